//! [`Renderer::render`]: the frame, a plain ordered list of passes, each in
//! its own profiler scope (a debug group, and timestamps where the device
//! has them: `crate::pass_timing`), between the whole frame's two
//! timestamps (`crate::timing::GpuTimer`); and the frame's times.

use super::{FrameOptions, Renderer};
use crate::error::{RendererError, Result};
use crate::pass_timing::{FramePass, PassTiming};
use crate::passes::light_culling::TileCulling;
use crate::scene::{OrbitCamera, ViewMode, ViewSettings};
use crate::uniforms::ViewUniform;

impl Renderer {
    /// Renders one frame and returns the sRGB output texture. The
    /// quantization-error view also runs the forward pass (built on first
    /// use, counted in [`RendererStats::pipeline_creations`]).
    pub fn render(&mut self, camera: &OrbitCamera, view: &ViewSettings) -> Result<&wgpu::Texture> {
        self.check_device("rendering a frame")?;
        self.profiler.begin_frame();
        let gbuffer_current = self.prepare_frame(camera, view)?;
        // The frame's own validation errors are caught here, whoever owns the
        // device's uncaptured-error handler (eframe's device is shared).
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        if let Some(timer) = &mut self.timer {
            timer.collect(&self.device);
            timer.start(&mut encoder);
        }
        self.profiler.collect(self.queue.get_timestamp_period());
        self.encode_passes(&mut encoder, view, gbuffer_current);
        let timed = self.timer.as_ref().is_some_and(|t| t.end(&mut encoder));
        self.profiler.resolve(&mut encoder);
        self.queue.submit([encoder.finish()]);
        self.profiler.end_frame();
        if let Some(timer) = &mut self.timer {
            timer.after_submit(timed);
        }
        self.stats.frames += 1;
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RendererError::Gpu(error.to_string()));
        }
        // A lost device drops its errors: only the watch knows.
        self.watch.check_lost("rendering a frame")?;
        if let Some(error) = self.watch.take_error() {
            return Err(RendererError::Gpu(error));
        }
        self.record_frame_inputs(camera, view);
        Ok(&self.targets.output.0)
    }

    /// Everything a frame needs before its passes are encoded: the layout,
    /// pipelines and bind groups `view` asks for, and the frame's and the
    /// view's uniforms. Returns whether the g-buffer (and the light tiles)
    /// already hold this frame: redrawing refined sums of an unchanged
    /// frame skips them (two thirds of such a frame's time at the editor's
    /// size on lavapipe: 165 ms → 47 ms).
    fn prepare_frame(&mut self, camera: &OrbitCamera, view: &ViewSettings) -> Result<bool> {
        self.ensure_layout(view)?;
        if view.mode == ViewMode::QuantizationError {
            self.ensure_forward()?;
        }
        self.ensure_view_mode(view.mode)?;
        self.ensure_surface_pipelines()?;
        let radius = self.write_frame_uniforms(
            camera,
            FrameOptions {
                culling: view.culling,
                spp: view.spp.max(1),
                environment_only: view.environment_only,
            },
        );
        self.ensure_culling_pipeline()?;
        let gbuffer_current = self.gbuffer_is_current(camera, view);
        self.frame.write_view(
            &self.queue,
            &ViewUniform {
                exposure: view.exposure,
                position_scale: radius * 2.0 + camera.distance,
                tonemap: view.tonemap.id(),
                ibl_error_valid: u32::from(
                    self.passes.layout.environment == crate::gbuffer::EnvironmentLighting::Compare,
                ),
            },
        );
        Ok(gbuffer_current)
    }

    /// The frame's passes, in order, each in its profiler scope: geometry
    /// with the silhouette clear and light culling (unless the g-buffer is
    /// `gbuffer_current`), the environment's reference samples, lighting,
    /// the forward reference (quantization-error view), view, wireframe.
    fn encode_passes(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &ViewSettings,
        gbuffer_current: bool,
    ) {
        if gbuffer_current {
            self.stats.geometry_draw_calls = 0;
        } else {
            self.encode_gbuffer(encoder);
        }
        let size = self.size();
        let passes = &mut self.passes;
        let profiler = &self.profiler;
        if let Some(environment) = &self.environment
            && std::mem::take(&mut self.environment_progress.clear)
        {
            environment.clear(encoder);
        }
        if let Some(ibl) = &passes.ibl
            && let Some(dispatch) = self.environment_progress.frame_dispatch
        {
            let mut encoder = profiler.scope(FramePass::EnvironmentReference, encoder);
            ibl.encode(&mut encoder, &self.targets, &self.frame, dispatch);
        }
        {
            let mut encoder = profiler.scope(FramePass::Lighting, encoder);
            passes.ubershader.encode(&mut encoder, &self.targets);
        }
        if view.mode == ViewMode::QuantizationError
            && let (Some(forward), Some(scene)) = (passes.forward.as_mut(), &self.scene)
        {
            forward.encode(
                &self.device,
                &mut profiler.scope(FramePass::Forward, encoder),
                size,
                &self.frame,
                scene.background,
                &scene.geometry,
                &scene.materials,
            );
            if let Some(normal) = forward.normal_view() {
                passes
                    .view
                    .bind_reference_normal(&self.device, &self.targets, &self.frame, normal);
            }
        }
        {
            let mut encoder = profiler.scope(FramePass::View, encoder);
            passes.view.encode(&mut encoder, &self.targets);
        }
        if view.wireframe
            && let Some(scene) = &self.scene
        {
            passes.wireframe.encode(
                &mut profiler.scope(FramePass::Wireframe, encoder),
                &self.targets,
                &self.frame,
                &scene.geometry,
            );
        }
    }

    /// The g-buffer's passes: geometry with the silhouette clear, then the
    /// light culling of the frame's tiles.
    fn encode_gbuffer(&mut self, encoder: &mut wgpu::CommandEncoder) {
        let passes = &mut self.passes;
        let profiler = &self.profiler;
        {
            let mut encoder = profiler.scope(FramePass::Geometry, encoder);
            self.stats.geometry_draw_calls = match &self.scene {
                Some(scene) => passes.geometry.encode(
                    &mut encoder,
                    &self.targets,
                    &self.frame,
                    &scene.geometry,
                    &scene.materials,
                ),
                None => 0,
            };
            passes
                .geometry
                .clear_silhouette(&mut encoder, &self.targets);
        }
        if let Some(mode) = self.frame_culling {
            let mut encoder = profiler.scope(FramePass::LightCulling, encoder);
            passes
                .light_culling
                .encode(&mut encoder, &self.targets, &self.frame, mode);
        }
    }

    /// The output texture of the last frame.
    pub fn output_texture(&self) -> &wgpu::Texture {
        &self.targets.output.0
    }

    /// A view of the output texture (sRGB-encoded bytes, what egui expects).
    pub fn display_view(&self) -> &wgpu::TextureView {
        &self.targets.output.1
    }

    /// Whether the last frame was culled in tiles (`--culling tiled` or
    /// `tiled-2.5d`, or `auto` with enough lights).
    pub fn frame_tiled(&self) -> bool {
        self.frame_culling.is_some()
    }

    /// How the last frame culled its tiles' lights, if it did.
    pub fn frame_tile_culling(&self) -> Option<TileCulling> {
        self.frame_culling
    }

    /// Reads the frame timer's last result and writes its start timestamp
    /// into `encoder` (the forward frame and the floor passes; the deferred
    /// frame does the same around its profiler scopes).
    pub(super) fn start_frame_timer(&mut self, encoder: &mut wgpu::CommandEncoder) {
        if let Some(timer) = &mut self.timer {
            timer.collect(&self.device);
            timer.start(encoder);
        }
    }

    /// Writes the frame timer's end timestamp into `encoder`, submits it
    /// and starts the timer's read-back.
    pub(super) fn submit_with_frame_timer(&mut self, mut encoder: wgpu::CommandEncoder) {
        let timed = self.timer.as_ref().is_some_and(|t| t.end(&mut encoder));
        self.queue.submit([encoder.finish()]);
        if let Some(timer) = &mut self.timer {
            timer.after_submit(timed);
        }
    }

    /// Waits for the last submitted frame (deferred or forward) and returns
    /// its GPU time from timestamp queries, where the device has them
    /// (blocking: for benchmarks; the status bar uses [`Renderer::gpu_frame_ms`]).
    pub fn finish_frame_gpu_ms(&mut self) -> Result<Option<f32>> {
        self.wait_idle()?;
        // The wait ran the map callbacks: the pass timings are in too.
        self.profiler.collect(self.queue.get_timestamp_period());
        Ok(self.timer.as_mut().and_then(|timer| {
            let before = timer.frames_measured();
            timer.collect(&self.device);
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
    /// stay as debug groups; [`Renderer::pass_timings`] says `None`): to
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
