//! The History window (Edit → History…: every step; clicking one jumps to
//! it). The history itself is `document/history.rs`; the Edit menu and the
//! undo keys are commands (`shell/menus.rs`, `shell/commands.rs`).

use crate::editor::windows;
use eframe::egui;

use crate::editor::document::history::HISTORY_LIMIT;
use crate::editor::document::state::EditorState;

/// Whether the History window is open.
#[derive(Default)]
pub struct HistoryPanel {
    pub open: bool,
}

impl HistoryPanel {
    /// The History window: the steps oldest first, the current one
    /// highlighted, the undone ones greyed; a click jumps there.
    pub fn window(&mut self, ctx: &egui::Context, state: &mut EditorState) {
        let now = ctx.input(|i| i.time);
        let mut jump = None;
        windows::window(ctx, "History")
            .open(&mut self.open)
            .default_width(260.0)
            .show(ctx, |ui| {
                let history = &state.history;
                ui.label(format!(
                    "{} steps (at most {HISTORY_LIMIT}), {:.1} KiB",
                    history.steps().len(),
                    history.memory_bytes() as f64 / 1024.0
                ));
                ui.separator();
                egui::ScrollArea::vertical()
                    .max_height(360.0)
                    .stick_to_bottom(true)
                    .show(ui, |ui| {
                        for (index, step) in history.steps().iter().enumerate() {
                            let current = index == history.position();
                            let mut text = egui::RichText::new(&step.label);
                            if index > history.position() {
                                text = text.weak();
                            }
                            if ui.selectable_label(current, text).clicked() && !current {
                                jump = Some(index);
                            }
                        }
                    });
            });
        if let Some(index) = jump {
            state.jump_to(index, now);
        }
    }
}
