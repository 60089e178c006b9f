//! A scene's GPU resources: every mesh merged into one set of vertex streams
//! with the index segments of its batched draws ([`GpuGeometry`], planned
//! by [`crate::draw_batches`]), textures with mipmaps, and the material
//! table (one buffer, one aligned entry per material). Editing a material
//! rewrites its entry; it never rebuilds a pipeline or re-uploads a mesh.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use crate::draw_batches::{DrawPlan, IndexedDraw, triangle_edges};
use crate::error::{RendererError, Result};
use crate::loading::mip_levels_below;
use crate::material_models::Place;
use crate::scene::{Material, MeshData, Scene, SceneObject, TextureId, TextureImage};
use crate::shaders::{TANGENT_FLAGGED_W, slots};
use crate::textures::{TextureSpec, texture_2d, write_mips};
use crate::uniforms::{MaterialUniform, align_up};

/// Every mesh of a scene on the GPU, merged into one set of vertex streams
/// (the arena of [`DrawPlan`]), with the index segments and instance table
/// of the plan's draws. Each vertex attribute is its own stream.
pub struct GpuGeometry {
    pub positions: wgpu::Buffer,
    pub normals: wgpu::Buffer,
    pub uvs: wgpu::Buffer,
    /// Per vertex: the object of a merged mesh, else 0 (see [`DrawPlan`]).
    pub objects: wgpu::Buffer,
    /// Per instance: an object index (entry 0 is 0, for merged draws).
    pub instances: wgpu::Buffer,
    /// Every index segment of the plan (surfaces and edges).
    pub indices: wgpu::Buffer,
    /// The tangent stream, allocated only while the layout needs tangents
    /// (a scene with anisotropic Ward): see [`GpuGeometry::ensure_tangents`].
    pub tangents: Option<wgpu::Buffer>,
    /// The tangent stream's data in arena order, kept on the CPU so that
    /// the stream can be created when a material switches to anisotropic Ward.
    pub tangent_data: Vec<[f32; 4]>,
    /// The draws and each mesh's place in the arena.
    pub plan: DrawPlan,
}

fn stream<T: bytemuck::Pod>(
    device: &wgpu::Device,
    label: &str,
    data: &[T],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    // A zero-sized vertex buffer is invalid; pad empty streams with one element.
    let bytes: &[u8] = bytemuck::cast_slice(data);
    let padded = [0u8; 16];
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: if bytes.is_empty() { &padded } else { bytes },
        usage,
    })
}

/// Checks that a mesh's indices are within its vertices.
fn check_mesh_indices(mesh: &MeshData) -> Result<()> {
    if let Some(bad) = mesh
        .indices
        .iter()
        .find(|i| **i as usize >= mesh.vertex_count())
    {
        return Err(RendererError::InvalidParameter(format!(
            "mesh {:?} has index {bad} but only {} vertices",
            mesh.name,
            mesh.vertex_count()
        )));
    }
    Ok(())
}

/// Checks that the merged streams fit the device: each within
/// `max_buffer_size`, and vertices addressable as u32.
fn check_geometry_fits(device: &wgpu::Device, meshes: &[MeshData], plan: &DrawPlan) -> Result<()> {
    let limit = device.limits().max_buffer_size;
    let vertices: u64 = meshes.iter().map(|m| m.vertex_count() as u64).sum();
    let largest = (vertices * size_of::<[f32; 4]>() as u64).max(plan.index_bytes.len() as u64);
    if largest > limit || vertices > u64::from(u32::MAX) {
        return Err(RendererError::InvalidParameter(format!(
            "the scene's meshes ({vertices} vertices, {} bytes of indices) exceed the GPU's buffer size limit of {limit} bytes",
            plan.index_bytes.len()
        )));
    }
    Ok(())
}

