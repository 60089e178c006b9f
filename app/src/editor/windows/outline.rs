//! The scene outline (left panel): objects with their materials, the
//! materials, lights (add / remove), the light cloud and the camera. A click
//! selects; the inspector shows the selection.
//!
//! The object list is virtualized (`ScrollArea::show_rows`: only the rows
//! in view are laid out), so a CAD model of 10⁵ parts scrolls as fast as
//! one of ten, and a filter box narrows it to the names that contain the
//! text ([`ObjectFilter`], recomputed only when the text or the scene's
//! objects change).

use eframe::egui;
use ubershade_renderer::scene::{Light, SceneObject};

use crate::editor::document::state::{EditorState, Selection};
use crate::editor::windows::text_field::labelled_text_field;

/// Height of the object list before it scrolls, in points.
const OBJECT_LIST_HEIGHT: f32 = 320.0;

/// The outline's object filter and the objects it lets through.
#[derive(Default)]
pub struct ObjectFilter {
    /// What the names must contain (case-insensitive); empty: all.
    pub text: String,
    /// Indices of the matching objects, for `key`.
    matches: Vec<usize>,
    /// What `matches` was computed for: the text, and the object list's
    /// address and length (a loaded scene has a new list).
    key: Option<(String, usize, usize)>,
}

impl ObjectFilter {
    /// The indices of the objects whose names contain the text.
    pub fn matches(&mut self, objects: &[SceneObject]) -> &[usize] {
        let key = (self.text.clone(), objects.as_ptr() as usize, objects.len());
        if self.key.as_ref() != Some(&key) {
            let needle = self.text.to_lowercase();
            self.matches = objects
                .iter()
                .enumerate()
                .filter(|(_, o)| needle.is_empty() || o.name.to_lowercase().contains(&needle))
                .map(|(index, _)| index)
                .collect();
            self.key = Some(key);
        }
        &self.matches
    }
}

/// The object list: the filter box, then the matching rows (only those in
/// view are laid out).
fn object_list(ui: &mut egui::Ui, state: &mut EditorState, filter: &mut ObjectFilter) {
    ui.horizontal(|ui| {
        labelled_text_field(ui, "Filter:", &mut filter.text, ("name contains…", 140.0));
    });
    let total = state.scene.objects.len();
    let filtering = !filter.text.is_empty();
    let matches = filter.matches(&state.scene.objects);
    if filtering {
        ui.weak(format!("{} of {total} objects", matches.len()));
    }
    let row_height = ui.spacing().interact_size.y;
    egui::ScrollArea::vertical()
        .id_salt("outline objects")
        .max_height(OBJECT_LIST_HEIGHT)
        .auto_shrink([false, true])
        .show_rows(ui, row_height, matches.len(), |ui, rows| {
            for &index in &matches[rows] {
                let Some(object) = state.scene.objects.get(index) else {
                    continue;
                };
                let material = state
                    .scene
                    .materials
                    .get(object.material)
                    .map_or("?", |m| m.name.as_str());
                let selected = state.selection == Selection::Object(index);
                if ui
                    .selectable_label(selected, format!("{} · {material}", object.name))
                    .clicked()
                {
                    state.selection = Selection::Object(index);
                }
            }
        });
}

/// Draws the outline.
pub fn outline(ui: &mut egui::Ui, state: &mut EditorState, filter: &mut ObjectFilter) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        egui::CollapsingHeader::new(format!("Objects ({})", state.scene.objects.len()))
            .id_salt("outline objects header")
            .default_open(true)
            .show(ui, |ui| object_list(ui, state, filter));
        egui::CollapsingHeader::new("Materials")
            .default_open(true)
            .show(ui, |ui| {
                for (index, material) in state.scene.materials.iter().enumerate() {
                    let selected = state.selection == Selection::Material(index);
                    let label = format!("{} ({})", material.name, material.model.display_name());
                    if ui.selectable_label(selected, label).clicked() {
                        state.selection = Selection::Material(index);
                    }
                }
            });
        egui::CollapsingHeader::new("Lights")
            .default_open(true)
            .show(ui, |ui| {
                let mut remove = None;
                for index in 0..state.scene.lights.len() {
                    ui.horizontal(|ui| {
                        let selected = state.selection == Selection::Light(index);
                        if ui
                            .selectable_label(selected, format!("Light {}", index + 1))
                            .clicked()
                        {
                            state.selection = Selection::Light(index);
                        }
                        if ui
                            .small_button("Remove")
                            .on_hover_text("Remove this light")
                            .clicked()
                        {
                            remove = Some(index);
                        }
                    });
                }
                if let Some(index) = remove {
                    state.scene.lights.remove(index);
                    state.selection = Selection::None;
                    state.lights_changed();
                }
                if ui.button("Add light").clicked() {
                    state.scene.lights.push(Light::default());
                    state.selection = Selection::Light(state.scene.lights.len() - 1);
                    state.lights_changed();
                }
                if let Some(cloud) = state.scene.light_cloud {
                    let selected = state.selection == Selection::LightCloud;
                    if ui
                        .selectable_label(selected, format!("Light cloud ({} lights)", cloud.count))
                        .clicked()
                    {
                        state.selection = Selection::LightCloud;
                    }
                }
            });
        let selected = state.selection == Selection::Camera;
        if ui.selectable_label(selected, "Camera").clicked() {
            state.selection = Selection::Camera;
        }
    });
}

#[cfg(test)]
#[path = "tests/outline.rs"]
mod tests;
