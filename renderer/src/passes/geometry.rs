//! The geometry pass: rasterizes every object into g-buffer textures 1–4
//! and depth (DESIGN.md §3.2), resolving each material's textures on the
//! way (`shaders/geometry.wgsl`). Reads: vertex streams, the material
//! table, the frame and object uniforms. Writes: diffuse, position,
//! material 1, material 2, depth.

use crate::error::Result;
use crate::gbuffer::{DEPTH_CLEAR, DEPTH_COMPARE, DEPTH_FORMAT, GbufferLayout, GbufferSlot};
use crate::gpu_scene::{GpuMaterials, GpuMesh};
use crate::passes::frame_resources::{FrameResources, TransformBindings};
use crate::passes::{begin_render_pass, checked, cleared_colour, create_shader, depth_attachment};
use crate::pipelines::PipelineFactory;
use crate::scene::SceneObject;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

/// Vertex buffer slots, in the order of [`vertex_layouts`].
pub(crate) const STREAM_POSITION: u32 = 0;
pub(crate) const STREAM_NORMAL: u32 = 1;
pub(crate) const STREAM_UV: u32 = 2;
pub(crate) const STREAM_TANGENT: u32 = 3;

/// The vertex stream layouts, one buffer per attribute, in stream-slot
/// order; the tangent stream only where `layout` has tangents.
pub(crate) fn vertex_layouts(
    layout: &GbufferLayout,
) -> Vec<Option<wgpu::VertexBufferLayout<'static>>> {
    const POSITION: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x3,
        offset: 0,
        shader_location: slots::VERTEX_LOCATION_POSITION,
    }];
    const NORMAL: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x3,
        offset: 0,
        shader_location: slots::VERTEX_LOCATION_NORMAL,
    }];
    const UV: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x2,
        offset: 0,
        shader_location: slots::VERTEX_LOCATION_UV,
    }];
    const TANGENT: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x4,
        offset: 0,
        shader_location: slots::VERTEX_LOCATION_TANGENT,
    }];
    let stream = |stride: u64, attributes: &'static [wgpu::VertexAttribute]| {
        Some(wgpu::VertexBufferLayout {
            array_stride: stride,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes,
        })
    };
    let mut streams = vec![
        stream(size_of::<[f32; 3]>() as u64, &POSITION),
        stream(size_of::<[f32; 3]>() as u64, &NORMAL),
        stream(size_of::<[f32; 2]>() as u64, &UV),
    ];
    if layout.has_tangents() {
        streams.push(stream(size_of::<[f32; 4]>() as u64, &TANGENT));
    }
    streams
}

/// A pipeline that rasterizes meshes as the geometry pass does — the
/// `surface.wgsl` vertex stage over [`vertex_layouts`], two-sided, depth
/// `Less` and written — with its own fragment entry point and targets. The
/// forward pass uses it too, so both passes cover exactly the same fragments.
pub(crate) fn surface_pipeline(
    pipelines: &PipelineFactory<'_>,
    layout: &GbufferLayout,
    label: &str,
    shader: &wgpu::ShaderModule,
    groups: &[Option<&wgpu::BindGroupLayout>],
    fragment_entry: &str,
    targets: &[Option<wgpu::ColorTargetState>],
) -> Result<wgpu::RenderPipeline> {
    let device = pipelines.device();
    checked(device, &format!("{label} pipeline"), || {
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: groups,
            immediate_size: 0,
        });
        pipelines.render(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &vertex_layouts(layout),
            },
            // Two-sided: back faces are shaded with the flipped normal.
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(DEPTH_COMPARE),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: shader,
                entry_point: Some(fragment_entry),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    })
}

