//! The wireframe overlay: draws every mesh's unique edges as a line list
//! (the edge draws of `crate::draw_batches`, batched like the surfaces)
//! over the output texture, depth-tested against the geometry pass's depth
//! (`shaders/wireframe.wgsl`). Line lists work on every backend, unlike
//! POLYGON_MODE_LINE.

use crate::error::Result;
use crate::gbuffer::{DEPTH_FORMAT, OUTPUT_FORMAT};
use crate::gpu_scene::GpuGeometry;
use crate::passes::PassBuild;
use crate::passes::frame_resources::FrameResources;
use crate::passes::{begin_render_pass, checked, colour_attachment, depth_attachment};
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;
use crate::vertex_streams::vertex_layouts;

pub struct WireframePass {
    pipeline: wgpu::RenderPipeline,
}

impl WireframePass {
    pub fn new(build: PassBuild<'_>, frame: &FrameResources) -> Result<Self> {
        let transforms = &frame.transforms;
        let (device, shader) = build.program(Program::Wireframe)?;
        let mut groups: [Option<&wgpu::BindGroupLayout>; 2] = [None; 2];
        groups[slots::GEOMETRY_GROUP_FRAME as usize] = Some(&transforms.frame_layout);
        groups[slots::GEOMETRY_GROUP_OBJECT as usize] = Some(&transforms.object_layout);
        let pipeline = checked(device, "wireframe pipeline", || {
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("wireframe"),
                bind_group_layouts: &groups,
                immediate_size: 0,
            });
            build.pipelines.render(&wgpu::RenderPipelineDescriptor {
                label: Some("wireframe"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &vertex_layouts(build.layout, false),
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::LineList,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(false),
                    // Reversed-Z: the pulled edge passes where it is not farther.
                    depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: OUTPUT_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })?;
        Ok(WireframePass { pipeline })
    }

    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        frame: &FrameResources,
        geometry: &GpuGeometry,
    ) {
        let mut pass = begin_render_pass(
            encoder,
            "wireframe",
            &[colour_attachment(&targets.output.1, wgpu::LoadOp::Load)],
            depth_attachment(&targets.depth.1, wgpu::LoadOp::Load),
        );
        let transforms = &frame.transforms;
        pass.set_pipeline(&self.pipeline);
        transforms.bind_to(&mut pass);
        geometry.bind_streams(&mut pass, false);
        for draw in &geometry.plan.edges {
            geometry.draw(&mut pass, draw);
        }
    }
}
