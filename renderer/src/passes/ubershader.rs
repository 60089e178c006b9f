//! The ubershader pass: a fullscreen triangle that reads g-buffer 1–4 at
//! each pixel, shades it with every light of the light storage buffer (no
//! fixed maximum), or only its tile's lights when the frame is culled in
//! tiles (`passes/light_culling.rs`), through `shaders/brdf.wgsl`, and
//! writes linear radiance into g-buffer 6 (`shaders/ubershader.wgsl`).
//! Owns the light buffer and the shading uniform.

use crate::error::Result;
use crate::gbuffer::{GbufferLayout, GbufferSlot};
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::{
    CONTROL_FLOW_CONSTANTS_USAGE, constants_entry, create_shader, fullscreen_pipeline,
    storage_entry,
};
use crate::pipelines::PipelineFactory;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;
use crate::uniforms::{GpuLight, ShadingUniform};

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

pub struct UbershaderPass {
    /// The g-buffer inputs (slots 1–4, depth, reconstruction constants).
    pub gbuffer: GbufferRead,
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
    uniform: wgpu::Buffer,
    lights: wgpu::Buffer,
    light_capacity: usize,
}

impl UbershaderPass {
    pub fn new(pipelines: &PipelineFactory<'_>, layout: &GbufferLayout) -> Result<Self> {
        let device = pipelines.device();
        let shader = create_shader(device, Program::Ubershader, layout)?;
        let gbuffer = GbufferRead::new(device, layout);
        let mut entries = gbuffer.layout_entries();
        entries.push(storage_entry(
            slots::SHADING_BINDING_LIGHTS,
            wgpu::ShaderStages::FRAGMENT,
            true,
        ));
        entries.push(constants_entry(
            slots::SHADING_BINDING_UNIFORM,
            wgpu::ShaderStages::FRAGMENT,
        ));
        entries.push(storage_entry(
            slots::SHADING_BINDING_TILE_LIGHTS,
            wgpu::ShaderStages::FRAGMENT,
            true,
        ));
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ubershader"),
            entries: &entries,
        });
        let pipeline = fullscreen_pipeline(
            pipelines,
            "ubershader",
            &shader,
            &bind_group_layout,
            layout.format(GbufferSlot::Final),
        )?;
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shading uniform"),
            size: std::mem::size_of::<ShadingUniform>() as u64,
            usage: CONTROL_FLOW_CONSTANTS_USAGE,
            mapped_at_creation: false,
        });
        let light_capacity = 1;
        Ok(UbershaderPass {
            gbuffer,
            pipeline,
            bind_group_layout,
            bind_group: None,
            uniform,
            lights: Self::light_buffer(device, light_capacity),
            light_capacity,
        })
    }

    /// The light storage buffer and the shading uniform, as last written by
    /// [`UbershaderPass::write`] (the forward and light-culling passes bind
    /// the same two). The light buffer is replaced when it grows: bind it
    /// after `write`.
    pub fn shading_buffers(&self) -> (&wgpu::Buffer, &wgpu::Buffer) {
        (&self.lights, &self.uniform)
    }

    fn light_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lights"),
            size: (capacity.max(1) * std::mem::size_of::<GpuLight>()) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Rebuilds the bind group for new targets (after a resize), a new
    /// light buffer or new tile lists (`tile_lights`, the light-culling
    /// pass's).
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        tile_lights: &wgpu::Buffer,
    ) {
        let mut entries = self.gbuffer.bind_entries(targets);
        entries.push(wgpu::BindGroupEntry {
            binding: slots::SHADING_BINDING_LIGHTS,
            resource: self.lights.as_entire_binding(),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: slots::SHADING_BINDING_UNIFORM,
            resource: self.uniform.as_entire_binding(),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: slots::SHADING_BINDING_TILE_LIGHTS,
            resource: tile_lights.as_entire_binding(),
        });
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ubershader"),
            layout: &self.bind_group_layout,
            entries: &entries,
        }));
    }

    /// Writes the frame's eye-space lights and shading constants (`tiles`:
    /// the frame's tiling, see [`TileSettings`]). The light buffer is sized
    /// to the scene: it grows when the count exceeds its capacity, and then
    /// this returns true — every bind group holding it must be rebuilt
    /// (this pass's with [`UbershaderPass::bind`]).
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lights: &[GpuLight],
        ambient: [f32; 3],
        background: [f32; 3],
        tiles: TileSettings,
    ) -> bool {
        let grown = lights.len() > self.light_capacity;
        if grown {
            self.light_capacity = lights.len();
            self.lights = Self::light_buffer(device, self.light_capacity);
            self.bind_group = None;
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
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        grown
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("ubershader"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: targets.view(GbufferSlot::Final),
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(slots::FULLSCREEN_GROUP, bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
