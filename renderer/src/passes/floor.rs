//! The floor microbenchmark's passes (`ubershade bench --floor`,
//! `shaders/floor.wgsl`): on the renderer's own g-buffer (same size, same
//! formats), [`FloorPass::encode`] runs one fullscreen pass that only
//! writes the bytes the geometry pass writes (its colour slots and the
//! depth buffer), or one that only reads the bytes the lighting pass reads
//! (slots 1–4 and depth). Their GPU times are the adapter's physical limit
//! for moving this g-buffer: the bench states each frame pass as a ratio
//! to them. Never in the frame loop.

use crate::error::Result;
use crate::gbuffer::{DEPTH_CLEAR, DEPTH_FORMAT, GbufferLayout, GbufferSlot};
use crate::passes::PassBuild;
use crate::passes::frame_resources::FrameResources;
use crate::passes::fullscreen::fullscreen_pipeline;
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::geometry::{gbuffer_colour_attachments, gbuffer_colour_targets};
use crate::passes::{begin_render_pass, checked, colour_attachment, depth_attachment};
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

/// Which bytes a floor pass moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FloorKind {
    /// Writes the geometry pass's colour slots and depth.
    Write,
    /// Reads the lighting pass's inputs (slots 1–4 and depth), writes nothing.
    Read,
}

impl FloorKind {
    pub const ALL: [FloorKind; 2] = [FloorKind::Write, FloorKind::Read];

    /// The bytes per pixel this pass moves in `layout`.
    pub fn bytes_per_pixel(self, layout: &GbufferLayout) -> u32 {
        let depth = crate::gbuffer::texel_bytes(DEPTH_FORMAT);
        match self {
            FloorKind::Write => layout.geometry_attachment_bytes_per_sample() + depth,
            FloorKind::Read => {
                crate::passes::gbuffer_read::INPUTS
                    .iter()
                    .filter(|s| layout.allocates(**s))
                    .map(|s| crate::gbuffer::texel_bytes(layout.format(*s)))
                    .sum::<u32>()
                    + depth
            }
        }
    }

    /// The name in bench.json and the report.
    pub fn name(self) -> &'static str {
        match self {
            FloorKind::Write => "write",
            FloorKind::Read => "read",
        }
    }
}

/// Both floor pipelines for one layout, bound to one set of targets.
pub struct FloorPass {
    write: wgpu::RenderPipeline,
    read: wgpu::RenderPipeline,
    read_bind_group: wgpu::BindGroup,
}

impl FloorPass {
    /// The floor passes of `targets`' layout, reading `targets` (rebuild
    /// after a resize or a layout change).
    pub fn new(
        build: PassBuild<'_>,
        targets: &RenderTargets,
        frame: &FrameResources,
    ) -> Result<Self> {
        let (pipelines, layout) = (build.pipelines, targets.layout);
        let (device, shader) = build.program(Program::Floor)?;
        let write = checked(device, "floor write pipeline", || {
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("floor write"),
                bind_group_layouts: &[],
                immediate_size: 0,
            });
            pipelines.render(&wgpu::RenderPipelineDescriptor {
                label: Some("floor write"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_floor_write"),
                    compilation_options: Default::default(),
                    targets: &gbuffer_colour_targets(&layout),
                }),
                multiview_mask: None,
                cache: None,
            })
        })?;
        let inputs = GbufferRead::new(&layout);
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("floor read"),
            entries: &inputs.layout_entries(),
        });
        let read = fullscreen_pipeline(
            pipelines,
            "floor read",
            &shader,
            &bind_group_layout,
            layout.format(GbufferSlot::Final),
            ("fs_floor_read", &[]),
        )?;
        let read_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("floor read"),
            layout: &bind_group_layout,
            entries: &inputs.bind_entries(targets, frame),
        });
        Ok(FloorPass {
            write,
            read,
            read_bind_group,
        })
    }

    /// Encodes one `kind` pass over `targets` (the ones given to `new`).
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        kind: FloorKind,
    ) {
        match kind {
            FloorKind::Write => {
                // Cleared first, as the geometry pass does: the clear is part
                // of its bytes on a tiler, and free elsewhere.
                let mut pass = begin_render_pass(
                    encoder,
                    "floor write",
                    &gbuffer_colour_attachments(targets),
                    depth_attachment(&targets.depth.1, wgpu::LoadOp::Clear(DEPTH_CLEAR)),
                );
                pass.set_pipeline(&self.write);
                pass.draw(0..3, 0..1);
            }
            FloorKind::Read => {
                // Loaded, not cleared: a clear would write the final slot's bytes.
                let mut pass = begin_render_pass(
                    encoder,
                    "floor read",
                    &[colour_attachment(
                        targets.view(GbufferSlot::Final),
                        wgpu::LoadOp::Load,
                    )],
                    None,
                );
                pass.set_pipeline(&self.read);
                pass.set_bind_group(slots::FULLSCREEN_GROUP, &self.read_bind_group, &[]);
                pass.draw(0..3, 0..1);
            }
        }
    }
}
