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
use crate::passes::fullscreen::{draw_fullscreen, fullscreen_pipeline_with_entry};
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::{constants_entry, create_shader, storage_entry};
use crate::pipelines::PipelineFactory;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

pub struct UbershaderPass {
    /// The g-buffer inputs (slots 1–4, depth, reconstruction constants).
    gbuffer: GbufferRead,
    /// Built as the environment variant (binds the reference path's sums).
    environment: bool,
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
}

impl UbershaderPass {
    pub fn new(pipelines: &PipelineFactory<'_>, layout: &GbufferLayout) -> Result<Self> {
        let device = pipelines.device();
        // A scene with an environment: the variant that adds the reference
        // path's mean (shaders/ubershader_environment.wgsl).
        let (program, entry) = if layout.environment {
            (Program::UbershaderEnvironment, "fs_environment")
        } else {
            (Program::Ubershader, "fs_main")
        };
        let shader = create_shader(device, program, layout)?;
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
        if layout.environment {
            entries.push(storage_entry(
                slots::IBL_BINDING_ACCUMULATION,
                wgpu::ShaderStages::FRAGMENT,
                true,
            ));
        }
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ubershader"),
            entries: &entries,
        });
        let pipeline = fullscreen_pipeline_with_entry(
            pipelines,
            "ubershader",
            &shader,
            &bind_group_layout,
            layout.format(GbufferSlot::Final),
            entry,
        )?;
        Ok(UbershaderPass {
            gbuffer,
            environment: layout.environment,
            pipeline,
            bind_group_layout,
            bind_group: None,
        })
    }

    /// Rebuilds the bind group for new targets (after a resize) or new
    /// frame buffers (a new [`FrameResources::generation`]).
    /// `environment_sums`: the reference path's sums, for the environment
    /// variant (ignored by the plain one).
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
        environment_sums: Option<&wgpu::Buffer>,
    ) {
        let mut entries = self.gbuffer.bind_entries(targets, frame);
        if self.environment
            && let Some(sums) = environment_sums
        {
            entries.push(wgpu::BindGroupEntry {
                binding: slots::IBL_BINDING_ACCUMULATION,
                resource: sums.as_entire_binding(),
            });
        }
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
