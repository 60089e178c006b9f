//! [`Passes`]: every pass built for one g-buffer layout, and how they are
//! bound to the targets and the frame's buffers.

use crate::error::Result;
use crate::gbuffer::GbufferLayout;
use crate::passes::depth_copy::DepthCopyPass;
use crate::passes::forward::ForwardPass;
use crate::passes::frame_resources::FrameResources;
use crate::passes::geometry::GeometryPass;
use crate::passes::ibl_reference::{EnvironmentBuffers, IblReferencePass};
use crate::passes::light_culling::LightCullingPass;
use crate::passes::ubershader::UbershaderPass;
use crate::passes::view::ViewPass;
use crate::passes::wireframe::WireframePass;
use crate::pipelines::PipelineFactory;
use crate::targets::RenderTargets;
/// The set of passes built for one g-buffer layout.
pub(super) struct Passes {
    pub(super) layout: GbufferLayout,
    pub(super) geometry: GeometryPass,
    pub(super) ubershader: UbershaderPass,
    pub(super) view: ViewPass,
    pub(super) wireframe: WireframePass,
    pub(super) light_culling: LightCullingPass,
    /// The environment's reference path (layouts of scenes with an
    /// environment only).
    pub(super) ibl: Option<IblReferencePass>,
    /// The forward f32 reference pass, built on first
    /// [`Renderer::render_forward`] (its pipeline counts then).
    pub(super) forward: Option<ForwardPass>,
    /// Depth read-backs; built only for layouts that rebuild position from
    /// depth (the CPU needs the depth to decode them).
    pub(super) depth_copy: Option<DepthCopyPass>,
    /// The [`FrameResources::generation`] the ubershader's and light
    /// culling's bind groups were built at.
    pub(super) bound_generation: u64,
    /// The [`EnvironmentBuffers::generation`] they were built at.
    pub(super) bound_environment: Option<u64>,
}

impl Passes {
    /// Builds every pass of `layout`, the view pass for `mode`; the
    /// pipelines go through `pipelines` (counted there, also when a later
    /// pass fails).
    pub(super) fn new(
        pipelines: &PipelineFactory<'_>,
        (layout, mode): (GbufferLayout, crate::scene::ViewMode),
        targets: &RenderTargets,
        frame: &FrameResources,
        environment: Option<&EnvironmentBuffers>,
    ) -> Result<Self> {
        let device = pipelines.device();
        let geometry = GeometryPass::new(pipelines, &layout, frame)?;
        let ubershader = UbershaderPass::new(pipelines, &layout)?;
        let mut view = ViewPass::new(pipelines, &layout, mode)?;
        let wireframe = WireframePass::new(pipelines, &layout, frame)?;
        let light_culling = LightCullingPass::new(pipelines, &layout)?;
        let ibl = if layout.environment.reference() {
            Some(IblReferencePass::new(pipelines, &layout)?)
        } else {
            None
        };
        view.resize(device, targets, frame);
        let depth_copy = if layout.position_from_depth() {
            Some(DepthCopyPass::new(pipelines, &layout)?)
        } else {
            None
        };
        let mut passes = Passes {
            layout,
            geometry,
            ubershader,
            view,
            wireframe,
            light_culling,
            ibl,
            forward: None,
            depth_copy,
            bound_generation: frame.generation(),
            bound_environment: None,
        };
        passes.bind_lighting(device, targets, frame, environment);
        Ok(passes)
    }

    /// Rebuilds the bind groups that hold the frame's light buffer, shading
    /// constants and tile lists (ubershader, light culling): after new
    /// targets, or when `frame` replaced a buffer (a new generation).
    pub(super) fn bind_lighting(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
        environment: Option<&EnvironmentBuffers>,
    ) {
        self.ubershader.bind(device, targets, frame, environment);
        self.light_culling.bind(device, targets, frame);
        if let (Some(ibl), Some(environment)) = (&mut self.ibl, environment) {
            ibl.bind(device, targets, frame, environment);
        }
        self.bound_generation = frame.generation();
        self.bound_environment = environment.map(EnvironmentBuffers::generation);
    }

    /// Binds every pass that reads the targets to `targets` (after a
    /// resize, or when kept passes are put back in use).
    pub(super) fn bind_targets(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
        environment: Option<&EnvironmentBuffers>,
    ) {
        self.bind_lighting(device, targets, frame, environment);
        self.view.resize(device, targets, frame);
    }
}
