//! The geometry pass: rasterizes every object into g-buffer textures 1–4
//! and depth (DESIGN.md §3.2), resolving each material's textures on the
//! way (`shaders/geometry.wgsl`). Reads: vertex streams, the material
//! table, the frame and object uniforms. Writes: diffuse, position,
//! material 1, material 2, depth.

use crate::error::Result;
use crate::gbuffer::{DEPTH_CLEAR, DEPTH_COMPARE, DEPTH_FORMAT, GbufferLayout, GbufferSlot};
use crate::gpu_scene::{GpuMaterials, GpuMesh};
use crate::passes::{checked, constants_entry, create_shader, uniform_entry};
use crate::pipelines::PipelineFactory;
use crate::scene::SceneObject;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;
use crate::uniforms::{FrameUniform, ObjectUniform, align_up};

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

/// The frame and per-object uniforms, shared with the wireframe pass.
pub struct TransformBindings {
    pub frame_layout: wgpu::BindGroupLayout,
    pub object_layout: wgpu::BindGroupLayout,
    pub frame_buffer: wgpu::Buffer,
    pub frame_bind_group: wgpu::BindGroup,
    pub object_buffer: wgpu::Buffer,
    pub object_bind_group: wgpu::BindGroup,
    /// Byte stride between object entries (dynamic offsets).
    pub object_stride: u64,
    pub object_capacity: usize,
}

impl TransformBindings {
    fn new(device: &wgpu::Device) -> Self {
        let vertex = wgpu::ShaderStages::VERTEX;
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[uniform_entry(slots::FRAME_BINDING_UNIFORM, vertex, false)],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[uniform_entry(
                slots::OBJECT_BINDING_UNIFORM,
                vertex | wgpu::ShaderStages::FRAGMENT,
                true,
            )],
        });
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: slots::FRAME_BINDING_UNIFORM,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        let object_stride = align_up(
            std::mem::size_of::<ObjectUniform>() as u64,
            u64::from(device.limits().min_uniform_buffer_offset_alignment),
        );
        let (object_buffer, object_bind_group) =
            Self::object_storage(device, &object_layout, object_stride, 1);
        TransformBindings {
            frame_layout,
            object_layout,
            frame_buffer,
            frame_bind_group,
            object_buffer,
            object_bind_group,
            object_stride,
            object_capacity: 1,
        }
    }

    fn object_storage(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        stride: u64,
        capacity: usize,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("object uniforms"),
            size: stride * capacity.max(1) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: slots::OBJECT_BINDING_UNIFORM,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<ObjectUniform>() as u64),
                }),
            }],
        });
        (buffer, bind_group)
    }

    /// Writes this frame's projection and per-object transforms.
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &FrameUniform,
        objects: &[ObjectUniform],
    ) {
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(frame));
        if objects.len() > self.object_capacity {
            let capacity = objects.len().next_power_of_two();
            (self.object_buffer, self.object_bind_group) =
                Self::object_storage(device, &self.object_layout, self.object_stride, capacity);
            self.object_capacity = capacity;
        }
        let mut bytes = vec![0u8; self.object_stride as usize * objects.len()];
        for (i, object) in objects.iter().enumerate() {
            let start = i * self.object_stride as usize;
            bytes[start..start + std::mem::size_of::<ObjectUniform>()]
                .copy_from_slice(bytemuck::bytes_of(object));
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.object_buffer, 0, &bytes);
        }
    }

    /// Dynamic offset of object `index`.
    pub fn object_offset(&self, index: usize) -> u32 {
        (index as u64 * self.object_stride) as u32
    }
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

/// Draws every object with its transform and material: the mesh draw of
/// the geometry pass and the forward pass (the same streams, bind groups and
/// order, so both cover the same fragments). Objects whose mesh or material
/// is missing, or whose mesh is empty, are skipped.
pub(crate) fn draw_surfaces(
    pass: &mut wgpu::RenderPass<'_>,
    transforms: &TransformBindings,
    objects: &[SceneObject],
    meshes: &[GpuMesh],
    materials: &GpuMaterials,
) {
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
    pub material_layout: wgpu::BindGroupLayout,
    pub transforms: TransformBindings,
}

impl GeometryPass {
    pub fn new(pipelines: &PipelineFactory<'_>, layout: &GbufferLayout) -> Result<Self> {
        let device = pipelines.device();
        let shader = create_shader(device, Program::Geometry, layout)?;
        let transforms = TransformBindings::new(device);
        let texture = |binding: u32| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let material_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                constants_entry(
                    slots::MATERIAL_BINDING_UNIFORM,
                    wgpu::ShaderStages::FRAGMENT,
                ),
                texture(slots::MATERIAL_BINDING_DIFFUSE),
                texture(slots::MATERIAL_BINDING_SPECULAR),
                texture(slots::MATERIAL_BINDING_SCALAR0),
                texture(slots::MATERIAL_BINDING_SCALAR1),
                wgpu::BindGroupLayoutEntry {
                    binding: slots::MATERIAL_BINDING_SAMPLER,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let mut groups: [Option<&wgpu::BindGroupLayout>; 3] = [None; 3];
        groups[slots::GEOMETRY_GROUP_FRAME as usize] = Some(&transforms.frame_layout);
        groups[slots::GEOMETRY_GROUP_OBJECT as usize] = Some(&transforms.object_layout);
        groups[slots::GEOMETRY_GROUP_MATERIAL as usize] = Some(&material_layout);
        let targets: Vec<Option<wgpu::ColorTargetState>> = GbufferSlot::ALL
            .into_iter()
            .filter(|s| s.geometry_location().is_some())
            .map(|s| {
                // A slot the layout does not allocate gets no target: the
                // shader's output there is discarded.
                layout.allocates(s).then_some(wgpu::ColorTargetState {
                    format: layout.format(s),
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })
            })
            .collect();
        let pipeline = surface_pipeline(
            pipelines, layout, "geometry", &shader, &groups, "fs_main", &targets,
        )?;
        Ok(GeometryPass {
            pipeline,
            material_layout,
            transforms,
        })
    }

    /// Clears the g-buffer (material id 0 = background) and draws every object.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        objects: &[SceneObject],
        meshes: &[GpuMesh],
        materials: &GpuMaterials,
    ) {
        // Clearing to zero writes material id 0: the background.
        const _: () = assert!(crate::scene::BACKGROUND_ID == 0);
        let clear = wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
            store: wgpu::StoreOp::Store,
        };
        let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = GbufferSlot::ALL
            .into_iter()
            .filter(|s| s.geometry_location().is_some())
            .map(|s| {
                targets
                    .layout
                    .allocates(s)
                    .then_some(wgpu::RenderPassColorAttachment {
                        view: targets.view(s),
                        depth_slice: None,
                        resolve_target: None,
                        ops: clear,
                    })
            })
            .collect();
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("geometry"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth.1,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(DEPTH_CLEAR),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(
            slots::GEOMETRY_GROUP_FRAME,
            &self.transforms.frame_bind_group,
            &[],
        );
        draw_surfaces(&mut pass, &self.transforms, objects, meshes, materials);
    }

    /// Clears the silhouette texture (unused in the classic layout) to black.
    pub fn clear_silhouette(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let _pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("silhouette clear"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: targets.view(GbufferSlot::Silhouette),
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
    }
}
