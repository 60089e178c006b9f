//! Refinement of the reference path between frames (issue 26 part 3): a
//! time-budgeted scheduler in the manner of Blender Cycles' viewport, and
//! the estimate it stops on.
//!
//! - [`Renderer::refine_environment`] spends a time budget adding samples
//!   to the current frame's sums without drawing a frame: slices of
//!   workgroup rows (or whole passes of several samples, once one pass fits
//!   the budget), sized from the measured seconds per pixel-sample, each
//!   submitted and waited for, so the caller's UI frame keeps its budget.
//! - Pixels stop on their own variance, measured where the eye sees it (`shaders/ibl_reference.wgsl`,
//!   [`EnvironmentProgress::set_error_target`]); every slice's statistics
//!   give the [`ReferenceEstimate`] (mean display error of the lit
//!   pixels, and how many still sample), and refinement ends once it is
//!   under the target or no pixel samples.
//! - [`DisplaySchedule`] says when the caller should draw the refined sums:
//!   at intervals growing from [`FIRST_DISPLAY_INTERVAL_S`] to
//!   [`LAST_DISPLAY_INTERVAL_S`], so that the early noisy images come fast
//!   and a long refinement spends its time sampling, not drawing.
//!
//! The editor's viewport and `bench --lighting ibl`'s convergence record
//! drive it the same way.

use std::time::{Duration, Instant};

use super::Renderer;
use crate::environment::reference_constants::IBL_WORKGROUP_SIZE;
use crate::error::Result;
use crate::passes::environment_buffers::{
    DisplayMapping, ReferenceDispatch, STATISTICS_BYTES_PER_WORKGROUP, workgroup_grid,
};
use crate::scene::{OrbitCamera, ViewSettings};

/// Most samples per pixel one frame adds (one dispatch must stay short):
/// the most a refinement's pass plans, and the clamp of
/// [`EnvironmentProgress::set_samples_per_frame`].
pub const MAX_SAMPLES_PER_FRAME: u32 = 64;

/// The first interval between two displays of a refinement, seconds.
pub const FIRST_DISPLAY_INTERVAL_S: f64 = 0.1;
/// The longest interval between two displays, seconds.
pub const LAST_DISPLAY_INTERVAL_S: f64 = 2.0;
/// Each display's interval is the previous one's times this.
pub const DISPLAY_INTERVAL_GROWTH: f64 = 1.5;
/// The least sampling an editor frame spends between two UI frames,
/// seconds (what `bench --lighting convergence` spends, with no UI).
pub const REFINE_BUDGET_PER_UI_FRAME_S: f64 = 0.06;
/// The most, seconds: the UI answers within this.
pub const MAX_REFINE_BUDGET_S: f64 = 0.25;
/// Sampling time per second of the UI's own frame (its layout, drawing and
/// present), so that most of the time samples: on lavapipe an egui frame
/// of the whole window costs about 60 ms, as much as the least budget.
pub const REFINE_PER_UI_TIME: f64 = 3.0;

/// The sampling budget between two UI frames whose own cost is
/// `ui_frame_s` (measured between refinements).
pub fn refine_budget(ui_frame_s: f64) -> Duration {
    let budget =
        (ui_frame_s * REFINE_PER_UI_TIME).clamp(REFINE_BUDGET_PER_UI_FRAME_S, MAX_REFINE_BUDGET_S);
    Duration::from_secs_f64(if budget.is_finite() {
        budget
    } else {
        REFINE_BUDGET_PER_UI_FRAME_S
    })
}
/// The editor's default stop: the mean estimated display error of the lit
/// pixels (a fraction of the display's range), and the target each tile's
/// pixels stop at. Measured (`bench --lighting convergence`, 372 × 375):
/// ±0.25 % reaches mean FLIP 0.01 soonest; ±0.5 % stops tiles whose few
/// samples understate their noise and took twice as long, and no stop
/// (0) a quarter longer.
pub const DEFAULT_ERROR_TARGET: f32 = 0.0025;

