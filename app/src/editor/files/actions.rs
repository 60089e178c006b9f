//! File actions of the editor: open (dialog, path field, drag and drop,
//! recent files) through the background [`Loader`], save and save-as,
//! screenshot export, the unsaved-changes prompt that guards opening
//! another scene and quitting, and the autosave with its recovery prompt
//! ([`Recovery`]). A failed load leaves the scene untouched.

use crate::editor::windows;
use std::path::PathBuf;

use eframe::egui;
use ubershade_renderer::Edit;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::scene::{Material, TextureId};
use ubershade_renderer::scene_file::save_scene;

use crate::editor::document::recovery::{Answer, Recovery};
use crate::editor::document::state::EditorState;
use crate::editor::files::loading::{self, DialogResult, LoadOutcome, LoadRequest, Loader};
use crate::editor::files::screenshot::export_screenshot;
use crate::editor::inspector::TextureSlotRef;
use crate::editor::viewport::Viewport;

/// What a path is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathPurpose {
    OpenModel,
    OpenScene,
    Texture {
        material: usize,
        slot: TextureSlotRef,
    },
    SaveScene,
    Screenshot,
}

impl PathPurpose {
    fn title(self) -> &'static str {
        match self {
            PathPurpose::OpenModel => "Open model",
            PathPurpose::OpenScene => "Open scene",
            PathPurpose::Texture { .. } => "Load texture",
            PathPurpose::SaveScene => "Save scene as",
            PathPurpose::Screenshot => "Export screenshot",
        }
    }
}

/// The path field shown when no native dialog exists.
struct PathPrompt {
    purpose: PathPurpose,
    text: String,
    reason: String,
    /// Focus the field on its first frame, so the user can type at once.
    just_opened: bool,
}

/// An action that would discard unsaved changes.
#[derive(Clone, Debug)]
enum Guarded {
    Open(LoadRequest),
    OpenBuiltin(String),
    Quit,
}

/// The editor's file handling.
pub struct Files {
    pub loader: Loader,
    prompt: Option<PathPrompt>,
    confirm: Option<Guarded>,
    /// Screenshot size; `None` = the viewport's size.
    pub screenshot_size: Option<(u32, u32)>,
    /// The user confirmed quitting with unsaved changes.
    quit_confirmed: bool,
    /// Skip native dialogs and always offer the path field
    /// (`UBERSHADE_NO_DIALOG=1`, and UI tests).
    pub no_dialogs: bool,
    /// The autosave and recovery prompt; `None` = no autosave.
    pub recovery: Option<Recovery>,
}

impl Default for Files {
    fn default() -> Self {
        Files {
            loader: Loader::new(),
            prompt: None,
            confirm: None,
            screenshot_size: None,
            quit_confirmed: false,
            no_dialogs: std::env::var("UBERSHADE_NO_DIALOG").is_ok_and(|v| v == "1"),
            recovery: None,
        }
    }
}

/// Binds `texture` to `slot` of `material`.
fn bind_slot(material: &mut Material, slot: TextureSlotRef, texture: Option<TextureId>) {
    material.set_texture(slot, texture);
}

impl Files {
    /// Asks for a path for `purpose`: the native dialog, or the path field.
    pub fn ask(
        &mut self,
        purpose: PathPurpose,
        state: &mut EditorState,
        viewport: &mut Viewport,
        now: f64,
    ) {
        let default_name = state
            .scene_path
            .as_ref()
            .and_then(|p| p.file_name())
            .map_or_else(
                || format!("{}.ron", state.scene.name),
                |n| n.to_string_lossy().into_owned(),
            );
        let result = match purpose {
            _ if self.no_dialogs => {
                DialogResult::Unavailable("native dialogs are turned off".into())
            }
            PathPurpose::OpenModel => loading::pick_model(),
            PathPurpose::OpenScene => loading::pick_scene(),
            PathPurpose::Texture { .. } => loading::pick_texture(),
            PathPurpose::SaveScene => loading::pick_save_scene(&default_name),
            PathPurpose::Screenshot => loading::pick_save_screenshot(),
        };
        match result {
            DialogResult::Picked(path) => self.act(purpose, path, state, viewport, now),
            DialogResult::Cancelled => {}
            DialogResult::Unavailable(reason) => {
                self.prompt = Some(PathPrompt {
                    purpose,
                    text: String::new(),
                    reason,
                    just_opened: true,
                })
            }
        }
    }

