//! The one place the renderer creates render and compute pipelines.
//!
//! Every pass builds its pipelines through a [`PipelineFactory`], which
//! counts them, so [`crate::RendererStats::pipeline_creations`] is what
//! was created (or attempted, when a build fails part-way), never a
//! hand-kept constant. A source test (`tests` below) fails if any other
//! file of the renderer or the app calls wgpu's `create_render_pipeline`
//! or `create_compute_pipeline` itself.

use std::cell::Cell;

/// Creates pipelines on one device and counts them.
pub struct PipelineFactory<'a> {
    device: &'a wgpu::Device,
    created: Cell<u32>,
}

impl<'a> PipelineFactory<'a> {
    /// A factory on `device` that has created nothing yet.
    pub fn new(device: &'a wgpu::Device) -> Self {
        PipelineFactory {
            device,
            created: Cell::new(0),
        }
    }

    /// The device, for everything that is not a pipeline.
    pub fn device(&self) -> &'a wgpu::Device {
        self.device
    }

    /// Creates a render pipeline and counts it.
    pub fn render(&self, descriptor: &wgpu::RenderPipelineDescriptor<'_>) -> wgpu::RenderPipeline {
        self.created.set(self.created.get() + 1);
        self.device.create_render_pipeline(descriptor)
    }

    /// Creates a compute pipeline and counts it.
    pub fn compute(
        &self,
        descriptor: &wgpu::ComputePipelineDescriptor<'_>,
    ) -> wgpu::ComputePipeline {
        self.created.set(self.created.get() + 1);
        self.device.create_compute_pipeline(descriptor)
    }

    /// The compute pipeline of `module`'s `entry` over one bind-group
    /// layout, with the override `constants`; counted.
    pub fn compute_entry(
        &self,
        label: &str,
        bind_group_layout: &wgpu::BindGroupLayout,
        (module, entry): (&wgpu::ShaderModule, &str),
        constants: &[(&str, f64)],
    ) -> wgpu::ComputePipeline {
        let layout = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(bind_group_layout)],
                immediate_size: 0,
            });
        self.compute(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(&layout),
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                ..Default::default()
            },
            cache: None,
        })
    }

    /// Pipelines created through this factory so far.
    pub fn created(&self) -> u32 {
        self.created.get()
    }
}

#[cfg(test)]
#[path = "tests/pipelines.rs"]
mod tests;
