//! The editor's commands in one table (after rerun's `UICommand` and egui's
//! demo app): each [`Command`]'s menu label, its keys and its line of help
//! ([`Command::info`]). The menus draw their items from it
//! ([`command_button`]), [`pressed`] turns a frame's keys into commands, and
//! the Keys window lists it ([`key_help`]), so a key cannot be bound without
//! appearing in the help, nor shown beside a menu item it does not run.
//! What a command does is `EditorApp::run_command` (`editor/mod.rs`).

use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};
use ubershade_renderer::scene::ViewMode;

/// Something the user asks the editor to do, from a menu or a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    OpenModel,
    OpenScene,
    SaveScene,
    SaveSceneAs,
    ExportScreenshot,
    Quit,
    Undo,
    Redo,
    ShowHistory,
    /// One of the ten views with a key of its own ([`ViewMode::key`]).
    ShowView(ViewMode),
    ToggleWireframe,
    CopyMaterial,
    PasteMaterial,
    ShowKeys,
    ShowAbout,
}

/// How the keyboard invokes a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keys {
    /// From a menu only.
    None,
    /// Shortcuts, consumed from egui's input (the first is shown in menus).
    Shortcuts(&'static [KeyboardShortcut]),
    /// A typed character (either case for a letter).
    Typed(char),
    /// The platform's copy or paste event, named as its keys: the event
    /// carries the clipboard's text, so the library's clipboard
    /// (`windows/library/clipboard.rs`) answers it.
    ClipboardEvent(&'static str),
}

/// A command's row of the table.
#[derive(Clone, Copy, Debug)]
pub struct CommandInfo {
    /// The menu item's text.
    pub label: &'static str,
    pub keys: Keys,
    /// What the Keys window says it does.
    pub help: &'static str,
    /// Whether its keys act while a text field has the keyboard (a text
    /// field has its own undo, and digits are text there).
    pub while_typing: bool,
}

const SCREENSHOT_KEYS: &[KeyboardShortcut] = &[KeyboardShortcut::new(Modifiers::NONE, Key::F12)];
const UNDO_KEYS: &[KeyboardShortcut] = &[KeyboardShortcut::new(Modifiers::COMMAND, Key::Z)];
const REDO_KEYS: &[KeyboardShortcut] = &[
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z),
    KeyboardShortcut::new(Modifiers::COMMAND, Key::Y),
];

/// What the pointer does in the viewport: the Keys window's other rows.
pub const GESTURES: &[(&str, &str)] = &[
    ("left drag", "orbit"),
    ("middle drag", "pan"),
    ("wheel", "zoom"),
    ("right drag", "spin the light cloud"),
    ("double click", "frame selection"),
    ("Ctrl+click", "pixel probe"),
];

impl Command {
    /// Every command, in the Keys window's order.
    pub fn all() -> Vec<Command> {
        let mut all = vec![
            Command::OpenModel,
            Command::OpenScene,
            Command::SaveScene,
            Command::SaveSceneAs,
            Command::ExportScreenshot,
            Command::Quit,
            Command::Undo,
            Command::Redo,
            Command::ShowHistory,
        ];
        all.extend(
            ViewMode::ALL
                .into_iter()
                .filter(|mode| mode.key().is_some())
                .map(Command::ShowView),
        );
        all.extend([
            Command::ToggleWireframe,
            Command::CopyMaterial,
            Command::PasteMaterial,
            Command::ShowKeys,
            Command::ShowAbout,
        ]);
        all
    }

    /// The command's row of the table.
    pub fn info(self) -> CommandInfo {
        let row = |label, keys, help, while_typing| CommandInfo {
            label,
            keys,
            help,
            while_typing,
        };
        match self {
            Command::OpenModel => row("Open model…", Keys::None, "open an OBJ", true),
            Command::OpenScene => row("Open scene…", Keys::None, "open a scene file", true),
            Command::SaveScene => row("Save scene", Keys::None, "save the scene", true),
            Command::SaveSceneAs => {
                row("Save scene as…", Keys::None, "save under a new name", true)
            }
            Command::ExportScreenshot => row(
                "Export screenshot…",
                Keys::Shortcuts(SCREENSHOT_KEYS),
                "export screenshot",
                true,
            ),
            Command::Quit => row("Quit", Keys::None, "quit", true),
            Command::Undo => row("Undo", Keys::Shortcuts(UNDO_KEYS), "undo", false),
            Command::Redo => row("Redo", Keys::Shortcuts(REDO_KEYS), "redo", false),
            Command::ShowHistory => row("History…", Keys::None, "every step", true),
            Command::ShowView(mode) => CommandInfo {
                label: mode.display_name(),
                keys: mode.key().map_or(Keys::None, Keys::Typed),
                // "1 Diffuse" names its key already: the help says "Diffuse".
                help: mode
                    .display_name()
                    .trim_start_matches(|c: char| c.is_ascii_digit())
                    .trim_start(),
                while_typing: false,
            },
            Command::ToggleWireframe => row("Wireframe", Keys::Typed('w'), "wireframe", false),
            Command::CopyMaterial => row(
                "Copy material",
                Keys::ClipboardEvent("Ctrl+C"),
                "copy the selected object's material",
                false,
            ),
            Command::PasteMaterial => row(
                "Paste material",
                Keys::ClipboardEvent("Ctrl+V"),
                "paste onto the selected object's material",
                false,
            ),
            Command::ShowKeys => row("Keys", Keys::None, "this window", true),
            Command::ShowAbout => row("About", Keys::None, "about ubershade", true),
        }
    }

