//! The floor microbenchmark on the renderer's own g-buffer
//! ([`crate::passes::floor`]): [`Renderer::render_floor`] submits one of
//! its passes between the frame's two timestamps, so
//! [`super::FrameTiming::finish_frame_gpu_ms`] times it as it times a
//! frame. The passes are built on first use for the current layout and
//! targets, and again whenever their generations move on (a resize or a
//! layout switch).

use super::Renderer;
use crate::error::{RendererError, Result};
use crate::passes::PassBuild;
use crate::passes::floor::{FloorKind, FloorPass};
use crate::pipelines::PipelineFactory;

/// The floor passes and the generations (targets, frame resources) they
/// were bound at.
pub(super) struct FloorPasses {
    generations: (u64, u64),
    pass: FloorPass,
}

impl Renderer {
    /// Submits one `kind` floor pass over the current g-buffer (render a
    /// frame of the layout first), timed like a frame.
    pub fn render_floor(&mut self, kind: FloorKind) -> Result<()> {
        self.check_device("running a floor pass")?;
        self.ensure_floor()?;
        let Some(floor) = &self.floor else {
            return Err(RendererError::Gpu("the floor passes were not built".into()));
        };
        let (scope, mut encoder) = self.gpu.scoped_encoder("floor");
        self.timing.start(&mut encoder);
        floor.pass.encode(&mut encoder, &self.targets, kind);
        // It overwrites the g-buffer: the next frame draws it again.
        self.environment_progress.refinement.forget_frame();
        self.timing.submit(encoder, false);
        self.gpu
            .end_frame_scope(scope, "running a floor pass", false)
    }

    /// Builds the floor passes for the current targets unless they are.
    fn ensure_floor(&mut self) -> Result<()> {
        let generations = (self.targets.generation, self.frame.generation());
        if self
            .floor
            .as_ref()
            .is_some_and(|f| f.generations == generations)
        {
            return Ok(());
        }
        let pipelines = PipelineFactory::new(&self.gpu.device);
        let build = PassBuild {
            pipelines: &pipelines,
            layout: &self.targets.layout,
        };
        let pass = FloorPass::new(build, &self.targets, &self.frame);
        self.stats.pipeline_creations += pipelines.created();
        self.floor = Some(FloorPasses {
            generations,
            pass: pass?,
        });
        Ok(())
    }
}
