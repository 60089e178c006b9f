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
        if let Some(timer) = &mut self.timer {
            timer.collect(&self.device);
            timer.start(&mut encoder);
        }
        pass.encode(&mut encoder, &self.targets, kind);
        let timed = self.timer.as_ref().is_some_and(|t| t.end(&mut encoder));
        self.queue.submit([encoder.finish()]);
        if let Some(timer) = &mut self.timer {
            timer.after_submit(timed);
        }
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RendererError::Gpu(error.to_string()));
        }
        self.watch.check_lost("running a floor pass")
    }
}
