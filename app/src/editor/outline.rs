//! The scene outline (left panel): objects with their materials, the
//! materials, lights (add / remove), the light cloud and the camera. A click
//! selects; the inspector shows the selection.

use eframe::egui;
use ubershade_renderer::scene::Light;

use super::state::{EditorState, Selection};

/// Draws the outline.
pub fn outline(ui: &mut egui::Ui, state: &mut EditorState) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        egui::CollapsingHeader::new("Objects")
            .default_open(true)
            .show(ui, |ui| {
                for (index, object) in state.scene.objects.iter().enumerate() {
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