impl GpuGeometry {
    /// Plans the draws of `objects` over `meshes` and uploads the merged
    /// streams; the tangent stream only when `with_tangents`.
    pub fn new(
        device: &wgpu::Device,
        meshes: &[MeshData],
        objects: &[SceneObject],
        with_tangents: bool,
    ) -> Result<Self> {
        for mesh in meshes {
            check_mesh_indices(mesh)?;
        }
        let edges: Vec<Vec<u32>> = meshes.iter().map(|m| triangle_edges(&m.indices)).collect();
        let plan = DrawPlan::new(meshes, &edges, objects);
        drop(edges);
        check_geometry_fits(device, meshes, &plan)?;
        let count = plan.vertex_count as usize;
        let (mut positions, mut normals, mut uvs, mut tangents) = (
            Vec::<[f32; 3]>::with_capacity(count),
            Vec::<[f32; 3]>::with_capacity(count),
            Vec::<[f32; 2]>::with_capacity(count),
            Vec::<[f32; 4]>::with_capacity(count),
        );
        for &index in &plan.arena_order {
            let mesh = &meshes[index];
            let n = mesh.vertex_count();
            positions.extend(mesh.positions.iter().map(|p| p.to_array()));
            // Streams a mesh lacks are filled so every stream has one entry per vertex.
            if mesh.normals.len() == n {
                normals.extend(mesh.normals.iter().map(|v| v.to_array()));
            } else {
                normals.extend(std::iter::repeat_n([0.0, 1.0, 0.0], n));
            }
            if mesh.uvs.len() == n {
                uvs.extend(mesh.uvs.iter().map(|u| u.to_array()));
            } else {
                uvs.extend(std::iter::repeat_n([0.0; 2], n));
            }
            if mesh.tangents.len() == n {
                tangents.extend(tangent_stream(&mesh.tangents, &mesh.tangent_flags));
            } else {
                tangents.extend(std::iter::repeat_n([0.0; 4], n));
            }
        }
        let vertex = wgpu::BufferUsages::VERTEX;
        Ok(GpuGeometry {
            positions: stream(device, "positions", &positions, vertex),
            normals: stream(device, "normals", &normals, vertex),
            uvs: stream(device, "uvs", &uvs, vertex),
            objects: stream(device, "object of vertex", &plan.object_of_vertex, vertex),
            instances: stream(device, "instances", &plan.instances, vertex),
            indices: stream(
                device,
                "indices",
                &plan.index_bytes,
                wgpu::BufferUsages::INDEX,
            ),
            tangents: with_tangents.then(|| tangent_buffer(device, &tangents)),
            tangent_data: tangents,
            plan,
        })
    }

    /// Creates or drops the tangent stream to match `with_tangents`;
    /// returns the bytes uploaded.
    pub fn ensure_tangents(&mut self, device: &wgpu::Device, with_tangents: bool) -> u64 {
        match (&self.tangents, with_tangents) {
            (None, true) => {
                self.tangents = Some(tangent_buffer(device, &self.tangent_data));
                std::mem::size_of_val(self.tangent_data.as_slice()) as u64
            }
            (Some(_), false) => {
                self.tangents = None;
                0
            }
            _ => 0,
        }
    }

    /// Binds the vertex streams every draw of the plan reads (all but the
    /// instance stream, which [`GpuGeometry::draw`] binds per draw).
    pub fn bind_streams(&self, pass: &mut wgpu::RenderPass<'_>, with_attributes: bool) {
        use crate::vertex_streams::{
            STREAM_NORMAL, STREAM_OBJECT, STREAM_POSITION, STREAM_TANGENT, STREAM_UV,
        };
        pass.set_vertex_buffer(STREAM_POSITION, self.positions.slice(..));
        pass.set_vertex_buffer(STREAM_OBJECT, self.objects.slice(..));
        if with_attributes {
            pass.set_vertex_buffer(STREAM_NORMAL, self.normals.slice(..));
            pass.set_vertex_buffer(STREAM_UV, self.uvs.slice(..));
            // Present exactly when the layout has tangents (Renderer::ensure_layout).
            if let Some(tangents) = &self.tangents {
                pass.set_vertex_buffer(STREAM_TANGENT, tangents.slice(..));
            }
        }
    }

    /// Encodes one draw of the plan (its index segment and instances).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, draw: &IndexedDraw) {
        use crate::vertex_streams::STREAM_INSTANCE;
        let instance_offset = u64::from(draw.first_instance) * size_of::<u32>() as u64;
        pass.set_vertex_buffer(STREAM_INSTANCE, self.instances.slice(instance_offset..));
        pass.set_index_buffer(
            self.indices
                .slice(draw.byte_offset..draw.byte_offset + draw.byte_len()),
            draw.format,
        );
        pass.draw_indexed(
            0..draw.index_count,
            draw.base_vertex as i32,
            0..draw.instance_count,
        );
    }
}

/// A tangent stream buffer (rewritable: the editor can switch a mesh's
/// tangent method).
fn tangent_buffer(device: &wgpu::Device, tangents: &[[f32; 4]]) -> wgpu::Buffer {
    stream(
        device,
        "tangents",
        tangents,
        wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
    )
}

