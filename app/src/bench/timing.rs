//! How the bench times a frame: GPU timestamps where the adapter has them
//! (`FrameTiming::finish_frame_gpu_ms`), otherwise the CPU time around submit
//! and poll(wait) ([`Timing`], [`timed`]); the median, min and max of a
//! run ([`summarize`]); and the renderer every measuring loop starts from
//! ([`renderer_for`]). Shared by the loops of [`super::measure`],
//! [`super::ibl`] and [`super::floor`], so it imports from none of them.

use std::time::Instant;

use anyhow::Result;
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::scene::{Scene, ViewSettings};
use ubershade_renderer::{Renderer, RendererOptions};

/// Timing source names (`BenchReport::timing`).
pub const TIMING_GPU: &str = "gpu-timestamps";
pub const TIMING_CPU: &str = "cpu-submit-poll";

/// Where timing came from so far (GPU timestamps until a frame lacks one).
pub struct Timing {
    pub(super) gpu: bool,
}

impl Default for Timing {
    fn default() -> Self {
        Timing { gpu: true }
    }
}

impl Timing {
    /// `bench.json`'s timing name.
    pub fn name(&self) -> &'static str {
        if self.gpu { TIMING_GPU } else { TIMING_CPU }
    }
}

/// Median, min and max of frame times, ms.
pub fn summarize(mut times: Vec<f64>) -> (f64, f64, f64) {
    times.sort_by(f64::total_cmp);
    match (times.first(), times.last()) {
        (Some(&min), Some(&max)) => (times[times.len() / 2], min, max),
        _ => (f64::NAN, f64::NAN, f64::NAN),
    }
}

/// One frame's time: GPU where measured, else the CPU time of the call.
pub fn timed(
    renderer: &mut Renderer,
    gpu_times: &mut bool,
    frame: impl FnOnce(&mut Renderer) -> Result<()>,
) -> Result<f64> {
    let start = Instant::now();
    frame(renderer)?;
    let gpu = renderer.timing_mut().finish_frame_gpu_ms()?;
    let cpu = start.elapsed().as_secs_f64() * 1e3;
    match gpu {
        Some(ms) if *gpu_times => Ok(f64::from(ms)),
        _ => {
            *gpu_times = false;
            Ok(cpu)
        }
    }
}

/// The times of `frames` frames of `frame`, ms, after `warmup` untimed
/// ones (each through [`timed`]).
pub fn time_frames(
    renderer: &mut Renderer,
    gpu_times: &mut bool,
    (warmup, frames): (usize, usize),
    mut frame: impl FnMut(&mut Renderer) -> Result<()>,
) -> Result<Vec<f64>> {
    let mut times = Vec::with_capacity(frames);
    for i in 0..warmup + frames {
        let ms = timed(renderer, gpu_times, &mut frame)?;
        if i >= warmup {
            times.push(ms);
        }
    }
    Ok(times)
}

/// The last frame's final buffer (linear radiance), read back and decoded
/// per pixel: what every measurement compares against its reference.
pub fn final_texels(renderer: &Renderer) -> Result<Vec<[f32; 4]>> {
    Ok(renderer.readback().final_radiance()?.rgba)
}

/// A renderer on `gpu` at `size` with `scene` uploaded, per-pass timestamps
/// off (the floor's renderer too).
pub fn renderer_for(
    gpu: &RenderDevice,
    scene: &Scene,
    view: ViewSettings,
    (width, height): (u32, u32),
) -> Result<Renderer> {
    let config = RendererOptions::for_scene(scene, view, width, height);
    let mut renderer = Renderer::new(gpu, config)?;
    // The frame's two timestamps only, as the bench has always measured:
    // the per-pass ones cost lavapipe about 2 % (docs/performance-editor.md).
    renderer.timing_mut().set_pass_timing(false)?;
    renderer.upload(scene)?;
    Ok(renderer)
}
