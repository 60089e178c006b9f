//! The filtered path's resources (issue 26, `shaders/ibl_filtered.wgsl`):
//! the remainder of the map once its sun is taken out
//! (`environment/sun.rs`) as a box-filtered radiance pyramid, and one
//! storage buffer with the path's constants ([`FilteredHeader`]: specular
//! samples per pixel, the sun's point counts, the pyramid's texel solid
//! angle and levels, what decides where the sun is refined) followed by
//! the sun's coarse points and its fine points. Built with the
//! prefiltered path's resources, whose irradiance map it reads, once per
//! environment; the samples per pixel are rewritten each frame (a setting,
//! nothing is rebuilt).

use bytemuck::{Pod, Zeroable};

use crate::environment::EnvironmentMap;
use crate::environment::prefilter::source_mips;
use crate::environment::sun::{MAX_SUN_COARSE_POINTS, MAX_SUN_POINTS, SunPoint, SunSeparation};
use crate::passes::ibl_prefilter::upload_texture;

/// `FilteredConstants` of ibl_filtered.wgsl, before its points.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FilteredHeader {
    pub samples: u32,
    /// The sun's coarse points (2 × 2 cells), first in the point list.
    pub sun_coarse_points: u32,
    /// The sun's fine points (4 × 4 cells), after the coarse ones.
    pub sun_points: u32,
    pub texel_solid_angle: f32,
    pub max_lod: f32,
    /// A lobe with a sampling α below this (half the sun's radius) always
    /// takes the fine points: it may fall between the coarse ones.
    pub sun_refine_alpha: f32,
    /// Luminance of the sun's whole power (normalized units).
    pub sun_luminance: f32,
    pub _padding: u32,
}

/// `FilteredSunPoint` of ibl_filtered.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct FilteredSunPoint {
    pub(crate) direction: [f32; 4],
    pub(crate) power: [f32; 4],
}

/// The filtered path's resources on the GPU.
pub struct FilteredEnvironment {
    /// The remainder's pyramid.
    pub source_view: wgpu::TextureView,
    /// [`FilteredHeader`], then [`MAX_SUN_COARSE_POINTS`] coarse points and
    /// [`MAX_SUN_POINTS`] fine points.
    pub constants: wgpu::Buffer,
    header: FilteredHeader,
    /// The sun's share of the map's power (0: none found).
    pub sun_power_share: f64,
    /// Bytes of the pyramid.
    pub bytes: u64,
}

impl FilteredEnvironment {
    /// Uploads the pyramid of `split`, `map`'s remainder, and its sun's
    /// points (`map` is what the GPU holds: normalized).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        map: &EnvironmentMap,
        split: &SunSeparation,
    ) -> Self {
        use wgpu::util::DeviceExt as _;
        let mips = source_mips(&split.remainder);
        let levels: Vec<(u32, u32, &[[f32; 4]])> = mips
            .iter()
            .map(|m| (m.width, m.height, m.texels.as_slice()))
            .collect();
        let source = upload_texture(device, queue, "environment remainder", &levels);
        let header = FilteredHeader {
            samples: crate::environment::DEFAULT_FILTERED_SAMPLES,
            sun_coarse_points: split.coarse.len() as u32,
            sun_points: split.points.len() as u32,
            texel_solid_angle: (4.0 * std::f64::consts::PI
                / (f64::from(map.width) * f64::from(map.height)))
                as f32,
            max_lod: (mips.len() - 1) as f32,
            sun_refine_alpha: (0.5 * split.radius) as f32,
            sun_luminance: split.luminance() as f32,
            _padding: 0,
        };
        let gpu_point = |point: &SunPoint| {
            let d = point.direction.map(|c| c as f32);
            let p = point.power.map(|c| c as f32);
            FilteredSunPoint {
                direction: [d[0], d[1], d[2], 0.0],
                power: [p[0], p[1], p[2], 0.0],
            }
        };
        let mut points = [FilteredSunPoint::zeroed(); MAX_SUN_COARSE_POINTS + MAX_SUN_POINTS];
        let (coarse, fine) = points.split_at_mut(split.coarse.len());
        for (slot, point) in coarse.iter_mut().zip(&split.coarse) {
            *slot = gpu_point(point);
        }
        for (slot, point) in fine.iter_mut().zip(&split.points) {
            *slot = gpu_point(point);
        }
        let mut bytes = bytemuck::bytes_of(&header).to_vec();
        bytes.extend_from_slice(bytemuck::cast_slice(&points));
        let constants = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("environment filtered constants"),
            contents: &bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        FilteredEnvironment {
            source_view: source.create_view(&wgpu::TextureViewDescriptor::default()),
            constants,
            header,
            sun_power_share: split.power_share,
            bytes: mips.iter().map(|m| m.texels.len() as u64 * 8).sum(),
        }
    }

    /// Writes the specular samples per pixel.
    pub fn write_samples(&self, queue: &wgpu::Queue, samples: u32) {
        let header = FilteredHeader {
            samples,
            ..self.header
        };
        queue.write_buffer(&self.constants, 0, bytemuck::bytes_of(&header));
    }
}
