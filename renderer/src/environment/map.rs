//! The equirectangular radiance map every environment source becomes:
//! linear RGB texels, row 0 at the zenith (v = 0), radiance constant over
//! each texel (nearest-texel lookup, on the GPU as here, so the reference
//! path and the CPU quadrature integrate the same function).

use std::f64::consts::PI;
use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageReader};

use super::EnvironmentSource;
use crate::error::{RendererError, Result};
use crate::loading::TextureLimits;

/// Largest map kept, in texels a side: a larger file is downscaled (with a
/// warning). 2048×1024 holds 8 MiB of f32 texels with their sampling tables.
pub const MAX_ENVIRONMENT_WIDTH: u32 = 2048;
/// See [`MAX_ENVIRONMENT_WIDTH`].
pub const MAX_ENVIRONMENT_HEIGHT: u32 = 1024;

/// Largest texel the GPU holds after [`EnvironmentMap::radiance_scale`]:
/// 2¹⁴, so that the prefiltered path's f16 textures never saturate (the
/// irradiance map holds E, up to π × the brightest texel, below f16's
/// 65,504), and the reference path's Σ estimate² stays far inside f32 at any
/// intensity.
pub const MAX_NORMALIZED_RADIANCE: f32 = 16_384.0;

/// An equirectangular map of linear radiance.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    pub width: u32,
    pub height: u32,
    /// `width * height` linear RGB radiances, row-major, top row first.
    pub texels: Vec<[f32; 3]>,
}

/// (u, v) ∈ [0, 1]² of a unit world direction (DESIGN.md §3.8).
pub fn direction_to_uv(w: [f64; 3]) -> (f64, f64) {
    let u = 0.5 + w[0].atan2(-w[2]) / (2.0 * PI);
    let v = w[1].clamp(-1.0, 1.0).acos() / PI;
    (u, v)
}

/// The unit world direction of (u, v): the inverse of [`direction_to_uv`].
pub fn uv_to_direction(u: f64, v: f64) -> [f64; 3] {
    let theta = PI * v;
    let phi = 2.0 * PI * (u - 0.5);
    let (sin_theta, cos_theta) = theta.sin_cos();
    [sin_theta * phi.sin(), cos_theta, -sin_theta * phi.cos()]
}

impl EnvironmentMap {
    /// One texel covering the sphere: the same radiance everywhere.
    pub fn uniform(rgb: [f32; 3]) -> Self {
        EnvironmentMap {
            width: 1,
            height: 1,
            texels: vec![rgb],
        }
    }

    /// A `width` × `height` map of the radiance function `radiance` of
    /// unit world directions: each texel the mean of `supersamples` ×
    /// `supersamples` evaluations inside it (the procedural sky's).
    pub fn from_radiance(
        (width, height): (u32, u32),
        supersamples: u32,
        radiance: impl Fn([f64; 3]) -> [f64; 3],
    ) -> Self {
        let mut texels = Vec::with_capacity((width * height) as usize);
        let n = f64::from(supersamples);
        for row in 0..height {
            for column in 0..width {
                let mut sum = [0.0; 3];
                for sy in 0..supersamples {
                    for sx in 0..supersamples {
                        let u = (f64::from(column) + (f64::from(sx) + 0.5) / n) / f64::from(width);
                        let v = (f64::from(row) + (f64::from(sy) + 0.5) / n) / f64::from(height);
                        let l = radiance(uv_to_direction(u, v));
                        (0..3).for_each(|i| sum[i] += l[i]);
                    }
                }
                texels.push(sum.map(|s| (s / (n * n)) as f32));
            }
        }
        EnvironmentMap {
            width,
            height,
            texels,
        }
    }

    /// The built-in procedural sky's map (`sky.rs`).
    pub fn sky() -> Self {
        EnvironmentMap::from_radiance(
            (super::sky::SKY_WIDTH, super::sky::SKY_HEIGHT),
            super::sky::SKY_SUPERSAMPLES,
            super::sky::sky_radiance,
        )
    }

    /// The map of `source` (a file through `limits`, like a texture). A
    /// downscaled file adds a warning naming it.
    pub fn from_source(
        source: &EnvironmentSource,
        limits: &TextureLimits,
        warnings: &mut Vec<String>,
    ) -> Result<Self> {
        match source {
            EnvironmentSource::Uniform(rgb) => Ok(EnvironmentMap::uniform(*rgb)),
            EnvironmentSource::Sky => Ok(EnvironmentMap::sky()),
            EnvironmentSource::File(path) => EnvironmentMap::load(path, limits, warnings),
        }
    }