/// Bytes [`upload_texture`] writes for `image`: RGBA8 over its mip chain.
fn mip_chain_bytes(image: &TextureImage) -> u64 {
    let (mut w, mut h, mut total) = (
        u64::from(image.width.max(1)),
        u64::from(image.height.max(1)),
        0,
    );
    loop {
        total += 4 * w * h;
        if w == 1 && h == 1 {
            return total;
        }
        w = (w / 2).max(1);
        h = (h / 2).max(1);
    }
}

/// Uploads a texture with its full mip chain, as sRGB or linear.
pub fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    image: &TextureImage,
    srgb: bool,
) -> wgpu::TextureView {
    let below = mip_levels_below(image, srgb);
    let format = if srgb {
        wgpu::TextureFormat::Rgba8UnormSrgb
    } else {
        wgpu::TextureFormat::Rgba8Unorm
    };
    let spec = TextureSpec {
        format,
        size: (image.width, image.height),
        mips: below.len() as u32 + 1,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
    };
    let texture = texture_2d(device, &image.source.to_string(), spec);
    // Level 0 is the image itself, uploaded without a copy.
    let levels = std::iter::once((image.width, image.height, image.rgba8.as_slice())).chain(
        below
            .iter()
            .map(|m| (m.width, m.height, m.rgba8.as_slice())),
    );
    write_mips(queue, &texture, 4, levels);
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}

/// The material table and each material's bind group.
pub struct GpuMaterials {
    pub buffer: wgpu::Buffer,
    /// Byte stride between entries (the device's storage offset alignment).
    pub stride: u64,
    pub bind_groups: Vec<wgpu::BindGroup>,
    /// What each entry holds now, to skip redundant writes.
    pub uniforms: Vec<MaterialUniform>,
    /// The texture ids each bind group was built with.
    bound_textures: Vec<[Option<TextureId>; 4]>,
    /// Uploaded textures by (texture id, sRGB).
    texture_views: HashMap<(TextureId, bool), wgpu::TextureView>,
    /// 1×1 white, bound to empty slots.
    white: wgpu::TextureView,
    sampler: wgpu::Sampler,
    /// Bytes written to the GPU since creation by material updates and the
    /// texture uploads they caused (edits are measured against it).
    pub uploaded_bytes: u64,
}

/// The texture of each of a material's four bound slots (diffuse, specular,
/// scalar 0, scalar 1) and whether it is sampled as sRGB.
fn slot_textures(material: &Material) -> [Option<TextureId>; 4] {
    [
        Place::Diffuse,
        Place::Specular,
        Place::Scalar0,
        Place::Scalar1,
    ]
    .map(|place| {
        material
            .model
            .param_at(place)
            .and_then(|p| material.texture(p))
    })
}

const SLOT_IS_SRGB: [bool; 4] = [true, true, false, false];
const SLOT_BINDINGS: [u32; 4] = [
    slots::MATERIAL_BINDING_DIFFUSE,
    slots::MATERIAL_BINDING_SPECULAR,
    slots::MATERIAL_BINDING_SCALAR0,
    slots::MATERIAL_BINDING_SCALAR1,
];

