//! The frame's shared resources, in one owner (after rend3's
//! `WholeFrameInterfaces`): everything more than one pass binds. That is the
//! eye-space light storage buffer and the shading constants (ubershader,
//! light culling, forward), the tile light lists (light culling writes them,
//! the ubershader reads them), the depth-reconstruction constants
//! (ubershader, view, light culling), the view constants, and the frame and
//! per-object transforms with the material bind group layout (geometry,
//! forward, wireframe); and on GL the compute fence the light culling and
//! the environment reference pass start with (`compute_fence.rs`), built
//! once so that a layout switch does not build it again.
//!
//! [`crate::renderer::Renderer`] owns one [`FrameResources`] for its whole
//! life (a g-buffer layout switch keeps it) and writes it once per frame.
//! The passes take `&FrameResources` and own only their pipelines and bind
//! groups. A buffer that must grow (the lights, the tile lists) is replaced,
//! and then [`FrameResources::generation`] moves on: a pass whose bind group
//! holds one of them rebuilds it when the generation differs from the one
//! it was built at. (The object table grows too, but its bind group lives
//! with it, in [`TransformBindings`].)

use crate::error::Result;
use crate::gbuffer::GbufferLayout;
use crate::passes::brdf_tables::BrdfTables;
use crate::passes::compute_fence::ComputeFence;
use crate::passes::environment_buffers::EnvironmentBuffers;
use crate::passes::{CONTROL_FLOW_CONSTANTS_USAGE, buffer_binding, constants_entry, uniform_entry};
use crate::pipelines::PipelineFactory;
use crate::scene::SceneObject;
use crate::shaders::slots;
use crate::uniforms::{
    FrameUniform, GpuLight, ObjectTransform, ReconstructUniform, ShadingUniform, ViewUniform,
};

/// The frame's shading constants besides the lights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingConstants {
    pub ambient: [f32; 3],
    pub background: [f32; 3],
    pub tiles: TileSettings,
    pub environment: EnvironmentShading,
}

/// The environment as the shading uniform carries it (a scale of one
/// without one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentShading {
    /// Background pixels show the environment.
    pub background: bool,
    /// What the environment passes' normalized radiance is multiplied by.
    pub radiance_scale: crate::passes::environment_buffers::RadianceScale,
}

impl Default for EnvironmentShading {
    fn default() -> Self {
        EnvironmentShading {
            background: false,
            radiance_scale: crate::passes::environment_buffers::RadianceScale::ONE,
        }
    }
}

/// How a frame's lights are culled, as the shading uniform carries it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileSettings {
    /// Loop over the tile's list (else over every light).
    pub tiled: bool,
    /// Tiles per row.
    pub tiles_x: u32,
    /// Indices per tile list.
    pub capacity: u32,
}

/// The frame uniform and the object table (geometry, forward and wireframe
/// passes), with their layouts and bind groups.
///
/// The object table holds each object's object → world transform, indexed
/// by the object streams of `crate::draw_batches`; it is written at upload
/// and per moved object, never per frame (the frame uniform carries the
/// camera).
pub struct TransformBindings {
    pub frame_layout: wgpu::BindGroupLayout,
    pub object_layout: wgpu::BindGroupLayout,
    pub frame_buffer: wgpu::Buffer,
    pub frame_bind_group: wgpu::BindGroup,
    pub object_buffer: wgpu::Buffer,
    pub object_bind_group: wgpu::BindGroup,
    /// Entries the object table has room for.
    pub object_capacity: usize,
}

impl TransformBindings {
    /// Binds the frame and object groups every mesh pass reads.
    pub fn bind_to(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(slots::GEOMETRY_GROUP_FRAME, &self.frame_bind_group, &[]);
        pass.set_bind_group(slots::GEOMETRY_GROUP_OBJECT, &self.object_bind_group, &[]);
    }

