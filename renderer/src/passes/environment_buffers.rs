//! The scene's environment on the GPU ([`EnvironmentBuffers`]): the map's
//! texels with the sun's excess separated, its sampling tables and guides,
//! the reference path's per-pixel sums and statistics, the constants of one
//! dispatch ([`ReferenceDispatch`], [`EnvironmentUniform`]), and the
//! prefiltered and filtered paths' resources once a layout needs them. Only
//! a scene with an environment creates them; every environment pass reads
//! them (the reference pass, the environment ubershaders).

use bytemuck::{Pod, Zeroable};

use crate::environment::cdf_guide::cdf_guides;
use crate::environment::reference_constants::IBL_WORKGROUP_SIZE;
use crate::environment::sun::{SunSeparation, separate_sun};
use crate::environment::sun_sampling::SunTexels;
use crate::environment::{Environment, EnvironmentDistribution, EnvironmentMap};
use crate::error::Result;
use crate::gbuffer::{EnvironmentLighting, GbufferLayout};
use crate::passes::CONTROL_FLOW_CONSTANTS_USAGE;
use crate::passes::ibl_filtered::FilteredEnvironment;
use crate::passes::ibl_prefilter::{IblPrefilterPass, PrefilteredEnvironment};
use crate::pipelines::PipelineFactory;
use crate::shaders::slots;

/// Bytes of accumulated sums per pixel: (Σ estimate (rgb), N) and
/// (Σ estimate² (rgb), Σ luminance²), each an RGBA f32 vector.
pub const ACCUMULATION_BYTES_PER_PIXEL: u64 = 32;
/// Bytes of statistics per workgroup: (Σ relative error, lit pixels,
/// pixels still sampling, 0) as f32.
pub const STATISTICS_BYTES_PER_WORKGROUP: u64 = 16;
/// `EnvironmentUniform` of environment.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct EnvironmentUniform {
    pub eye_to_world: [[f32; 4]; 3],
    pub width: u32,
    pub height: u32,
    pub row_start: u32,
    pub samples: u32,
    pub intensity: f32,
    pub rotation_cos: f32,
    pub rotation_sin: f32,
    pub pdf_floor: f32,
    pub pdf_total: f32,
    pub error_target: f32,
    pub display_scale: f32,
    pub tonemap: u32,
    pub sun_texels: u32,
    pub sun_total: f32,
    /// Where the tables' guides start in the tables' buffer
    /// (environment/cdf_guide.rs): their own length.
    pub cdf_guide_offset: u32,
    pub pad: u32,
}

/// How the passes turn the normalized radiance they compute back into
/// radiance (`environment_denormalize` in ubershader.wgsl): × `scale`,
/// after saturating at `limit` = f32's largest / `scale`, so the product
/// never overflows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadianceScale {
    pub scale: f32,
    pub limit: f32,
}

impl RadianceScale {
    pub const ONE: RadianceScale = RadianceScale {
        scale: 1.0,
        limit: f32::MAX,
    };

    pub fn new(scale: f32) -> Self {
        RadianceScale {
            scale,
            limit: (f64::from(f32::MAX) / f64::from(scale)) as f32,
        }
    }
}

/// The scene's environment on the GPU, and the reference path's sums.
pub struct EnvironmentBuffers {
    pub settings: Environment,
    /// The map divided by `radiance_scale` (what every buffer holds), kept
    /// to build the prefiltered path's resources when a layout first asks
    /// for them.
    map: EnvironmentMap,
    /// What the passes multiply their result by
    /// ([`EnvironmentMap::radiance_scale`]).
    radiance_scale: RadianceScale,
    /// The prefiltered path's resources, once a layout needed them.
    prefiltered: Option<PrefilteredEnvironment>,
    /// The filtered path's, built with them.
    filtered: Option<FilteredEnvironment>,
    /// The map's sun and remainder (separated once: the reference path
    /// samples them apart, the filtered path shades them apart).
    sun: SunSeparation,
    map_size: (u32, u32),
    /// The remainder's sampling table's floor and total, the sun's
    /// texels and total.
    floor: f32,
    total: f32,
    sun_texels: u32,
    sun_total: f32,
    cdf_guide_offset: u32,
    texels: wgpu::Buffer,
    cdf: wgpu::Buffer,
    uniform: wgpu::Buffer,
    accumulation: wgpu::Buffer,
    statistics: wgpu::Buffer,
    accumulation_pixels: (u32, u32),
    /// Changes when a buffer is replaced (the sums after a resize).
    generation: u64,
}