/// The reference path's estimate of its own error, from the per-workgroup
/// statistics of the last refinement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceEstimate {
    /// Mean over the lit pixels of each pixel's estimated display error:
    /// the standard error of its mean luminance through the view's
    /// exposure, tone map and sRGB encoding, as a fraction of the display's
    /// range (`shaders/ibl_reference.wgsl`).
    pub mean_error: f64,
    pub lit_pixels: u64,
    /// Lit pixels not yet under the target.
    pub sampling_pixels: u64,
}

impl ReferenceEstimate {
    /// Sums the statistics read back (per workgroup: Σ error, lit,
    /// still sampling, 0).
    pub fn from_statistics(statistics: &[f32]) -> Self {
        let (mut error, mut lit, mut sampling) = (0.0f64, 0u64, 0u64);
        for group in statistics.chunks_exact(4) {
            error += f64::from(group[0]);
            lit += group[1] as u64;
            sampling += group[2] as u64;
        }
        ReferenceEstimate {
            mean_error: if lit > 0 { error / lit as f64 } else { 0.0 },
            lit_pixels: lit,
            sampling_pixels: sampling,
        }
    }

    /// Whether refinement towards `target` is done.
    pub fn converged(&self, target: f32) -> bool {
        self.sampling_pixels == 0 || (target > 0.0 && self.mean_error <= f64::from(target))
    }
}

/// The renderer's refinement state (in `EnvironmentProgress`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Refinement {
    /// Set by [`EnvironmentProgress::set_refinement`].
    pub enabled: bool,
    pub error_target: f32,
    /// The next slice's first workgroup row.
    cursor_row: u32,
    /// Samples per pixel of every slice of the current sweep.
    sweep_samples: u32,
    /// Measured seconds per pixel-sample dispatched.
    seconds_per_pixel_sample: Option<f64>,
    pub estimate: Option<ReferenceEstimate>,
    /// The inputs of the last frame drawn, and the renderer's target
    /// allocations then (new targets hold no g-buffer).
    pub(super) last_frame: Option<(OrbitCamera, ViewSettings, u64, (u32, u32))>,
    last_frame_targets: u32,
}

impl Refinement {
    /// A restart: the sums are new (the measured rate is kept).
    pub fn restart(&mut self) {
        self.cursor_row = 0;
        self.estimate = None;
    }

    /// The last frame's targets or inputs are gone: the next needs drawing.
    pub fn forget_frame(&mut self) {
        self.last_frame = None;
    }
}

/// A slice of rows adds at most 1/this of the samples its pixels have
/// (and at least one), so that the rows a display shows ahead of the others
/// are no more than a quarter less noisy.
pub const SLICE_SAMPLE_SHARE: u32 = 4;
/// The most samples a slice of rows adds per pixel.
pub const MAX_SLICE_SAMPLES: u32 = 16;

/// Samples per pixel of a sweep of row slices when the viewport has `done`.
///
/// One sample per slice spent much of each on what a dispatch does once
/// per pixel whatever its samples (the g-buffer's decode, the sums' load
/// and store, the tile's check): measured at 372 × 375 on lavapipe, 15.6
/// spp/s in slices of one sample, 25.5 in slices of this many.
pub fn slice_samples(done: u32) -> u32 {
    (done / SLICE_SAMPLE_SHARE).clamp(1, MAX_SLICE_SAMPLES)
}

