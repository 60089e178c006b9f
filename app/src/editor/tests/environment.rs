//! The Environment window through the real editor: Sky builds the
//! environment passes on the filtered path (the editor's default), a bad file is a toast that
//! names it and keeps the environment, the prefiltered path is one click
//! (and reports its build time), White furnace is one click, None drops the
//! environment passes again; the reference path refines between frames
//! and stops under its error target.

use super::*;
use ubershade_renderer::environment::{EnvironmentSource, IblPath};
use ubershade_renderer::gbuffer::EnvironmentLighting;

fn renderer_of<'a>(harness: &'a Harness<'_, EditorApp>) -> &'a Renderer {
    harness
        .state()
        .viewport
        .renderer()
        .unwrap_or_else(|| panic!("the editor has a renderer"))
}

/// The document's environment.
fn environment_of<'h>(
    harness: &'h Harness<'_, EditorApp>,
) -> Option<&'h ubershade_renderer::environment::Environment> {
    harness.state().state.scene.environment.as_ref()
}

editor_test!(
    the_environment_window_sets_sky_furnace_and_none,
    "material-test",
    |harness| {
        assert!(!renderer_of(&harness).layout().environment.any());
        harness.menu_item("View", "Environment…");
        assert!(harness.state().environment.open);

        harness.click_label("Sky");
        let environment = harness.state().state.scene.environment.clone();
        assert_eq!(
            environment.as_ref().map(|e| e.source.clone()),
            Some(EnvironmentSource::Sky),
            "Sky set the document's environment"
        );
        assert!(
            harness.state().state.dirty,
            "an environment change is unsaved"
        );
        assert_eq!(
            environment.map(|e| e.path),
            Some(IblPath::Filtered),
            "a new environment starts on the filtered path"
        );
        step_until(&mut harness, "the filtered path under the sky", |app| {
            app.viewport
                .renderer()
                .is_some_and(|r| r.layout().environment == EnvironmentLighting::Filtered)
        });

        // A missing file: a toast names it, the sky stays.
        harness.type_into("Environment file", "/nonexistent/studio.hdr");
        harness.click_label("Load");
        let app = harness.state();
        let error = first_error_toast(app);
        assert!(
            error.contains("/nonexistent/studio.hdr"),
            "the error names the file: {error}"
        );
        assert_eq!(
            app.state.scene.environment.as_ref().map(|e| &e.source),
            Some(&EnvironmentSource::Sky),
            "a failed load keeps the environment"
        );

        // The prefiltered path: a setting of the environment, one click.
        harness.click_label("Prefiltered (split sum)");
        assert_eq!(
            environment_of(&harness).map(|e| e.path),
            Some(IblPath::Prefiltered),
            "the radio sets the document's path"
        );
        step_until(
            &mut harness,
            "the prefiltered layout and its build time",
            |app| {
                app.viewport.renderer().is_some_and(|r| {
                    r.layout().environment == EnvironmentLighting::Prefiltered
                        && r.environment().prefilter_times().is_some()
                })
            },
        );
        harness.run();
        assert!(
            harness.query_by_label_contains("Prefiltered in ").is_some(),
            "the window reports the prefilter time"
        );
        harness.click_label("Reference (Monte Carlo)");
        harness.click_label("White furnace");
        let app = harness.state();
        assert_eq!(
            environment_of(&harness).map(|e| (&e.source, e.background)),
            Some((&EnvironmentSource::Uniform([1.0; 3]), false)),
            "White furnace: uniform 1 without background"
        );
        assert!(
            app.state.scene.view.environment_only,
            "and the environment alone"
        );

        harness.click_label("None");
        assert!(harness.state().state.scene.environment.is_none());
        step_until(&mut harness, "the environment passes dropped", |app| {
            app.viewport
                .renderer()
                .is_some_and(|r| !r.layout().environment.any() && r.environment().samples() == 0)
        });
    }
);

/// A file dropped on the window, as the integration hands it to egui.
#[derive(Debug)]
struct DroppedPath(std::path::PathBuf);