impl GpuMaterials {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        scene: &Scene,
    ) -> Result<Self> {
        // Bound as read-only storage (`passes::CONTROL_FLOW_CONSTANTS_USAGE`).
        let stride = align_up(
            std::mem::size_of::<MaterialUniform>() as u64,
            u64::from(device.limits().min_storage_buffer_offset_alignment),
        );
        let count = scene.materials.len().max(1) as u64;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("material table"),
            size: stride * count,
            usage: crate::passes::CONTROL_FLOW_CONSTANTS_USAGE,
            mapped_at_creation: false,
        });
        let white_image = TextureImage {
            source: crate::scene::TextureSource::Builtin("white".into()),
            width: 1,
            height: 1,
            rgba8: vec![255; 4],
        };
        let white = upload_texture(device, queue, &white_image, false);
        let max_dimension = device.limits().max_texture_dimension_2d;
        if let Some(big) = scene
            .textures
            .iter()
            .find(|t| t.width > max_dimension || t.height > max_dimension)
        {
            return Err(RendererError::Texture {
                path: big.source.to_string(),
                reason: format!(
                    "{}×{} exceeds the GPU's maximum texture size {max_dimension}",
                    big.width, big.height
                ),
            });
        }
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("material sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: 1,
            ..Default::default()
        });
        let mut materials = GpuMaterials {
            buffer,
            stride,
            bind_groups: Vec::new(),
            uniforms: Vec::new(),
            bound_textures: Vec::new(),
            texture_views: HashMap::new(),
            white,
            sampler,
            uploaded_bytes: 0,
        };
        for (index, material) in scene.materials.iter().enumerate() {
            let uniform = MaterialUniform::new(material);
            queue.write_buffer(
                &materials.buffer,
                index as u64 * stride,
                bytemuck::bytes_of(&uniform),
            );
            let textures = slot_textures(material);
            let bind_group =
                materials.bind_group(device, queue, layout, index, textures, &scene.textures);
            materials.uniforms.push(uniform);
            materials.bound_textures.push(textures);
            materials.bind_groups.push(bind_group);
        }
        Ok(materials)
    }

    fn view(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: Option<TextureId>,
        srgb: bool,
        images: &[TextureImage],
    ) -> wgpu::TextureView {
        let Some(id) = id else {
            return self.white.clone();
        };
        let Some(image) = images.get(id) else {
            return self.white.clone();
        };
        let uploaded = &mut self.uploaded_bytes;
        self.texture_views
            .entry((id, srgb))
            .or_insert_with(|| {
                *uploaded += mip_chain_bytes(image);
                upload_texture(device, queue, image, srgb)
            })
            .clone()
    }

    fn bind_group(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        index: usize,
        textures: [Option<TextureId>; 4],
        images: &[TextureImage],
    ) -> wgpu::BindGroup {
        let views: Vec<wgpu::TextureView> = (0..4)
            .map(|slot| self.view(device, queue, textures[slot], SLOT_IS_SRGB[slot], images))
            .collect();
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: slots::MATERIAL_BINDING_UNIFORM,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &self.buffer,
                    offset: index as u64 * self.stride,
                    size: wgpu::BufferSize::new(std::mem::size_of::<MaterialUniform>() as u64),
                }),
            },
            wgpu::BindGroupEntry {
                binding: slots::MATERIAL_BINDING_SAMPLER,
                resource: wgpu::BindingResource::Sampler(&self.sampler),
            },
        ];
        for (slot, view) in views.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: SLOT_BINDINGS[slot],
                resource: wgpu::BindingResource::TextureView(view),
            });
        }
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("material"),
            layout,
            entries: &entries,
        })
    }

    /// Writes a material's new values. Rebuilds only its bind group, and only
    /// when the set of bound textures changed.
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        index: usize,
        material: &Material,
        images: &[TextureImage],
    ) {
        if index >= self.uniforms.len() {
            return;
        }
        let uniform = MaterialUniform::new(material);
        if uniform != self.uniforms[index] {
            queue.write_buffer(
                &self.buffer,
                index as u64 * self.stride,
                bytemuck::bytes_of(&uniform),
            );
            self.uploaded_bytes += std::mem::size_of::<MaterialUniform>() as u64;
            self.uniforms[index] = uniform;
        }
        let textures = slot_textures(material);
        if textures != self.bound_textures[index] {
            self.bind_groups[index] =
                self.bind_group(device, queue, layout, index, textures, images);
            self.bound_textures[index] = textures;
        }
    }

    /// A texture's image changed: drops its uploads and rebuilds the bind
    /// group of every material that binds it.
    pub fn replace_texture(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        id: TextureId,
        images: &[TextureImage],
    ) {
        self.texture_views.retain(|(texture, _), _| *texture != id);
        for index in 0..self.bound_textures.len() {
            let textures = self.bound_textures[index];
            if textures.contains(&Some(id)) {
                self.bind_groups[index] =
                    self.bind_group(device, queue, layout, index, textures, images);
            }
        }
    }
}

/// The GPU tangent stream of a mesh: xyz the tangent, w its handedness ±1,
/// scaled to ±[`TANGENT_FLAGGED_W`] where the vertex's frame is a fallback
/// (`flags`, see [`crate::tangents`]; a missing flag counts as unflagged).
/// surface.wgsl reads the flag back as |w| ≥ `TANGENT_FLAGGED_W`.
pub fn tangent_stream(tangents: &[glam::Vec4], flags: &[bool]) -> Vec<[f32; 4]> {
    tangents
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let scale = if flags.get(i).copied().unwrap_or(false) {
                TANGENT_FLAGGED_W
            } else {
                1.0
            };
            [t.x, t.y, t.z, t.w * scale]
        })
        .collect()
}