    /// Does `purpose` with `path`.
    pub fn act(
        &mut self,
        purpose: PathPurpose,
        path: PathBuf,
        state: &mut EditorState,
        viewport: &mut Viewport,
        now: f64,
    ) {
        match purpose {
            PathPurpose::OpenModel => self.guard(Guarded::Open(LoadRequest::Model(path)), state),
            PathPurpose::OpenScene => self.guard(Guarded::Open(LoadRequest::Scene(path)), state),
            PathPurpose::Texture { material, slot } => self.loader.start(LoadRequest::Texture {
                path,
                material,
                slot,
            }),
            PathPurpose::SaveScene => self.save(path, state, now),
            PathPurpose::Screenshot => self.screenshot(path, state, viewport, now),
        }
    }

    /// Opens a dropped or command-line file: models and scenes open, images
    /// go to the diffuse slot of the selected material.
    pub fn open_path(&mut self, path: PathBuf, state: &mut EditorState, now: f64) {
        if let Some(request) = loading::request_for_path(&path) {
            self.guard(Guarded::Open(request), state);
        } else if loading::is_image_path(&path) {
            match state.selected_material() {
                Some(material) => self.loader.start(LoadRequest::Texture {
                    path,
                    material,
                    slot: TextureSlotRef::Diffuse,
                }),
                None => state.toast(now, "Select a material to drop a texture on it", true),
            }
        } else {
            state.toast(
                now,
                format!("{}: not a model, scene or image", path.display()),
                true,
            );
        }
    }

    /// Opens a built-in scene (after the unsaved-changes prompt).
    pub fn open_builtin(&mut self, name: &str, state: &mut EditorState) {
        self.guard(Guarded::OpenBuiltin(name.to_owned()), state);
    }

    /// Saves to the scene's file, or asks where.
    pub fn save_or_ask(&mut self, state: &mut EditorState, viewport: &mut Viewport, now: f64) {
        match state.scene_path.clone() {
            Some(path) => self.save(path, state, now),
            None => self.ask(PathPurpose::SaveScene, state, viewport, now),
        }
    }

    fn save(&mut self, path: PathBuf, state: &mut EditorState, now: f64) {
        let path = if path.extension().is_none() {
            path.with_extension("ron")
        } else {
            path
        };
        match save_scene(&state.scene, &path) {
            Ok(()) => {
                state.toast(now, format!("Saved {}", path.display()), false);
                state.scene_path = Some(path.clone());
                state.mark_saved(true);
                state.remember(path);
            }
            Err(e) => state.toast(now, e.to_string(), true),
        }
    }

    fn screenshot(
        &mut self,
        path: PathBuf,
        state: &mut EditorState,
        viewport: &mut Viewport,
        now: f64,
    ) {
        let Some(renderer) = viewport.renderer_mut() else {
            state.toast(now, "No renderer: nothing to export", true);
            return;
        };
        match export_screenshot(renderer, &state.scene, self.screenshot_size, &path) {
            Ok(written) => state.toast(
                now,
                format!("Screenshot saved to {}", written.display()),
                false,
            ),
            Err(e) => state.toast(now, format!("{e:#}"), true),
        }
    }

    /// Runs `action` now, or asks first when there are unsaved changes.
    fn guard(&mut self, action: Guarded, state: &mut EditorState) {
        if state.dirty {
            self.confirm = Some(action);
        } else {
            self.run_guarded(action, state);
        }
    }

    fn run_guarded(&mut self, action: Guarded, state: &mut EditorState) {
        match action {
            Guarded::Open(request) => self.loader.start(request),
            Guarded::OpenBuiltin(name) => match builtin_scene(&name) {
                Ok(scene) => state.replace_scene(scene, None),
                Err(e) => state.toast(0.0, e.to_string(), true),
            },
            Guarded::Quit => {
                self.quit_confirmed = true;
                // The user discarded the changes: nothing is left to recover.
                if let Some(recovery) = &mut self.recovery {
                    recovery.remove(state, 0.0);
                }
            }
        }
    }

    /// Whether closing the window may go ahead (asks when there are unsaved
    /// changes). Going ahead is a clean exit: this session's recovery file
    /// is removed.
    pub fn may_close(&mut self, state: &mut EditorState, now: f64) -> bool {
        if self.quit_confirmed || !state.dirty {
            if let Some(recovery) = &mut self.recovery {
                recovery.remove(state, now);
            }
            return true;
        }
        self.confirm = Some(Guarded::Quit);
        false
    }

    /// Applies what the loader finished, then lets the autosave run.
    pub fn poll(&mut self, state: &mut EditorState, now: f64) {
        if let Some(outcome) = self.loader.poll() {
            self.apply(outcome, state, now);
        }
        if let Some(recovery) = &mut self.recovery {
            recovery.tick(state, now);
        }
    }

