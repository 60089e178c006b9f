//! The forward f32 reference pass (issue 4, item 2): rasterizes every
//! object straight into a linear radiance target and shades each fragment
//! with the ubershader's BRDFs and lights on the un-quantized interpolated
//! surface: no g-buffer encode or decode (`shaders/forward.wgsl`).
//!
//! It is the accuracy reference of every deferred configuration. Everything
//! that could differ from the deferred path is shared with it instead: the
//! vertex stage, texture resolve and mesh draw (`shaders/surface.wgsl` and
//! `surface_pipelines.rs` and `geometry.rs`'s `draw_surfaces`, also used by the
//! geometry pass), the scene's vertex buffers, and the frame's transforms,
//! material layout, light storage buffer and shading constants
//! ([`FrameResources`]).
//!
//! Reads: vertex streams, the material table, frame and object uniforms, the
//! lights. Writes: the renderer's [`ForwardTargets`] (colour as f32 bits in
//! [`F32_STORAGE_FORMAT`], alpha 1 where covered, the background with alpha
//! 0 elsewhere; the resolved eye-space normal, f32 bits, alpha 1 where
//! covered, which the quantization-error view reads; and depth).

use crate::error::Result;
use crate::gbuffer::{DEPTH_CLEAR, F32_STORAGE_FORMAT};
use crate::gpu_scene::{GpuGeometry, GpuMaterials};
use crate::passes::PassBuild;
use crate::passes::buffer_binding;
use crate::passes::frame_resources::FrameResources;
use crate::passes::geometry::{draw_surfaces, surface_groups};
use crate::passes::surface_pipelines::SurfacePipelines;
use crate::passes::{begin_render_pass, cleared_colour, depth_attachment};
use crate::shaders::{Program, slots};
use crate::targets::ForwardTargets;

/// The forward f32 reference pass.
pub struct ForwardPass {
    /// One pipeline per texture set; the renderer prepares the scene\'s
    /// sets ([`SurfacePipelines::prepare`]).
    pub(crate) surfaces: SurfacePipelines,
    shading_layout: wgpu::BindGroupLayout,
    /// The lights and shading constants, and the [`FrameResources::generation`]
    /// it was built at.
    shading: Option<(u64, wgpu::BindGroup)>,
}

impl ForwardPass {
    /// Builds the pipeline on `frame`'s transform and material layouts.
    pub fn new(build: PassBuild<'_>, frame: &FrameResources) -> Result<Self> {
        let (device, shader) = build.program(Program::Forward)?;
        let storage = crate::passes::storage_entry(
            slots::SHADING_BINDING_LIGHTS,
            wgpu::ShaderStages::FRAGMENT,
            true,
        );
        let shading_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("forward shading"),
            entries: &[
                storage,
                crate::passes::constants_entry(
                    slots::SHADING_BINDING_UNIFORM,
                    wgpu::ShaderStages::FRAGMENT,
                ),
            ],
        });
        let mut groups: [Option<&wgpu::BindGroupLayout>; 4] = [None; 4];
        groups[..3].copy_from_slice(&surface_groups(frame));
        groups[slots::FORWARD_GROUP_SHADING as usize] = Some(&shading_layout);
        // Radiance at location 0, the normal at
        // slots::FORWARD_LOCATION_NORMAL (= 1, its index here).
        let target = Some(wgpu::ColorTargetState {
            format: F32_STORAGE_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        });
        let surfaces = SurfacePipelines::new(
            (build, "forward"),
            shader,
            &groups,
            ("fs_forward", vec![target.clone(), target]),
        )?;
        Ok(ForwardPass {
            surfaces,
            shading_layout,
            shading: None,
        })
    }

    /// Clears `targets` and draws every object into them. `frame`'s
    /// transforms and lights must have been written for this frame.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        targets: &ForwardTargets,
        frame: &FrameResources,
        background: [f32; 3],
        geometry: &GpuGeometry,
        materials: &GpuMaterials,
    ) {
        // Rebuilt when the frame's light buffer was replaced.
        if self
            .shading
            .as_ref()
            .is_none_or(|(generation, _)| *generation != frame.generation())
        {
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("forward shading"),
                layout: &self.shading_layout,
                entries: &[
                    buffer_binding(slots::SHADING_BINDING_LIGHTS, frame.lights()),
                    buffer_binding(slots::SHADING_BINDING_UNIFORM, frame.shading()),
                ],
            });
            self.shading = Some((frame.generation(), bind_group));
        }
        let Some((_, shading)) = &self.shading else {
            return;
        };
        // An integer target clears to integer values: the f32 bits of the
        // background (exact in f64), alpha 0 = not covered.
        let bits = |v: f32| f64::from(v.to_bits());
        let clear = wgpu::Color {
            r: bits(background[0]),
            g: bits(background[1]),
            b: bits(background[2]),
            a: 0.0,
        };
        let mut pass = begin_render_pass(
            encoder,
            "forward",
            &[
                cleared_colour(&targets.colour.1, clear),
                cleared_colour(&targets.normal.1, wgpu::Color::TRANSPARENT),
            ],
            depth_attachment(&targets.depth.1, wgpu::LoadOp::Clear(DEPTH_CLEAR)),
        );
        pass.set_bind_group(slots::FORWARD_GROUP_SHADING, shading, &[]);
        draw_surfaces(
            &mut pass,
            &self.surfaces,
            (&frame.transforms, geometry, materials),
        );
    }
}
