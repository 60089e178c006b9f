//! The BRDF's tables on the GPU: GGX's single-scattering albedo
//! (`brdf_multiscatter.rs`), bound at `slots::BRDF_BINDING_GGX_ENERGY` (a
//! uniform buffer) in group 0 of every program that evaluates a BRDF
//! (ubershader, reference path, forward pass, BRDF evaluator).
//!
//! The buffer exists from the start (every layout binds it) but is filled
//! only when a material first turns the compensation on
//! ([`BrdfTables::ensure_ggx_energy`]): computing the table costs ~0.15 s
//! of CPU, measured as +14 % on a small `render` of material-test when it
//! was computed for every renderer, and a scene without the compensation
//! never reads it (the shader reads it only behind the variant bit).

use crate::brdf_multiscatter::{self, GGX_ENERGY_COSINES, GGX_ENERGY_ROUGHNESSES};
use crate::passes::buffer_binding;
use crate::passes::uniform_entry;
use crate::shaders::slots;

/// The uploaded tables.
pub struct BrdfTables {
    ggx_energy: wgpu::Buffer,
    /// Whether `ggx_energy` holds the table yet (it starts zeroed).
    ggx_energy_filled: bool,
}

impl BrdfTables {
    pub fn new(device: &wgpu::Device) -> Self {
        BrdfTables {
            ggx_energy: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("GGX single-scattering albedo"),
                size: (GGX_ENERGY_COSINES * GGX_ENERGY_ROUGHNESSES * size_of::<f32>()) as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            ggx_energy_filled: false,
        }
    }

    /// Writes GGX's table the first time a material needs it (`needed`:
    /// some material of the scene has the compensation on).
    pub fn ensure_ggx_energy(&mut self, queue: &wgpu::Queue, needed: bool) {
        if needed && !self.ggx_energy_filled {
            self.write_ggx_energy(queue);
            self.ggx_energy_filled = true;
        }
    }

    /// Writes GGX's table now (the BRDF evaluator, per evaluation that
    /// needs it: 4 KiB).
    pub fn write_ggx_energy(&self, queue: &wgpu::Queue) {
        queue.write_buffer(
            &self.ggx_energy,
            0,
            bytemuck::cast_slice(brdf_multiscatter::table()),
        );
    }

    /// Whether GGX's table has been written.
    pub fn ggx_energy_filled(&self) -> bool {
        self.ggx_energy_filled
    }

    /// The layout entry of the table, visible to `visibility`: a uniform
    /// buffer (the environment ubershaders already bind the 8 storage
    /// buffers a fragment stage is guaranteed).
    pub fn layout_entry(visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
        uniform_entry(slots::BRDF_BINDING_GGX_ENERGY, visibility, false)
    }

    /// The bind-group entry of the table.
    pub fn bind_entry(&self) -> wgpu::BindGroupEntry<'_> {
        buffer_binding(slots::BRDF_BINDING_GGX_ENERGY, &self.ggx_energy)
    }
}
