//! The GL compute fence (`shaders/compute_fence.wgsl`): makes the driver
//! finish every render pass encoded so far before a compute pass of the
//! frame reads their targets. Built on wgpu's GL backend only, once per
//! renderer ([`crate::passes::frame_resources::FrameResources`] owns it).
//!
//! Why: wgpu's GL backend issues no barrier between a render pass's
//! attachment write and a later compute pass's texture fetch, as GL
//! promises that synchronisation implicitly. Mesa 22.3's llvmpipe keeps
//! the promise only when the first pending scene that references the
//! texture writes it: a pending scene that only samples it (a g-buffer
//! view of a compact layout samples depth) hides the geometry scene still
//! writing it, and the light culling read depth mid-rasterization
//! (docs/reliability-gpu.md, "Compact tiled frames on GL"). Two
//! one-invocation dispatches that write the same storage word make wgpu
//! put a storage barrier between them; on GL that is a `glMemoryBarrier`,
//! which llvmpipe implements as a full finish. The compute pass's own
//! dispatch follows, with every render pass before it complete.

use crate::error::Result;
use crate::gbuffer::GbufferLayout;
use crate::passes::buffer_binding;
use crate::passes::{checked, create_shader, storage_entry};
use crate::pipelines::PipelineFactory;
use crate::shaders::{Program, slots};

pub struct ComputeFence {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
}

impl ComputeFence {
    /// The fence for a compute pass on `pipelines`' device: built on GL,
    /// `None` on every other backend (their barriers cover the hazard).
    pub fn for_device(
        pipelines: &PipelineFactory<'_>,
        layout: &GbufferLayout,
    ) -> Result<Option<Self>> {
        let device = pipelines.device();
        if device.adapter_info().backend != wgpu::Backend::Gl {
            return Ok(None);
        }
        let shader = create_shader(device, Program::ComputeFence, layout)?;
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("compute fence"),
            entries: &[storage_entry(
                slots::FENCE_BINDING_WORD,
                wgpu::ShaderStages::COMPUTE,
                false,
            )],
        });
        let pipeline = checked(device, "compute fence", || {
            pipelines.compute_entry(
                "compute fence",
                &bind_group_layout,
                (&shader, "cs_fence"),
                &[],
            )
        })?;

        let word = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("compute fence word"),
            size: std::mem::size_of::<u32>() as u64,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("compute fence"),
            layout: &bind_group_layout,
            entries: &[buffer_binding(slots::FENCE_BINDING_WORD, &word)],
        });
        Ok(Some(ComputeFence {
            pipeline,
            bind_group,
        }))
    }

    /// Encodes the fence at the start of `pass`, before the pass sets its
    /// own pipeline and bind groups.
    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(slots::FENCE_GROUP, &self.bind_group, &[]);
        // The barrier wgpu puts between these two is the fence.
        pass.dispatch_workgroups(1, 1, 1);
        pass.dispatch_workgroups(1, 1, 1);
    }
}
