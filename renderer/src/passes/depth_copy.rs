//! The depth-copy pass: a fullscreen triangle that writes the depth
//! buffer's f32 values, as bits, into an R32Uint texture
//! (`shaders/depth_copy.wgsl`). wgpu's GL backend cannot copy a depth
//! texture to a buffer (no `DEPTH_TEXTURE_AND_BUFFER_COPIES`), so every
//! depth read-back goes through this pass, on every backend alike. It runs
//! for read-backs (tests, the pixel probe), never in the frame loop.

use crate::error::Result;
use crate::passes::PassBuild;
use crate::passes::fullscreen::{draw_fullscreen, fullscreen_pipeline};
use crate::passes::gbuffer_texture_entry;
use crate::shaders::{Program, slots};
use crate::targets::{RenderTargets, render_target};

/// The copy's format: depth bits.
pub const DEPTH_COPY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;

pub struct DepthCopyPass {
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
}

impl DepthCopyPass {
    pub fn new(build: PassBuild<'_>) -> Result<Self> {
        let (device, shader) = build.program(Program::DepthCopy)?;
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("depth copy"),
            entries: &[gbuffer_texture_entry(
                slots::GBUFFER_BINDING_DEPTH,
                // Unfilterable float, not Depth: see gbuffer_read.wgsl.
                wgpu::TextureSampleType::Float { filterable: false },
            )],
        });
        let pipeline = fullscreen_pipeline(
            build.pipelines,
            "depth copy",
            &shader,
            &bind_group_layout,
            DEPTH_COPY_FORMAT,
            ("fs_main", &[]),
        )?;
        Ok(DepthCopyPass {
            pipeline,
            bind_group_layout,
        })
    }

    /// Copies `targets`' depth into a new R32Uint texture and submits.
    pub fn copy(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        targets: &RenderTargets,
    ) -> wgpu::Texture {
        let (texture, view) = render_target(
            device,
            "depth copy",
            DEPTH_COPY_FORMAT,
            targets.width,
            targets.height,
        );
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("depth copy"),
            layout: &self.bind_group_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: slots::GBUFFER_BINDING_DEPTH,
                resource: wgpu::BindingResource::TextureView(&targets.depth.1),
            }],
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("depth copy"),
        });
        draw_fullscreen(
            &mut encoder,
            "depth copy",
            &view,
            wgpu::Color::TRANSPARENT,
            &self.pipeline,
            &bind_group,
        );
        queue.submit([encoder.finish()]);
        texture
    }
}
