//! The reference path of environment light (DESIGN.md §3.8, issue 13
//! item 2): a compute pass (`shaders/ibl_reference.wgsl`) that adds
//! `samples` Monte Carlo samples per pixel of the environment's reflected
//! radiance, MIS between environment sampling and BRDF sampling, to
//! per-pixel sums kept across frames; the environment ubershader
//! (`shaders/environment_accumulation.wgsl`, in the generated `fs_environment`) adds their mean to the point
//! lights. It reads the scene's map and adds to the sums that
//! [`EnvironmentBuffers`] (`environment_buffers.rs`) holds; its constants
//! shared with WGSL are `environment/reference_constants.rs`.

use crate::error::Result;
use crate::passes::PassBuild;
use crate::passes::brdf_tables::BrdfTables;
use crate::passes::environment_buffers::{EnvironmentBuffers, ReferenceDispatch, workgroup_grid};
use crate::passes::frame_resources::FrameResources;
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::{checked, storage_entry};
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

/// The reference path's compute pass (see the module docs).
pub struct IblReferencePass {
    gbuffer: GbufferRead,
    pipeline: wgpu::ComputePipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
}

impl IblReferencePass {
    pub fn new(build: PassBuild<'_>) -> Result<Self> {
        let (device, shader) = build.program(Program::IblReference)?;
        let compute = wgpu::ShaderStages::COMPUTE;
        let gbuffer = GbufferRead::new(build.layout);
        let mut entries = gbuffer.layout_entries();
        for entry in &mut entries {
            entry.visibility = compute;
        }
        entries.push(storage_entry(
            slots::IBL_BINDING_ACCUMULATION,
            compute,
            false,
        ));
        entries.push(storage_entry(slots::IBL_BINDING_ENVIRONMENT, compute, true));
        entries.push(storage_entry(slots::IBL_BINDING_TEXELS, compute, true));
        entries.push(storage_entry(slots::IBL_BINDING_CDF, compute, true));
        entries.push(storage_entry(slots::IBL_BINDING_STATISTICS, compute, false));
        entries.push(BrdfTables::layout_entry(compute));
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("environment reference"),
            entries: &entries,
        });
        let pipeline = checked(device, "environment reference", || {
            build.pipelines.compute_entry(
                "environment reference",
                &bind_group_layout,
                (&shader, "ibl_main"),
                &[],
            )
        })?;

        Ok(IblReferencePass {
            gbuffer,
            pipeline,
            bind_group_layout,
            bind_group: None,
        })
    }

    /// Rebuilds the bind group (new targets, frame buffers or sums).
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
        environment: &EnvironmentBuffers,
    ) {
        let mut entries = self.gbuffer.bind_entries(targets, frame);
        let (uniform, texels, cdf) = environment.map_buffers();
        for (binding, buffer) in [
            (slots::IBL_BINDING_ACCUMULATION, environment.accumulation()),
            (slots::IBL_BINDING_ENVIRONMENT, uniform),
            (slots::IBL_BINDING_TEXELS, texels),
            (slots::IBL_BINDING_CDF, cdf),
            (slots::IBL_BINDING_STATISTICS, environment.statistics()),
        ] {
            entries.push(wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            });
        }
        entries.push(frame.brdf_tables().bind_entry());
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("environment reference"),
            layout: &self.bind_group_layout,
            entries: &entries,
        }));
    }

    /// Adds the samples of `dispatch` (whose constants were written) to the
    /// sums (after the geometry pass, before the ubershader). On GL the
    /// pass starts with `frame`'s compute fence, so the g-buffer is
    /// complete before the samples read it.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        frame: &FrameResources,
        dispatch: ReferenceDispatch,
    ) {
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("environment reference"),
            timestamp_writes: None,
        });
        frame.fence(&mut pass);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(slots::FULLSCREEN_GROUP, bind_group, &[]);
        let (groups_x, groups_y) = workgroup_grid((targets.width, targets.height));
        let rows = dispatch
            .rows
            .min(groups_y.saturating_sub(dispatch.row_start));
        if rows > 0 {
            pass.dispatch_workgroups(groups_x, rows, 1);
        }
    }
}