    /// Reads an equirectangular `.hdr` or `.exr` file. Errors name the file
    /// and the cause; non-finite or negative texels become 0 (counted in a
    /// warning), and a map over [`MAX_ENVIRONMENT_WIDTH`] ×
    /// [`MAX_ENVIRONMENT_HEIGHT`] is downscaled (a warning too).
    pub fn load(path: &Path, limits: &TextureLimits, warnings: &mut Vec<String>) -> Result<Self> {
        let fail = |reason: String| RendererError::load(path, reason);
        let bytes = crate::loading::read_limited(path, limits.max_alloc).map_err(fail)?;
        if bytes.is_empty() {
            return Err(fail("empty file".into()));
        }
        let mut reader = ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| fail(format!("cannot read: {e}")))?;
        if reader.format().is_none()
            && let Ok(format) = image::ImageFormat::from_path(path)
        {
            reader.set_format(format);
        }
        match reader.format() {
            Some(image::ImageFormat::Hdr | image::ImageFormat::OpenExr) => {}
            Some(other) => {
                return Err(fail(format!(
                    "{other:?} is not an HDR environment format (expected .hdr or .exr)"
                )));
            }
            None => return Err(fail("unrecognized image format".into())),
        }
        let image = crate::loading::texture::decode_limited(reader, limits)
            .map_err(|e| fail(format!("cannot decode: {e}")))?;
        Ok(EnvironmentMap::from_image(image, path, warnings))
    }

    fn from_image(image: DynamicImage, path: &Path, warnings: &mut Vec<String>) -> Self {
        let (width, height) = (image.width(), image.height());
        let image = if width > MAX_ENVIRONMENT_WIDTH || height > MAX_ENVIRONMENT_HEIGHT {
            let scale = (f64::from(MAX_ENVIRONMENT_WIDTH) / f64::from(width))
                .min(f64::from(MAX_ENVIRONMENT_HEIGHT) / f64::from(height));
            let fit = |side: u32| ((f64::from(side) * scale).floor() as u32).max(1);
            let (w, h) = (fit(width), fit(height));
            warnings.push(format!(
                "{}: {width}×{height} is larger than the {MAX_ENVIRONMENT_WIDTH}×{MAX_ENVIRONMENT_HEIGHT} \
                 environment budget; downscaled to {w}×{h}",
                path.display()
            ));
            image.resize_exact(w, h, image::imageops::FilterType::Triangle)
        } else {
            image
        };
        let rgb = image.into_rgb32f();
        let mut bad = 0usize;
        let texels: Vec<[f32; 3]> = rgb
            .pixels()
            .map(|p| {
                p.0.map(|c| {
                    if c.is_finite() && c >= 0.0 {
                        c
                    } else {
                        bad += 1;
                        0.0
                    }
                })
            })
            .collect();
        if bad > 0 {
            warnings.push(format!(
                "{}: {bad} texel channels were negative, NaN or infinite; they read as 0",
                path.display()
            ));
        }
        EnvironmentMap {
            width: rgb.width(),
            height: rgb.height(),
            texels,
        }
    }

    /// The power of two the GPU divides this map's texels by, so that none
    /// exceeds [`MAX_NORMALIZED_RADIANCE`]: 1 for every map already below
    /// it (the sky, the furnace; their images are unchanged), else the
    /// least power of two that brings the brightest texel down to it. A
    /// power of two divides exactly. The passes multiply their result by it
    /// at the end, saturating at f32's largest value, so radiance of any
    /// finite size stays finite (issue 26 part 5).
    pub fn radiance_scale(&self) -> f32 {
        let brightest = self
            .texels
            .iter()
            .flatten()
            .fold(0.0f32, |most, &c| most.max(c));
        if brightest <= MAX_NORMALIZED_RADIANCE {
            return 1.0;
        }
        let exponent = (f64::from(brightest) / f64::from(MAX_NORMALIZED_RADIANCE))
            .log2()
            .ceil() as i32;
        2.0f32.powi(exponent)
    }

    /// This map with every texel divided by `scale` (see
    /// [`EnvironmentMap::radiance_scale`]).
    pub fn normalized(&self, scale: f32) -> EnvironmentMap {
        EnvironmentMap {
            texels: self.texels.iter().map(|t| t.map(|c| c / scale)).collect(),
            ..self.clone()
        }
    }

    /// The texel (column, row) holding direction `w` (nearest: radiance is
    /// constant over a texel).
    pub fn texel_of(&self, w: [f64; 3]) -> (u32, u32) {
        let (u, v) = direction_to_uv(w);
        let column = ((u * f64::from(self.width)).floor() as i64).rem_euclid(i64::from(self.width));
        let row =
            ((v * f64::from(self.height)).floor() as i64).clamp(0, i64::from(self.height) - 1);
        (column as u32, row as u32)
    }

    /// Radiance in world direction `w` (unit), before intensity and
    /// rotation.
    pub fn radiance(&self, w: [f64; 3]) -> [f64; 3] {
        let (column, row) = self.texel_of(w);
        self.texel(column, row)
    }

    /// Texel (column, row) in f64.
    pub fn texel(&self, column: u32, row: u32) -> [f64; 3] {
        let index = row as usize * self.width as usize + column as usize;
        self.texels[index].map(f64::from)
    }

    /// cos θ at the top and the bottom edge of `row` (θ from +y).
    pub fn row_cosines(&self, row: u32) -> (f64, f64) {
        let top = (PI * f64::from(row) / f64::from(self.height)).cos();
        let bottom = (PI * f64::from(row + 1) / f64::from(self.height)).cos();
        (top, bottom)
    }

    /// Solid angle of one texel of `row`: (2π / width)(cos θ_top − cos θ_bottom).
    pub fn texel_solid_angle(&self, row: u32) -> f64 {
        let (top, bottom) = self.row_cosines(row);
        2.0 * PI / f64::from(self.width) * (top - bottom)
    }
}
