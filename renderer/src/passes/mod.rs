//! The render passes, one file and one struct each. A pass owns its
//! pipeline, bind group layouts and bind groups, and offers `new`, `resize`
//! and `encode`; the buffers more than one pass binds live in
//! [`frame_resources::FrameResources`], which the passes take by reference.
//! [`crate::renderer::Renderer::render`] calls them in order.

pub mod brdf_tables;
pub mod compute_fence;
pub mod depth_copy;
pub mod environment_buffers;
pub mod floor;
pub mod forward;
pub mod frame_resources;
pub mod fullscreen;
pub mod gbuffer_read;
pub mod geometry;
pub mod ibl_filtered;
pub mod ibl_prefilter;
pub mod ibl_reference;
pub mod light_culling;
pub mod surface_pipelines;
pub mod ubershader;
pub mod view;
pub mod wireframe;

#[cfg(test)]
pub(crate) mod fault_injection;

use crate::error::Result;
use crate::gbuffer::{GbufferLayout, GbufferSlot};
use crate::gpu_faults::error_scoped;
use crate::pipelines::PipelineFactory;
use crate::shaders::Program;
use wgpu::{BindGroupLayoutEntry as LayoutEntry, BufferBindingType, ShaderStages};

/// What every pass is built from: the factory that creates (and counts)
/// its pipelines, and the g-buffer layout its programs are compiled for.
#[derive(Clone, Copy)]
pub struct PassBuild<'a> {
    pub pipelines: &'a PipelineFactory<'a>,
    pub layout: &'a GbufferLayout,
}

impl<'a> PassBuild<'a> {
    pub fn device(&self) -> &'a wgpu::Device {
        self.pipelines.device()
    }

    /// The device, and `program` compiled for this layout ([`create_shader`]).
    pub fn program(&self, program: Program) -> Result<(&'a wgpu::Device, wgpu::ShaderModule)> {
        Ok((
            self.device(),
            create_shader(self.device(), program, self.layout)?,
        ))
    }
}

/// Compiles one WGSL program inside error scopes
/// ([`crate::gpu_faults::error_scoped`]), turning a rejected shader into a
/// [`crate::RendererError`] naming the program, instead of wgpu's default panic.
pub fn create_shader(
    device: &wgpu::Device,
    program: Program,
    layout: &GbufferLayout,
) -> Result<wgpu::ShaderModule> {
    let source = program.source(layout);
    #[cfg(test)]
    let source = fault_injection::apply(program, source);
    error_scoped(
        device,
        &format!("shader {program:?} failed to compile"),
        || {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&format!("{program:?}")),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        },
    )
}

/// Runs `build` inside error scopes: a pipeline the adapter rejects
/// (a validation error, or on GL an internal GLSL translation or link
/// failure) becomes an error naming `what`.
pub fn checked<T>(device: &wgpu::Device, what: &str, build: impl FnOnce() -> T) -> Result<T> {
    error_scoped(device, what, build)
}

/// Usage of the constants whose values steer a shader's control flow (the
/// ubershader's, light culling's and forward pass's light count and tiling,
/// the view pass's mode, a material's model, variant and texture flags):
/// they are read-only *storage* buffers ([`constants_entry`]), not uniforms.
/// Mesa 22.3's lavapipe inlines uniform values used in branches and loop
/// bounds into a shader variant it recompiles at every bind and never
/// frees: 2–6 MB and several ms per frame at 64×48, found by the soak test
/// (docs/reliability-gpu.md). Storage loads are never inlined.
pub const CONTROL_FLOW_CONSTANTS_USAGE: wgpu::BufferUsages =
    wgpu::BufferUsages::STORAGE.union(wgpu::BufferUsages::COPY_DST);

/// The layout entry of a [`CONTROL_FLOW_CONSTANTS_USAGE`] buffer.
pub fn constants_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    storage_entry(binding, visibility, true)
}

/// A bind group layout entry for a non-filterable 2-D texture read with
/// `textureLoad` in fragment shaders.
pub fn gbuffer_texture_entry(
    binding: u32,
    sample_type: wgpu::TextureSampleType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filterable 2-D float texture read by fragment shaders with a sampler
/// (the prefiltered environment's maps).
pub fn sampled_texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    gbuffer_texture_entry(binding, wgpu::TextureSampleType::Float { filterable: true })
}

/// A filtering sampler for fragment shaders.
pub fn filtering_sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// The sample type of a g-buffer slot's texture in `layout`.
pub fn gbuffer_sample_type(layout: &GbufferLayout, slot: GbufferSlot) -> wgpu::TextureSampleType {
    if layout.slot_is_uint(slot) {
        wgpu::TextureSampleType::Uint
    } else {
        wgpu::TextureSampleType::Float { filterable: false }
    }
}

/// A storage-buffer layout entry.
pub fn storage_entry(binding: u32, stages: ShaderStages, read_only: bool) -> LayoutEntry {
    buffer_layout_entry(
        binding,
        stages,
        BufferBindingType::Storage { read_only },
        false,
    )
}

/// A uniform-buffer layout entry (`dynamic`: with a dynamic offset).
pub fn uniform_entry(binding: u32, stages: ShaderStages, dynamic: bool) -> LayoutEntry {
    buffer_layout_entry(binding, stages, BufferBindingType::Uniform, dynamic)
}

fn buffer_layout_entry(
    binding: u32,
    visibility: ShaderStages,
    ty: BufferBindingType,
    has_dynamic_offset: bool,
) -> LayoutEntry {
    LayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset,
            min_binding_size: None,
        },
        count: None,
    }
}

/// The bind-group entry of the whole of `buffer` at `binding`.
pub fn buffer_binding(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

/// A colour attachment of `view`, loaded with `load` (a clear colour, or
/// `Load` to draw over it) and stored.
pub fn colour_attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        },
    })
}

/// A colour attachment of `view` cleared to `colour` and stored.
pub fn cleared_colour(
    view: &wgpu::TextureView,
    colour: wgpu::Color,
) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    colour_attachment(view, wgpu::LoadOp::Clear(colour))
}

/// The depth attachment `view`, loaded with `load` (`Clear(DEPTH_CLEAR)` or
/// `Load`) and stored; no stencil.
pub fn depth_attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<f32>,
) -> Option<wgpu::RenderPassDepthStencilAttachment<'_>> {
    Some(wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: None,
    })
}

/// Begins the render pass `label` on `colour` and `depth` (no timestamps,
/// occlusion queries or multiview: no pass uses them).
pub fn begin_render_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    colour: &[Option<wgpu::RenderPassColorAttachment<'_>>],
    depth: Option<wgpu::RenderPassDepthStencilAttachment<'_>>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: colour,
        depth_stencil_attachment: depth,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
