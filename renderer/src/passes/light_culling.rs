//! The light-culling pass: exact tiled culling in compute
//! (`shaders/light_culling.wgsl`). One workgroup of [`CULLING_GROUP_SIDE`]²
//! invocations per [`TILE_SIZE_PX`]² tile reads the depth buffer for the tile's depth
//! bounds and writes the tile's list of lights whose finite range reaches
//! the tile, in ascending light index (the naive loop's order, so the tiled
//! image is bit-equal to the naive one); the ubershader then loops over its
//! tile's list only.
//!
//! Two modes, one pipeline each ([`TileCulling`], the `CULLING_DEPTH_MASK`
//! override): the tile's depth bounds alone (`tiled`), or the bounds and
//! a 2.5D depth mask of [`DEPTH_MASK_CELLS`] cells (`tiled-2.5d`), built on
//! its first frame.
//!
//! Writes the frame's tile lists ([`FrameResources::tile_lights`], bound by
//! the ubershader too): per-tile counts, then per-tile index lists of
//! `tile_capacity` entries. The capacity follows the light count, up to
//! [`MAX_LIGHTS_PER_TILE`]; a tile with more lights than that is marked
//! [`TILE_LIGHTS_OVERFLOW`] and shaded with every light, so the image stays
//! exact whatever the scene.

use crate::error::Result;
use crate::passes::PassBuild;
use crate::passes::buffer_binding;
use crate::passes::frame_resources::FrameResources;
use crate::passes::{
    checked, constants_entry, gbuffer_texture_entry, storage_entry, uniform_entry,
};
use crate::pipelines::PipelineFactory;
use crate::scene::Culling;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

pub use crate::light_tiles::{
    AUTO_TILED_MIN_LIGHTS, CULLING_GROUP_SIDE, CULLING_HIT_WORDS, DEPTH_MASK_CELLS,
    MAX_LIGHTS_PER_TILE, TILE_LIGHTS_OVERFLOW, TILE_SIZE_PX, TILED_CULLING_POSITION_SLACK,
};

/// How a tiled frame culls its tiles' lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TileCulling {
    /// The tile's frustum between its depth bounds.
    Bounds,
    /// The bounds and the tile's 2.5D depth mask.
    DepthMask,
}

impl TileCulling {
    const ALL: [TileCulling; 2] = [TileCulling::Bounds, TileCulling::DepthMask];

    fn index(self) -> usize {
        self as usize
    }

    fn depth_mask(self) -> bool {
        self == TileCulling::DepthMask
    }
}

/// How a frame with `light_count` lights is culled in tiles, if it is.
/// `auto` follows the crossovers `ubershade bench` measured: naive below
/// [`AUTO_TILED_MIN_LIGHTS`], the bounds from there on. The depth mask
/// never beat the bounds by more than the noise at any light count
/// measured (docs/performance-floor.md), so `auto` does not pick it.
pub fn tile_culling(culling: Culling, light_count: usize) -> Option<TileCulling> {
    match culling {
        Culling::Naive => None,
        Culling::Tiled => Some(TileCulling::Bounds),
        Culling::Tiled25D => Some(TileCulling::DepthMask),
        Culling::Auto if light_count >= AUTO_TILED_MIN_LIGHTS => Some(TileCulling::Bounds),
        Culling::Auto => None,
    }
}

/// Tiles across and down a `width × height` viewport.
pub fn tile_grid(width: u32, height: u32) -> (u32, u32) {
    (width.div_ceil(TILE_SIZE_PX), height.div_ceil(TILE_SIZE_PX))
}

/// Per-tile list capacity for a frame: the light count (capped), or 1 when
/// the frame is not tiled (the buffer is then a placeholder).
pub fn tile_capacity(tiled: bool, light_count: usize) -> u32 {
    if tiled {
        (light_count as u32).clamp(1, MAX_LIGHTS_PER_TILE)
    } else {
        1
    }
}