    fn apply(&mut self, outcome: LoadOutcome, state: &mut EditorState, now: f64) {
        match outcome {
            LoadOutcome::Scene {
                scene,
                path,
                warnings,
            } => {
                let is_scene_file = path
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("ron"));
                state.replace_scene(scene, is_scene_file.then(|| path.clone()));
                state.first_frame_clock = self.loader.last_started();
                state.toast(now, format!("Opened {}", path.display()), false);
                for warning in warnings.into_iter().take(5) {
                    state.toast(now, warning, true);
                }
                state.remember(path);
            }
            LoadOutcome::Texture {
                image,
                material,
                slot,
                path,
                warnings,
            } => {
                for warning in warnings {
                    state.toast(now, warning, true);
                }
                let Some(mut updated) = state.scene.materials.get(material).cloned() else {
                    state.toast(
                        now,
                        format!("{}: its material no longer exists", path.display()),
                        true,
                    );
                    return;
                };
                let id = state.scene.textures.len();
                state.scene.textures.push(image.clone());
                state.pending_edits.push(Edit::Texture { id, image });
                bind_slot(&mut updated, slot, Some(id));
                state.set_material(material, updated);
                state.toast(now, format!("Loaded {}", path.display()), false);
            }
            LoadOutcome::Recovered {
                scene, scene_path, ..
            } => {
                let name = scene.name.clone();
                state.replace_scene(scene, scene_path);
                state.mark_saved(false);
                if let Some(recovery) = &mut self.recovery {
                    recovery.recovered();
                }
                state.toast(now, format!("Recovered {name} (not saved yet)"), false);
            }
            LoadOutcome::Failed { path, error } => {
                if let Some(recovery) = &mut self.recovery
                    && recovery.is_offering()
                    && recovery.file() == path
                {
                    recovery.recovery_failed(error.clone());
                }
                state.toast(now, error, true)
            }
            LoadOutcome::Cancelled => {
                if let Some(recovery) = self.recovery.as_mut().filter(|r| r.is_offering()) {
                    recovery.recovery_failed("loading was cancelled".into());
                }
                state.toast(now, "Loading cancelled", false)
            }
        }
    }

    /// The path field, the unsaved-changes prompt, and the loading indicator.
    pub fn windows(
        &mut self,
        ctx: &egui::Context,
        state: &mut EditorState,
        viewport: &mut Viewport,
    ) {
        let now = ctx.input(|i| i.time);
        if let Some(recovery) = &mut self.recovery
            && let Some(answer) = recovery.prompt(ctx)
        {
            match answer {
                Answer::Recover => {
                    self.loader
                        .start(LoadRequest::Recovery(recovery.file().to_path_buf()));
                    recovery.recovering();
                }
                Answer::Discard => recovery.discard_found(state, now),
            }
        }
        if let Some(prompt) = self.prompt.as_mut() {
            let mut open = true;
            let mut chosen = None;
            windows::window(ctx, prompt.purpose.title())
                .open(&mut open)
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label(format!("No native file dialog: {}", prompt.reason));
                    chosen = loading::path_field(ui, "Path:", &mut prompt.text, prompt.just_opened);
                    prompt.just_opened = false;
                });
            let purpose = prompt.purpose;
            if let Some(path) = chosen {
                self.prompt = None;
                self.act(purpose, path, state, viewport, now);
            } else if !open {
                self.prompt = None;
            }
        }
        if let Some(action) = self.confirm.clone() {
            let mut decision = None;
            windows::window(ctx, "Unsaved changes")
                .collapsible(false)
                .resizable(false)
                .show(ctx, |ui| {
                    ui.label("The scene has unsaved changes. Discard them?");
                    ui.horizontal(|ui| {
                        if ui.button("Discard").clicked() {
                            decision = Some(true);
                        }
                        if ui.button("Cancel").clicked() {
                            decision = Some(false);
                        }
                    });
                });
            if let Some(discard) = decision {
                self.confirm = None;
                if discard {
                    let quitting = matches!(action, Guarded::Quit);
                    self.run_guarded(action, state);
                    if quitting {
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                }
            }
        }
    }

    /// Status-bar indicator: what is loading, a progress bar, and Cancel;
    /// whether it showed anything.
    pub fn busy_indicator(&mut self, ui: &mut egui::Ui) -> bool {
        let Some((label, fraction)) = self.loader.busy() else {
            return false;
        };
        {
            ui.label(label);
            ui.add(
                egui::ProgressBar::new(fraction)
                    .desired_width(160.0)
                    .show_percentage(),
            );
            if ui.small_button("Cancel").clicked() {
                self.loader.cancel();
            }
            ui.ctx().request_repaint();
        }
        true
    }
}
