//! Per-pass GPU timings (issue 14, part 4): after a few frames,
//! `FrameTiming::pass_timings` lists the passes the frame ran, each with a
//! finite, non-negative time, where the device has timestamps between
//! passes (lavapipe's Vulkan, and llvmpipe's GL on this machine image:
//! Mesa 22.3 exposes GL timer queries); on a device without them (made
//! without the optional features) it says `None` and the frame renders as
//! usual.

use anyhow::{Context, Result, ensure};
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::environment::{Environment, IblPath};
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::pass_timing::{FramePass, PassTiming};
use ubershade_renderer::scene::{Culling, Scene, ViewSettings};
use ubershade_tests::{for_each_backend, for_each_backend_on};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;
/// Frames rendered before the timings are read: one frame in
/// `PASS_TIMING_INTERVAL` is timed, so two intervals hold a timed frame
/// after the first (which builds what the scene needs).
const FRAMES: usize = 2 * ubershade_renderer::pass_timing::PASS_TIMING_INTERVAL as usize;

/// Whether `context`'s device writes timestamps between passes.
fn has_pass_timestamps(context: &GpuContext) -> bool {
    context
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS)
}

/// Renders `FRAMES` frames without waiting, then waits for the GPU and
/// renders one more, whose start reads the finished frames back (the
/// editor's path: nothing waits for a timestamp).
fn timings_after_frames(
    context: &GpuContext,
    scene: &Scene,
    view: ViewSettings,
) -> Result<(Renderer, Option<Vec<PassTiming>>)> {
    let mut renderer = context.uploaded_renderer(scene, view, WIDTH, HEIGHT)?;
    for _ in 0..FRAMES {
        renderer.render(&scene.camera, &view)?;
    }
    renderer.gpu().wait_idle()?;
    renderer.render(&scene.camera, &view)?;
    let timings = renderer.timing().pass_timings().map(<[PassTiming]>::to_vec);
    Ok((renderer, timings))
}

/// Checks that `timings` hold every pass of `expected` (in that order, and
/// nothing else) with a finite time ≥ 0, on a device with timestamps; and
/// that there are none without.
fn check(
    backend: &str,
    context: &GpuContext,
    timings: Option<Vec<PassTiming>>,
    expected: &[FramePass],
) -> Result<()> {
    ensure!(
        backend != "vulkan" || has_pass_timestamps(context),
        "lavapipe's Vulkan has timestamps between passes"
    );
    if !has_pass_timestamps(context) {
        ensure!(
            timings.is_none(),
            "a device without timestamps reports no pass timings, got {timings:?}"
        );
        return Ok(());
    }
    let timings = timings.context("a device with timestamps reports pass timings")?;
    let passes: Vec<FramePass> = timings.iter().map(|t| t.pass).collect();
    ensure!(
        passes == expected,
        "the frame's timed passes are {passes:?}, expected {expected:?}"
    );
    for timing in &timings {
        ensure!(
            timing.ms.is_finite() && timing.ms >= 0.0,
            "{:?} took {} ms: not a finite time ≥ 0",
            timing.pass,
            timing.ms
        );
    }
    Ok(())
}

#[test]
fn material_test_with_tiled_culling_times_every_pass_culling_included() -> Result<()> {
    let scene = builtin_scene("material-test")?;
    let view = ViewSettings {
        culling: Culling::Tiled,
        wireframe: true,
        ..scene.view
    };
    for_each_backend(|backend, context| {
        let (renderer, timings) = timings_after_frames(context, &scene, view)?;
        ensure!(
            renderer.stats().tile_culling.is_some(),
            "the frame culled in tiles"
        );
        check(
            backend,
            context,
            timings,
            &[
                FramePass::Geometry,
                FramePass::LightCulling,
                FramePass::Lighting,
                FramePass::View,
                FramePass::Wireframe,
            ],
        )
    })
}

#[test]
fn an_environment_scene_times_the_ibl_passes() -> Result<()> {
    let mut scene = builtin_scene("material-test")?;
    scene.environment = Some(Environment::default());
    let view = ViewSettings {
        culling: Culling::Naive,
        ..scene.view
    };
    for_each_backend(|backend, context| {
        // The reference path accumulates in every frame.
        let (_, timings) = timings_after_frames(context, &scene, view)?;
        check(
            backend,
            context,
            timings,
            &[
                FramePass::Geometry,
                FramePass::EnvironmentReference,
                FramePass::Lighting,
                FramePass::View,
            ],
        )?;

        // The prefiltered path builds its chain once, in the first frame.
        let mut prefiltered = scene.clone();
        if let Some(environment) = &mut prefiltered.environment {
            environment.path = IblPath::Prefiltered;
        }
        let (renderer, timings) = timings_after_frames(context, &prefiltered, view)?;
        check(
            backend,
            context,
            timings,
            &[FramePass::Geometry, FramePass::Lighting, FramePass::View],
        )?;
        let prefilter = renderer.timing().last_prefilter_timing();
        if has_pass_timestamps(context) {
            let prefilter = prefilter.context("the prefilter's build was timed")?;
            ensure!(
                prefilter.pass == FramePass::EnvironmentPrefilter
                    && prefilter.ms.is_finite()
                    && prefilter.ms >= 0.0,
                "the prefilter's timing is {prefilter:?}"
            );
        } else {
            ensure!(prefilter.is_none(), "no timestamps, no prefilter timing");
        }
        Ok(())
    })
}

#[test]
fn a_device_without_timestamps_reports_no_pass_timings_and_renders() -> Result<()> {
    for_each_backend_on("material-test", |backend, context, scene| {
        let bare = context.without_optional_features()?;
        ensure!(
            !has_pass_timestamps(&bare),
            "the bare device has no timestamps"
        );
        let (renderer, timings) = timings_after_frames(&bare, scene, scene.view)?;
        ensure!(
            timings.is_none(),
            "on {backend} without timestamps the pass timings are None, got {timings:?}"
        );
        ensure!(
            renderer.timing().gpu_frame_ms().is_none()
                && renderer.timing().last_prefilter_timing().is_none(),
            "no timestamps, no GPU times"
        );
        ensure!(renderer.stats().frames > 0, "the frames rendered");
        Ok(())
    })
}
