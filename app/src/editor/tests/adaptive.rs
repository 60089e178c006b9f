//! Adaptive resolution and the Timings window through the real editor: a
//! viewport drag renders at a lower size when frames are slow (a 0 ms
//! threshold makes every frame slow) and the release restores the full
//! size, the status bar says when it is active, and with the feature off
//! the size never changes; View → Timings… lists the frame's passes, or
//! says the adapter has no GPU timestamps.

use super::*;
use crate::editor::windows::timings::NO_TIMESTAMPS;

fn renderer_size(harness: &Harness<'_, EditorApp>) -> (u32, u32) {
    harness
        .state()
        .viewport
        .renderer()
        .map_or((0, 0), Renderer::size)
}

/// The status bar's adaptive note, if shown.
fn adaptive_label(harness: &Harness<'_, EditorApp>) -> Option<String> {
    ["adaptive 1/2", "adaptive 1/4"]
        .into_iter()
        .find(|label| harness.query_by_label(label).is_some())
        .map(str::to_owned)
}

/// The renderer's size and the status bar's adaptive note at one drag frame.
type DragFrame = ((u32, u32), Option<String>);

/// What a drag across the viewport saw.
struct Drag {
    /// Each frame of the drag.
    during: Vec<DragFrame>,
    /// The renderer's size after the release.
    after: (u32, u32),
}

/// Drags across the viewport's centre, a step per frame; returns the
/// renderer's size and the status bar's adaptive note at each step, and
/// the size after the release.
fn drag_viewport(harness: &mut Harness<'_, EditorApp>) -> Result<Drag, Box<dyn std::error::Error>> {
    let rect = harness
        .state()
        .viewport
        .shown_rect
        .ok_or("the viewport was laid out")?;
    let start = rect.center();
    harness.drag_at(start);
    harness.step();
    let mut during = Vec::new();
    for t in 1..=8 {
        harness.hover_at(start + egui::vec2(3.0 * t as f32, 1.0));
        harness.step();
        during.push((renderer_size(harness), adaptive_label(harness)));
    }
    let end = start + egui::vec2(27.0, 1.0);
    harness.drop_at(end);
    harness.step();
    harness.step();
    Ok(Drag {
        during,
        after: renderer_size(harness),
    })
}

#[test]
fn a_slow_viewport_drag_renders_smaller_and_the_release_restores_the_size() -> TestResult {
    for_each_editor("default", |mut harness| {
        harness.state_mut().viewport.adaptive.threshold_ms = 0.0;
        harness.run();
        let full = renderer_size(&harness);
        assert_eq!(adaptive_label(&harness), None, "no note before the drag");
        let Drag { during, after } = drag_viewport(&mut harness)?;
        let half = (full.0 / 2, full.1 / 2);
        let quarter = (full.0 / 4, full.1 / 4);
        assert!(
            during.iter().any(|(size, _)| *size == half),
            "the drag rendered at half of {full:?}: {during:?}"
        );
        assert_eq!(
            during.last().map(|(size, _)| *size),
            Some(quarter),
            "slow frames at half size stepped down to a quarter: {during:?}"
        );
        // The status bar is laid out before the viewport renders: it names
        // the scale of the frame before.
        for pair in during.windows(2) {
            let (size, label) = (pair[0].0, &pair[1].1);
            let expected = match size {
                s if s == half => Some("adaptive 1/2"),
                s if s == quarter => Some("adaptive 1/4"),
                _ => None,
            };
            assert_eq!(
                label.as_deref(),
                expected,
                "the status bar names the scale at {size:?}"
            );
        }
        assert_eq!(after, full, "the release renders full size again");
        assert_eq!(adaptive_label(&harness), None, "no note after the release");
        Ok(())
    })
}

#[test]
fn with_adaptive_resolution_off_a_slow_drag_keeps_the_size() -> TestResult {
    for_each_editor("default", |mut harness| {
        harness.state_mut().viewport.adaptive.threshold_ms = 0.0;
        harness.click_label("View");
        harness
            .get_by_label("Adaptive resolution while dragging")
            .click();
        harness.run();
        assert!(
            !harness.state().viewport.adaptive.enabled,
            "the View menu turned it off"
        );
        harness.key_press(egui::Key::Escape);
        harness.run();
        let full = renderer_size(&harness);
        let allocations = renderer_stats(&harness).target_allocations;
        let Drag { during, after } = drag_viewport(&mut harness)?;
        assert!(
            during
                .iter()
                .all(|(size, label)| *size == full && label.is_none()),
            "the size stayed {full:?} with no note: {during:?}"
        );
        assert_eq!(after, full);
        assert_eq!(
            renderer_stats(&harness).target_allocations,
            allocations,
            "no target was reallocated"
        );
        Ok(())
    })
}

