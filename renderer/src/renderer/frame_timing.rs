//! The renderer's GPU timing subsystem ([`FrameTiming`]): the whole
//! frame's two timestamps (`crate::timing::GpuTimer`) and the per-pass
//! profiler (`crate::pass_timing::PassProfiler`), reached through
//! [`super::Renderer::timing`] and [`super::Renderer::timing_mut`]. Every
//! frame the renderer submits (deferred, forward or floor) is timed here.

use crate::error::Result;
use crate::gpu_faults::RenderDevice;
use crate::pass_timing::{PassProfiler, PassTiming};
use crate::timing::GpuTimer;

/// GPU frame and pass times, where the device has timestamp queries.
pub struct FrameTiming {
    gpu: RenderDevice,
    /// The whole frame's timer (`None` without timestamp queries).
    timer: Option<GpuTimer>,
    /// Per-pass scopes and their GPU times.
    pub(super) profiler: PassProfiler,
}

impl FrameTiming {
    pub(super) fn new(gpu: &RenderDevice) -> Result<Self> {
        Ok(FrameTiming {
            gpu: gpu.clone(),
            timer: GpuTimer::new(&gpu.device, &gpu.queue),
            profiler: PassProfiler::new(&gpu.device)?,
        })
    }

    /// Reads the frame timer's last result and writes its start timestamp
    /// into `encoder`.
    pub(super) fn start(&mut self, encoder: &mut wgpu::CommandEncoder) {
        if let Some(timer) = &mut self.timer {
            timer.collect(&self.gpu.device);
            timer.start(encoder);
        }
    }

    /// Writes the frame timer's end timestamp into `encoder` (and, for a
    /// deferred frame, `with_passes`, resolves the pass scopes), submits it
    /// and starts the timers' read-back.
    pub(super) fn submit(&mut self, mut encoder: wgpu::CommandEncoder, with_passes: bool) {
        let timed = self.timer.as_ref().is_some_and(|t| t.end(&mut encoder));
        if with_passes {
            self.profiler.resolve(&mut encoder);
        }
        self.gpu.queue.submit([encoder.finish()]);
        if with_passes {
            self.profiler.end_frame();
        }
        if let Some(timer) = &mut self.timer {
            timer.after_submit(timed);
        }
    }

    /// Waits for the last submitted frame (deferred, forward or floor) and
    /// returns its GPU time from timestamp queries, where the device has
    /// them (blocking: for benchmarks; the status bar uses
    /// [`FrameTiming::gpu_frame_ms`]).
    pub fn finish_frame_gpu_ms(&mut self) -> Result<Option<f32>> {
        self.gpu.wait_idle()?;
        // The wait ran the map callbacks: the pass timings are in too.
        self.profiler.collect(self.gpu.queue.get_timestamp_period());
        Ok(self.timer.as_mut().and_then(|timer| {
            let before = timer.frames_measured();
            timer.collect(&self.gpu.device);
            (timer.frames_measured() > before)
                .then_some(timer.last_ms)
                .flatten()
        }))
    }

    /// GPU time of a recent frame in ms, where the device has timestamp
    /// queries (the whole frame, read back one or two frames late).
    pub fn gpu_frame_ms(&self) -> Option<f32> {
        self.timer.as_ref().and_then(|t| t.last_ms)
    }

    /// The GPU time of each pass of a recent frame ([`PassTiming`], in the
    /// order they ran; one to three frames old, read back without
    /// waiting), or `None` where the device has no timestamps between
    /// passes (`TIMESTAMP_QUERY_INSIDE_ENCODERS`; llvmpipe's GL). Empty
    /// until the first frame is read back.
    pub fn pass_timings(&self) -> Option<&[PassTiming]> {
        self.profiler.timings()
    }

    /// Turns the per-pass timestamps on (the default) or off (the scopes
    /// stay as debug groups; [`FrameTiming::pass_timings`] says `None`): to
    /// measure what they cost (`examples/pass_timing_cost.rs`).
    pub fn set_pass_timing(&mut self, enabled: bool) -> Result<()> {
        self.profiler.set_enabled(enabled)
    }

    /// Times the passes of every frame (`true`) rather than one frame in
    /// [`crate::pass_timing::PASS_TIMING_INTERVAL`]: the bench's pass-timed
    /// frames, where each frame's figures are collected.
    pub fn set_pass_timing_every_frame(&mut self, every_frame: bool) {
        self.profiler.set_every_frame(every_frame);
    }

    /// The GPU time of the last environment prefilter (which runs in one
    /// frame only), where timestamps measured it.
    pub fn last_prefilter_timing(&self) -> Option<PassTiming> {
        self.profiler.last_prefilter()
    }

    /// Frames whose pass timings were read back so far.
    pub fn pass_timing_frames(&self) -> u64 {
        self.profiler.frames_measured()
    }
}