fn storage_buffer(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt as _;
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: wgpu::BufferUsages::STORAGE,
    })
}

/// Workgroups of the reference pass across and down a `size` viewport.
pub fn workgroup_grid((width, height): (u32, u32)) -> (u32, u32) {
    (
        width.div_ceil(IBL_WORKGROUP_SIZE),
        height.div_ceil(IBL_WORKGROUP_SIZE),
    )
}

/// A zeroed buffer of sums the reference pass adds to and the CPU reads.
fn sums_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(32),
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The per-pixel sums and per-workgroup statistics of a `size` viewport.
fn accumulation_buffers(device: &wgpu::Device, size: (u32, u32)) -> (wgpu::Buffer, wgpu::Buffer) {
    let (groups_x, groups_y) = workgroup_grid(size);
    (
        sums_buffer(
            device,
            "environment sums",
            u64::from(size.0) * u64::from(size.1) * ACCUMULATION_BYTES_PER_PIXEL,
        ),
        sums_buffer(
            device,
            "environment statistics",
            u64::from(groups_x) * u64::from(groups_y) * STATISTICS_BYTES_PER_WORKGROUP,
        ),
    )
}

impl EnvironmentBuffers {
    pub fn new(
        device: &wgpu::Device,
        settings: &Environment,
        map: &EnvironmentMap,
        size: (u32, u32),
    ) -> Self {
        let scale = map.radiance_scale();
        let map = &map.normalized(scale);
        let split = separate_sun(map);
        let sun = SunTexels::new(map, &split.remainder);
        let distribution = EnvironmentDistribution::new(&split.remainder);
        // Each texel holds what the remainder's strategy integrates there
        // (the map less the sun's excess) and its sun slot, so drawing from
        // the remainder reads one entry; the map itself (the background) is
        // the remainder plus the excess (environment.wgsl).
        let mut texels: Vec<[f32; 4]> =
            map.texels.iter().map(|t| [t[0], t[1], t[2], 0.0]).collect();
        for (slot, texel) in sun.texels.iter().enumerate() {
            let entry = &mut texels[texel.index as usize];
            for (c, excess) in texel.excess.iter().enumerate() {
                entry[c] = (entry[c] - *excess as f32).max(0.0);
            }
            entry[3] = (slot + 1) as f32;
        }
        texels.extend(sun.texels.iter().map(|t| {
            let e = t.excess.map(|c| c as f32);
            [e[0], e[1], e[2], t.index as f32]
        }));
        let (accumulation, statistics) = accumulation_buffers(device, size);
        let mut cdf: Vec<f32> = distribution
            .row_cdf
            .iter()
            .chain(&distribution.column_cdf)
            .chain(&sun.cdf)
            .map(|c| *c as f32)
            .collect();
        let (width, height) = (map.width as usize, map.height as usize);
        let lengths = std::iter::once(height + 1)
            .chain(std::iter::repeat_n(width + 1, height))
            .chain((!sun.cdf.is_empty()).then_some(sun.cdf.len()));
        let cdf_guide_offset = cdf.len() as u32;
        cdf.extend(cdf_guides(&cdf, lengths));
        EnvironmentBuffers {
            settings: settings.clone(),
            map: map.clone(),
            radiance_scale: RadianceScale::new(scale),
            prefiltered: None,
            filtered: None,
            map_size: (map.width, map.height),
            floor: distribution.floor as f32,
            total: distribution.total as f32,
            sun_texels: sun.texels.len() as u32,
            sun_total: sun.total as f32,
            cdf_guide_offset,
            sun: split,
            texels: storage_buffer(device, "environment texels", bytemuck::cast_slice(&texels)),
            cdf: storage_buffer(device, "environment tables", bytemuck::cast_slice(&cdf)),
            uniform: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("environment constants"),
                size: std::mem::size_of::<EnvironmentUniform>() as u64,
                usage: CONTROL_FLOW_CONSTANTS_USAGE,
                mapped_at_creation: false,
            }),
            accumulation,
            statistics,
            accumulation_pixels: size,
            generation: crate::generation::next_generation(),
        }
    }

    /// Sizes the sums for a `size` viewport (replacing them on a change).
    pub fn ensure_size(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if self.accumulation_pixels != size {
            (self.accumulation, self.statistics) = accumulation_buffers(device, size);
            self.accumulation_pixels = size;
            self.generation = crate::generation::next_generation();
        }
    }

    /// What the passes multiply their normalized result by.
    pub fn radiance_scale(&self) -> RadianceScale {
        self.radiance_scale
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The prefiltered path's resources, if built.
    pub fn prefiltered(&self) -> Option<&PrefilteredEnvironment> {
        self.prefiltered.as_ref()
    }

    /// The filtered path's resources, if built.
    pub fn filtered(&self) -> Option<&FilteredEnvironment> {
        self.filtered.as_ref()
    }

    /// Builds the prefiltered path's resources unless they exist (the
    /// prefilter pipeline counts in `pipelines`), and the filtered path's
    /// only for a layout that shades with it (a prefiltered scene separates
    /// no sun); a new build bumps the generation, so the passes bind them.
    pub fn ensure_prefiltered(
        &mut self,
        pipelines: &PipelineFactory<'_>,
        queue: &wgpu::Queue,
        profiler: &crate::pass_timing::PassProfiler,
        layout: &GbufferLayout,
    ) -> Result<()> {
        let device = pipelines.device();
        if self.prefiltered.is_none() {
            let pass = IblPrefilterPass::new(crate::passes::PassBuild { pipelines, layout })?;
            let built =
                crate::gpu_faults::error_scoped(device, "prefiltering the environment", || {
                    pass.build(device, queue, profiler, &self.map)
                })??;
            self.prefiltered = Some(built);
            self.generation = crate::generation::next_generation();
        }
        if layout.environment.filtered() && self.filtered.is_none() {
            self.filtered = Some(FilteredEnvironment::new(
                device, queue, &self.map, &self.sun,
            ));
            self.generation = crate::generation::next_generation();
        }
        Ok(())
    }

    /// Bytes of the map's texels and tables (what a new environment uploads).
    pub fn uploaded_bytes(&self) -> u64 {
        self.texels.size() + self.cdf.size()
    }

    /// The bind group entries of what a program lit by `lighting` reads
    /// (the reference path's sums; the prefiltered path's map, tables,
    /// chains and sampler; the filtered path's source and constants), or
    /// `None` while a resource it needs is not built yet.
    pub fn bind_entries(
        &self,
        lighting: EnvironmentLighting,
    ) -> Option<Vec<wgpu::BindGroupEntry<'_>>> {
        fn buffer(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            }
        }
        fn view(binding: u32, view: &wgpu::TextureView) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry {
                binding,
                resource: wgpu::BindingResource::TextureView(view),
            }
        }
        let mut entries = Vec::new();
        if lighting.reference() {
            entries.push(buffer(slots::IBL_BINDING_ACCUMULATION, &self.accumulation));
        }
        if lighting.prefiltered() {
            let prefiltered = self.prefiltered.as_ref()?;
            entries.extend([
                buffer(slots::IBL_BINDING_ENVIRONMENT, &self.uniform),
                buffer(slots::IBL_BINDING_TEXELS, &self.texels),
                buffer(slots::IBL_BINDING_CDF, &self.cdf),
                buffer(slots::IBL_BINDING_ALBEDO_TABLE, &prefiltered.albedo_table),
                view(slots::IBL_BINDING_PREFILTERED, &prefiltered.radiance_view),
                view(slots::IBL_BINDING_IRRADIANCE, &prefiltered.irradiance_view),
                wgpu::BindGroupEntry {
                    binding: slots::IBL_BINDING_PREFILTERED_SAMPLER,
                    resource: wgpu::BindingResource::Sampler(&prefiltered.sampler),
                },
            ]);
        }
        if lighting.filtered() {
            let filtered = self.filtered.as_ref()?;
            entries.extend([
                view(slots::IBL_BINDING_FILTERED_SOURCE, &filtered.source_view),
                buffer(slots::IBL_BINDING_FILTERED, &filtered.constants),
            ]);
        }
        Some(entries)
    }

    /// The map's constants, texels and sampling tables (bound by the
    /// prefiltered ubershader for the background and the rotation).
    pub fn map_buffers(&self) -> (&wgpu::Buffer, &wgpu::Buffer, &wgpu::Buffer) {
        (&self.uniform, &self.texels, &self.cdf)
    }

    /// The per-pixel sums (Σ, Σ² per pixel).
    pub fn accumulation(&self) -> &wgpu::Buffer {
        &self.accumulation
    }

    /// The per-workgroup statistics.
    pub fn statistics(&self) -> &wgpu::Buffer {
        &self.statistics
    }

    /// Zeroes the sums and statistics (a restart), before this frame's pass.
    pub fn clear(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.clear_buffer(&self.accumulation, 0, None);
        encoder.clear_buffer(&self.statistics, 0, None);
    }

    /// Writes a dispatch's constants: `samples` more per pixel of the rows
    /// `dispatch` covers, pixels at or under `error_target` stopping (0:
    /// none), with the eye → world rotation `eye_to_world` (columns).
    pub fn write(
        &self,
        queue: &wgpu::Queue,
        eye_to_world: [[f32; 3]; 3],
        dispatch: ReferenceDispatch,
    ) {
        let (sin, cos) = self.settings.rotation_deg.to_radians().sin_cos();
        let column = |c: [f32; 3]| [c[0], c[1], c[2], 0.0];
        let uniform = EnvironmentUniform {
            eye_to_world: eye_to_world.map(column),
            width: self.map_size.0,
            height: self.map_size.1,
            row_start: dispatch.row_start,
            samples: dispatch.samples,
            intensity: self.settings.intensity,
            rotation_cos: cos,
            rotation_sin: sin,
            pdf_floor: self.floor,
            pdf_total: self.total,
            error_target: dispatch.error_target,
            display_scale: (f64::from(dispatch.display.exposure)
                * f64::from(self.radiance_scale.scale))
            .min(f64::from(f32::MAX)) as f32,
            tonemap: dispatch.display.tonemap.id(),
            sun_texels: self.sun_texels,
            sun_total: self.sun_total,
            cdf_guide_offset: self.cdf_guide_offset,
            pad: 0,
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        if let Some(filtered) = &self.filtered {
            filtered.write_samples(queue, self.settings.filtered_samples);
        }
    }
}

/// How the view shows radiance: what a pixel's display error is measured
/// through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayMapping {
    /// 2^EV.
    pub exposure: f32,
    pub tonemap: crate::tonemap::ToneMap,
}

impl Default for DisplayMapping {
    fn default() -> Self {
        DisplayMapping {
            exposure: 1.0,
            tonemap: crate::tonemap::ToneMap::default(),
        }
    }
}

/// What one dispatch of the reference pass does: `samples` more per pixel
/// in the workgroup rows `row_start .. row_start + rows`, a pixel whose
/// estimated display error (through `display`) is at most `error_target`
/// adding none (0: every pixel samples).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceDispatch {
    pub row_start: u32,
    pub rows: u32,
    pub samples: u32,
    pub error_target: f32,
    pub display: DisplayMapping,
}

impl ReferenceDispatch {
    /// `samples` more for every pixel of a `size` viewport, none stopping.
    pub fn whole(size: (u32, u32), samples: u32) -> Self {
        ReferenceDispatch {
            row_start: 0,
            rows: workgroup_grid(size).1,
            samples,
            error_target: 0.0,
            display: DisplayMapping::default(),
        }
    }
}

#[cfg(test)]
#[path = "tests/environment_buffers.rs"]
mod tests;
