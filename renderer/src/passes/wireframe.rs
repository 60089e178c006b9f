//! The wireframe overlay: draws every mesh's unique edges as a line list
//! over the output texture, depth-tested against the geometry pass's depth
//! (`shaders/wireframe.wgsl`). Line lists work on every backend, unlike
//! POLYGON_MODE_LINE.

use crate::error::Result;
use crate::gbuffer::{DEPTH_FORMAT, GbufferLayout, OUTPUT_FORMAT};
use crate::gpu_scene::GpuMesh;
use crate::passes::frame_resources::FrameResources;
use crate::passes::{
    begin_render_pass, checked, colour_attachment, create_shader, depth_attachment,
};
use crate::pipelines::PipelineFactory;
use crate::scene::SceneObject;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

pub struct WireframePass {
    pipeline: wgpu::RenderPipeline,
}

impl WireframePass {
    pub fn new(
        pipelines: &PipelineFactory<'_>,
        layout: &GbufferLayout,
        frame: &FrameResources,
    ) -> Result<Self> {
        let transforms = &frame.transforms;
        let device = pipelines.device();
        let shader = create_shader(device, Program::Wireframe, layout)?;
        let mut groups: [Option<&wgpu::BindGroupLayout>; 2] = [None; 2];
        groups[slots::GEOMETRY_GROUP_FRAME as usize] = Some(&transforms.frame_layout);
        groups[slots::GEOMETRY_GROUP_OBJECT as usize] = Some(&transforms.object_layout);
        let pipeline = checked(device, "wireframe pipeline", || {
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("wireframe"),
                bind_group_layouts: &groups,
                immediate_size: 0,
            });
            pipelines.render(&wgpu::RenderPipelineDescriptor {
                label: Some("wireframe"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: size_of::<[f32; 3]>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &[wgpu::VertexAttribute {
                            format: wgpu::VertexFormat::Float32x3,
                            offset: 0,
                            shader_location: slots::VERTEX_LOCATION_POSITION,
                        }],
                    })],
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
        objects: &[SceneObject],
        meshes: &[GpuMesh],
    ) {
        let mut pass = begin_render_pass(
            encoder,
            "wireframe",
            &[colour_attachment(&targets.output.1, wgpu::LoadOp::Load)],
            depth_attachment(&targets.depth.1, wgpu::LoadOp::Load),
        );
        let transforms = &frame.transforms;
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(
            slots::GEOMETRY_GROUP_FRAME,
            &transforms.frame_bind_group,
            &[],
        );
        for (index, object) in objects.iter().enumerate() {
            let Some(mesh) = meshes.get(object.mesh) else {
                continue;
            };
            if mesh.edge_index_count == 0 {
                continue;
            }
            pass.set_bind_group(
                slots::GEOMETRY_GROUP_OBJECT,
                &transforms.object_bind_group,
                &[transforms.object_offset(index)],
            );
            pass.set_vertex_buffer(0, mesh.positions.slice(..));
            pass.set_index_buffer(mesh.edges.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.edge_index_count, 0, 0..1);
        }
    }
}
