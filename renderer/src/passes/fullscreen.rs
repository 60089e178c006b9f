//! The fullscreen-triangle passes' shared pieces (ubershader, view, depth
//! copy): the pipeline (vertex `vs_fullscreen` of
//! `shaders/fullscreen.wgsl`, one colour target, no depth) and the draw
//! (clear the target, then one triangle that covers it, with the pass's one
//! bind group at `slots::FULLSCREEN_GROUP`).

use crate::error::Result;
use crate::passes::{begin_render_pass, checked, cleared_colour};
use crate::pipelines::PipelineFactory;
use crate::shaders::slots;

/// A fullscreen-triangle pipeline: vertex `vs_fullscreen`, fragment
/// `fragment_entry` with its pipeline-overridable constants (`override` in
/// WGSL) set to `constants`.
pub fn fullscreen_pipeline(
    pipelines: &PipelineFactory<'_>,
    label: &str,
    shader: &wgpu::ShaderModule,
    bind_group_layout: &wgpu::BindGroupLayout,
    target: wgpu::TextureFormat,
    (fragment_entry, constants): (&str, &[(&str, f64)]),
) -> Result<wgpu::RenderPipeline> {
    let device = pipelines.device();
    checked(device, &format!("{label} pipeline"), || {
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(bind_group_layout)],
            immediate_size: 0,
        });
        pipelines.render(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: shader,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: shader,
                entry_point: Some(fragment_entry),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants,
                    ..Default::default()
                },
                targets: &[Some(wgpu::ColorTargetState {
                    format: target,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    })
}

/// Clears `target` to `clear` and draws the fullscreen triangle with
/// `pipeline` and `bind_group`.
pub fn draw_fullscreen(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
    clear: wgpu::Color,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
) {
    let mut pass = begin_render_pass(encoder, label, &[cleared_colour(target, clear)], None);
    pass.set_pipeline(pipeline);
    pass.set_bind_group(slots::FULLSCREEN_GROUP, bind_group, &[]);
    // vs_fullscreen's one triangle: vertices 0, 1, 2 cover the target.
    pass.draw(0..3, 0..1);
}
