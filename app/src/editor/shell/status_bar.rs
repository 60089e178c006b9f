//! The status bar: GPU and CPU frame time (the costliest pass), the
//! viewport's size and whether adaptive resolution is active, the adapter,
//! device-loss and layout-fault notes, light count, g-buffer bytes per
//! pixel, flagged tangents, the view, the unsaved flag and the loader's
//! progress, and the reference path's samples and estimated error while
//! it lights the view.

use eframe::egui;

use crate::editor::EditorApp;
use crate::editor::shell::ui_report;
use crate::editor::windows::timings;

impl EditorApp {
    pub(in crate::editor) fn status_bar(&mut self, ui: &mut egui::Ui) {
        let scene = &self.state.scene;
        let lights = scene.lights.len() + scene.light_cloud.map_or(0, |c| c.count as usize);
        let (size, layout, layout_details) = self
            .viewport
            .renderer()
            .map(|r| (r.size(), r.layout()))
            .map_or(((0, 0), String::new(), String::new()), |(s, l)| {
                (s, format!("{} B/px", l.bytes_per_pixel()), l.describe())
            });
        ui.horizontal(|ui| {
            // First, so its Cancel button is never pushed off the window.
            if self.files.busy_indicator(ui) {
                ui.separator();
            }
            if timings::status_label(ui, self.viewport.renderer(), self.viewport.frame_ms) {
                self.timings.open = true;
            }
            ui.separator();
            ui.label(format!("{}×{}", size.0, size.1));
            if let Some(adaptive) = self.viewport.adaptive.status_label() {
                ui.separator();
                ui.label(adaptive);
            }
            ui.separator();
            ui.label(&self.viewport.adapter);
            if let Some(notice) = &self.viewport.device_notice {
                ui.colored_label(egui::Color32::LIGHT_RED, "device lost, rebuilt")
                    .on_hover_text(notice);
            }
            if let Some(fault) = self.viewport.renderer().and_then(|r| r.layout_fault()) {
                ui.separator();
                ui.colored_label(
                    egui::Color32::LIGHT_RED,
                    "g-buffer layout failed: previous in use",
                )
                .on_hover_text(fault);
            }
            if let Some(renderer) = self.viewport.renderer()
                && renderer.layout().environment.reference()
                && let Some(estimate) = renderer.environment().estimate()
            {
                ui.separator();
                let refining = renderer.environment().refining(&scene.view);
                ui.label(format!(
                    "reference {} spp {}",
                    renderer.environment().samples(),
                    crate::editor::windows::environment::estimate_label(
                        &estimate,
                        refining,
                        self.viewport.error_target
                    )
                ))
                .on_hover_text(
                    "The reference path's estimated error: the mean over the lit pixels of \
                     each pixel's standard error relative to its mean",
                );
            }
            ui.separator();
            ui.label(format!("{lights} lights"));
            ui.separator();
            ui.label(format!("g-buffer {layout}"))
                .on_hover_text(layout_details);
            ui.separator();
            ui.label(format!(
                "{} flagged tangents",
                scene.flagged_tangent_count()
            ));
            ui.separator();
            ui.label(ui_report::view_label(&scene.view));
            if self.state.dirty {
                ui.separator();
                ui.label("unsaved changes");
            }
        });
    }
}
