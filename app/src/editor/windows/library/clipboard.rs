//! Ctrl+C / Ctrl+V of the selected object's (or material's) material.
//!
//! egui turns the keys into [`egui::Event::Copy`] and
//! [`egui::Event::Paste`] (with the system clipboard's text; no event at
//! all when it is empty), so Copy also puts the material on the system
//! clipboard, as library RON with absolute texture paths, and keeps it (with
//! its decoded textures) in [`Copied`]. Paste of that same text applies the
//! kept copy; other text is parsed as a library material, so a material
//! copied from another editor or a text file pastes too. Nothing happens
//! while a text field has the keyboard (it copies and pastes text then).
//! Paste writes through [`EditorState::set_material`].

use std::path::Path;

use eframe::egui;
use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::scene::TextureSource;

use crate::editor::document::state::EditorState;
use crate::editor::windows::library::store::{self, StoredMaterial};
use crate::editor::windows::library::{apply_stored, stored_from_scene};

/// The last material copied in this editor.
#[derive(Clone, Debug)]
pub struct Copied {
    /// What went to the system clipboard.
    pub text: String,
    pub stored: StoredMaterial,
}

/// The clipboard text of `stored`: its library RON, file textures as
/// absolute paths.
pub fn clipboard_text(stored: &StoredMaterial) -> Result<String, String> {
    let file = store::material_file(
        &stored.material,
        &stored.material.name,
        &stored.textures,
        |_, image| {
            Ok(match &image.source {
                TextureSource::File(path) => std::path::absolute(path)
                    .unwrap_or_else(|_| path.clone())
                    .to_string_lossy()
                    .into_owned(),
                builtin => builtin.to_string(),
            })
        },
    )?;
    store::to_text(&file)
}

/// Handles this frame's Copy and Paste events (see the module docs).
pub fn handle_events(
    ctx: &egui::Context,
    state: &mut EditorState,
    clipboard: &mut Option<Copied>,
    limits: &TextureLimits,
) {
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    let now = ctx.input(|i| i.time);
    let events: Vec<egui::Event> = ctx.input(|i| {
        i.events
            .iter()
            .filter(|e| matches!(e, egui::Event::Copy | egui::Event::Paste(_)))
            .cloned()
            .collect()
    });
    for event in events {
        match event {
            egui::Event::Copy => copy(ctx, state, clipboard, now),
            egui::Event::Paste(text) => paste(state, clipboard, &text, limits, now),
            _ => {}
        }
    }
}

fn copy(ctx: &egui::Context, state: &mut EditorState, clipboard: &mut Option<Copied>, now: f64) {
    let Some(stored) = state
        .selected_material()
        .and_then(|index| stored_from_scene(state, index))
    else {
        return;
    };
    match clipboard_text(&stored) {
        Ok(text) => {
            ctx.copy_text(text.clone());
            state.toast(
                now,
                format!("Copied material {}", stored.material.name),
                false,
            );
            *clipboard = Some(Copied { text, stored });
        }
        Err(e) => state.toast(now, format!("Copy: {e}"), true),
    }
}

fn paste(
    state: &mut EditorState,
    clipboard: &Option<Copied>,
    text: &str,
    limits: &TextureLimits,
    now: f64,
) {
    let Some(target) = state.selected_material() else {
        return;
    };
    let stored = match clipboard.as_ref().filter(|c| c.text == text) {
        Some(copied) => copied.stored.clone(),
        None => {
            let origin = Path::new("clipboard");
            let parsed = store::parse(text, origin)
                .and_then(|file| store::resolve(&file, Path::new("."), origin, limits));
            match parsed {
                Ok(stored) => stored,
                Err(e) => {
                    state.toast(now, format!("Paste: {e}"), true);
                    return;
                }
            }
        }
    };
    apply_stored(state, target, &stored);
    state.toast(
        now,
        format!("Pasted material {}", stored.material.name),
        false,
    );
}
