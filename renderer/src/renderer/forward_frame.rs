//! The forward f32 reference frame (the accuracy reference and the
//! bench's speed baseline): building the forward pass on first use,
//! submitting a timed forward frame, and reading its radiance back.

use super::Renderer;
use crate::error::{RendererError, Result};
use crate::gbuffer::GbufferLayout;
use crate::passes::PassBuild;
use crate::passes::forward::ForwardPass;
use crate::pipelines::PipelineFactory;
use crate::readback::{RadianceImage, read_texture};

use super::readback::Readback;
use crate::scene::{Culling, OrbitCamera, Precision};

impl Renderer {
    /// Builds the forward pass on first use (its pipeline counts then) and
    /// its targets at this size.
    pub(super) fn ensure_forward(&mut self) -> Result<()> {
        self.targets.ensure_forward(&self.gpu.device);
        if self.passes.forward.is_none() {
            let pipelines = PipelineFactory::new(&self.gpu.device);
            let build = PassBuild {
                pipelines: &pipelines,
                layout: &self.passes.layout,
            };
            let forward = ForwardPass::new(build, &self.frame);
            self.stats.pipeline_creations += pipelines.created();
            self.passes.forward = Some(forward?);
        }
        self.ensure_surface_pipelines()
    }

    /// Renders the uploaded scene from `camera` with the forward f32
    /// reference pass ([`ForwardPass`]): straight to a linear f32 radiance
    /// target (f32 bits in `Rgba32Uint`, as the f32 g-buffer; alpha 1 where
    /// covered, 0 on the background) with its own depth, at the renderer's
    /// size ([`Readback::forward`] reads it back). Shares the deferred
    /// path's transforms, scene resources, lights and BRDFs, but no
    /// g-buffer. Timed like a deferred frame: the speed baseline of
    /// `ubershade bench`. Builds the pass's pipeline on first call
    /// (counted in [`super::RendererStats::pipeline_creations`]).
    pub fn render_forward(&mut self, camera: &OrbitCamera) -> Result<()> {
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
        let (scope, mut encoder) = self.gpu.scoped_encoder("forward frame");
        self.timing.start(&mut encoder);
        let (Some(forward), Some(targets)) = (self.passes.forward.as_mut(), &self.targets.forward)
        else {
            return Err(RendererError::Gpu("the forward pass was not built".into()));
        };
        encoder.push_debug_group("forward");
        if let Some(scene) = &self.scene {
            forward.encode(
                &self.gpu.device,
                &mut encoder,
                targets,
                &self.frame,
                background,
                &scene.geometry,
                &scene.materials,
            );
        }
        encoder.pop_debug_group();
        self.timing.submit(encoder, false);
        self.gpu
            .end_frame_scope(scope, "rendering the forward reference", true)
    }
}

impl Readback<'_> {
    /// Reads back the last forward reference frame's linear radiance
    /// ([`Renderer::render_forward`]) as f32 RGBA.
    pub fn forward(&self) -> Result<RadianceImage> {
        let r = self.renderer();
        let Some(targets) = &r.targets.forward else {
            return Err(RendererError::InvalidParameter(
                "no forward reference frame was rendered".into(),
            ));
        };
        let image = r.checked_read("reading back the forward reference", || {
            read_texture(&r.gpu.device, &r.gpu.queue, &targets.colour.0)
        })?;
        RadianceImage::from_final(&GbufferLayout::classic(Precision::F32), &image)
    }
}
