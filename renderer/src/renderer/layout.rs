//! The g-buffer layout in use and how it changes: a frame asking for
//! another precision, encoding or set of material models re-specializes the
//! passes once, and a layout whose passes fail to build is reported while
//! the last good passes stay in use.

use super::Renderer;
use super::pass_set::Passes;
use crate::environment::IblPath;
use crate::error::{RendererError, Result};
use crate::gbuffer::{EnvironmentLighting, GbufferLayout, ModelSet};
use crate::gpu_faults::error_scoped;
use crate::pipelines::PipelineFactory;
use crate::scene::{ViewMode, ViewSettings};
use crate::targets::RenderTargets;

/// A g-buffer layout whose passes failed to build: the renderer keeps the
/// last good passes and does not retry this layout until another one is
/// asked for.
#[derive(Clone, Debug)]
pub(super) struct LayoutFault {
    layout: GbufferLayout,
    message: String,
}

/// "f16 octahedral (lambertian, ward)": a layout in a message.
fn layout_name(layout: &GbufferLayout) -> String {
    format!(
        "{} {} ({})",
        layout.precision.cli_name(),
        layout.encoding.cli_name(),
        layout.models.describe()
    )
}

impl Renderer {
    /// The layout a frame with `view` needs: its precision and encoding,
    /// specialized to the uploaded scene's models (every model without one).
    pub(crate) fn layout_for(&self, view: &ViewSettings) -> GbufferLayout {
        let models = self.scene.as_ref().map_or(ModelSet::ALL, |s| s.models);
        let environment = match &self.frame.environment {
            None => EnvironmentLighting::None,
            Some(_) if view.mode == ViewMode::IblError => EnvironmentLighting::Compare,
            Some(e) => match e.settings.path {
                IblPath::Reference => EnvironmentLighting::Reference,
                IblPath::Prefiltered => EnvironmentLighting::Prefiltered,
                IblPath::Filtered => EnvironmentLighting::Filtered,
            },
        };
        GbufferLayout::new(view.precision, view.encoding, models).with_environment(environment)
    }

    /// Builds the prefiltered path's resources when `layout` reads them
    /// and the environment lacks them (once per environment).
    fn ensure_environment_resources(&mut self, layout: &GbufferLayout) -> Result<()> {
        if !layout.environment.prefiltered() {
            return Ok(());
        }
        let Some(environment) = &mut self.frame.environment else {
            return Ok(());
        };
        if environment.prefiltered().is_some()
            && (!layout.environment.filtered() || environment.filtered().is_some())
        {
            return Ok(());
        }
        let pipelines = PipelineFactory::new(&self.gpu.device);
        // The build runs once: time it whatever the frame's number.
        self.timing.profiler.time_this_frame();
        let built = environment.ensure_prefiltered(
            &pipelines,
            &self.gpu.queue,
            &self.timing.profiler,
            layout,
        );
        self.stats.pipeline_creations += pipelines.created();
        built
    }

    /// Rebuilds the passes if the view or the scene's models ask for
    /// another g-buffer layout (once per change, never per frame), and
    /// gives the meshes a tangent stream exactly when the layout in use has
    /// tangents.
    ///
    /// A layout whose passes fail to build is reported once (the error
    /// names the layout and the program or pipeline) and remembered in
    /// [`Renderer::layout_fault`]; the previous passes and targets stay in
    /// use, and later frames asking for the same layout render with them
    /// without retrying.
    pub(super) fn ensure_layout(&mut self, view: &ViewSettings) -> Result<()> {
        let wanted = self.layout_for(view);
        self.ensure_environment_resources(&wanted)?;
        let result = if wanted == self.passes.layout {
            self.layout_fault = None;
            Ok(())
        } else if self
            .layout_fault
            .as_ref()
            .is_some_and(|fault| fault.layout == wanted)
        {
            Ok(())
        } else {
            self.switch_layout(wanted, view.mode)
        };
        let has_tangents = self.passes.layout.has_tangents();
        if let Some(scene) = &mut self.scene {
            self.stats.edit_upload_bytes += scene
                .geometry
                .ensure_tangents(&self.gpu.device, has_tangents);
        }
        result
    }