/// The colour targets of the g-buffer slots the geometry pass writes (at
/// their `geometry_location`s; a slot the layout does not allocate gets no
/// target, and the shader's output there is discarded). The floor's write
/// pass (`passes/floor.rs`) writes the same ones.
pub(crate) fn gbuffer_colour_targets(
    layout: &GbufferLayout,
) -> Vec<Option<wgpu::ColorTargetState>> {
    GbufferSlot::ALL
        .into_iter()
        .filter(|s| s.geometry_location().is_some())
        .map(|s| {
            layout.allocates(s).then_some(wgpu::ColorTargetState {
                format: layout.format(s),
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        })
        .collect()
}

/// The attachments of [`gbuffer_colour_targets`] in `targets`, cleared to
/// zero (material id 0: the background).
pub(crate) fn gbuffer_colour_attachments(
    targets: &RenderTargets,
) -> Vec<Option<wgpu::RenderPassColorAttachment<'_>>> {
    GbufferSlot::ALL
        .into_iter()
        .filter(|s| s.geometry_location().is_some())
        .map(|s| {
            if targets.layout.allocates(s) {
                cleared_colour(targets.view(s), wgpu::Color::TRANSPARENT)
            } else {
                None
            }
        })
        .collect()
}

/// The frame, object and material layouts at their `GEOMETRY_GROUP_*`
/// indices: the first bind groups of every [`surface_pipeline`].
pub(crate) fn surface_groups(frame: &FrameResources) -> [Option<&wgpu::BindGroupLayout>; 3] {
    let mut groups = [None; 3];
    groups[slots::GEOMETRY_GROUP_FRAME as usize] = Some(&frame.transforms.frame_layout);
    groups[slots::GEOMETRY_GROUP_OBJECT as usize] = Some(&frame.transforms.object_layout);
    groups[slots::GEOMETRY_GROUP_MATERIAL as usize] = Some(&frame.material_layout);
    groups
}

/// Binds the frame uniforms and draws every object with its transform and
/// material: the mesh draw of the geometry pass and the forward pass (the
/// same streams, bind groups and order, so both cover the same fragments). Objects whose mesh or material
/// is missing, or whose mesh is empty, are skipped.
pub(crate) fn draw_surfaces(
    pass: &mut wgpu::RenderPass<'_>,
    transforms: &TransformBindings,
    objects: &[SceneObject],
    meshes: &[GpuMesh],
    materials: &GpuMaterials,
) {
    pass.set_bind_group(
        slots::GEOMETRY_GROUP_FRAME,
        &transforms.frame_bind_group,
        &[],
    );
    for (index, object) in objects.iter().enumerate() {
        let (Some(mesh), Some(material)) = (
            meshes.get(object.mesh),
            materials.bind_groups.get(object.material),
        ) else {
            continue;
        };
        if mesh.index_count == 0 {
            continue;
        }
        pass.set_bind_group(
            slots::GEOMETRY_GROUP_OBJECT,
            &transforms.object_bind_group,
            &[transforms.object_offset(index)],
        );
        pass.set_bind_group(slots::GEOMETRY_GROUP_MATERIAL, material, &[]);
        pass.set_vertex_buffer(STREAM_POSITION, mesh.positions.slice(..));
        pass.set_vertex_buffer(STREAM_NORMAL, mesh.normals.slice(..));
        pass.set_vertex_buffer(STREAM_UV, mesh.uvs.slice(..));
        // Present exactly when the layout has tangents (Renderer::ensure_layout).
        if let Some(tangents) = &mesh.tangents {
            pass.set_vertex_buffer(STREAM_TANGENT, tangents.slice(..));
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
    }
}

/// The geometry pass.
pub struct GeometryPass {
    pipeline: wgpu::RenderPipeline,
}

impl GeometryPass {
    /// Builds the pipeline on `frame`'s transform and material layouts.
    pub fn new(
        pipelines: &PipelineFactory<'_>,
        layout: &GbufferLayout,
        frame: &FrameResources,
    ) -> Result<Self> {
        let device = pipelines.device();
        let shader = create_shader(device, Program::Geometry, layout)?;
        let groups = surface_groups(frame);
        let targets = gbuffer_colour_targets(layout);
        let pipeline = surface_pipeline(
            pipelines, layout, "geometry", &shader, &groups, "fs_main", &targets,
        )?;
        Ok(GeometryPass { pipeline })
    }

    /// Clears the g-buffer (material id 0 = background) and draws every object.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        frame: &FrameResources,
        objects: &[SceneObject],
        meshes: &[GpuMesh],
        materials: &GpuMaterials,
    ) {
        // Clearing to zero writes material id 0: the background.
        const _: () = assert!(crate::scene::BACKGROUND_ID == 0);
        let mut pass = begin_render_pass(
            encoder,
            "geometry",
            &gbuffer_colour_attachments(targets),
            depth_attachment(&targets.depth.1, wgpu::LoadOp::Clear(DEPTH_CLEAR)),
        );
        pass.set_pipeline(&self.pipeline);
        draw_surfaces(&mut pass, &frame.transforms, objects, meshes, materials);
    }

    /// Clears the silhouette texture (unused in the classic layout) to black.
    pub fn clear_silhouette(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let _pass = begin_render_pass(
            encoder,
            "silhouette clear",
            &[cleared_colour(
                targets.view(GbufferSlot::Silhouette),
                wgpu::Color::BLACK,
            )],
            None,
        );
    }
}