impl Refinement {
    /// The next slice of a refinement of a viewport of `size` pixels with
    /// `remaining_s` of its budget of `budget_s` left, from the cursor's
    /// workgroup row;
    /// the viewport has `samples_done` per pixel and may take
    /// `samples_left` more.
    ///
    /// Slices sweep the rows top to bottom. Every slice of a sweep adds the
    /// same samples per pixel, chosen at its first row (an eighth of the
    /// rows and one sample before the rate is measured; whole passes of
    /// several once two fit what is left of the budget; else
    /// [`slice_samples`], within what one row fits of the whole budget and
    /// the samples left), so after a sweep every
    /// pixel has the same count and none passes `samples_left`.
    pub fn plan_slice(
        &mut self,
        size: (u32, u32),
        (remaining_s, budget_s): (f64, f64),
        (samples_done, samples_left): (u32, u32),
    ) -> ReferenceDispatch {
        let (_, groups_y) = workgroup_grid(size);
        let cursor_row = self.cursor_row;
        let rows_left = groups_y.saturating_sub(cursor_row).max(1);
        let row_pixels = f64::from(size.0) * f64::from(IBL_WORKGROUP_SIZE);
        let (rows, samples) = match self.seconds_per_pixel_sample {
            None => {
                self.sweep_samples = 1;
                ((groups_y / 8).clamp(1, rows_left), 1)
            }
            Some(rate) => {
                let fit = remaining_s / rate.max(1e-15);
                let passes = fit / (row_pixels * f64::from(groups_y));
                if cursor_row == 0 && passes >= 2.0 {
                    let most = samples_left.clamp(1, MAX_SAMPLES_PER_FRAME);
                    let samples = (passes.floor() as u32).clamp(1, most);
                    self.sweep_samples = samples;
                    (groups_y, samples)
                } else {
                    if cursor_row == 0 {
                        // From the whole budget: a sweep may start late in one.
                        let whole = budget_s.max(remaining_s) / rate.max(1e-15);
                        self.sweep_samples = slice_samples(samples_done)
                            .min((whole / row_pixels).floor().max(1.0) as u32)
                            .min(samples_left.max(1));
                    }
                    let samples = self.sweep_samples.max(1);
                    let rows = (fit / (row_pixels * f64::from(samples))).floor() as u32;
                    (rows.clamp(1, rows_left), samples)
                }
            }
        };
        ReferenceDispatch {
            row_start: cursor_row,
            rows,
            samples,
            error_target: self.error_target,
            display: DisplayMapping::default(),
        }
    }
}

/// When a refinement's sums should be drawn: intervals growing by
/// [`DISPLAY_INTERVAL_GROWTH`] from [`FIRST_DISPLAY_INTERVAL_S`] to
/// [`LAST_DISPLAY_INTERVAL_S`] since the restart.
#[derive(Clone, Copy, Debug)]
pub struct DisplaySchedule {
    interval_s: f64,
    last_display_s: f64,
}

impl Default for DisplaySchedule {
    fn default() -> Self {
        DisplaySchedule {
            interval_s: FIRST_DISPLAY_INTERVAL_S,
            last_display_s: 0.0,
        }
    }
}

impl DisplaySchedule {
    /// A frame was drawn at `now_s`; `restarted` when it started new sums.
    pub fn displayed(&mut self, now_s: f64, restarted: bool) {
        self.interval_s = if restarted {
            FIRST_DISPLAY_INTERVAL_S
        } else {
            (self.interval_s * DISPLAY_INTERVAL_GROWTH).min(LAST_DISPLAY_INTERVAL_S)
        };
        self.last_display_s = now_s;
    }

    /// Whether the refined sums should be drawn at `now_s`.
    pub fn due(&self, now_s: f64) -> bool {
        now_s - self.last_display_s >= self.interval_s
    }

    /// The interval until the next display, seconds.
    pub fn interval_s(&self) -> f64 {
        self.interval_s
    }
}

impl Renderer {
    /// Records the inputs of a frame just drawn.
    pub(super) fn record_frame_inputs(&mut self, camera: &OrbitCamera, view: &ViewSettings) {
        let epoch = self.environment_progress.epoch;
        self.environment_progress.refinement.last_frame =
            Some((*camera, *view, epoch, self.size()));
        self.environment_progress.refinement.last_frame_targets = self.stats.target_allocations;
    }

    /// Whether a refining frame for these inputs may keep the g-buffer and
    /// light tiles of the last frame: refinement is on, the frame runs the
    /// reference path on sums of this size (a frame without it always
    /// draws, and its passes are timed as drawn), the last frame had these
    /// inputs with no edit since ([`EnvironmentStatus::frame_is_current`]) and the
    /// targets it drew into are still the renderer's.
    pub(super) fn gbuffer_is_current(&self, camera: &OrbitCamera, view: &ViewSettings) -> bool {
        let refinement = &self.environment_progress.refinement;
        refinement.enabled
            && self.passes.ibl.is_some()
            && self
                .environment_progress
                .key
                .is_some_and(|key| key.size() == self.size())
            && self.environment().frame_is_current(camera, view)
            && refinement.last_frame_targets == self.stats.target_allocations
    }

