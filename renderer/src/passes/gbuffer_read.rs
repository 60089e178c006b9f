//! The g-buffer inputs of the fullscreen passes (ubershader, view), as
//! `shaders/gbuffer_read.wgsl` declares them: slots 1–4, the depth buffer
//! and the [`ReconstructUniform`] that rebuilds position from depth in the
//! compact layout. Each fullscreen pass owns one [`GbufferRead`] and adds
//! its entries to its own bind group.

use crate::gbuffer::{GbufferLayout, GbufferSlot};
use crate::passes::{gbuffer_sample_type, gbuffer_texture_entry, uniform_entry};
use crate::shaders::slots;
use crate::targets::RenderTargets;
use crate::uniforms::ReconstructUniform;

/// The g-buffer slots `gbuffer_load` reads.
pub const INPUTS: [GbufferSlot; 4] = [
    GbufferSlot::Diffuse,
    GbufferSlot::Position,
    GbufferSlot::Material1,
    GbufferSlot::Material2,
];

pub struct GbufferRead {
    layout: GbufferLayout,
    uniform: wgpu::Buffer,
}

impl GbufferRead {
    pub fn new(device: &wgpu::Device, layout: &GbufferLayout) -> Self {
        GbufferRead {
            layout: *layout,
            uniform: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("reconstruct uniform"),
                size: std::mem::size_of::<ReconstructUniform>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
        }
    }

    /// Bind group layout entries of the inputs.
    pub fn layout_entries(&self) -> Vec<wgpu::BindGroupLayoutEntry> {
        let mut entries: Vec<wgpu::BindGroupLayoutEntry> = INPUTS
            .iter()
            .map(|s| gbuffer_texture_entry(s.index(), gbuffer_sample_type(&self.layout, *s)))
            .collect();
        entries.push(gbuffer_texture_entry(
            slots::GBUFFER_BINDING_DEPTH,
            // Unfilterable float, not Depth: see gbuffer_read.wgsl.
            wgpu::TextureSampleType::Float { filterable: false },
        ));
        entries.push(uniform_entry(
            slots::GBUFFER_BINDING_RECONSTRUCT,
            wgpu::ShaderStages::FRAGMENT,
            false,
        ));
        entries
    }

    /// Bind group entries of the inputs in `targets`.
    pub fn bind_entries<'a>(&'a self, targets: &'a RenderTargets) -> Vec<wgpu::BindGroupEntry<'a>> {
        let mut entries: Vec<wgpu::BindGroupEntry> = INPUTS
            .iter()
            .map(|s| wgpu::BindGroupEntry {
                binding: s.index(),
                resource: wgpu::BindingResource::TextureView(targets.view(*s)),
            })
            .collect();
        entries.push(wgpu::BindGroupEntry {
            binding: slots::GBUFFER_BINDING_DEPTH,
            resource: wgpu::BindingResource::TextureView(&targets.depth.1),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: slots::GBUFFER_BINDING_RECONSTRUCT,
            resource: self.uniform.as_entire_binding(),
        });
        entries
    }

    /// The reconstruction constants' buffer (the light culling binds it too).
    pub fn uniform(&self) -> &wgpu::Buffer {
        &self.uniform
    }

    /// Writes the frame's reconstruction constants.
    pub fn write(&self, queue: &wgpu::Queue, uniform: &ReconstructUniform) {
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(uniform));
    }
}
