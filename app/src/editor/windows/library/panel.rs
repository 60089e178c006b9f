//! The Library window (View → Library…): the presets and the user's
//! materials as preview spheres in a grid; click one to choose it, then
//! Apply it to the selected object's material, or (user entries only)
//! Rename or Delete it (Delete asks first). Above the grid, the selected
//! material's own preview and Save selected to library (a name field).
//! The library is read when the window first opens and on Refresh; the
//! files that did not load are listed, one line each, above the grid.

use crate::editor::windows;
use std::path::PathBuf;

use eframe::egui;
use ubershade_renderer::Renderer;
use ubershade_renderer::loading::TextureLimits;

use crate::editor::document::state::EditorState;
use crate::editor::windows::library::clipboard::Copied;
use crate::editor::windows::library::preview::Previews;
use crate::editor::windows::library::{Library, Origin, apply_stored, store};

/// Grid columns of the entries.
const COLUMNS: usize = 4;

/// The Library window's state.
pub struct LibraryPanel {
    pub open: bool,
    /// The library folder (`None`: presets only).
    dir: Option<PathBuf>,
    library: Option<Library>,
    pub previews: Previews,
    /// The name Save selected writes under.
    pub save_name: String,
    /// The chosen entry (index into the library's entries).
    chosen: Option<usize>,
    rename_to: String,
    confirm_delete: bool,
    /// What Ctrl+C copied (see [`super::clipboard`]).
    pub clipboard: Option<Copied>,
}

impl LibraryPanel {
    pub fn new(dir: Option<PathBuf>) -> Self {
        LibraryPanel {
            open: false,
            dir,
            library: None,
            previews: Previews::default(),
            save_name: String::new(),
            chosen: None,
            rename_to: String::new(),
            confirm_delete: false,
            clipboard: None,
        }
    }

    /// Uses `dir` as the library folder (read again when next shown).
    pub fn set_dir(&mut self, dir: Option<PathBuf>) {
        self.dir = dir;
        self.library = None;
        self.chosen = None;
    }

    /// The library as last read (`None` before the window first showed).
    pub fn library(&self) -> Option<&Library> {
        self.library.as_ref()
    }

    /// Whether a preview still waits for its render.
    pub fn previews_pending(&self) -> bool {
        self.previews.pending
    }

    fn reload(&mut self, limits: &TextureLimits) {
        self.library = Some(Library::load(self.dir.as_deref(), limits));
        self.chosen = None;
        self.confirm_delete = false;
    }

    /// The window, when open.
    pub fn window(
        &mut self,
        ctx: &egui::Context,
        state: &mut EditorState,
        device: Option<&Renderer>,
        limits: &TextureLimits,
    ) {
        if self.library.is_none() {
            self.reload(limits);
        }
        self.previews.begin_frame();
        let mut open = self.open;
        windows::window(ctx, "Library")
            .open(&mut open)
            .default_size([470.0, 640.0])
            .show(ctx, |ui| self.contents(ui, state, device, limits));
        self.open = open;
    }

    fn contents(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        device: Option<&Renderer>,
        limits: &TextureLimits,
    ) {
        let now = ui.input(|i| i.time);
        ui.horizontal(|ui| {
            let folder = self.dir.as_ref().map_or_else(
                || "(no library folder: presets only)".to_owned(),
                |d| d.display().to_string(),
            );
            ui.label(format!("Folder: {folder}"));
            if ui.button("Refresh").clicked() {
                self.reload(limits);
            }
        });
        if let Some(library) = &self.library {
            for error in &library.errors {
                ui.colored_label(egui::Color32::LIGHT_RED, error);
            }
        }
        ui.separator();
        self.save_row(ui, state, device, now, limits);
        ui.separator();
        self.chosen_row(ui, state, now, limits);
        ui.separator();
        self.grid(ui, device);
    }

