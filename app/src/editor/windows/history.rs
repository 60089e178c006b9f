//! The Edit menu (Undo <what> / Redo <what>, the History window), the
//! History window (every step; clicking one jumps to it) and the undo
//! shortcuts: Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y, ignored while a text field
//! has the keyboard (it has its own undo). The history itself is
//! `history.rs`.

use crate::editor::windows;
use eframe::egui;

use crate::editor::document::history::HISTORY_LIMIT;
use crate::editor::document::state::EditorState;

/// Whether the History window is open.
#[derive(Default)]
pub struct HistoryPanel {
    pub open: bool,
}

/// Applies Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y.
pub fn undo_shortcuts(ctx: &egui::Context, state: &mut EditorState) {
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    let now = ctx.input(|i| i.time);
    let command = egui::Modifiers::COMMAND;
    let redo = ctx.input_mut(|i| {
        i.consume_shortcut(&egui::KeyboardShortcut::new(
            command | egui::Modifiers::SHIFT,
            egui::Key::Z,
        )) || i.consume_shortcut(&egui::KeyboardShortcut::new(command, egui::Key::Y))
    });
    if redo {
        state.redo(now);
    } else if ctx
        .input_mut(|i| i.consume_shortcut(&egui::KeyboardShortcut::new(command, egui::Key::Z)))
    {
        state.undo(now);
    }
}

/// The Edit menu.
pub fn edit_menu(ui: &mut egui::Ui, state: &mut EditorState, panel: &mut HistoryPanel) {
    let now = ui.input(|i| i.time);
    let undo = state.history.undo_label().map(|l| format!("Undo {l}"));
    let redo = state.history.redo_label().map(|l| format!("Redo {l}"));
    let undo_button = egui::Button::new(undo.as_deref().unwrap_or("Undo")).shortcut_text("Ctrl+Z");
    if ui.add_enabled(undo.is_some(), undo_button).clicked() {
        state.undo(now);
    }
    let redo_button =
        egui::Button::new(redo.as_deref().unwrap_or("Redo")).shortcut_text("Ctrl+Shift+Z");
    if ui.add_enabled(redo.is_some(), redo_button).clicked() {
        state.redo(now);
    }
    ui.separator();
    if ui.button("History…").clicked() {
        panel.open = true;
    }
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