    fn new(device: &wgpu::Device, brdf_tables: &BrdfTables) -> Self {
        let vertex = wgpu::ShaderStages::VERTEX;
        // The BRDF's tables ride in the frame group for the forward pass's
        // fragment stage (the other mesh passes leave them unused).
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                uniform_entry(slots::FRAME_BINDING_UNIFORM, vertex, false),
                BrdfTables::layout_entry(wgpu::ShaderStages::FRAGMENT),
            ],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object table"),
            entries: &[constants_entry(slots::OBJECT_BINDING_TRANSFORMS, vertex)],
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
            entries: &[
                buffer_binding(slots::FRAME_BINDING_UNIFORM, &frame_buffer),
                brdf_tables.bind_entry(),
            ],
        });
        let (object_buffer, object_bind_group) = Self::object_table(device, &object_layout, 1);
        TransformBindings {
            frame_layout,
            object_layout,
            frame_buffer,
            frame_bind_group,
            object_buffer,
            object_bind_group,
            object_capacity: 1,
        }
    }

    fn object_table(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        capacity: usize,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("object table"),
            size: (std::mem::size_of::<ObjectTransform>() * capacity.max(1)) as u64,
            usage: CONTROL_FLOW_CONSTANTS_USAGE,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object table"),
            layout,
            entries: &[buffer_binding(slots::OBJECT_BINDING_TRANSFORMS, &buffer)],
        });
        (buffer, bind_group)
    }

    /// Writes this frame's camera.
    pub fn write_frame(&self, queue: &wgpu::Queue, frame: &FrameUniform) {
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(frame));
    }

    /// Writes the whole object table from `objects`' transforms (growing
    /// it to fit).
    pub fn write_objects(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        objects: &[SceneObject],
    ) {
        let objects: Vec<ObjectTransform> = objects
            .iter()
            .map(|o| ObjectTransform::new(o.transform))
            .collect();
        if objects.len() > self.object_capacity {
            let capacity = objects.len().next_power_of_two();
            (self.object_buffer, self.object_bind_group) =
                Self::object_table(device, &self.object_layout, capacity);
            self.object_capacity = capacity;
        }
        if !objects.is_empty() {
            queue.write_buffer(&self.object_buffer, 0, bytemuck::cast_slice(&objects));
        }
    }

    /// Rewrites object `index`'s entry (it must be within the table);
    /// returns the bytes written.
    pub fn write_object(&self, queue: &wgpu::Queue, index: usize, object: &ObjectTransform) -> u64 {
        if index >= self.object_capacity {
            return 0;
        }
        let size = std::mem::size_of::<ObjectTransform>();
        queue.write_buffer(
            &self.object_buffer,
            (index * size) as u64,
            bytemuck::bytes_of(object),
        );
        size as u64
    }
}

/// The material bind group layout (geometry and forward passes; each
/// material's bind group in [`crate::gpu_scene::GpuMaterials`] is made on it).
fn material_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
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
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
    })
}

/// The buffers and layouts the passes share, written once per frame.
pub struct FrameResources {
    /// Frame and per-object transforms.
    pub transforms: TransformBindings,
    /// The layout of every material's bind group.
    pub material_layout: wgpu::BindGroupLayout,
    lights: wgpu::Buffer,
    light_capacity: usize,
    shading: wgpu::Buffer,
    tile_lights: wgpu::Buffer,
    /// (tiles x, tiles y, capacity) the tile lists were sized for.
    tiles_sized_for: (u32, u32, u32),
    reconstruct: wgpu::Buffer,
    /// The last frame's reconstruction constants (for read-backs).
    reconstruct_values: ReconstructUniform,
    view: wgpu::Buffer,
    /// The BRDF's tables (also in the frame group, for the forward pass).
    brdf_tables: BrdfTables,
    /// GL only (`None` elsewhere).
    compute_fence: Option<ComputeFence>,
    /// The scene's environment on the GPU (scenes with one only; made at
    /// upload, resized with the targets).
    pub environment: Option<EnvironmentBuffers>,
    generation: u64,
}