pub struct LightCullingPass {
    shader: wgpu::ShaderModule,
    /// By [`TileCulling::index`]; the bounds' built with the pass.
    pipelines: [Option<wgpu::ComputePipeline>; TileCulling::ALL.len()],
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
}

impl LightCullingPass {
    pub fn new(build: PassBuild<'_>) -> Result<Self> {
        let (device, shader) = build.program(Program::LightCulling)?;
        let compute = wgpu::ShaderStages::COMPUTE;
        let storage = |binding, read_only| storage_entry(binding, compute, read_only);
        let mut depth = gbuffer_texture_entry(
            slots::CULLING_BINDING_DEPTH,
            // Unfilterable float, not Depth: see gbuffer_read.wgsl.
            wgpu::TextureSampleType::Float { filterable: false },
        );
        depth.visibility = compute;
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light culling"),
            entries: &[
                depth,
                storage(slots::CULLING_BINDING_LIGHTS, true),
                constants_entry(slots::CULLING_BINDING_SHADING, compute),
                uniform_entry(slots::CULLING_BINDING_RECONSTRUCT, compute, false),
                storage(slots::CULLING_BINDING_TILE_LIGHTS, false),
            ],
        });
        let mut pass = LightCullingPass {
            shader,
            pipelines: Default::default(),
            bind_group_layout,
            bind_group: None,
        };
        pass.prepare(build.pipelines, TileCulling::Bounds)?;
        Ok(pass)
    }

    /// Builds `mode`'s pipeline if it is not built yet.
    pub fn prepare(&mut self, pipelines: &PipelineFactory<'_>, mode: TileCulling) -> Result<()> {
        if self.pipelines[mode.index()].is_some() {
            return Ok(());
        }
        let device = pipelines.device();
        let constants = [("CULLING_DEPTH_MASK", f64::from(u8::from(mode.depth_mask())))];
        let pipeline = checked(device, "light culling", || {
            pipelines.compute_entry(
                "light culling",
                &self.bind_group_layout,
                (&self.shader, "cs_main"),
                &constants,
            )
        })?;
        self.pipelines[mode.index()] = Some(pipeline);
        Ok(())
    }

    /// Rebuilds the bind group for new targets (after a resize) or new
    /// frame buffers (a new [`FrameResources::generation`]).
    pub fn bind(&mut self, device: &wgpu::Device, targets: &RenderTargets, frame: &FrameResources) {
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("light culling"),
            layout: &self.bind_group_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: slots::CULLING_BINDING_DEPTH,
                    resource: wgpu::BindingResource::TextureView(&targets.depth.1),
                },
                buffer_binding(slots::CULLING_BINDING_LIGHTS, frame.lights()),
                buffer_binding(slots::CULLING_BINDING_SHADING, frame.shading()),
                buffer_binding(
                    slots::CULLING_BINDING_RECONSTRUCT,
                    frame.reconstruct_buffer(),
                ),
                buffer_binding(slots::CULLING_BINDING_TILE_LIGHTS, frame.tile_lights()),
            ],
        }));
    }

    /// Culls the frame's lights into the tile lists with `mode` (after the
    /// geometry pass, before the ubershader; `mode`'s pipeline built by
    /// [`LightCullingPass::prepare`], else nothing is encoded). On GL the
    /// pass starts with `frame`'s compute fence, so the geometry pass's
    /// depth is complete before culling reads it.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        frame: &FrameResources,
        mode: TileCulling,
    ) {
        let (Some(bind_group), Some(pipeline)) = (&self.bind_group, &self.pipelines[mode.index()])
        else {
            return;
        };
        let (tiles_x, tiles_y) = tile_grid(targets.width, targets.height);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("light culling"),
            timestamp_writes: None,
        });
        frame.fence(&mut pass);
        pass.set_pipeline(pipeline);
        pass.set_bind_group(slots::CULLING_GROUP, bind_group, &[]);
        pass.dispatch_workgroups(tiles_x, tiles_y, 1);
    }
}