    /// Its keys as the Keys window and the menus write them (`None`
    /// without any).
    pub fn keys_text(self) -> Option<String> {
        match self.info().keys {
            Keys::None => None,
            Keys::Shortcuts(shortcuts) => Some(
                shortcuts
                    .iter()
                    .map(shortcut_text)
                    .collect::<Vec<_>>()
                    .join(" or "),
            ),
            Keys::Typed(c) => Some(c.to_string()),
            Keys::ClipboardEvent(keys) => Some(keys.to_owned()),
        }
    }
}

/// A shortcut as written on this platform ("Ctrl+Shift+Z").
fn shortcut_text(shortcut: &KeyboardShortcut) -> String {
    shortcut.format(&egui::ModifierNames::NAMES, cfg!(target_os = "macos"))
}

/// The commands this frame's keys ask for, in the order they came: each
/// shortcut is consumed (so egui does not see it again), shortcuts with
/// more modifiers first (Ctrl+Shift+Z is redo, not undo); typed keys only
/// while no text field has the keyboard, as every command not meant
/// `while_typing`.
pub fn pressed(ctx: &egui::Context) -> Vec<Command> {
    let typing = ctx.egui_wants_keyboard_input();
    let usable = |command: &Command| !typing || command.info().while_typing;
    let mut shortcuts: Vec<(KeyboardShortcut, Command)> = Command::all()
        .into_iter()
        .filter(usable)
        .flat_map(|command| match command.info().keys {
            Keys::Shortcuts(keys) => keys.iter().map(|k| (*k, command)).collect(),
            _ => Vec::new(),
        })
        .collect();
    shortcuts.sort_by_key(|(shortcut, _)| std::cmp::Reverse(modifier_count(shortcut.modifiers)));
    let mut commands = Vec::new();
    ctx.input_mut(|input| {
        for (shortcut, command) in &shortcuts {
            if input.consume_shortcut(shortcut) && !commands.contains(command) {
                commands.push(*command);
            }
        }
    });
    if typing {
        return commands;
    }
    let typed: Vec<char> = ctx.input(|input| {
        input
            .events
            .iter()
            .filter_map(|e| match e {
                egui::Event::Text(text) => Some(text.chars().collect::<Vec<_>>()),
                _ => None,
            })
            .flatten()
            .collect()
    });
    let typed_commands: Vec<(char, Command)> = Command::all()
        .into_iter()
        .filter_map(|command| match command.info().keys {
            Keys::Typed(key) => Some((key, command)),
            _ => None,
        })
        .collect();
    for c in typed {
        if let Some((_, command)) = typed_commands
            .iter()
            .find(|(key, _)| key.eq_ignore_ascii_case(&c))
        {
            commands.push(*command);
        }
    }
    commands
}

fn modifier_count(modifiers: Modifiers) -> usize {
    [
        modifiers.alt,
        modifiers.ctrl,
        modifiers.shift,
        modifiers.mac_cmd,
        modifiers.command,
    ]
    .into_iter()
    .filter(|m| *m)
    .count()
}

/// The Keys window's rows: every command with keys, then the pointer's
/// gestures, each as (keys, what they do).
pub fn key_help() -> Vec<(String, &'static str)> {
    let commands = Command::all()
        .into_iter()
        .filter_map(|command| command.keys_text().map(|keys| (keys, command.info().help)));
    let gestures = GESTURES
        .iter()
        .map(|(gesture, what)| ((*gesture).to_owned(), *what));
    commands.chain(gestures).collect()
}

/// The Keys window's contents: [`key_help`] as a two-column grid.
pub fn key_help_grid(ui: &mut egui::Ui) {
    egui::Grid::new("keys").striped(true).show(ui, |ui| {
        for (keys, what) in key_help() {
            ui.strong(keys);
            ui.label(what);
            ui.end_row();
        }
    });
}

/// A menu item for `command` (its label, or `label` where it says more,
/// e.g. "Undo move"), with its keys at the right; whether it was clicked.
pub fn command_button(
    ui: &mut egui::Ui,
    command: Command,
    label: Option<&str>,
    enabled: bool,
) -> bool {
    let mut button = egui::Button::new(label.unwrap_or(command.info().label));
    if let Some(keys) = command.keys_text() {
        button = button.shortcut_text(keys);
    }
    ui.add_enabled(enabled, button).clicked()
}

#[cfg(test)]
#[path = "tests/commands.rs"]
mod tests;
