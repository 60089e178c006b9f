//! The geometry pass: rasterizes every object into g-buffer textures 1–4
//! and depth (DESIGN.md §3.2), resolving each material's textures on the
//! way (`shaders/geometry.wgsl`). Reads: vertex streams, the material
//! table, the frame and object uniforms. Writes: diffuse, position,
//! material 1, material 2, depth.

use crate::error::Result;
use crate::gbuffer::{DEPTH_CLEAR, GbufferLayout, GbufferSlot};
use crate::gpu_scene::{GpuMaterials, GpuMesh};
use crate::passes::frame_resources::{FrameResources, TransformBindings};
use crate::passes::surface_pipelines::SurfacePipelines;
use crate::passes::{begin_render_pass, cleared_colour, create_shader, depth_attachment};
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
/// indices: the first bind groups of every [`SurfacePipelines`].
pub(crate) fn surface_groups(frame: &FrameResources) -> [Option<&wgpu::BindGroupLayout>; 3] {
    let mut groups = [None; 3];
    groups[slots::GEOMETRY_GROUP_FRAME as usize] = Some(&frame.transforms.frame_layout);
    groups[slots::GEOMETRY_GROUP_OBJECT as usize] = Some(&frame.transforms.object_layout);
    groups[slots::GEOMETRY_GROUP_MATERIAL as usize] = Some(&frame.material_layout);
    groups
}

/// Binds the frame uniforms and draws every object with its transform and
/// material, each with the pipeline of its material's texture set: the mesh
/// draw of the geometry pass and the forward pass (the same streams, bind
/// groups and order, so both cover the same fragments). Objects whose mesh
/// or material is missing, or whose mesh is empty, are skipped; so are those
/// whose texture set has no pipeline (none, after
/// [`SurfacePipelines::prepare`] on `materials`).
pub(crate) fn draw_surfaces(
    pass: &mut wgpu::RenderPass<'_>,
    pipelines: &SurfacePipelines,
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
    let mut bound_texture_set = None;
    for (index, object) in objects.iter().enumerate() {
        let (Some(mesh), Some(material), Some(uniform)) = (
            meshes.get(object.mesh),
            materials.bind_groups.get(object.material),
            materials.uniforms.get(object.material),
        ) else {
            continue;
        };
        if mesh.index_count == 0 {
            continue;
        }
        let texture_set = uniform.texture_flags;
        if bound_texture_set != Some(texture_set) {
            let Some(pipeline) = pipelines.get(texture_set) else {
                continue;
            };
            pass.set_pipeline(pipeline);
            bound_texture_set = Some(texture_set);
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
    pipelines: SurfacePipelines,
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
        let pipelines = SurfacePipelines::new(
            pipelines,
            ("geometry", layout),
            shader,
            &surface_groups(frame),
            ("fs_main", gbuffer_colour_targets(layout)),
        )?;
        Ok(GeometryPass { pipelines })
    }

    /// Builds the pipelines of `materials`' texture sets not built yet.
    pub fn prepare(
        &mut self,
        pipelines: &PipelineFactory<'_>,
        materials: &GpuMaterials,
    ) -> Result<()> {
        self.pipelines.prepare(pipelines, materials)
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
        draw_surfaces(
            &mut pass,
            &self.pipelines,
            &frame.transforms,
            objects,
            meshes,
            materials,
        );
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
