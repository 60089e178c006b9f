//! The view pass: turns the final buffer (with exposure) or any g-buffer
//! channel, normals, tangents or bitangents into the sRGB output texture
//! (`shaders/view.wgsl`), and the stability and quantization-error views.
//! Reads: all six g-buffer textures, depth (compact layout) and, for the quantization-error view,
//! the forward pass's normal target (a 1×1 placeholder otherwise). Writes:
//! output.
//!
//! One pipeline per view mode, the mode a pipeline-overridable constant
//! (`VIEW_MODE`), built on the mode's first frame and kept: a mode the
//! shader reads at run time made llvmpipe run every mode's code for every
//! pixel (docs/performance-floor.md).

use crate::error::Result;
use crate::gbuffer::{F32_STORAGE_FORMAT, GbufferSlot, OUTPUT_FORMAT};
use crate::passes::PassBuild;
use crate::passes::buffer_binding;
use crate::passes::frame_resources::FrameResources;
use crate::passes::fullscreen::{draw_fullscreen, fullscreen_pipeline};
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::{constants_entry, gbuffer_sample_type, gbuffer_texture_entry};
use crate::pipelines::PipelineFactory;
use crate::scene::ViewMode;
use crate::shaders::{Program, slots, view_mode_number};
use crate::targets::RenderTargets;
use crate::textures::{TextureSpec, texture_2d};

/// The slots the view pass binds itself (the rest come from [`GbufferRead`]).
const OWN_SLOTS: [GbufferSlot; 2] = [GbufferSlot::Silhouette, GbufferSlot::Final];

pub struct ViewPass {
    /// The g-buffer inputs (slots 1–4, depth, reconstruction constants).
    gbuffer: GbufferRead,
    shader: wgpu::ShaderModule,
    /// The pipelines built so far, by the mode they draw.
    pipelines: Vec<(ViewMode, wgpu::RenderPipeline)>,
    /// The mode [`ViewPass::encode`] draws ([`ViewPass::set_mode`]).
    mode: ViewMode,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
    /// Bound as the reference normal until the forward pass provides one.
    placeholder: (wgpu::Texture, wgpu::TextureView),
}

impl ViewPass {
    /// The pass for `layout`, with `mode`'s pipeline built (so a layout
    /// whose view pipeline fails fails as a whole).
    pub fn new(build: PassBuild<'_>, mode: ViewMode) -> Result<Self> {
        let (device, shader) = build.program(Program::View)?;
        let gbuffer = GbufferRead::new(build.layout);
        let mut entries = gbuffer.layout_entries();
        entries.extend(
            OWN_SLOTS
                .iter()
                .map(|s| gbuffer_texture_entry(s.index(), gbuffer_sample_type(build.layout, *s))),
        );
        entries.push(constants_entry(
            slots::VIEW_BINDING_UNIFORM,
            wgpu::ShaderStages::FRAGMENT,
        ));
        entries.push(gbuffer_texture_entry(
            slots::VIEW_BINDING_REFERENCE_NORMAL,
            wgpu::TextureSampleType::Uint,
        ));
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view"),
            entries: &entries,
        });
        let spec = TextureSpec {
            format: F32_STORAGE_FORMAT,
            size: (1, 1),
            mips: 1,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
        };
        let texture = texture_2d(device, "view reference normal placeholder", spec);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let mut pass = ViewPass {
            gbuffer,
            shader,
            pipelines: Vec::new(),
            mode,
            bind_group_layout,
            bind_group: None,
            placeholder: (texture, view),
        };
        pass.set_mode(build.pipelines, mode)?;
        Ok(pass)
    }

    /// Builds the bind group of `targets` and `frame` (the forward
    /// reference's normal where `targets` has it, else the placeholder):
    /// called through the renderer's pass set whenever their generations
    /// move on.
    pub fn bind(&mut self, device: &wgpu::Device, targets: &RenderTargets, frame: &FrameResources) {
        let reference = targets.forward.as_ref().map(|f| &f.normal.1);
        let mut entries = self.gbuffer.bind_entries(targets, frame);
        entries.extend(OWN_SLOTS.iter().map(|s| wgpu::BindGroupEntry {
            binding: s.index(),
            resource: wgpu::BindingResource::TextureView(targets.view(*s)),
        }));
        entries.push(buffer_binding(
            slots::VIEW_BINDING_UNIFORM,
            frame.view_uniform(),
        ));
        entries.push(wgpu::BindGroupEntry {
            binding: slots::VIEW_BINDING_REFERENCE_NORMAL,
            resource: wgpu::BindingResource::TextureView(reference.unwrap_or(&self.placeholder.1)),
        });
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view"),
            layout: &self.bind_group_layout,
            entries: &entries,
        }));
    }

    /// Draws `mode` from now on, building its pipeline if this is its
    /// first frame (through `pipelines`, which counts it).
    pub fn set_mode(&mut self, pipelines: &PipelineFactory<'_>, mode: ViewMode) -> Result<()> {
        if !self.pipelines.iter().any(|(built, _)| *built == mode) {
            let pipeline = fullscreen_pipeline(
                pipelines,
                "view",
                &self.shader,
                &self.bind_group_layout,
                OUTPUT_FORMAT,
                (
                    "fs_main",
                    &[("VIEW_MODE", f64::from(view_mode_number(mode)))],
                ),
            )?;
            self.pipelines.push((mode, pipeline));
        }
        self.mode = mode;
        Ok(())
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        let Some((_, pipeline)) = self.pipelines.iter().find(|(mode, _)| *mode == self.mode) else {
            return;
        };
        draw_fullscreen(
            encoder,
            "view",
            &targets.output.1,
            wgpu::Color::BLACK,
            pipeline,
            bind_group,
        );
    }
}
