//! The forward f32 reference frame (the accuracy reference and the
//! bench's speed baseline): building the forward pass on first use,
//! submitting a timed forward frame, and reading its radiance back.

use super::Renderer;
use crate::error::{RendererError, Result};
use crate::passes::forward::ForwardPass;
use crate::pipelines::PipelineFactory;
use crate::readback::{ReadbackImage, read_texture};
use crate::scene::{Culling, OrbitCamera};

impl Renderer {
    /// Builds the forward pass on first use (its pipeline counts then).
    pub(super) fn ensure_forward(&mut self) -> Result<()> {
        if self.passes.forward.is_none() {
            let pipelines = PipelineFactory::new(&self.device);
            let forward = ForwardPass::new(&pipelines, &self.passes.layout, &self.frame);
            self.stats.pipeline_creations += pipelines.created();
            self.passes.forward = Some(forward?);
        }
        self.ensure_surface_pipelines()
    }

    /// Renders the uploaded scene from `camera` with the forward f32
    /// reference pass ([`ForwardPass`]): straight to a linear f32 radiance
    /// target (f32 bits in `Rgba32Uint`, as the f32 g-buffer; alpha 1 where
    /// covered, 0 on the background) with its own depth, and reads it back
    /// at the renderer's size. Shares the deferred path's transforms, scene
    /// resources, lights and BRDFs, but no g-buffer. Builds the pass's
    /// pipeline on first call (counted in [`RendererStats::pipeline_creations`]).
    pub fn render_forward(&mut self, camera: &OrbitCamera) -> Result<ReadbackImage> {
        self.render_forward_frame(camera)?;
        match self
            .passes
            .forward
            .as_ref()
            .and_then(|f| f.colour_texture())
        {
            Some(texture) => read_texture(&self.device, &self.queue, texture),
            None => Err(RendererError::InvalidParameter("no scene uploaded".into())),
        }
    }

    /// Submits one forward reference frame (as [`Renderer::render_forward`],
    /// without the read-back), timed like a deferred frame: the speed
    /// baseline of `ubershade bench`.
    pub fn render_forward_frame(&mut self, camera: &OrbitCamera) -> Result<()> {
        self.ensure_forward()?;
        // The reference loops over every light.
        self.write_frame_uniforms(
            camera,
            super::FrameOptions {
                culling: Culling::Naive,
                spp: 0,
                environment_only: false,
            },
        );
        let (_, background) = self.ambient_and_background();
        let size = self.size();
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("forward frame"),
            });
        self.start_frame_timer(&mut encoder);
        let passes = &mut self.passes;
        let Some(forward) = passes.forward.as_mut() else {
            return Err(RendererError::Gpu("the forward pass was not built".into()));
        };
        encoder.push_debug_group("forward");
        if let Some(scene) = &self.scene {
            forward.encode(
                &self.device,
                &mut encoder,
                size,
                &self.frame,
                background,
                &scene.geometry,
                &scene.materials,
            );
        }
        encoder.pop_debug_group();
        self.submit_with_frame_timer(encoder);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RendererError::Gpu(error.to_string()));
        }
        self.watch.check_lost("rendering the forward reference")?;
        if let Some(error) = self.watch.take_error() {
            return Err(RendererError::Gpu(error));
        }
        Ok(())
    }
}
