//! The prefiltered path of environment light (DESIGN.md §3.8, issue 13
//! item 3): [`PrefilteredEnvironment`] holds what the split sum reads on
//! the GPU — the irradiance map, the GGX-prefiltered radiance
//! chain (Rgba16Float, `PREFILTER_LEVELS` mips) with its sampler, and the
//! directional-albedo tables — and builds them once per environment: the
//! irradiance map and the source's mips on the CPU
//! (`environment/prefilter.rs`), the chain on the GPU by
//! [`IblPrefilterPass`] (`shaders/ibl_prefilter.wgsl`, one draw per
//! level), the tables once per process (`environment/albedo_table.rs`).
//! The irradiance map and the source's mips are computed on the CPU.
//! The times of each are kept ([`PrefilterTimes`]). Intensity and rotation
//! are applied when the chain is read, so changing them re-filters nothing.
//! Only a layout with the prefiltered path creates any of this.

use std::time::Instant;

use bytemuck::{Pod, Zeroable};

use crate::environment::EnvironmentMap;
use crate::environment::albedo_table::AlbedoTable;
use crate::environment::prefilter::{
    IrradianceMap, PREFILTER_LEVELS, level_roughness, level_size, source_mips,
};
use crate::error::Result;
use crate::pass_timing::{FramePass, PassProfiler};
use crate::passes::PassBuild;
use crate::passes::buffer_binding;
use crate::passes::fullscreen::fullscreen_pipeline;
use crate::passes::{
    begin_render_pass, cleared_colour, filtering_sampler_entry, sampled_texture_entry,
    uniform_entry,
};
use crate::shaders::Program;
use crate::textures::{TextureSpec, texture_2d, write_mips};

/// Format of the source pyramid and of the radiance chain (filterable on
/// every backend).
pub const PREFILTER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// `PrefilterLevel` of ibl_prefilter.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct PrefilterLevelUniform {
    pub(crate) alpha: f32,
    pub(crate) mirror_lod: f32,
    pub(crate) source_texel_solid_angle: f32,
    pub(crate) source_max_lod: f32,
    pub(crate) width: f32,
    pub(crate) height: f32,
    pub(crate) _pad: [f32; 2],
}

/// How long building a [`PrefilteredEnvironment`] took, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PrefilterTimes {
    /// The irradiance map and the source's mips (CPU).
    pub cpu_ms: f64,
    /// The chain's draws, from submit to the GPU being idle.
    pub gpu_ms: f64,
    /// The albedo tables (0 after the process's first environment).
    pub table_ms: f64,
}

/// The prefiltered path's resources on the GPU.
pub struct PrefilteredEnvironment {
    pub irradiance_view: wgpu::TextureView,
    pub radiance_view: wgpu::TextureView,
    pub sampler: wgpu::Sampler,
    pub albedo_table: wgpu::Buffer,
    pub times: PrefilterTimes,
    /// Bytes of the chain, the source pyramid (freed after the build) not counted.
    pub bytes: u64,
}

fn f16_bits(texels: &[[f32; 4]]) -> Vec<u16> {
    texels
        .iter()
        .flat_map(|t| t.map(|c| half::f16::from_f32(c).to_bits()))
        .collect()
}

/// An Rgba16Float texture of `levels` (width, height, texels), one mip each.
pub(crate) fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    levels: &[(u32, u32, &[[f32; 4]])],
) -> wgpu::Texture {
    let spec = TextureSpec {
        format: PREFILTER_FORMAT,
        size: levels.first().map_or((1, 1), |l| (l.0, l.1)),
        mips: levels.len() as u32,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
    };
    let texture = texture_2d(device, label, spec);
    let halves: Vec<Vec<u16>> = levels.iter().map(|(_, _, t)| f16_bits(t)).collect();
    let bytes = levels
        .iter()
        .zip(&halves)
        .map(|((w, h, _), bits)| (*w, *h, bytemuck::cast_slice::<u16, u8>(bits)));
    write_mips(queue, &texture, 8, bytes);
    texture
}

/// The sampler of the source and the chain: trilinear, wrapping in u
/// (the equirect seam), clamped in v (the poles).
fn equirect_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("environment chain"),
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    })
}

/// The pipeline that writes one chain level.
pub struct IblPrefilterPass {
    pipeline: wgpu::RenderPipeline,
    bind_group_layout: wgpu::BindGroupLayout,
}