    /// Spends about `budget` adding samples (towards `view.spp`) to the
    /// last frame's sums, in slices each waited for (at least one, of at
    /// least a workgroup row); returns the estimate after them. Nothing
    /// happens unless [`EnvironmentStatus::refining`].
    pub fn refine_environment(
        &mut self,
        view: &ViewSettings,
        budget: Duration,
    ) -> Result<Option<ReferenceEstimate>> {
        if !self.environment().refining(view) {
            return Ok(self.environment().estimate());
        }
        self.passes
            .follow(&self.gpu.device, &self.targets, &self.frame);
        let (Some(environment), Some(pass)) = (&self.frame.environment, &self.passes.ibl) else {
            return Ok(None);
        };
        let size = (self.targets.width, self.targets.height);
        let pixels = u64::from(size.0) * u64::from(size.1);
        let (_, groups_y) = workgroup_grid(size);
        let start = Instant::now();
        let budget_s = budget.as_secs_f64();
        let mut sliced = false;
        loop {
            let progress = &mut self.environment_progress;
            let samples_done = progress.samples(pixels);
            let samples_left = view.spp.saturating_sub(samples_done);
            let remaining = budget_s - start.elapsed().as_secs_f64();
            let refinement = &mut progress.refinement;
            if samples_left == 0 || (sliced && remaining <= 0.0) {
                break;
            }
            sliced = true;
            let mut dispatch =
                refinement.plan_slice(size, (remaining, budget_s), (samples_done, samples_left));
            dispatch.display = DisplayMapping {
                exposure: view.exposure,
                tonemap: view.tonemap,
            };
            environment.write(&self.gpu.queue, progress.eye_to_world, dispatch);
            let slice_start = Instant::now();
            let mut encoder =
                self.gpu
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("environment refinement"),
                    });
            pass.encode(&mut encoder, &self.targets, &self.frame, dispatch);
            self.gpu.queue.submit([encoder.finish()]);
            self.gpu.wait_idle()?;
            let first_row = dispatch.row_start * IBL_WORKGROUP_SIZE;
            let rows = (dispatch.rows * IBL_WORKGROUP_SIZE).min(size.1.saturating_sub(first_row));
            let covered = u64::from(rows) * u64::from(size.0) * u64::from(dispatch.samples);
            let progress = &mut self.environment_progress;
            progress.pixel_samples += covered;
            let refinement = &mut progress.refinement;
            let measured = slice_start.elapsed().as_secs_f64() / covered.max(1) as f64;
            refinement.seconds_per_pixel_sample = Some(
                refinement
                    .seconds_per_pixel_sample
                    .map_or(measured, |rate| 0.5 * (rate + measured)),
            );
            refinement.cursor_row = (dispatch.row_start + dispatch.rows) % groups_y.max(1);
            // The next slice would not fit: the rest of the budget is the UI's.
            let next = refinement.seconds_per_pixel_sample.unwrap_or(0.0)
                * f64::from(refinement.sweep_samples.max(1))
                * f64::from(size.0)
                * f64::from(IBL_WORKGROUP_SIZE);
            if start.elapsed().as_secs_f64() + next > budget_s {
                break;
            }
        }
        let estimate = self.read_environment_estimate()?;
        self.environment_progress.refinement.estimate = estimate;
        Ok(estimate)
    }

    /// Reads the per-workgroup statistics back into an estimate.
    fn read_environment_estimate(&self) -> Result<Option<ReferenceEstimate>> {
        let Some(environment) = &self.frame.environment else {
            return Ok(None);
        };
        let (groups_x, groups_y) = workgroup_grid(self.size());
        let floats = self.read_floats(
            "reading back the environment statistics",
            environment.statistics(),
            u64::from(groups_x) * u64::from(groups_y) * STATISTICS_BYTES_PER_WORKGROUP,
        )?;
        Ok(Some(ReferenceEstimate::from_statistics(&floats)))
    }
}

#[cfg(test)]
#[path = "tests/environment_refine.rs"]
mod tests;
