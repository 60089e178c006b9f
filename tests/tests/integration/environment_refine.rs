//! Refinement of the reference path between frames (issue 26 part 3,
//! `renderer/src/renderer/environment_refine.rs`):
//! - slices of rows (of one sample or of several) and whole passes add to
//!   the frame's sums exactly as whole frames of samples would (each
//!   pixel's own count and sequence);
//! - a frame that only draws refined sums keeps the g-buffer, and any
//!   change (camera, edit, new targets, a floor pass) draws it again;
//! - with a target, tiles of pixels stop on their own variance (never
//!   before the minimum), the estimate falls, and refinement ends under
//!   the target;
//! - any camera move or edit makes the frame stale and restarts.

use std::time::Duration;

use anyhow::{Context, Result, ensure};
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::environment::Environment;
use ubershade_renderer::environment::reference_constants::IBL_ADAPTIVE_MIN_SAMPLES;
use ubershade_renderer::passes::floor::FloorKind;
use ubershade_renderer::scene::{Scene, ViewSettings};
use ubershade_tests::{ensure_samples, for_each_backend, run_ubershade};

const WIDTH: u32 = 64;
/// Not a multiple of the workgroup side: the last row of slices is partial.
const HEIGHT: u32 = 45;

fn sky_scene() -> Result<Scene> {
    let mut scene = builtin_scene("material-test")?;
    scene.environment = Some(Environment::default());
    Ok(scene)
}

/// Refines until `done` or the sample target, at most 2 000 slices' worth.
fn refine_until(
    renderer: &mut Renderer,
    view: &ViewSettings,
    budget: Duration,
    done: impl Fn(&Renderer) -> bool,
) -> Result<()> {
    for _ in 0..2_000 {
        if done(renderer) || !renderer.environment().refining(view) {
            return Ok(());
        }
        renderer.refine_environment(view, budget)?;
    }
    anyhow::bail!("refinement did not finish in 2 000 calls")
}

#[test]
fn refined_sums_equal_whole_frames_of_the_same_samples() -> Result<()> {
    for_each_backend(|backend, context| {
        let scene = sky_scene()?;
        let view = ViewSettings {
            spp: 48,
            ..scene.view
        };
        // Whole frames of 4 samples.
        let mut frames = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
        frames.environment_mut().set_samples_per_frame(4);
        while frames.environment().needs_samples(&view) {
            frames.render(&scene.camera, &view)?;
        }
        let want = frames.readback().environment_sums()?.context("sums")?;
        // One frame of one sample, then slices of a few rows (a tiny
        // budget) and, as the rate is learnt, whole passes.
        let mut refined = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
        refined.environment_mut().set_refinement(true);
        refined.environment_mut().set_error_target(0.0);
        refined.render(&scene.camera, &view)?;
        ensure!(
            refined.environment().frame_is_current(&scene.camera, &view),
            "{backend}: the frame just drawn is current"
        );
        ensure_samples(
            &refined,
            1,
            &format!("{backend}: with refinement a frame adds its samples only after a restart"),
        )?;
        // Row slices of one sample (a budget too small for more than one),
        // then sweeps of slices of several (a budget of a few rows), then
        // whole passes.
        refine_until(&mut refined, &view, Duration::from_micros(1), |r| {
            r.environment().samples() >= 8
        })?;
        // A call whose budget fits less than a sweep of two samples but
        // more than a row of them ends within such a sweep: its rows then
        // hold counts two apart. The budgets climb until one does (the rate
        // each is planned with is measured, so the one that does varies).
        let mut uneven = 0;
        'ladder: for _ in 0..3 {
            for budget_us in [
                100, 200, 500, 1_000, 2_000, 5_000, 10_000, 20_000, 50_000, 100_000,
            ] {
                refined.refine_environment(&view, Duration::from_micros(budget_us))?;
                let counts = refined.readback().environment_sums()?.context("sums")?;
                let counts: Vec<u32> = counts.sums.iter().map(|s| s.2).collect();
                let least = counts.iter().copied().min().unwrap_or(0);
                let most = counts.iter().copied().max().unwrap_or(0);
                uneven = uneven.max(most - least);
                if uneven >= 2 || refined.environment().samples() + 8 >= view.spp {
                    break 'ladder;
                }
            }
        }
        ensure!(
            uneven >= 2,
            "{backend}: no sweep added several samples a slice (counts at most {uneven} apart)"
        );
        refine_until(&mut refined, &view, Duration::from_millis(200), |_| false)?;
        ensure!(
            refined.environment().samples() == view.spp,
            "{backend}: refinement stopped at {} spp, not the target {}",
            refined.environment().samples(),
            view.spp
        );
        // Drawing the refined sums adds none.
        refined.render(&scene.camera, &view)?;
        let got = refined.readback().environment_sums()?.context("sums")?;
        ensure!(got.samples == view.spp, "{backend}: {} spp", got.samples);
        let mut worst = 0.0f64;
        for (i, (w, g)) in want.sums.iter().zip(&got.sums).enumerate() {
            ensure!(
                w.2 == g.2,
                "{backend}: pixel {i} holds {} samples refined, {} from whole frames",
                g.2,
                w.2
            );
            for c in 0..3 {
                let off = f64::from((w.0[c] - g.0[c]).abs()) / f64::from(w.0[c].abs()).max(1e-3);
                worst = worst.max(off);
            }
        }
        ensure!(
            worst < 1e-4,
            "{backend}: refined sums differ from whole frames' by {worst:.2e} (relative): the slices do not continue each pixel's sequence"
        );
        Ok(())
    })
}