    /// Builds targets and passes for `layout` (the view pass for `mode`)
    /// and replaces the current ones only once both exist: a failed build
    /// keeps the current layout working.
    fn switch_layout(&mut self, layout: GbufferLayout, mode: ViewMode) -> Result<()> {
        let (width, height) = self.size();
        let pipelines = PipelineFactory::new(&self.gpu.device);
        let built = error_scoped(&self.gpu.device, "allocating the g-buffer", || {
            RenderTargets::new(&self.gpu.device, layout, width, height)
        })
        .and_then(|targets| {
            Ok((
                Passes::new(&pipelines, (layout, mode), &targets, &self.frame)?,
                targets,
            ))
        });
        // What was created counts, also the pipelines of a build that
        // failed part-way (they were made, then dropped).
        self.stats.pipeline_creations += pipelines.created();
        match built {
            Ok((passes, targets)) => {
                self.passes = passes;
                self.targets = targets;
                self.layout_fault = None;
                self.stats.target_allocations += 1;
                self.stats.output_generation += 1;
                Ok(())
            }
            Err(error) => {
                let cause = match error {
                    RendererError::Gpu(message) => message,
                    other => other.to_string(),
                };
                let message = format!(
                    "the g-buffer layout {} failed to build ({cause}); the previous layout {} stays in use",
                    layout_name(&layout),
                    layout_name(&self.passes.layout)
                );
                log::error!("{message}");
                self.layout_fault = Some(LayoutFault {
                    layout,
                    message: message.clone(),
                });
                Err(RendererError::Gpu(message))
            }
        }
    }

    /// Why the last g-buffer layout switch failed, while the renderer keeps
    /// rendering with the previous layout's passes. Cleared when a later
    /// switch succeeds or the previous layout is asked for again.
    pub fn layout_fault(&self) -> Option<&str> {
        self.layout_fault
            .as_ref()
            .map(|fault| fault.message.as_str())
    }

    /// The view pass draws `mode` (its pipeline built on the mode's first
    /// frame, counted in [`super::RendererStats::pipeline_creations`]).
    pub(super) fn ensure_view_mode(&mut self, mode: ViewMode) -> Result<()> {
        let pipelines = PipelineFactory::new(&self.gpu.device);
        let set = self.passes.view.set_mode(&pipelines, mode);
        self.stats.pipeline_creations += pipelines.created();
        set
    }

    /// Builds the pipelines of the uploaded materials' texture sets that
    /// the geometry pass (and the forward pass, once built) has not built
    /// yet: one per set, on its first frame, counted in
    /// [`super::RendererStats::pipeline_creations`]
    /// (`passes/surface_pipelines.rs`).
    pub(super) fn ensure_surface_pipelines(&mut self) -> Result<()> {
        let Some(scene) = &self.scene else {
            return Ok(());
        };
        let pipelines = PipelineFactory::new(&self.gpu.device);
        let built = self
            .passes
            .geometry
            .surfaces
            .prepare(&pipelines, &scene.materials)
            .and_then(|()| match &mut self.passes.forward {
                Some(forward) => forward.surfaces.prepare(&pipelines, &scene.materials),
                None => Ok(()),
            });
        self.stats.pipeline_creations += pipelines.created();
        built
    }

    /// Builds the light-culling pipeline of this frame's tile culling mode
    /// if it is not built yet (on the mode's first frame, counted in
    /// [`super::RendererStats::pipeline_creations`]).
    pub(super) fn ensure_culling_pipeline(&mut self) -> Result<()> {
        let Some(mode) = self.stats.tile_culling else {
            return Ok(());
        };
        let pipelines = PipelineFactory::new(&self.gpu.device);
        let built = self.passes.light_culling.prepare(&pipelines, mode);
        self.stats.pipeline_creations += pipelines.created();
        built
    }
}
