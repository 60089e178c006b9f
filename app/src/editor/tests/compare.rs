//! A/B compare on the real editor (issue 14, part 2): A = B is a zero
//! difference; a known change gives the RMSE the CPU reference computes
//! from both sides' g-buffers; a configuration compare (f32 against f16)
//! is listed and measured; the swipe's split follows a drag.

use ubershade_renderer::scene::Precision;

use super::*;
use crate::bench::measure::image_error;
use crate::editor::compare::difference::Difference;
use crate::editor::compare::{APath, CompareView};

/// Opens the Compare window from the View menu and holds A.
pub(super) fn hold_a(harness: &mut Harness<'_, EditorApp>) {
    harness.menu_item("View", "Compare A/B…");
    harness.click_label("Hold A");
}

/// Frames run after a change that starts a difference job (its numbers
/// land a frame or more later, so the window is not waited on to settle).
const DIFFERENCE_FRAMES: usize = 6;

/// Steps until a difference satisfying `done` is shown, then returns it.
fn difference_where(
    harness: &mut Harness<'_, EditorApp>,
    what: &str,
    done: impl Fn(&Difference) -> bool,
) -> Result<crate::bench::measure::ImageError, Box<dyn std::error::Error>> {
    step_until(harness, what, |app| {
        app.viewport.compare.difference().is_some_and(&done)
            || app.viewport.compare.difference_error.is_some()
    });
    let compare = &harness.state().viewport.compare;
    if let Some(error) = &compare.difference_error {
        return Err(format!("{what}: {error}").into());
    }
    Ok(compare.difference().ok_or("no difference")?.error)
}

/// RMSE over the pixels A covers of the CPU reference's shading of A's and
/// B's g-buffers (each with its own lights), from the last frame's camera.
fn cpu_rmse(app: &EditorApp) -> Result<f64, Box<dyn std::error::Error>> {
    let a = app
        .viewport
        .compare
        .renderer_a()
        .ok_or("A has no renderer")?;
    let b = app.viewport.renderer().ok_or("no renderer")?;
    let camera = &app.state.scene.camera;
    let shade_all = |renderer: &Renderer| -> Result<Vec<glam::DVec3>, Box<dyn std::error::Error>> {
        let gbuffer = renderer.readback().gbuffer_all()?;
        let lighting = renderer
            .scene()
            .map(|s| s.lighting(camera))
            .unwrap_or_default();
        Ok((0..gbuffer.final_radiance.len())
            .map(|i| lighting.shade(&gbuffer.surface(i)))
            .collect())
    };
    let covered = a.readback().final_radiance()?.rgba;
    let (a, b) = (shade_all(a)?, shade_all(b)?);
    let (mut sum, mut count) = (0.0, 0usize);
    for ((p, q), mask) in a.iter().zip(&b).zip(&covered) {
        if mask[3] >= 0.5 {
            sum += (*p - *q).length_squared();
            count += 3;
        }
    }
    Ok((sum / count.max(1) as f64).sqrt())
}

editor_test!(
    a_equal_to_b_is_no_difference_and_a_known_change_the_cpu_rmse,
    "material-test",
    |harness| {
        hold_a(&mut harness);
        harness
            .get_by_label(CompareView::Difference.display_name())
            .click();
        // The difference is computed on a thread and its numbers fill a grid
        // when they land, so the window does not settle in a fixed number of
        // frames (CI: "Harness::run exceeded max_steps (4) … after 6 steps",
        // a grid's repaint): a few frames, then wait for the job.
        harness.run_steps(DIFFERENCE_FRAMES);
        let same = difference_where(&mut harness, "the A = B difference", |_| true)?;
        if same.rmse != 0.0 || same.max_abs != 0.0 || same.flip_mean != 0.0 {
            return Err(format!("A = B differs: {same:?}").into());
        }
        harness.get_by_label_contains("A and B are the same.");

        // B's key light at twice its intensity.
        let state = &mut harness.state_mut().state;
        state.scene.lights[0].intensity *= 2.0;
        state.lights_changed();
        let changed = difference_where(&mut harness, "the changed difference", |d| {
            d.error.rmse > 0.0
        })?;
        // Let any job started before the last frame land.
        harness.run_steps(DIFFERENCE_FRAMES);
        let changed = harness
            .state()
            .viewport
            .compare
            .difference()
            .map_or(changed, |d| d.error);
        let expected = cpu_rmse(harness.state())?;
        let relative = (changed.rmse - expected).abs() / expected;
        eprintln!(
            "light ×2: RMSE {:.6e} (CPU {expected:.6e}, relative {relative:.2e}), max abs {:.4}, mean FLIP {:.4}",
            changed.rmse, changed.max_abs, changed.flip_mean
        );
        if relative > 1e-5 {
            return Err(format!(
                "the compare's RMSE {:.6e} is not the CPU reference's {expected:.6e}",
                changed.rmse
            )
            .into());
        }
        if changed.flip_mean <= 0.0 {
            return Err("a visible change has zero mean FLIP".into());
        }
        harness.get_by_label_contains("the document (materials, lights, …) was edited");
    }
);

