//! Per-pass GPU times of the frame, from timestamp queries through
//! wgpu-profiler: [`PassProfiler`] opens one profiler scope (a debug group
//! and two encoder timestamps) around each pass of [`crate::Renderer::render`]
//! and around the environment prefilter's draws, resolves the queries at the
//! end of the frame and reads them back without blocking: the figures
//! [`crate::FrameTiming::pass_timings`] returns are one to three frames old.
//! The frame's total stays with [`crate::timing::GpuTimer`] (the bench's
//! number).
//!
//! Only one frame in [`PASS_TIMING_INTERVAL`] is timed (and the frame that
//! builds a prefiltered environment); the others open the same scopes on a
//! second profiler without timer queries (debug groups only). Timing every
//! frame cost 2–3 % of the frame on lavapipe; one in four costs a quarter
//! of that, and the figures shown are at most a few frames older.
//!
//! Encoder timestamps need `TIMESTAMP_QUERY_INSIDE_ENCODERS` (Vulkan, lavapipe
//! included, has it; llvmpipe's GL has no timestamps at all): without it the
//! scopes are debug groups only and there are no timings (`None`).

use wgpu_profiler::{GpuProfiler, GpuProfilerSettings, GpuTimerQueryResult, Scope};

use crate::error::{RendererError, Result};

/// Frames the profiler keeps in flight before it drops new ones (the
/// read-back is then at most this many frames late).
const PENDING_FRAMES: usize = 3;

/// One frame in this many is timed pass by pass.
pub const PASS_TIMING_INTERVAL: u64 = 4;

/// A pass of the frame that is timed on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FramePass {
    /// The g-buffer draws and the silhouette clear.
    Geometry,
    /// Tiled light culling (compute), in frames that cull in tiles.
    LightCulling,
    /// The environment's reference path: this frame's Monte Carlo samples.
    EnvironmentReference,
    /// The ubershader (the lighting of every pixel).
    Lighting,
    /// The forward reference of the quantization-error view.
    Forward,
    /// The view pass (the sRGB output).
    View,
    /// The wireframe overlay.
    Wireframe,
    /// The GGX-prefiltered chain of a new environment (once per environment,
    /// in the frame that first needs it).
    EnvironmentPrefilter,
}

impl FramePass {
    /// Every pass, in frame order (the prefilter, which runs before the
    /// frame's encoder, last).
    pub const ALL: [FramePass; 8] = [
        FramePass::Geometry,
        FramePass::LightCulling,
        FramePass::EnvironmentReference,
        FramePass::Lighting,
        FramePass::Forward,
        FramePass::View,
        FramePass::Wireframe,
        FramePass::EnvironmentPrefilter,
    ];

    /// The pass's debug group and profiler scope label.
    pub fn label(self) -> &'static str {
        match self {
            FramePass::Geometry => "geometry",
            FramePass::LightCulling => "light culling",
            FramePass::EnvironmentReference => "environment reference",
            FramePass::Lighting => "ubershader",
            FramePass::Forward => "forward",
            FramePass::View => "view",
            FramePass::Wireframe => "wireframe",
            FramePass::EnvironmentPrefilter => "environment prefilter",
        }
    }

    /// The key of a bench record's `"passes"` (DESIGN.md §6).
    pub fn key(self) -> &'static str {
        match self {
            FramePass::Geometry => "geometry",
            FramePass::LightCulling => "culling",
            FramePass::EnvironmentReference => "ibl",
            FramePass::Lighting => "lighting",
            FramePass::Forward => "forward",
            FramePass::View => "view",
            FramePass::Wireframe => "wireframe",
            FramePass::EnvironmentPrefilter => "prefilter",
        }
    }

    /// What the Timings window calls it.
    pub fn display_name(self) -> &'static str {
        match self {
            FramePass::Geometry => "Geometry",
            FramePass::LightCulling => "Light culling",
            FramePass::EnvironmentReference => "IBL reference accumulation",
            FramePass::Lighting => "Lighting (ubershader)",
            FramePass::Forward => "Forward reference",
            FramePass::View => "View",
            FramePass::Wireframe => "Wireframe",
            FramePass::EnvironmentPrefilter => "IBL prefilter",
        }
    }

    /// The pass whose scope has this label.
    pub fn from_label(label: &str) -> Option<FramePass> {
        FramePass::ALL.into_iter().find(|p| p.label() == label)
    }
}

/// One pass's GPU time in a measured frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassTiming {
    pub pass: FramePass,
    /// Milliseconds between the timestamps before and after the pass.
    pub ms: f32,
}

/// The frame's profiler scopes and their latest read-back.
pub struct PassProfiler {
    /// Scopes with timer queries (the sampled frames).
    profiler: GpuProfiler,
    /// The same scopes without (debug groups only), for the other frames.
    untimed: GpuProfiler,
    /// Frames begun so far.
    frames: u64,
    /// This frame's scopes are timed.
    sampled: bool,
    /// The device writes timestamps between passes.
    timed: bool,
    /// Timestamps are asked for (see [`PassProfiler::set_enabled`]).
    enabled: bool,
    /// Every frame is timed, not one in [`PASS_TIMING_INTERVAL`] (the
    /// bench's pass-timed frames: [`PassProfiler::set_every_frame`]).
    every_frame: bool,
    /// The newest read-back frame's passes, in the order they ran.
    latest: Vec<PassTiming>,
    /// The last prefilter build's time (it runs in one frame only).
    last_prefilter: Option<PassTiming>,
    /// Frames read back so far.
    measured: u64,
}

