//! The menu bar: File, Edit, View (`view_menu.rs`), Scene and Help. Every
//! item that runs a command is drawn from the command table
//! (`commands.rs`: its label and keys) and runs it through
//! [`EditorApp::run_command`]; the rest (the screenshot size, recent
//! files, the built-in scenes) are settings and lists.

use eframe::egui;

use crate::editor::EditorApp;
use crate::editor::shell::commands::{Command, command_button};
use crate::editor::shell::view_menu::view_menu;

impl EditorApp {
    /// The menu bar's contents.
    pub(in crate::editor) fn menu_bar(&mut self, ui: &mut egui::Ui) {
        let now = ui.input(|i| i.time);
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| self.file_menu(ui, now));
            ui.menu_button("Edit", |ui| self.edit_menu(ui));
            ui.menu_button("View", |ui| view_menu(self, ui, now));
            ui.menu_button("Scene", |ui| {
                for name in ubershade_renderer::builtin::builtin_names() {
                    if ui.button(name).clicked() {
                        self.files.open_builtin(name, &mut self.state);
                    }
                }
            });
            ui.menu_button("Help", |ui| {
                self.command_items(ui, &[Command::ShowKeys, Command::ShowAbout]);
            });
        });
    }

    /// A menu item per command, each enabled as [`EditorApp::enabled`]
    /// says; runs the one clicked.
    fn command_items(&mut self, ui: &mut egui::Ui, commands: &[Command]) {
        for &command in commands {
            if command_button(ui, command, None, self.enabled(command)) {
                self.run_command(ui.ctx(), command);
            }
        }
    }

    fn file_menu(&mut self, ui: &mut egui::Ui, now: f64) {
        self.command_items(
            ui,
            &[
                Command::OpenModel,
                Command::OpenScene,
                Command::SaveScene,
                Command::SaveSceneAs,
            ],
        );
        ui.separator();
        self.command_items(ui, &[Command::ExportScreenshot]);
        let viewport = &self.viewport;
        ui.horizontal(|ui| {
            let mut custom = self.files.screenshot_size.is_some();
            ui.checkbox(&mut custom, "at");
            let (mut w, mut h) = self
                .files
                .screenshot_size
                .unwrap_or_else(|| viewport.renderer().map_or((1920, 1080), |r| r.size()));
            ui.add_enabled(
                custom,
                egui::DragValue::new(&mut w).range(1..=16384).suffix(" px"),
            );
            ui.label("×");
            ui.add_enabled(
                custom,
                egui::DragValue::new(&mut h).range(1..=16384).suffix(" px"),
            );
            self.files.screenshot_size = custom.then_some((w, h));
        });
        ui.separator();
        let state = &mut self.state;
        ui.menu_button("Recent", |ui| {
            if state.recent.is_empty() {
                ui.label("(none)");
            }
            for path in state.recent.clone() {
                if ui.button(path.display().to_string()).clicked() {
                    self.files.open_path(path, state, now);
                }
            }
        });
        ui.separator();
        self.command_items(ui, &[Command::Quit]);
    }

    /// Undo <what> / Redo <what> (the history's labels of the next steps)
    /// and the History window.
    fn edit_menu(&mut self, ui: &mut egui::Ui) {
        let history = &self.state.history;
        let undo = history.undo_label().map(|l| format!("Undo {l}"));
        let redo = history.redo_label().map(|l| format!("Redo {l}"));
        for (command, label) in [(Command::Undo, undo), (Command::Redo, redo)] {
            if command_button(ui, command, label.as_deref(), self.enabled(command)) {
                self.run_command(ui.ctx(), command);
            }
        }
        ui.separator();
        self.command_items(ui, &[Command::ShowHistory]);
    }
}
