//! The ubershader pass: a fullscreen triangle that reads g-buffer 1–4 at
//! each pixel, shades it with every light of the light storage buffer (no
//! fixed maximum), or only its tile's lights when the frame is culled in
//! tiles (`passes/light_culling.rs`), through `shaders/brdf.wgsl`, and
//! writes linear radiance into g-buffer 6 (`shaders/ubershader.wgsl`).
//! The lights, shading constants and tile lists are the frame's
//! ([`FrameResources`]).

use crate::error::Result;
use crate::gbuffer::{EnvironmentLighting, GbufferLayout, GbufferSlot};
use crate::passes::PassBuild;
use crate::passes::brdf_tables::BrdfTables;
use crate::passes::buffer_binding;
use crate::passes::environment_buffers::EnvironmentBuffers;
use crate::passes::frame_resources::FrameResources;
use crate::passes::fullscreen::{draw_fullscreen, fullscreen_pipeline};
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::{
    constants_entry, filtering_sampler_entry, sampled_texture_entry, storage_entry,
};
use crate::shaders::{Program, environment_variant, slots};
use crate::targets::RenderTargets;

pub struct UbershaderPass {
    /// The g-buffer inputs (slots 1–4, depth, reconstruction constants).
    gbuffer: GbufferRead,
    /// The environment variant it was built as (which environment
    /// resources it binds).
    environment: EnvironmentLighting,
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
}

/// The ubershader program of `layout` and its fragment entry: a scene with
/// an environment takes the variant of its path (generated entries,
/// `shaders/environment_variants.rs`; the ibl-error view's in
/// ubershader_ibl_error.wgsl).
fn program_and_entry(layout: &GbufferLayout) -> (Program, &'static str) {
    let program = match layout.environment {
        EnvironmentLighting::None => Program::Ubershader,
        EnvironmentLighting::Reference => Program::UbershaderEnvironment,
        EnvironmentLighting::Prefiltered => Program::UbershaderPrefiltered,
        EnvironmentLighting::Compare => Program::UbershaderIblError,
        EnvironmentLighting::Filtered => Program::UbershaderFiltered,
    };
    let entry = match (program, environment_variant(program)) {
        (_, Some(variant)) => variant.entry_point,
        (Program::UbershaderIblError, None) => "fs_ibl_error",
        _ => "fs_main",
    };
    (program, entry)
}

impl UbershaderPass {
    pub fn new(build: PassBuild<'_>) -> Result<Self> {
        let (program, entry) = program_and_entry(build.layout);
        let (device, shader) = build.program(program)?;
        let gbuffer = GbufferRead::new(build.layout);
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
        let fragment = wgpu::ShaderStages::FRAGMENT;
        entries.push(BrdfTables::layout_entry(fragment));
        if build.layout.environment.reference() {
            entries.push(storage_entry(
                slots::IBL_BINDING_ACCUMULATION,
                fragment,
                true,
            ));
        }
        if build.layout.environment.prefiltered() {
            for binding in [
                slots::IBL_BINDING_ENVIRONMENT,
                slots::IBL_BINDING_TEXELS,
                slots::IBL_BINDING_CDF,
                slots::IBL_BINDING_ALBEDO_TABLE,
            ] {
                entries.push(storage_entry(binding, fragment, true));
            }
            entries.push(sampled_texture_entry(slots::IBL_BINDING_IRRADIANCE));
            entries.push(sampled_texture_entry(slots::IBL_BINDING_PREFILTERED));
            entries.push(filtering_sampler_entry(
                slots::IBL_BINDING_PREFILTERED_SAMPLER,
            ));
        }
        if build.layout.environment.filtered() {
            entries.push(sampled_texture_entry(slots::IBL_BINDING_FILTERED_SOURCE));
            entries.push(storage_entry(slots::IBL_BINDING_FILTERED, fragment, true));
        }
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ubershader"),
            entries: &entries,
        });
        let pipeline = fullscreen_pipeline(
            build.pipelines,
            "ubershader",
            &shader,
            &bind_group_layout,
            build.layout.format(GbufferSlot::Final),
            (entry, &[]),
        )?;
        Ok(UbershaderPass {
            gbuffer,
            environment: build.layout.environment,
            pipeline,
            bind_group_layout,
            bind_group: None,
        })
    }

    /// Rebuilds the bind group for new targets (after a resize) or new
    /// frame buffers (a new [`FrameResources::generation`]).
    /// `environment`: the scene's environment, for the environment variants
    /// (ignored by the plain one). A variant whose resources are missing
    /// gets no bind group and draws nothing until they are bound.
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
        environment: Option<&EnvironmentBuffers>,
    ) {
        self.bind_group = None;
        let mut entries = self.gbuffer.bind_entries(targets, frame);
        entries.push(frame.brdf_tables().bind_entry());
        if self.environment.any() {
            let Some(bound) = environment.and_then(|e| e.bind_entries(self.environment)) else {
                return;
            };
            entries.extend(bound);
        }
        entries.push(buffer_binding(
            slots::SHADING_BINDING_LIGHTS,
            frame.lights(),
        ));
        entries.push(buffer_binding(
            slots::SHADING_BINDING_UNIFORM,
            frame.shading(),
        ));
        entries.push(buffer_binding(
            slots::SHADING_BINDING_TILE_LIGHTS,
            frame.tile_lights(),
        ));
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
