//! The ubershader pass: a fullscreen triangle that reads g-buffer 1–4 at
//! each pixel, shades it with every light of the light storage buffer (no
//! fixed maximum), or only its tile's lights when the frame is culled in
//! tiles (`passes/light_culling.rs`), through `shaders/brdf.wgsl`, and
//! writes linear radiance into g-buffer 6 (`shaders/ubershader.wgsl`).
//! The lights, shading constants and tile lists are the frame's
//! ([`FrameResources`]).

use crate::error::Result;
use crate::gbuffer::{GbufferLayout, GbufferSlot};
use crate::passes::frame_resources::FrameResources;
use crate::passes::fullscreen::{draw_fullscreen, fullscreen_pipeline};
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::{constants_entry, create_shader, storage_entry};
use crate::pipelines::PipelineFactory;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

pub struct UbershaderPass {
    /// The g-buffer inputs (slots 1–4, depth, reconstruction constants).
    gbuffer: GbufferRead,
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
}

impl UbershaderPass {
    pub fn new(pipelines: &PipelineFactory<'_>, layout: &GbufferLayout) -> Result<Self> {
        let device = pipelines.device();
        let shader = create_shader(device, Program::Ubershader, layout)?;
        let gbuffer = GbufferRead::new(layout);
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
        Ok(UbershaderPass {
            gbuffer,
            pipeline,
            bind_group_layout,
            bind_group: None,
        })
    }

    /// Rebuilds the bind group for new targets (after a resize) or new
    /// frame buffers (a new [`FrameResources::generation`]).
    pub fn bind(&mut self, device: &wgpu::Device, targets: &RenderTargets, frame: &FrameResources) {
        let mut entries = self.gbuffer.bind_entries(targets, frame);
        entries.push(wgpu::BindGroupEntry {
            binding: slots::SHADING_BINDING_LIGHTS,
            resource: frame.lights().as_entire_binding(),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: slots::SHADING_BINDING_UNIFORM,
            resource: frame.shading().as_entire_binding(),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: slots::SHADING_BINDING_TILE_LIGHTS,
            resource: frame.tile_lights().as_entire_binding(),
        });
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ubershader"),
            layout: &self.bind_group_layout,
            entries: &entries,
        }));
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        draw_fullscreen(
            encoder,
            "ubershader",
            targets.view(GbufferSlot::Final),
            wgpu::Color::TRANSPARENT,
            &self.pipeline,
            bind_group,
        );
    }
}
