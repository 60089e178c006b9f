//! The renderer's side of environment light: the scene's map on the GPU
//! ([`EnvironmentBuffers`], made at upload only for a scene with an
//! environment), the reference path's progress (samples accumulated, and
//! the state they were taken in: any edit, camera move, resize or layout
//! change restarts it), and the read-back of its per-pixel sums.

use glam::Mat3;

use super::Renderer;
use super::readback::Readback;
use crate::environment::{Environment, EnvironmentMap};
use crate::error::Result;
use crate::gbuffer::EnvironmentLighting;
use crate::loading::TextureLimits;
use crate::passes::environment_buffers::{
    ACCUMULATION_BYTES_PER_PIXEL, EnvironmentBuffers, ReferenceDispatch,
};
use crate::passes::frame_resources::EnvironmentShading;
use crate::scene::{OrbitCamera, ViewSettings};

use super::environment_refine::{MAX_SAMPLES_PER_FRAME, ReferenceEstimate};
use crate::environment::reference_constants::IBL_ADAPTIVE_MIN_SAMPLES;

/// Samples per pixel a frame adds by default (the editor's pace: on
/// lavapipe a 900 × 800 viewport spends about 200 ms per sample; the
/// command line takes more per frame, [`EnvironmentProgress::set_samples_per_frame`]).
pub const DEFAULT_SAMPLES_PER_FRAME: u32 = 1;

/// What the accumulated samples were taken under: a frame with another key
/// restarts the accumulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct AccumulationKey {
    view: [f32; 16],
    projection: [f32; 16],
    size: (u32, u32),
    /// [`EnvironmentProgress::epoch`] when the samples started.
    epoch: u64,
    environment_layout: EnvironmentLighting,
}

/// The reference path's progress and its controls
/// ([`Renderer::environment_mut`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct EnvironmentProgress {
    /// Samples dispatched since the restart, summed over the pixels (a
    /// refinement slice covers only some rows; a converged pixel that adds
    /// none still counts its dispatch).
    pub(super) pixel_samples: u64,
    /// What this frame's pass adds (`None`: nothing to do).
    pub(super) frame_dispatch: Option<ReferenceDispatch>,
    /// The sums must be zeroed before this frame's pass (a restart).
    pub(super) clear: bool,
    pub(super) key: Option<AccumulationKey>,
    /// Bumped by every edit and upload.
    pub(super) epoch: u64,
    pub(super) samples_per_frame: u32,
    /// The last frame's eye → world rotation (columns), which refinement
    /// slices between frames sample under too.
    pub(super) eye_to_world: [[f32; 3]; 3],
    /// Refinement between frames (`environment_refine.rs`).
    pub(super) refinement: super::environment_refine::Refinement,
}

impl EnvironmentProgress {
    /// Samples per pixel each frame adds (clamped to 1..=[`MAX_SAMPLES_PER_FRAME`];
    /// with refinement between frames, only the first frame after a restart
    /// adds them).
    pub fn set_samples_per_frame(&mut self, samples: u32) {
        self.samples_per_frame = samples.clamp(1, MAX_SAMPLES_PER_FRAME);
    }

    /// Restarts the reference path's accumulation at the next frame.
    pub fn restart(&mut self) {
        self.epoch += 1;
        self.pixel_samples = 0;
        self.key = None;
        self.refinement.restart();
        self.refinement.forget_frame();
    }

    /// Samples per pixel dispatched to the whole viewport of `pixels`
    /// pixels (rounded down).
    pub(super) fn samples(&self, pixels: u64) -> u32 {
        u32::try_from(self.pixel_samples / pixels.max(1)).unwrap_or(u32::MAX)
    }
}

/// What the renderer's environment shows now ([`Renderer::environment`]).
pub struct EnvironmentStatus<'a> {
    pub(super) renderer: &'a Renderer,
}

impl EnvironmentStatus<'_> {
    /// Whether a frame with `view` would add reference samples: the scene
    /// has an environment, the layout `view` asks for runs the reference
    /// path and fewer than `view.spp` samples are accumulated.
    pub fn needs_samples(&self, view: &crate::scene::ViewSettings) -> bool {
        self.renderer.frame.environment.is_some()
            && self.renderer.layout_for(view).environment.reference()
            && self.samples() < view.spp
    }

    /// The environment the renderer lights with (its settings), if any.
    pub fn settings(&self) -> Option<&crate::environment::Environment> {
        self.renderer
            .frame
            .environment
            .as_ref()
            .map(|e| &e.settings)
    }

    /// The prefiltered path's build times, once it was built.
    pub fn prefilter_times(&self) -> Option<crate::passes::ibl_prefilter::PrefilterTimes> {
        self.renderer
            .frame
            .environment
            .as_ref()
            .and_then(|e| e.prefiltered())
            .map(|p| p.times)
    }

    /// Samples per pixel the reference path has accumulated (0 without an
    /// environment).
    pub fn samples(&self) -> u32 {
        let r = self.renderer;
        r.frame.environment.as_ref().map_or(0, |_| {
            r.environment_progress
                .samples(u64::from(r.targets.width) * u64::from(r.targets.height))
        })
    }
}

