//! The view pass: turns the final buffer (with exposure) or any g-buffer
//! channel, normals, tangents or bitangents into the sRGB output texture
//! (`shaders/view.wgsl`). Reads: all six g-buffer textures. Writes: output.

use crate::error::Result;
use crate::gbuffer::{GbufferLayout, GbufferSlot, OUTPUT_FORMAT};
use crate::passes::{
    create_shader, fullscreen_pipeline, gbuffer_sample_type, gbuffer_texture_entry, uniform_entry,
};
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;
use crate::uniforms::ViewUniform;

pub struct ViewPass {
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
    uniform: wgpu::Buffer,
}

impl ViewPass {
    pub fn new(device: &wgpu::Device, layout: &GbufferLayout) -> Result<Self> {
        let shader = create_shader(device, Program::View, layout)?;
        let data = gbuffer_sample_type(layout);
        let mut entries: Vec<wgpu::BindGroupLayoutEntry> = GbufferSlot::ALL
            .iter()
            .map(|s| {
                let sample_type = if *s == GbufferSlot::Silhouette {
                    wgpu::TextureSampleType::Float { filterable: false }
                } else {
                    data
                };
                gbuffer_texture_entry(s.index(), sample_type)
            })
            .collect();
        entries.push(uniform_entry(
            slots::VIEW_BINDING_UNIFORM,
            wgpu::ShaderStages::FRAGMENT,
            false,
        ));
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view"),
            entries: &entries,
        });
        let pipeline =
            fullscreen_pipeline(device, "view", &shader, &bind_group_layout, OUTPUT_FORMAT)?;
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view uniform"),
            size: std::mem::size_of::<ViewUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(ViewPass {
            pipeline,
            bind_group_layout,
            bind_group: None,
            uniform,
        })
    }

    /// Rebuilds the bind group for new targets.
    pub fn resize(&mut self, device: &wgpu::Device, targets: &RenderTargets) {
        let mut entries: Vec<wgpu::BindGroupEntry> = GbufferSlot::ALL
            .iter()
            .map(|s| wgpu::BindGroupEntry {
                binding: s.index(),
                resource: wgpu::BindingResource::TextureView(targets.view(*s)),
            })
            .collect();
        entries.push(wgpu::BindGroupEntry {
            binding: slots::VIEW_BINDING_UNIFORM,
            resource: self.uniform.as_entire_binding(),
        });
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view"),
            layout: &self.bind_group_layout,
            entries: &entries,
        }));
    }

    pub fn write(&self, queue: &wgpu::Queue, uniform: &ViewUniform) {
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(uniform));
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("view"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.output.1,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(slots::FULLSCREEN_GROUP, bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