    /// The selected material's preview and Save selected to library.
    fn save_row(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        device: Option<&Renderer>,
        now: f64,
        limits: &TextureLimits,
    ) {
        let selected = state
            .selected_material()
            .and_then(|index| crate::editor::windows::library::stored_from_scene(state, index));
        ui.horizontal(|ui| {
            let Some(selected) = selected else {
                ui.label("Select an object to save or apply a material.");
                return;
            };
            self.previews
                .show(ui, device, &selected.material, &selected.textures);
            ui.vertical(|ui| {
                ui.label(format!("Selected: {}", selected.material.name));
                ui.horizontal(|ui| {
                    let label = ui.label("Library name");
                    ui.add(
                        egui::TextEdit::singleline(&mut self.save_name)
                            .hint_text(&selected.material.name)
                            .desired_width(160.0),
                    )
                    .labelled_by(label.id);
                });
                let Some(dir) = self.dir.clone() else {
                    return;
                };
                if ui.button("Save selected to library").clicked() {
                    let name = match self.save_name.trim() {
                        "" => selected.material.name.clone(),
                        name => name.to_owned(),
                    };
                    match store::save_material(&dir, &name, &selected.material, &selected.textures)
                    {
                        Ok(path) => {
                            state.toast(now, format!("Saved {}", path.display()), false);
                            self.reload(limits);
                        }
                        Err(e) => state.toast(now, e, true),
                    }
                }
            });
        });
    }

    /// The chosen entry's actions: Apply, and for user entries Rename and
    /// Delete (with a confirmation).
    fn chosen_row(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        now: f64,
        limits: &TextureLimits,
    ) {
        let Some(entry) = self
            .chosen
            .and_then(|i| self.library.as_ref()?.entries.get(i))
            .cloned()
        else {
            ui.label("Click a material below to choose it.");
            return;
        };
        let mut reload = false;
        ui.horizontal(|ui| {
            let kind = match entry.origin {
                Origin::Preset => "preset",
                Origin::User(_) => "user",
            };
            ui.label(format!("Chosen: {} ({kind})", entry.name()));
            let target = state.selected_material();
            if ui
                .add_enabled(target.is_some(), egui::Button::new("Apply"))
                .on_disabled_hover_text("select an object first")
                .clicked()
                && let Some(target) = target
            {
                apply_stored(state, target, &entry.stored);
                state.toast(now, format!("Applied {}", entry.name()), false);
            }
        });
        let Origin::User(path) = &entry.origin else {
            return;
        };
        ui.horizontal(|ui| {
            let label = ui.label("Rename to");
            ui.add(egui::TextEdit::singleline(&mut self.rename_to).desired_width(160.0))
                .labelled_by(label.id);
            if ui.button("Rename").clicked() {
                match store::rename_entry(path, &entry.stored, self.rename_to.trim()) {
                    Ok(new_path) => {
                        state.toast(now, format!("Renamed to {}", new_path.display()), false);
                        reload = true;
                    }
                    Err(e) => state.toast(now, e, true),
                }
            }
            if self.confirm_delete {
                ui.label(format!("Delete {}?", entry.name()));
                if ui.button("Yes, delete").clicked() {
                    match store::delete_entry(path) {
                        Ok(()) => {
                            state.toast(now, format!("Deleted {}", path.display()), false);
                            reload = true;
                        }
                        Err(e) => state.toast(now, e, true),
                    }
                }
                if ui.button("Cancel").clicked() {
                    self.confirm_delete = false;
                }
            } else if ui.button("Delete…").clicked() {
                self.confirm_delete = true;
            }
        });
        if reload {
            self.reload(limits);
        }
    }

    /// Every entry: preview, then its name (click to choose).
    fn grid(&mut self, ui: &mut egui::Ui, device: Option<&Renderer>) {
        let Some(library) = &self.library else {
            return;
        };
        let mut chosen = self.chosen;
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                egui::Grid::new("library grid")
                    .spacing(egui::vec2(8.0, 8.0))
                    .show(ui, |ui| {
                        for (i, entry) in library.entries.iter().enumerate() {
                            ui.vertical(|ui| {
                                ui.set_width(preview_width());
                                self.previews.show(
                                    ui,
                                    device,
                                    &entry.stored.material,
                                    &entry.stored.textures,
                                );
                                let mut text = egui::RichText::new(entry.name()).small();
                                if entry.origin != Origin::Preset {
                                    text = text.italics();
                                }
                                if ui.selectable_label(chosen == Some(i), text).clicked() {
                                    chosen = Some(i);
                                }
                            });
                            if i % COLUMNS == COLUMNS - 1 {
                                ui.end_row();
                            }
                        }
                    });
            });
        if chosen != self.chosen {
            self.chosen = chosen;
            self.confirm_delete = false;
            self.rename_to = chosen
                .and_then(|i| library.entries.get(i))
                .map(|e| e.name().to_owned())
                .unwrap_or_default();
        }
    }
}

fn preview_width() -> f32 {
    crate::editor::windows::library::preview::PREVIEW_SIZE as f32
}