#[test]
fn pixels_stop_on_their_own_variance_and_refinement_ends_under_the_target() -> Result<()> {
    for_each_backend(|backend, context| {
        let scene = sky_scene()?;
        let view = ViewSettings {
            spp: 4096,
            ..scene.view
        };
        let target = 0.005;
        let mut renderer = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
        renderer.environment_mut().set_refinement(true);
        renderer.environment_mut().set_error_target(target);
        renderer.render(&scene.camera, &view)?;
        ensure!(renderer.environment().estimate().is_none());
        let budget = Duration::from_millis(20);
        renderer.refine_environment(&view, budget)?;
        let first = renderer
            .environment()
            .estimate()
            .context("an estimate after a refinement")?;
        ensure!(
            first.lit_pixels > 0 && first.sampling_pixels > 0,
            "{backend}: {first:?}"
        );
        refine_until(&mut renderer, &view, budget, |_| false)?;
        let last = renderer.environment().estimate().context("estimate")?;
        ensure!(
            !renderer.environment().refining(&view),
            "{backend}: refinement goes on: {last:?}"
        );
        ensure!(
            last.mean_error <= f64::from(target) && last.mean_error < first.mean_error,
            "{backend}: the estimate went from {first:?} to {last:?}, not under the target {target}"
        );
        ensure!(
            renderer.environment().samples() < view.spp,
            "{backend}: nothing stopped before the sample target"
        );
        let sums = renderer.readback().environment_sums()?.context("sums")?;
        let counts: Vec<u32> = sums.sums.iter().map(|s| s.2).collect();
        let (least, most) = (
            counts.iter().copied().min().unwrap_or(0),
            counts.iter().copied().max().unwrap_or(0),
        );
        ensure!(
            least >= IBL_ADAPTIVE_MIN_SAMPLES,
            "{backend}: a pixel stopped at {least} samples, under the minimum {IBL_ADAPTIVE_MIN_SAMPLES}"
        );
        ensure!(
            most > least + IBL_ADAPTIVE_MIN_SAMPLES,
            "{backend}: every pixel took {least}..{most} samples: none stopped on its own"
        );
        // A resize makes the frame stale and stops refinement until a frame
        // at the new size (the sums are of the old one).
        renderer.resize(WIDTH + 8, HEIGHT);
        ensure!(
            !renderer
                .environment()
                .frame_is_current(&scene.camera, &view)
                && !renderer.environment().refining(&view),
            "{backend}: a resize leaves the frame current or refining"
        );
        renderer.resize(WIDTH, HEIGHT);
        ensure!(
            !renderer
                .environment()
                .frame_is_current(&scene.camera, &view)
                && !renderer.environment().refining(&view),
            "{backend}: a size that comes back leaves the new, empty targets current"
        );
        renderer.render(&scene.camera, &view)?;
        ensure_samples(
            &renderer,
            1,
            &format!("{backend}: a resize and back did not restart"),
        )?;
        // A camera move makes the frame stale; the next frame restarts.
        let mut moved = scene.camera;
        moved.yaw += 0.05;
        ensure!(!renderer.environment().frame_is_current(&moved, &view));
        renderer.render(&moved, &view)?;
        ensure!(
            renderer.environment().samples() == 1 && renderer.environment().estimate().is_none(),
            "{backend}: a camera move did not restart: {} spp",
            renderer.environment().samples()
        );
        // So does an edit.
        renderer.apply(ubershade_renderer::Edit::Material {
            index: 0,
            material: Box::new(scene.materials[0].clone()),
        })?;
        ensure!(
            !renderer.environment().frame_is_current(&moved, &view),
            "{backend}: an edit leaves the frame current"
        );
        Ok(())
    })
}

