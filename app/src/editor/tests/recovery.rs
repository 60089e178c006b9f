//! The crash-recovery path through the real editor: an autosave written
//! after 30 s of egui time, found by the next editor, recovered by its
//! prompt, and removed by a confirmed discard.

use super::*;
use crate::editor::document::recovery::{AUTOSAVE_INTERVAL_S, RECOVERY_FILE_NAME};

/// Sets egui's clock: kittest keeps `RawInput::time` from step to step, so
/// time stays at `seconds` until set again.
fn set_time(harness: &mut Harness<'_, EditorApp>, seconds: f64) {
    harness.input_mut().time = Some(seconds);
}

#[test]
fn an_autosave_is_offered_and_recovered_by_the_next_editor() -> TestResult {
    for_each_backend("the recovery test", |_, context| {
        let dir = tempfile::tempdir()?;
        let file = dir.path().join(RECOVERY_FILE_NAME);
        let Some(mut harness) = editor_on(context, "default", Some(dir.path()))? else {
            return Ok(());
        };
        harness.run();
        assert!(
            harness.query_by_label("Recover").is_none(),
            "nothing to recover"
        );

        // Edit a material: switch the satin sphere's model.
        let material = select_material(&mut harness, "satin sphere · blue satin")?;
        let original = harness.state().state.scene.materials[material].clone();
        harness.get_by_role(Role::ComboBox).click();
        harness.run();
        harness.click_label("Anisotropic Ward");
        let edited = harness.state().state.scene.materials[material].clone();
        assert_eq!(edited.model, MaterialModel::WardAniso);
        assert!(harness.state().state.dirty);

        let edited_at = harness.ctx.input(|i| i.time);
        set_time(&mut harness, edited_at + AUTOSAVE_INTERVAL_S - 1.0);
        harness.step();
        harness.step();
        assert!(!file.exists(), "no autosave before {AUTOSAVE_INTERVAL_S} s");
        set_time(&mut harness, edited_at + AUTOSAVE_INTERVAL_S + 1.0);
        step_until(&mut harness, "the recovery file", |_| file.exists());
        // The editor "crashes": it goes away without closing.
        drop(harness);
        assert!(file.exists(), "the recovery file outlives the editor");

        let Some(mut next) = editor_on(context, "default", Some(dir.path()))? else {
            return Ok(());
        };
        next.run();
        next.get_by_label("Recover unsaved work?");
        next.get_by_label("Scene: default");
        next.get_by_label_contains("Autosaved: ");
        assert_eq!(
            next.state().state.scene.materials[material],
            original,
            "nothing is recovered before the user says so"
        );
        next.get_by_label("Recover").click();
        step_until(&mut next, "the recovered scene", |app| {
            app.state.dirty && app.state.scene.materials[material] == edited
        });
        next.run();
        assert!(
            next.query_by_label("Recover").is_none(),
            "the prompt is gone"
        );
        let app = next.state();
        assert!(app.viewport.error.is_none(), "{:?}", app.viewport.error);
        assert_eq!(
            app.viewport
                .renderer()
                .and_then(|r| r.scene()?.material(material)),
            Some(&edited),
            "the renderer shows the recovered material"
        );

        // Quitting and confirming Discard is a clean exit: the file goes.
        next.input_mut()
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .events
            .push(egui::ViewportEvent::Close);
        next.run();
        next.get_by_label("The scene has unsaved changes. Discard them?");
        assert!(file.exists(), "kept until the user decides");
        next.click_label("Discard");
        assert!(
            !file.exists(),
            "a confirmed discard removes the recovery file"
        );
        Ok(())
    })
}
