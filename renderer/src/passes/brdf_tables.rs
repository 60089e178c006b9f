//! The BRDF's tables on the GPU: GGX's single-scattering albedo
//! (`brdf_multiscatter.rs`), uploaded once per device and bound at
//! `slots::BRDF_BINDING_GGX_ENERGY` (a uniform buffer) in group 0 of every program that
//! evaluates a BRDF (ubershader, reference path, forward pass, BRDF
//! evaluator).

use wgpu::util::DeviceExt;

use crate::brdf_multiscatter;
use crate::passes::uniform_entry;
use crate::shaders::slots;

/// The uploaded tables.
pub struct BrdfTables {
    ggx_energy: wgpu::Buffer,
}

impl BrdfTables {
    pub fn new(device: &wgpu::Device) -> Self {
        BrdfTables {
            ggx_energy: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("GGX single-scattering albedo"),
                contents: bytemuck::cast_slice(brdf_multiscatter::table()),
                usage: wgpu::BufferUsages::UNIFORM,
            }),
        }
    }

    /// The layout entry of the table, visible to `visibility`: a uniform
    /// buffer (the environment ubershaders already bind the 8 storage
    /// buffers a fragment stage is guaranteed).
    pub fn layout_entry(visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
        uniform_entry(slots::BRDF_BINDING_GGX_ENERGY, visibility, false)
    }

    /// The bind-group entry of the table.
    pub fn bind_entry(&self) -> wgpu::BindGroupEntry<'_> {
        wgpu::BindGroupEntry {
            binding: slots::BRDF_BINDING_GGX_ENERGY,
            resource: self.ggx_energy.as_entire_binding(),
        }
    }
}