impl PassProfiler {
    /// Scopes on `device`; timed where it has encoder timestamps.
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        let timed = device.features().contains(
            wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS,
        );
        let profiler = GpuProfiler::new(device, settings(timed))
            .map_err(|e| RendererError::Gpu(format!("creating the pass profiler: {e}")))?;
        let untimed = GpuProfiler::new(device, settings(false))
            .map_err(|e| RendererError::Gpu(format!("creating the pass profiler: {e}")))?;
        Ok(PassProfiler {
            profiler,
            untimed,
            frames: 0,
            sampled: false,
            timed,
            enabled: true,
            every_frame: false,
            latest: Vec::new(),
            last_prefilter: None,
            measured: 0,
        })
    }

    /// Turns the timestamps on or off (on by default; off, the scopes are
    /// debug groups only and [`PassProfiler::timings`] says `None`): what
    /// measuring their own cost needs.
    pub fn set_enabled(&mut self, enabled: bool) -> Result<()> {
        self.enabled = enabled;
        self.latest.clear();
        self.profiler
            .change_settings(settings(self.timed && enabled))
            .map_err(|e| RendererError::Gpu(format!("pass profiler settings: {e}")))
    }

    /// Times every frame (`true`) or one in [`PASS_TIMING_INTERVAL`] (the
    /// default): the bench's pass-timed frames want a figure for each.
    pub fn set_every_frame(&mut self, every_frame: bool) {
        self.every_frame = every_frame;
    }

    /// Starts a frame: timed if it is one in [`PASS_TIMING_INTERVAL`], or
    /// every frame (call before any scope of the frame is opened).
    pub fn begin_frame(&mut self) {
        self.sampled = self.every_frame || self.frames.is_multiple_of(PASS_TIMING_INTERVAL);
        self.frames += 1;
    }

    /// Times this frame whatever its number (the frame that builds a
    /// prefiltered environment: that build runs once). Call before any
    /// scope of the frame is opened.
    pub fn time_this_frame(&mut self) {
        self.sampled = true;
    }

    /// The profiler this frame's scopes go to.
    fn active(&self) -> &GpuProfiler {
        if self.sampled && self.timed && self.enabled {
            &self.profiler
        } else {
            &self.untimed
        }
    }

    fn active_mut(&mut self) -> &mut GpuProfiler {
        if self.sampled && self.timed && self.enabled {
            &mut self.profiler
        } else {
            &mut self.untimed
        }
    }

    /// Opens `pass`'s scope on `encoder` (closed when the scope drops; it
    /// derefs to the encoder).
    pub fn scope<'a>(
        &'a self,
        pass: FramePass,
        encoder: &'a mut wgpu::CommandEncoder,
    ) -> Scope<'a, wgpu::CommandEncoder> {
        self.active().scope(pass.label(), encoder)
    }

    /// Resolves this frame's queries into `encoder`, the frame's last
    /// (submitted after every encoder that opened a scope).
    pub fn resolve(&mut self, encoder: &mut wgpu::CommandEncoder) {
        self.active_mut().resolve_queries(encoder);
    }

    /// Ends the profiler frame, after the submit, and starts mapping its
    /// results.
    pub fn end_frame(&mut self) {
        if let Err(e) = self.active_mut().end_frame() {
            // A scope left open is a bug here, not the user's; the next
            // frame measures again.
            log::warn!("pass timings: {e}");
        }
    }

    /// Takes every frame whose results have been mapped (never waits; the
    /// device's map callbacks run on its polls) and keeps the newest.
    pub fn collect(&mut self, timestamp_period: f32) {
        while let Some(frame) = self.profiler.process_finished_frame(timestamp_period) {
            let timings = timings_of(&frame);
            if let Some(prefilter) = timings
                .iter()
                .find(|t| t.pass == FramePass::EnvironmentPrefilter)
            {
                self.last_prefilter = Some(*prefilter);
            }
            self.latest = timings;
            self.measured += 1;
        }
    }

    /// The newest measured frame's passes, or `None` where the device has
    /// no encoder timestamps or they are off (empty until the first
    /// read-back).
    pub fn timings(&self) -> Option<&[PassTiming]> {
        (self.timed && self.enabled).then_some(self.latest.as_slice())
    }

    /// The last environment prefilter's GPU time, if one was measured.
    pub fn last_prefilter(&self) -> Option<PassTiming> {
        self.last_prefilter
    }

    /// Frames read back so far.
    pub fn frames_measured(&self) -> u64 {
        self.measured
    }
}

/// The profiler's settings, with timestamps or without.
fn settings(timed: bool) -> GpuProfilerSettings {
    GpuProfilerSettings {
        enable_timer_queries: timed,
        enable_debug_groups: true,
        max_num_pending_frames: PENDING_FRAMES,
    }
}

/// The top-level scopes of a read-back frame with a time, as passes (a
/// scope of another label is skipped).
fn timings_of(frame: &[GpuTimerQueryResult]) -> Vec<PassTiming> {
    frame
        .iter()
        .filter_map(|scope| {
            let pass = FramePass::from_label(&scope.label)?;
            let time = scope.time.as_ref()?;
            // A reversed pair (a timestamp counter that wrapped or reset)
            // reads as 0, never as a negative time.
            let ms = ((time.end - time.start) * 1e3).max(0.0) as f32;
            Some(PassTiming { pass, ms })
        })
        .collect()
}

#[cfg(test)]
#[path = "tests/pass_timing.rs"]
mod tests;