// Refinement between frames (`environment_refine.rs`): its switches and
// what it reports.
impl EnvironmentProgress {
    /// Refinement between frames on or off: when on, a frame adds samples
    /// only after a restart (so it shows an image) and
    /// [`Renderer::refine_environment`] adds the rest.
    pub fn set_refinement(&mut self, enabled: bool) {
        self.refinement.enabled = enabled;
    }

    /// The relative error at which a pixel stops sampling and a refinement
    /// ends (0: none stops; [`DEFAULT_ERROR_TARGET`] in the editor).
    pub fn set_error_target(&mut self, target: f32) {
        let target = if target.is_finite() {
            target.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.refinement.error_target = target;
    }
}

impl EnvironmentStatus<'_> {
    /// The estimate of the last refinement (none since the restart: none).
    pub fn estimate(&self) -> Option<ReferenceEstimate> {
        self.renderer.environment_progress.refinement.estimate
    }

    /// Whether the last frame drawn had these inputs at this size and no
    /// edit since (a refinement adds to its sums; anything else, a resize
    /// included, needs a new frame).
    pub fn frame_is_current(&self, camera: &OrbitCamera, view: &ViewSettings) -> bool {
        let r = self.renderer;
        r.environment_progress.refinement.last_frame
            == Some((*camera, *view, r.environment_progress.epoch, r.size()))
    }

    /// Whether [`Renderer::refine_environment`] has work for `view`: the
    /// last frame ran the reference path, fewer than `view.spp` samples are
    /// dispatched and the estimate is not yet under the target (it never
    /// is before every pixel has [`IBL_ADAPTIVE_MIN_SAMPLES`]).
    pub fn refining(&self, view: &ViewSettings) -> bool {
        let r = self.renderer;
        let refinement = &r.environment_progress.refinement;
        refinement.enabled
            && r.environment_progress
                .key
                .is_some_and(|key| key.size() == r.size())
            && self.needs_samples(view)
            && !(self.samples() >= IBL_ADAPTIVE_MIN_SAMPLES
                && refinement
                    .estimate
                    .is_some_and(|e| e.converged(refinement.error_target)))
    }
}

impl AccumulationKey {
    /// The viewport the sums were taken at.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }
}

/// The per-pixel statistics of the reference path, read back.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentSums {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel dispatched to the whole viewport.
    pub samples: u32,
    /// Per pixel: Σ estimate (rgb), Σ estimate² (rgb) and the pixel's own
    /// sample count, in the map's normalized units (radiance ÷
    /// `radiance_scale`).
    pub sums: Vec<([f32; 3], [f32; 3], u32)>,
    /// What an estimate is multiplied by to be radiance
    /// (`EnvironmentMap::radiance_scale`; 1 for maps below 2¹⁴).
    pub radiance_scale: f64,
}

impl EnvironmentSums {
    /// Mean radiance of pixel (x, y) and the standard error of that mean
    /// per channel (√(sample variance / N)).
    pub fn mean_and_error(&self, x: u32, y: u32) -> ([f64; 3], [f64; 3]) {
        let (sum, sum_sq, count) = self.sums[(y * self.width + x) as usize];
        let n = f64::from(count.max(1));
        let mean = sum.map(|s| f64::from(s) / n);
        let error = [0, 1, 2].map(|c| {
            let variance = (f64::from(sum_sq[c]) / n - mean[c] * mean[c]).max(0.0);
            (variance / n).sqrt() * self.radiance_scale
        });
        (mean.map(|m| m * self.radiance_scale), error)
    }
}