impl FrameResources {
    /// The resources of a renderer on `pipelines`' device (`layout`: the
    /// first layout, for the fence's shader prelude).
    pub fn new(pipelines: &PipelineFactory<'_>, layout: &GbufferLayout) -> Result<Self> {
        let device = pipelines.device();
        let constants = |label: &str, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: CONTROL_FLOW_CONSTANTS_USAGE,
                mapped_at_creation: false,
            })
        };
        let brdf_tables = BrdfTables::new(device);
        Ok(FrameResources {
            transforms: TransformBindings::new(device, &brdf_tables),
            brdf_tables,
            material_layout: material_layout(device),
            lights: light_buffer(device, 1),
            light_capacity: 1,
            shading: constants("shading uniform", std::mem::size_of::<ShadingUniform>()),
            tile_lights: tile_buffer(device, (1, 1, 1)),
            tiles_sized_for: (1, 1, 1),
            reconstruct: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("reconstruct uniform"),
                size: std::mem::size_of::<ReconstructUniform>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            reconstruct_values: bytemuck::Zeroable::zeroed(),
            view: constants("view uniform", std::mem::size_of::<ViewUniform>()),
            compute_fence: ComputeFence::for_device(pipelines, layout)?,
            environment: None,
            generation: crate::generation::next_generation(),
        })
    }

    /// Starts `pass`, a compute pass that reads render targets, with the
    /// compute fence (GL only; nothing on other backends).
    pub fn fence(&self, pass: &mut wgpu::ComputePass<'_>) {
        if let Some(fence) = &self.compute_fence {
            fence.encode(pass);
        }
    }

    /// The BRDF's tables, for the passes that evaluate a BRDF.
    pub fn brdf_tables(&self) -> &BrdfTables {
        &self.brdf_tables
    }

    /// The BRDF's tables, to fill one when a material first needs it.
    pub fn brdf_tables_mut(&mut self) -> &mut BrdfTables {
        &mut self.brdf_tables
    }

    /// Changes whenever a buffer is replaced (the lights or the tile lists
    /// grew): a bind group built at another generation holds a stale buffer.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Writes the frame's eye-space lights and shading constants (`tiles`:
    /// the frame's tiling, see [`TileSettings`]). The light buffer is sized
    /// to the scene: it is replaced when the count exceeds its capacity.
    pub fn write_lights(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lights: &[GpuLight],
        constants: ShadingConstants,
    ) {
        let ShadingConstants {
            ambient,
            background,
            tiles,
            environment,
        } = constants;
        if lights.len() > self.light_capacity {
            self.light_capacity = lights.len();
            self.lights = light_buffer(device, self.light_capacity);
            self.generation = crate::generation::next_generation();
        }
        if !lights.is_empty() {
            queue.write_buffer(&self.lights, 0, bytemuck::cast_slice(lights));
        }
        let uniform = ShadingUniform {
            ambient: [ambient[0], ambient[1], ambient[2], 0.0],
            background: [background[0], background[1], background[2], 0.0],
            light_count: lights.len() as u32,
            tiled: u32::from(tiles.tiled),
            tiles_x: tiles.tiles_x,
            tile_capacity: tiles.capacity,
            _pad: 0,
            environment_background: u32::from(environment.background),
            environment_scale: environment.radiance_scale.scale,
            environment_scale_limit: environment.radiance_scale.limit,
        };
        queue.write_buffer(&self.shading, 0, bytemuck::bytes_of(&uniform));
    }

    /// Sizes the tile lists for `(tiles_x, tiles_y)` tiles of `capacity`
    /// indices each, replacing them when that changes.
    pub fn ensure_tile_lists(&mut self, device: &wgpu::Device, tiles: (u32, u32), capacity: u32) {
        let wanted = (tiles.0, tiles.1, capacity);
        if self.tiles_sized_for != wanted {
            self.tile_lights = tile_buffer(device, wanted);
            self.tiles_sized_for = wanted;
            self.generation = crate::generation::next_generation();
        }
    }

    /// Writes the frame's position-from-depth constants.
    pub fn write_reconstruct(&mut self, queue: &wgpu::Queue, uniform: &ReconstructUniform) {
        queue.write_buffer(&self.reconstruct, 0, bytemuck::bytes_of(uniform));
        self.reconstruct_values = *uniform;
    }

    /// Writes the frame's view constants.
    pub fn write_view(&self, queue: &wgpu::Queue, uniform: &ViewUniform) {
        queue.write_buffer(&self.view, 0, bytemuck::bytes_of(uniform));
    }

    /// The eye-space light storage buffer.
    pub fn lights(&self) -> &wgpu::Buffer {
        &self.lights
    }

    /// The shading constants (`ShadingUniform`, read-only storage).
    pub fn shading(&self) -> &wgpu::Buffer {
        &self.shading
    }

    /// The tile lists: per-tile counts, then per-tile index lists.
    pub fn tile_lights(&self) -> &wgpu::Buffer {
        &self.tile_lights
    }

    /// Tiles the lists are sized for (x, y).
    pub fn tiles(&self) -> (u32, u32) {
        (self.tiles_sized_for.0, self.tiles_sized_for.1)
    }

    /// The position-from-depth constants' buffer.
    pub fn reconstruct_buffer(&self) -> &wgpu::Buffer {
        &self.reconstruct
    }

    /// The last frame's position-from-depth constants.
    pub fn reconstruct(&self) -> ReconstructUniform {
        self.reconstruct_values
    }

    /// The view constants (`ViewUniform`, read-only storage).
    pub fn view_uniform(&self) -> &wgpu::Buffer {
        &self.view
    }
}

fn light_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("lights"),
        size: (capacity.max(1) * std::mem::size_of::<GpuLight>()) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn tile_buffer(
    device: &wgpu::Device,
    (tiles_x, tiles_y, capacity): (u32, u32, u32),
) -> wgpu::Buffer {
    let tiles = u64::from(tiles_x) * u64::from(tiles_y);
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("tile lights"),
        size: tiles * (1 + u64::from(capacity)) * std::mem::size_of::<u32>() as u64,
        // COPY_SRC: read-backs of the per-tile counts (tests, the editor).
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}
