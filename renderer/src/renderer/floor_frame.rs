//! The floor microbenchmark on the renderer's own g-buffer
//! ([`crate::passes::floor`]): [`Renderer::floor_pass`] builds the passes
//! for the current layout and targets; [`Renderer::render_floor`] submits
//! one of them between the frame's two timestamps, so
//! [`Renderer::finish_frame_gpu_ms`] times it as it times a frame.

use super::Renderer;
use crate::error::{RendererError, Result};
use crate::passes::floor::{FloorKind, FloorPass};
use crate::pipelines::PipelineFactory;

impl Renderer {
    /// The floor passes of the current layout and targets (render a frame
    /// of the layout first; rebuild after a resize or a layout change).
    pub fn floor_pass(&mut self) -> Result<FloorPass> {
        self.check_device("building the floor passes")?;
        let pipelines = PipelineFactory::new(&self.device);
        let pass = FloorPass::new(&pipelines, &self.targets, &self.frame);
        self.stats.pipeline_creations += pipelines.created();
        pass
    }

    /// Submits one `kind` floor pass, timed like a frame.
    pub fn render_floor(&mut self, pass: &FloorPass, kind: FloorKind) -> Result<()> {
        self.check_device("running a floor pass")?;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("floor"),
            });
        self.start_frame_timer(&mut encoder);
        pass.encode(&mut encoder, &self.targets, kind);
        // It overwrites the g-buffer: the next frame draws it again.
        self.environment_progress.refinement.forget_frame();
        self.submit_with_frame_timer(encoder);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RendererError::Gpu(error.to_string()));
        }
        self.watch.check_lost("running a floor pass")
    }
}