impl eframe::egui::DroppedFile for DroppedPath {
    fn path(&self) -> &std::path::Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// A dropped .exr becomes the environment (its settings kept); a dropped
/// missing .hdr is a toast naming it, and the environment stays.
#[test]
fn dropping_an_hdr_or_exr_sets_the_environment() -> TestResult {
    let dir = std::env::temp_dir().join(format!("ubershade-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let exr = dir.join("studio.exr");
    image::Rgba32FImage::from_pixel(8, 4, image::Rgba([0.5, 1.0, 2.0, 1.0])).save(&exr)?;
    let result = for_each_editor("material-test", |mut harness| {
        harness.run();
        let drop = |harness: &mut Harness<'_, EditorApp>, path: &std::path::Path| {
            harness
                .input_mut()
                .dropped_files
                .push(std::sync::Arc::new(DroppedPath(path.to_path_buf())));
            harness.run();
        };
        drop(&mut harness, &exr);
        assert_eq!(
            environment_of(&harness).map(|e| e.source.clone()),
            Some(EnvironmentSource::File(exr.clone())),
            "the dropped .exr is the environment"
        );
        assert!(
            harness.state().environment.open,
            "the Environment window opens"
        );
        drop(&mut harness, std::path::Path::new("/nonexistent/night.hdr"));
        let app = harness.state();
        let error = first_error_toast(app);
        assert!(error.contains("/nonexistent/night.hdr"), "{error}");
        assert_eq!(
            environment_of(&harness).map(|e| e.source.clone()),
            Some(EnvironmentSource::File(exr.clone())),
            "a bad drop keeps the environment"
        );
        Ok(())
    });
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// View → Environment… → Sky → Reference, from a fresh editor.
fn open_sky(harness: &mut Harness<'_, EditorApp>) {
    harness.run();
    harness.menu_item("View", "Environment…");
    harness.click_label("Sky");
    harness.click_label("Reference (Monte Carlo)");
}

/// The reference path refines between frames with no input (it used to add
/// a sample only when an event woke the editor), the status bar and the
/// window show its estimated error, and it stops under the window's target.
#[test]
fn the_reference_refines_between_frames_and_stops_under_its_target() -> TestResult {
    for_each_editor("material-test", |mut harness| {
        open_sky(&mut harness);
        step_until(&mut harness, "a refined estimate", |app| {
            app.viewport.renderer().is_some_and(|r| {
                r.environment().estimate().is_some() && r.environment().samples() >= 4
            })
        });
        assert!(
            harness.query_by_label_contains("spp ±").is_some(),
            "the status bar shows the reference's estimated error"
        );
        assert!(
            harness
                .query_by_label_contains("Estimated error ±")
                .is_some(),
            "the Environment window shows the estimated error"
        );
        // A loose target: the estimate is soon under it and sampling stops.
        harness.state_mut().viewport.error_target = 0.2;
        step_until(&mut harness, "the reference under a ±20 % target", |app| {
            app.viewport
                .renderer()
                .is_some_and(|r| !r.environment().refining(&app.state.scene.view))
        });
        harness.run();
        let samples = renderer_of(&harness).environment().samples();
        for _ in 0..3 {
            harness.step();
        }
        assert_eq!(
            renderer_of(&harness).environment().samples(),
            samples,
            "a converged reference still adds samples"
        );
        assert_eq!(
            harness.query_all_by_label_contains("converged").count(),
            2,
            "the status bar and the window say the reference converged"
        );
        Ok(())
    })
}

/// While comparing A/B under the sky, B (the live side) still gains a
/// sample each frame without input, in step with A (both drawn every
/// frame: neither side gains samples faster than the other). B keeps the
/// samples it had before A was held, so the counts are compared from the
/// hold on.
#[test]
fn while_comparing_the_reference_still_accumulates() -> TestResult {
    for_each_editor("material-test", |mut harness| {
        open_sky(&mut harness);
        crate::editor::tests::compare::hold_a(&mut harness);
        assert!(
            harness.state().viewport.compare.held().is_some(),
            "A is held"
        );
        let samples_of_a = |harness: &Harness<'_, EditorApp>| {
            harness
                .state()
                .viewport
                .compare
                .renderer_a()
                .map_or(0, |r| r.environment().samples())
        };
        let (a0, b0) = (
            samples_of_a(&harness),
            renderer_of(&harness).environment().samples(),
        );
        step_until(&mut harness, "B accumulating while comparing", |app| {
            app.viewport
                .renderer()
                .is_some_and(|r| r.environment().samples() >= b0 + 6)
        });
        let a = samples_of_a(&harness) - a0;
        let b = renderer_of(&harness).environment().samples() - b0;
        assert!(
            a + 2 >= b && b + 2 >= a,
            "since the hold A gained {a} spp and B {b}: the sides do not sample in step while comparing"
        );
        Ok(())
    })
}