editor_test!(
    the_timings_window_lists_the_frames_passes,
    "material-test",
    |harness| {
        harness.menu_item("View", "Timings…");
        assert!(harness.state().timings.open, "View → Timings… opens it");
        let timed = harness
            .state()
            .viewport
            .renderer()
            .and_then(|r| r.timing().pass_timings())
            .is_some();
        if timed {
            step_until(&mut harness, "the first pass timings", |app| {
                app.viewport
                    .renderer()
                    .and_then(|r| r.timing().pass_timings())
                    .is_some_and(|t| !t.is_empty())
            });
            harness.get_by_label("Geometry");
            harness.get_by_label("Lighting (ubershader)");
            harness.get_by_label("Sum of passes");
        } else {
            harness.get_by_label(NO_TIMESTAMPS);
        }
    }
);

/// Viewport size of the measurement, physical pixels.
const MEASURE_SIZE: (f32, f32) = (1280.0, 720.0);
/// Drag frames timed per run (after `MEASURE_WARMUP` untimed ones, which
/// take the adaptive scale to where it settles).
const MEASURE_FRAMES: usize = 12;
const MEASURE_WARMUP: usize = 6;
/// Runs per scene and setting, interleaved on / off.
const MEASURE_ROUNDS: usize = 3;

/// One run: the mean wall time of a drag frame (the editor's frame plus
/// the wait for its GPU work, as a presented frame would wait), and the
/// renderer's size at the end of the drag.
fn drag_frame_ms(
    harness: &mut Harness<'_, EditorApp>,
    adaptive: bool,
) -> Result<(f64, (u32, u32)), Box<dyn std::error::Error>> {
    harness.state_mut().viewport.adaptive.enabled = adaptive;
    let rect = harness.state().viewport.shown_rect.ok_or("no viewport")?;
    let start = rect.center();
    harness.drag_at(start);
    let mut times = Vec::new();
    for frame in 0..MEASURE_WARMUP + MEASURE_FRAMES {
        harness.hover_at(start + egui::vec2(2.0 * (frame % 20) as f32, 0.0));
        let began = Instant::now();
        harness.step();
        if let Some(renderer) = harness.state().viewport.renderer() {
            renderer.gpu().wait_idle()?;
        }
        if frame >= MEASURE_WARMUP {
            times.push(began.elapsed().as_secs_f64() * 1e3);
        }
    }
    let size = renderer_size(harness);
    harness.drop_at(start);
    harness.step();
    harness.step();
    Ok((times.iter().sum::<f64>() / times.len() as f64, size))
}

/// Drag frame times of `default` and `material-test` in the editor with a
/// 1280×720 viewport, adaptive resolution on and off (docs/performance-editor.md):
/// `UBERSHADE_TEST_BACKENDS=vulkan cargo test -p ubershade --lib
/// measure_drag_frame_times -- --ignored --nocapture`. Prints; asserts nothing.
#[test]
#[ignore = "a measurement, not a test: run it by name"]
fn measure_drag_frame_times() -> TestResult {
    for scene in ["default", "material-test"] {
        for_each_editor(scene, |mut harness| {
            harness.run();
            // Grow the window until the viewport is 1280×720 (the side
            // panels keep their widths).
            let rect = harness.state().viewport.shown_rect.ok_or("no viewport")?;
            let ppp = harness.ctx.pixels_per_point();
            let window = harness.ctx.content_rect().size();
            harness.set_size(
                window + egui::vec2(MEASURE_SIZE.0 / ppp, MEASURE_SIZE.1 / ppp) - rect.size(),
            );
            harness.run();
            let full = renderer_size(&harness);
            let adapter = harness.state().viewport.adapter.clone();
            let mut on = Vec::new();
            let mut off = Vec::new();
            for _ in 0..MEASURE_ROUNDS {
                for adaptive in [true, false] {
                    let (ms, size) = drag_frame_ms(&mut harness, adaptive)?;
                    println!(
                        "{scene} {full:?} adaptive {}: {ms:.1} ms per drag frame, rendering {size:?}",
                        if adaptive { "on" } else { "off" }
                    );
                    if adaptive {
                        on.push(ms)
                    } else {
                        off.push(ms)
                    };
                }
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            println!(
                "SUMMARY {scene} on {adapter} at {}x{}: adaptive on {:.1} ms, off {:.1} ms, off/on {:.2}",
                full.0,
                full.1,
                mean(&on),
                mean(&off),
                mean(&off) / mean(&on)
            );
            Ok(())
        })?;
    }
    Ok(())
}

#[test]
fn without_gpu_timestamps_the_timings_window_and_status_bar_say_so() -> TestResult {
    for_each_backend("the editor without timestamps", |_, context| {
        let bare = context.without_optional_features()?;
        let Some(mut harness) = editor_on(&bare, "material-test", None)? else {
            return Ok(());
        };
        harness.run();
        harness.get_by_label_contains("ms CPU (no GPU timestamps)");
        harness.menu_item("View", "Timings…");
        harness.get_by_label(NO_TIMESTAMPS);
        harness.get_by_label_contains("CPU (render call, submit included)");
        Ok(())
    })
}