/// A refining frame of unchanged inputs draws no geometry and shows what a
/// whole frame of the same sums shows, bit for bit; a camera move, an
/// edit, new targets or a floor pass make the next frame draw it, and a
/// frame without an environment always draws.
#[test]
fn a_refining_frame_keeps_the_gbuffer_until_anything_changes() -> Result<()> {
    for_each_backend(|backend, context| {
        let scene = sky_scene()?;
        let view = ViewSettings {
            spp: 4,
            ..scene.view
        };
        let mut renderer = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
        renderer.environment_mut().set_refinement(true);
        renderer.environment_mut().set_error_target(0.0);
        let draws = |renderer: &mut Renderer, camera| -> Result<u32> {
            renderer.render(camera, &view)?;
            Ok(renderer.stats().geometry_draw_calls)
        };
        ensure!(
            draws(&mut renderer, &scene.camera)? > 0,
            "{backend}: the first frame drew nothing"
        );
        refine_until(&mut renderer, &view, Duration::from_millis(200), |_| false)?;
        ensure!(
            draws(&mut renderer, &scene.camera)? == 0,
            "{backend}: a frame of refined sums drew the g-buffer again"
        );
        let kept = renderer
            .readback()
            .gbuffer(ubershade_renderer::gbuffer::GbufferSlot::Final)?;
        // Without refinement every frame draws: the same sums, the same image.
        renderer.environment_mut().set_refinement(false);
        ensure!(draws(&mut renderer, &scene.camera)? > 0);
        let drawn = renderer
            .readback()
            .gbuffer(ubershade_renderer::gbuffer::GbufferSlot::Final)?;
        ensure!(
            kept.bytes == drawn.bytes,
            "{backend}: the frame that kept the g-buffer differs from one that drew it"
        );
        renderer.environment_mut().set_refinement(true);
        let mut moved = scene.camera;
        moved.yaw += 0.05;
        ensure!(
            draws(&mut renderer, &moved)? > 0,
            "{backend}: a camera move kept the g-buffer"
        );
        ensure!(draws(&mut renderer, &moved)? == 0);
        renderer.apply(ubershade_renderer::Edit::Material {
            index: 0,
            material: Box::new(scene.materials[0].clone()),
        })?;
        ensure!(
            draws(&mut renderer, &moved)? > 0,
            "{backend}: an edit kept the g-buffer"
        );
        renderer.resize(WIDTH + 8, HEIGHT);
        renderer.resize(WIDTH, HEIGHT);
        ensure!(
            draws(&mut renderer, &moved)? > 0,
            "{backend}: new targets kept the old g-buffer"
        );
        ensure!(draws(&mut renderer, &moved)? == 0);
        renderer.render_floor(FloorKind::Write)?;
        ensure!(
            draws(&mut renderer, &moved)? > 0,
            "{backend}: a floor pass overwrote the g-buffer and the next frame kept it"
        );
        // Without an environment nothing refines: every frame draws (and its
        // passes are timed as drawn).
        let plain = builtin_scene("material-test")?;
        let mut renderer = context.uploaded_renderer(&plain, view, WIDTH, HEIGHT)?;
        renderer.environment_mut().set_refinement(true);
        draws(&mut renderer, &plain.camera)?;
        ensure!(
            draws(&mut renderer, &plain.camera)? > 0,
            "{backend}: a frame without an environment kept the g-buffer"
        );
        Ok(())
    })
}

/// `bench --lighting convergence` measures both policies to the end: each
/// reaches the FLIP target, and the scheduled one refines between the
/// images it shows (it once stopped after the first, which a restart
/// leaves with nothing to refine).
#[test]
fn the_convergence_bench_measures_both_policies() -> Result<()> {
    let temp = tempfile::tempdir()?;
    let out = temp.path();
    let out_arg = out.to_str().context("path")?;
    run_ubershade(&[
        "bench",
        "--lighting",
        "convergence",
        "--size",
        "48x36",
        "--out",
        out_arg,
    ])?;
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("convergence.json"))?)?;
    let policies = report["policies"]
        .as_array()
        .context("convergence.json has no policies")?;
    ensure!(policies.len() == 2, "{} policies", policies.len());
    for policy in policies {
        let name = &policy["name"];
        let points = policy["points"].as_array().map_or(0, Vec::len);
        let spp = |i: usize| policy["points"][i]["spp"].as_u64().unwrap_or(0);
        ensure!(
            policy["seconds_to_converge"].is_number(),
            "{name}: never within the FLIP target ({points} images, last at {} spp)",
            spp(points.saturating_sub(1))
        );
        ensure!(
            points > 1 && spp(points - 1) > spp(0),
            "{name}: {points} images, {} spp at the first and {} at the last: it stopped sampling",
            spp(0),
            spp(points.saturating_sub(1))
        );
    }
    Ok(())
}