editor_test!(
    a_precision_compare_is_listed_and_measured_and_the_split_follows_a_drag,
    "material-test",
    |harness| {
        if harness.state().state.scene.view.precision != Precision::F32 {
            return Err("material-test opens in f32".into());
        }
        hold_a(&mut harness);
        harness.state_mut().state.scene.view.precision = Precision::F16;
        harness.run();
        harness.get_by_label_contains("precision: A f32, B f16");

        // The swipe: drag the split from the middle to a quarter (with the
        // Compare window closed: it would lie over the handle).
        harness.state_mut().viewport.compare.open = false;
        harness.run();
        let rect = harness.state().viewport.shown_rect.ok_or("no viewport")?;
        let split = harness.state().viewport.compare.split;
        let start = egui::pos2(rect.left() + rect.width() * split, rect.center().y);
        let end = start - egui::vec2(rect.width() / 4.0, 0.0);
        harness.hover_at(start);
        harness.step();
        harness.drag_at(start);
        harness.step();
        harness.hover_at(start.lerp(end, 0.5));
        harness.step();
        harness.hover_at(end);
        harness.step();
        harness.drop_at(end);
        harness.run();
        let moved = harness.state().viewport.compare.split;
        if (moved - 0.25).abs() > 0.02 {
            return Err(format!("the split is at {moved}, dragged to 0.25").into());
        }
        if harness.state().state.scene.camera != harness.state().state.home_camera {
            return Err("dragging the split orbited the camera".into());
        }

        harness.state_mut().viewport.compare.view = CompareView::Difference;
        harness.run_steps(DIFFERENCE_FRAMES);
        let error = difference_where(&mut harness, "f32 against f16", |_| true)?;
        eprintln!(
            "f32 (A) against f16 (B): RMSE {:.3e}, max abs {:.3e}, mean FLIP {:.4}",
            error.rmse, error.max_abs, error.flip_mean
        );
        if !(error.rmse > 0.0 && error.rmse < 0.01) {
            return Err(format!("f16 against f32: RMSE {:.3e}", error.rmse).into());
        }

        // A on the forward f32 reference path: the bench's comparison of
        // the f16 frame with the forward frame, on B's own renderer.
        harness.state_mut().viewport.compare.a_path = APath::Forward;
        harness.run_steps(DIFFERENCE_FRAMES);
        let before = error;
        let forward = difference_where(&mut harness, "forward against f16", |d| d.error != before)?;
        harness.run_steps(DIFFERENCE_FRAMES);
        let app = harness.state_mut();
        let forward = app
            .viewport
            .compare
            .difference()
            .map_or(forward, |d| d.error);
        let camera = app.state.scene.camera;
        let b = app.viewport.renderer_mut().ok_or("no renderer")?;
        let deferred = b.readback().final_radiance()?;
        b.render_forward(&camera)?;
        let reference = b.readback().forward()?.rgba;
        let expected = image_error(&reference, &deferred.rgba, deferred.width, deferred.height)?;
        eprintln!(
            "forward (A) against f16 (B): RMSE {:.3e} (bench metric {:.3e}), mean FLIP {:.4}",
            forward.rmse, expected.rmse, forward.flip_mean
        );
        if (forward.rmse - expected.rmse).abs() > 1e-9 * expected.rmse.max(1e-9) {
            return Err(format!(
                "forward A against B: RMSE {:.6e}, the bench's forward-reference RMSE {:.6e}",
                forward.rmse, expected.rmse
            )
            .into());
        }
    }
);
