//! [`Renderer::render`]: the frame, a plain ordered list of passes, each in
//! its own profiler scope (a debug group, and timestamps where the device
//! has them: `crate::pass_timing`), between the whole frame's two
//! timestamps (`crate::timing::GpuTimer`); and the frame's times.

use super::{FrameOptions, FrameTiming, Renderer};
use crate::error::Result;
use crate::pass_timing::FramePass;
use crate::scene::{OrbitCamera, ViewMode, ViewSettings};
use crate::uniforms::ViewUniform;

impl Renderer {
    /// Renders one frame and returns the sRGB output texture. The
    /// quantization-error view also runs the forward pass (built on first
    /// use, counted in [`RendererStats::pipeline_creations`]).
    pub fn render(&mut self, camera: &OrbitCamera, view: &ViewSettings) -> Result<&wgpu::Texture> {
        self.check_device("rendering a frame")?;
        self.timing.profiler.begin_frame();
        let gbuffer_current = self.prepare_frame(camera, view)?;
        let (scope, mut encoder) = self.gpu.scoped_encoder("frame");
        self.timing.start(&mut encoder);
        self.timing
            .profiler
            .collect(self.gpu.queue.get_timestamp_period());
        self.encode_passes(&mut encoder, view, gbuffer_current);
        self.timing.submit(encoder, true);
        self.stats.frames += 1;
        self.gpu.end_frame_scope(scope, "rendering a frame", true)?;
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
            &self.gpu.queue,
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
        let passes = &mut self.passes;
        let profiler = &self.timing.profiler;
        if let Some(environment) = &self.frame.environment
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
            && let (Some(forward), Some(forward_targets), Some(scene)) =
                (passes.forward.as_mut(), &self.targets.forward, &self.scene)
        {
            forward.encode(
                &self.gpu.device,
                &mut profiler.scope(FramePass::Forward, encoder),
                forward_targets,
                &self.frame,
                scene.background,
                &scene.geometry,
                &scene.materials,
            );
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
        let profiler = &self.timing.profiler;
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
        if let Some(mode) = self.stats.tile_culling {
            let mut encoder = profiler.scope(FramePass::LightCulling, encoder);
            passes
                .light_culling
                .encode(&mut encoder, &self.targets, &self.frame, mode);
        }
    }

    /// The GPU frame and pass times.
    pub fn timing(&self) -> &FrameTiming {
        &self.timing
    }

    /// The GPU timing's switches ([`FrameTiming::set_pass_timing`]) and its
    /// blocking read ([`FrameTiming::finish_frame_gpu_ms`]).
    pub fn timing_mut(&mut self) -> &mut FrameTiming {
        &mut self.timing
    }

    /// A view of the output texture (sRGB-encoded bytes, what egui expects).
    pub fn display_view(&self) -> &wgpu::TextureView {
        &self.targets.output.1
    }
}
