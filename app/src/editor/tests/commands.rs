//! The command table in the running editor: every key it lists runs its
//! command (undo and redo are driven in `history.rs`), and Help → Keys
//! shows the table's help.

use super::*;
use crate::editor::shell::commands::{Command, Keys, key_help};

editor_test!(
    every_typed_key_and_the_screenshot_key_run_their_commands,
    "material-test",
    |harness| {
        for command in Command::all() {
            let Keys::Typed(key) = command.info().keys else {
                continue;
            };
            let before = harness.state().state.scene.view;
            harness.event(egui::Event::Text(key.to_string()));
            harness.run();
            let after = harness.state().state.scene.view;
            match command {
                Command::ShowView(mode) => assert_eq!(after.mode, mode, "key {key}"),
                Command::ToggleWireframe => {
                    assert_ne!(after.wireframe, before.wireframe, "key {key}")
                }
                other => panic!("no check for {other:?}'s key {key}"),
            }
        }
        // F12: no native dialog here, so the path prompt asks where to.
        assert!(
            harness
                .query_by_role_and_label(Role::TextInput, "Path:")
                .is_none(),
            "a path prompt before F12"
        );
        harness.key_press(egui::Key::F12);
        harness.run();
        assert!(
            harness
                .query_by_role_and_label(Role::TextInput, "Path:")
                .is_some(),
            "F12 asked for no screenshot path"
        );
    }
);

editor_test!(
    help_keys_shows_the_command_tables_help,
    "material-test",
    |harness| {
        harness.menu_item("Help", "Keys");
        for (keys, what) in key_help() {
            for text in [keys.as_str(), what] {
                assert!(
                    harness.query_all_by_label(text).next().is_some(),
                    "the Keys window does not show {text:?}"
                );
            }
        }
    }
);
