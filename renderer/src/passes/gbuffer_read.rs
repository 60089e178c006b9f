//! The g-buffer inputs of the fullscreen passes (ubershader, view), as
//! `shaders/gbuffer_read.wgsl` declares them: slots 1–4, the depth buffer
//! and the reconstruction constants that rebuild position from depth in the
//! compact layout (owned by [`FrameResources`]). Each fullscreen pass owns
//! one [`GbufferRead`] and adds its entries to its own bind group.

use crate::gbuffer::{GbufferLayout, GbufferSlot};
use crate::passes::buffer_binding;
use crate::passes::frame_resources::FrameResources;
use crate::passes::{gbuffer_sample_type, gbuffer_texture_entry, uniform_entry};
use crate::shaders::slots;
use crate::targets::RenderTargets;

/// The g-buffer slots `gbuffer_load` reads.
pub const INPUTS: [GbufferSlot; 4] = [
    GbufferSlot::Diffuse,
    GbufferSlot::Position,
    GbufferSlot::Material1,
    GbufferSlot::Material2,
];

pub struct GbufferRead {
    layout: GbufferLayout,
}

impl GbufferRead {
    pub fn new(layout: &GbufferLayout) -> Self {
        GbufferRead { layout: *layout }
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

    /// Bind group entries of the inputs in `targets`, with `frame`'s
    /// reconstruction constants.
    pub fn bind_entries<'a>(
        &self,
        targets: &'a RenderTargets,
        frame: &'a FrameResources,
    ) -> Vec<wgpu::BindGroupEntry<'a>> {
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
        entries.push(buffer_binding(
            slots::GBUFFER_BINDING_RECONSTRUCT,
            frame.reconstruct_buffer(),
        ));
        entries
    }
}
