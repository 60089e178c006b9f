//! The pass set ([`Passes`]): every pass built for one g-buffer layout,
//! and the lighting bind groups kept up to date with the generations of
//! what they hold ([`Passes::follow`]).

use crate::error::Result;
use crate::gbuffer::GbufferLayout;
use crate::passes::PassBuild;
use crate::passes::depth_copy::DepthCopyPass;
use crate::passes::environment_buffers::EnvironmentBuffers;
use crate::passes::forward::ForwardPass;
use crate::passes::frame_resources::FrameResources;
use crate::passes::geometry::GeometryPass;
use crate::passes::ibl_reference::IblReferencePass;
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
    /// The generations the lighting bind groups were built at.
    bound: Generations,
}

/// The generations ([`crate::generation`]) of what the lighting bind
/// groups (ubershader, light culling, reference path) hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Generations {
    targets: u64,
    frame: u64,
    environment: Option<u64>,
}

impl Generations {
    fn of(targets: &RenderTargets, frame: &FrameResources) -> Self {
        Generations {
            targets: targets.generation,
            frame: frame.generation(),
            environment: frame
                .environment
                .as_ref()
                .map(EnvironmentBuffers::generation),
        }
    }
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
    ) -> Result<Self> {
        let device = pipelines.device();
        let build = PassBuild {
            pipelines,
            layout: &layout,
        };
        let geometry = GeometryPass::new(build, frame)?;
        let ubershader = UbershaderPass::new(build)?;
        let view = ViewPass::new(build, mode)?;
        let wireframe = WireframePass::new(build, frame)?;
        let light_culling = LightCullingPass::new(build)?;
        let ibl = if layout.environment.reference() {
            Some(IblReferencePass::new(build)?)
        } else {
            None
        };
        let depth_copy = if layout.position_from_depth() {
            Some(DepthCopyPass::new(build)?)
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
            bound: Generations::of(targets, frame),
        };
        passes.bind_lighting(device, targets, frame);
        Ok(passes)
    }

    /// Brings the bind groups that hold the targets, the frame's light
    /// buffer, shading constants and tile lists and the environment's
    /// buffers (ubershader, light culling, reference path) up to date:
    /// rebuilt when any of their generations moved on (new targets, a
    /// replaced frame buffer, a new or rebuilt environment), else nothing.
    /// Called before every pass of them is encoded.
    pub(super) fn follow(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
    ) {
        if self.bound != Generations::of(targets, frame) {
            self.bind_lighting(device, targets, frame);
        }
    }

    fn bind_lighting(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
    ) {
        self.ubershader
            .bind(device, targets, frame, frame.environment.as_ref());
        self.view.bind(device, targets, frame);
        self.light_culling.bind(device, targets, frame);
        if let (Some(ibl), Some(environment)) = (&mut self.ibl, &frame.environment) {
            ibl.bind(device, targets, frame, environment);
        }
        self.bound = Generations::of(targets, frame);
    }
}
