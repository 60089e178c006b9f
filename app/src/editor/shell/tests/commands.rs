//! Tests of `shell/commands.rs`.

use super::*;

/// A key bound twice runs whichever the table lists first: refused.
#[test]
fn no_two_commands_share_a_key() {
    let mut seen: Vec<(String, Command)> = Vec::new();
    for command in Command::all() {
        let keys: Vec<String> = match command.info().keys {
            Keys::None => Vec::new(),
            Keys::Shortcuts(shortcuts) => shortcuts.iter().map(shortcut_text).collect(),
            Keys::Typed(c) => vec![c.to_ascii_lowercase().to_string()],
            Keys::ClipboardEvent(keys) => vec![keys.to_owned()],
        };
        for key in keys {
            if let Some((_, other)) = seen.iter().find(|(k, _)| *k == key) {
                panic!("{key} is bound to both {other:?} and {command:?}");
            }
            seen.push((key, command));
        }
    }
}

/// The Keys window has a row for every command's keys and every
/// gesture, each saying what it does.
#[test]
fn the_key_help_has_a_row_for_every_key_and_gesture() {
    let rows = key_help();
    for command in Command::all() {
        if let Some(keys) = command.keys_text() {
            let row = (keys, command.info().help);
            assert!(
                rows.contains(&row),
                "the Keys window has no row for {command:?} ({row:?}): {rows:?}"
            );
        }
    }
    for (gesture, what) in GESTURES {
        assert!(
            rows.contains(&((*gesture).to_owned(), *what)),
            "the Keys window has no row for the gesture {gesture}: {rows:?}"
        );
    }
}