impl Renderer {
    /// The GPU buffers of `environment` for the current size: the map its
    /// scene's load decoded, else loaded within the device's texture limits
    /// (warnings are logged).
    pub(super) fn environment_buffers(
        &self,
        environment: &Environment,
    ) -> Result<EnvironmentBuffers> {
        environment.validate()?;
        let loaded;
        let map = match environment.decoded.map_for(&environment.source) {
            Some(map) => map,
            None => {
                let limits = TextureLimits::for_device(&self.gpu.device.limits());
                let mut warnings = Vec::new();
                loaded = EnvironmentMap::from_source(&environment.source, &limits, &mut warnings)?;
                for warning in warnings {
                    log::warn!("{warning}");
                }
                &loaded
            }
        };
        Ok(EnvironmentBuffers::new(
            &self.gpu.device,
            environment,
            map,
            self.size(),
        ))
    }

    /// What the renderer's environment shows now (settings, samples,
    /// refinement).
    pub fn environment(&self) -> EnvironmentStatus<'_> {
        EnvironmentStatus { renderer: self }
    }

    /// The reference path's controls: samples per frame, restarts,
    /// refinement between frames and its error target.
    pub fn environment_mut(&mut self) -> &mut EnvironmentProgress {
        &mut self.environment_progress
    }
    /// Advances the reference path for a frame from `camera` towards
    /// `target_spp` samples per pixel and writes its constants; returns
    /// what the shading constants carry.
    pub(super) fn step_environment(
        &mut self,
        camera: &OrbitCamera,
        projection: glam::Mat4,
        target_spp: u32,
    ) -> EnvironmentShading {
        let Some(environment) = &self.frame.environment else {
            self.environment_progress.frame_dispatch = None;
            return EnvironmentShading::default();
        };
        let view = camera.view_matrix();
        let size = (self.targets.width, self.targets.height);
        let pixels = u64::from(size.0) * u64::from(size.1);
        let progress = &mut self.environment_progress;
        let key = AccumulationKey {
            view: view.to_cols_array(),
            projection: projection.to_cols_array(),
            size,
            epoch: progress.epoch,
            environment_layout: self.passes.layout.environment,
        };
        if progress.key != Some(key) {
            progress.key = Some(key);
            progress.pixel_samples = 0;
            progress.clear = true;
            progress.refinement.restart();
        }
        // A target of 0 (the forward reference frame) adds no sample, nor
        // does a layout without the reference path; with refinement between
        // frames only a restart's frame samples (so it shows an image).
        let target_spp = if key.environment_layout.reference()
            && (!progress.refinement.enabled || progress.pixel_samples == 0)
        {
            target_spp
        } else {
            0
        };
        let samples = progress
            .samples_per_frame
            .max(1)
            .min(target_spp.saturating_sub(progress.samples(pixels)));
        let eye_to_world = Mat3::from_mat4(view).transpose();
        progress.eye_to_world = [
            eye_to_world.x_axis,
            eye_to_world.y_axis,
            eye_to_world.z_axis,
        ]
        .map(|c| c.to_array());
        let dispatch = ReferenceDispatch::whole(size, samples);
        environment.write(&self.gpu.queue, progress.eye_to_world, dispatch);
        progress.frame_dispatch = (samples > 0).then_some(dispatch);
        progress.pixel_samples += pixels * u64::from(samples);
        EnvironmentShading {
            background: environment.settings.background,
            radiance_scale: environment.radiance_scale(),
        }
    }

    /// The first `bytes` of `buffer` as f32s (`doing` names a failure).
    pub(super) fn read_floats(
        &self,
        doing: &str,
        buffer: &wgpu::Buffer,
        bytes: u64,
    ) -> Result<Vec<f32>> {
        let data = self.checked_read(doing, || {
            crate::readback::read_buffer(&self.gpu.device, &self.gpu.queue, buffer, bytes)
        })?;
        Ok(bytemuck::pod_collect_to_vec(&data))
    }
}

impl Readback<'_> {
    /// Reads back the reference path's per-pixel sums (`None` without an
    /// environment).
    pub fn environment_sums(&self) -> Result<Option<EnvironmentSums>> {
        let r = self.renderer();
        let Some(environment) = &r.frame.environment else {
            return Ok(None);
        };
        let (width, height) = r.size();
        let floats = r.read_floats(
            "reading back the environment sums",
            environment.accumulation(),
            u64::from(width) * u64::from(height) * ACCUMULATION_BYTES_PER_PIXEL,
        )?;
        let sums = floats
            .chunks_exact(8)
            .map(|p| ([p[0], p[1], p[2]], [p[4], p[5], p[6]], p[3] as u32))
            .collect();
        Ok(Some(EnvironmentSums {
            width,
            height,
            samples: r.environment().samples(),
            sums,
            radiance_scale: f64::from(environment.radiance_scale().scale),
        }))
    }
}
