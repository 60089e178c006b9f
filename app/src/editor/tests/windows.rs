//! Windows never cover the menus (issue 25): each window opened from its
//! menu stays below the menu bar, and with it open every menu of the bar
//! still opens, its items on top (the layer under each item's centre is
//! the menu's, not the window's).

use super::*;

/// Each window, with the menu and the item that open it.
const WINDOWS: [(&str, &str, &str); 6] = [
    ("View", "Compare A/B…", "Compare A/B"),
    ("View", "Library…", "Library"),
    ("View", "Environment…", "Environment"),
    ("Edit", "History…", "History"),
    ("View", "Timings…", "Timings"),
    ("View", "Performance…", "Performance"),
];

/// Each menu of the bar, and one of its items.
const MENUS: [(&str, &str); 5] = [
    ("File", "Open model…"),
    ("Edit", "History…"),
    ("View", "Compare A/B…"),
    ("Scene", "material-test"),
    ("Help", "Keys"),
];

/// Runs a few frames (the Library window repaints while its previews
/// render, so it never settles).
fn settle(harness: &mut Harness<'_, EditorApp>) {
    harness.run_steps(6);
}

/// Clicks the menu `menu` of the bar and runs the frames it needs.
fn open_menu(harness: &mut Harness<'_, EditorApp>, menu: &str) {
    harness.get_by_label(menu).click();
    settle(harness);
}

/// Closes any open menu (Escape).
fn close_menus(harness: &mut Harness<'_, EditorApp>) {
    harness.key_press(egui::Key::Escape);
    settle(harness);
}

#[test]
fn every_menu_opens_over_every_window() -> TestResult {
    // No GPU is needed: the viewport shows its error, the windows and menus work.
    let state = EditorState::new(builtin_scene("default")?);
    let viewport = Viewport::new(None, &state);
    let mut app = EditorApp::with_viewport(state, viewport);
    app.files.no_dialogs = true;
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1100.0, 760.0))
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui, None), app);
    settle(&mut harness);
    let menu_bottom = harness.get_by_label("File").rect().max.y;
    for (window_menu, item, title) in WINDOWS {
        open_menu(&mut harness, window_menu);
        harness.get_by_label(item).click();
        settle(&mut harness);
        close_menus(&mut harness);
        let window_top = harness.get_by_label(title).rect().min.y;
        if window_top < menu_bottom {
            return Err(format!(
                "the {title} window (top {window_top}) covers the menu bar (bottom {menu_bottom})"
            )
            .into());
        }
        for (menu, entry) in MENUS {
            open_menu(&mut harness, menu);
            let Some(node) = harness.query_by_label(entry) else {
                return Err(format!(
                    "with the {title} window open, the {menu} menu did not open: no {entry:?}"
                )
                .into());
            };
            let centre = node.rect().center();
            let layer = harness.ctx.layer_id_at(centre);
            if layer.is_none_or(|l| l.order != egui::Order::Foreground) {
                return Err(format!(
                    "with the {title} window open, the {menu} menu's {entry:?} is under {layer:?}, not on top"
                )
                .into());
            }
            close_menus(&mut harness);
        }
    }
    Ok(())
}