impl IblPrefilterPass {
    pub fn new(build: PassBuild<'_>) -> Result<Self> {
        let (device, shader) = build.program(Program::IblPrefilter)?;
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("environment prefilter"),
            entries: &[
                sampled_texture_entry(0),
                filtering_sampler_entry(1),
                uniform_entry(2, wgpu::ShaderStages::FRAGMENT, false),
            ],
        });
        let pipeline = fullscreen_pipeline(
            build.pipelines,
            "environment prefilter",
            &shader,
            &bind_group_layout,
            PREFILTER_FORMAT,
            ("fs_prefilter", &[]),
        )?;
        Ok(IblPrefilterPass {
            pipeline,
            bind_group_layout,
        })
    }

    /// Draws level `level` of `chain` from the source (its view and
    /// sampler) with the level's constants.
    fn draw_level(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        (chain, level): (&wgpu::Texture, u32),
        (source_view, sampler): (&wgpu::TextureView, &wgpu::Sampler),
        uniform: &PrefilterLevelUniform,
    ) {
        use wgpu::util::DeviceExt as _;
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("environment prefilter level"),
            contents: bytemuck::bytes_of(uniform),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("environment prefilter"),
            layout: &self.bind_group_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(source_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
                buffer_binding(2, &buffer),
            ],
        });
        let target = chain.create_view(&wgpu::TextureViewDescriptor {
            label: Some("environment prefiltered level"),
            base_mip_level: level,
            mip_level_count: Some(1),
            ..Default::default()
        });
        let mut pass = begin_render_pass(
            encoder,
            "environment prefilter",
            &[cleared_colour(&target, wgpu::Color::TRANSPARENT)],
            None,
        );
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }

    /// Builds the prefiltered resources of `map` (waits for the GPU, so
    /// the time it reports is the chain's). The draws are one scope of
    /// `profiler` (timestamps read back with the next frame's timings).
    pub fn build(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        profiler: &PassProfiler,
        map: &EnvironmentMap,
    ) -> Result<PrefilteredEnvironment> {
        use wgpu::util::DeviceExt as _;
        let started = Instant::now();
        let table = AlbedoTable::shared();
        let table_ms = started.elapsed().as_secs_f64() * 1e3;

        let started = Instant::now();
        let irradiance_map = IrradianceMap::convolve(map);
        let mips = source_mips(map);
        let cpu_ms = started.elapsed().as_secs_f64() * 1e3;

        let levels: Vec<(u32, u32, &[[f32; 4]])> = mips
            .iter()
            .map(|m| (m.width, m.height, m.texels.as_slice()))
            .collect();
        let source = upload_texture(device, queue, "environment source", &levels);
        let source_view = source.create_view(&wgpu::TextureViewDescriptor::default());
        let chain = chain_texture(device);
        let sampler = equirect_sampler(device);
        let mut frame_encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("environment prefilter"),
        });
        let mut encoder = profiler.scope(FramePass::EnvironmentPrefilter, &mut frame_encoder);
        for level in 0..PREFILTER_LEVELS {
            let uniform = PrefilterLevelUniform::of_level(level, map, mips.len());
            self.draw_level(
                device,
                &mut encoder,
                (&chain, level),
                (&source_view, &sampler),
                &uniform,
            );
        }
        drop(encoder);
        let started = Instant::now();
        queue.submit([frame_encoder.finish()]);
        crate::gpu_faults::poll(
            device,
            wgpu::PollType::wait_indefinitely(),
            "prefiltering the environment",
        )?;
        let gpu_ms = started.elapsed().as_secs_f64() * 1e3;

        let times = PrefilterTimes {
            cpu_ms,
            gpu_ms,
            table_ms,
        };
        log::info!(
            "environment prefiltered: irradiance map + source mips {cpu_ms:.1} ms (CPU), chain {gpu_ms:.1} ms (GPU), albedo tables {table_ms:.1} ms"
        );
        Ok(PrefilteredEnvironment {
            irradiance_view: upload_texture(
                device,
                queue,
                "environment irradiance",
                &[(
                    irradiance_map.width,
                    irradiance_map.height,
                    &irradiance_map.texels,
                )],
            )
            .create_view(&wgpu::TextureViewDescriptor::default()),
            radiance_view: chain.create_view(&wgpu::TextureViewDescriptor::default()),
            sampler,
            albedo_table: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("environment albedo tables"),
                contents: bytemuck::cast_slice(&table.entries),
                usage: wgpu::BufferUsages::STORAGE,
            }),
            times,
            bytes: chain_bytes(),
        })
    }
}

/// Bytes of the prefiltered chain, every level (8 bytes a texel).
fn chain_bytes() -> u64 {
    (0..PREFILTER_LEVELS)
        .map(|l| {
            let (w, h) = level_size(l);
            u64::from(w) * u64::from(h) * 8
        })
        .sum()
}

impl PrefilterLevelUniform {
    /// The constants of chain level `level` drawn from `map` and its
    /// `source_levels` mips.
    fn of_level(level: u32, map: &EnvironmentMap, source_levels: usize) -> Self {
        let (width, height) = level_size(level);
        let roughness = level_roughness(level);
        let source_texel_solid_angle =
            (4.0 * std::f64::consts::PI / (f64::from(map.width) * f64::from(map.height))) as f32;
        PrefilterLevelUniform {
            alpha: roughness * roughness,
            mirror_lod: (map.width as f32 / width as f32).log2().max(0.0),
            source_texel_solid_angle,
            source_max_lod: (source_levels - 1) as f32,
            width: width as f32,
            height: height as f32,
            _pad: [0.0; 2],
        }
    }
}

/// The prefiltered radiance chain: every level, each drawn into.
fn chain_texture(device: &wgpu::Device) -> wgpu::Texture {
    let spec = TextureSpec {
        format: PREFILTER_FORMAT,
        size: level_size(0),
        mips: PREFILTER_LEVELS,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::RENDER_ATTACHMENT,
    };
    texture_2d(device, "environment prefiltered radiance", spec)
}
