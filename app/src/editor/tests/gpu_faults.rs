//! egui_kittest tests of the viewport's GPU fault handling (issue 6,
//! item 5): a destroyed device is noticed, said, and the viewport is
//! rebuilt from the scene in memory with every edit; a panel without
//! pixels renders nothing and never resizes the renderer to 0.

use eframe::egui;

use crate::editor::tests::{TestResult, differing_bytes, for_each_editor, output, step_until};
use crate::editor::viewport::render_size;

editor_test!(
    a_lost_device_is_noticed_and_the_viewport_is_rebuilt_from_the_scene,
    "material-test",
    |harness| {
        // An edit the renderer has applied: it must survive the rebuild.
        let mut material = harness.state().state.scene.materials[0].clone();
        material.diffuse = [0.9, 0.2, 0.1];
        harness.state_mut().state.set_material(0, material);
        harness.run();
        let materials = harness.state().state.scene.materials.clone();
        let before = output(&harness);
        assert!(!before.is_empty(), "the viewport renders before the loss");

        let Some(device) = harness
            .state()
            .viewport
            .renderer()
            .map(|r| r.gpu().device.clone())
        else {
            panic!("the viewport has no renderer");
        };
        device.destroy();
        step_until(&mut harness, "the viewport to rebuild", |app| {
            app.viewport.device_recoveries() == 1
        });

        let app = harness.state();
        assert!(app.viewport.error.is_none(), "{:?}", app.viewport.error);
        let Some(renderer) = app.viewport.renderer() else {
            panic!("no renderer after the rebuild");
        };
        assert_eq!(renderer.gpu().device_lost(), None, "the new device works");
        let notice = app.viewport.device_notice.clone().unwrap_or_default();
        assert!(notice.contains("lost"), "the status bar says so: {notice}");
        assert!(
            app.state
                .toasts
                .iter()
                .any(|t| t.is_error && t.text.contains("device lost")),
            "a toast says so"
        );
        assert_eq!(
            app.state.scene.materials, materials,
            "the document is unchanged"
        );
        for (index, material) in materials.iter().enumerate() {
            assert_eq!(
                renderer.scene().and_then(|s| s.material(index)),
                Some(material),
                "material {index} reached the new renderer with its edit"
            );
        }
        let after = output(&harness);
        assert_eq!(after.len(), before.len(), "same size after the rebuild");
        // The same scene on the same kind of adapter: the same image.
        let differing = differing_bytes(&before, &after, 2);
        assert!(
            differing * 1000 < before.len(),
            "{differing} of {} bytes differ after the rebuild",
            before.len()
        );
        // Not one flat colour (the background where nothing was drawn).
        let corner = after.get(..4).unwrap_or_default();
        assert!(
            after.chunks_exact(4).any(|p| p != corner),
            "the rebuilt image is not blank"
        );
    }
);

#[test]
fn a_panel_without_pixels_renders_nothing_and_keeps_the_renderer_size() -> TestResult {
    for_each_editor("default", |mut harness| {
        // A window minimized to 0×0 (eframe still runs the UI then).
        harness.set_size(egui::vec2(0.0, 0.0));
        harness.run();
        let stats = |harness: &egui_kittest::Harness<'_, crate::editor::EditorApp>| {
            harness
                .state()
                .viewport
                .renderer()
                .map(|r| (r.stats().frames, r.size()))
        };
        let squeezed = stats(&harness);
        for _ in 0..5 {
            harness.step();
        }
        assert_eq!(stats(&harness), squeezed, "no frame rendered, no resize");
        assert!(
            squeezed.is_some_and(|(_, (w, h))| w >= 1 && h >= 1),
            "never 0"
        );
        assert!(harness.state().viewport.error.is_none());

        harness.set_size(egui::vec2(1100.0, 760.0));
        harness.run();
        let renderer = harness.state().viewport.renderer();
        assert!(
            renderer.is_some_and(|r| r.stats().frames > 0),
            "renders again"
        );
        assert!(renderer.is_some_and(|r| r.size().0 > 1 && r.size().1 > 1));
        Ok(())
    })
}

#[test]
fn the_render_size_is_none_below_one_pixel() {
    assert_eq!(render_size(egui::vec2(0.0, 0.0), 1.0), None, "minimized");
    assert_eq!(render_size(egui::vec2(300.0, 0.0), 2.0), None);
    assert_eq!(render_size(egui::vec2(0.4, 100.0), 2.0), None, "0.8 px");
    assert_eq!(render_size(egui::vec2(-5.0, 100.0), 1.0), None);
    assert_eq!(render_size(egui::vec2(f32::NAN, 100.0), 1.0), None);
    assert_eq!(render_size(egui::vec2(0.5, 0.5), 2.0), Some((1, 1)));
    assert_eq!(render_size(egui::vec2(320.5, 240.0), 1.5), Some((480, 360)));
}
