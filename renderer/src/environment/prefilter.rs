//! The CPU half of the prefiltered path (DESIGN.md §3.8): the
//! environment's irradiance as a small equirectangular map
//! ([`IrradianceMap`]), and the box-filtered mip pyramid of the map ([`source_mips`]) that the GPU prefilter
//! (`passes/ibl_prefilter.rs`) samples with filtered importance sampling.
//! The prefiltered chain's shape (levels, sizes, roughness per level) is
//! declared here and exported to WGSL.

use std::f64::consts::PI;

use super::map::{EnvironmentMap, uv_to_direction};

/// Levels of the prefiltered radiance chain; level i holds the GGX-filtered
/// radiance at roughness r = i / (levels − 1) (α = r²).
pub const PREFILTER_LEVELS: u32 = 6;
/// Width × height of level 0 (each next level halves both).
pub const PREFILTER_BASE_WIDTH: u32 = 256;
pub const PREFILTER_BASE_HEIGHT: u32 = 128;
/// GGX samples per texel of a level above 0.
pub const PREFILTER_SAMPLES: u32 = 128;
/// Largest radiance the f16 chain holds (f16's largest finite value).
pub const PREFILTER_MAX_RADIANCE: f32 = 65504.0;

/// `(WGSL name, value)` of the chain's constants.
pub fn wgsl_u32_constants() -> [(&'static str, u32); 3] {
    [
        ("PREFILTER_LEVELS", PREFILTER_LEVELS),
        ("PREFILTER_SAMPLES", PREFILTER_SAMPLES),
        ("IRRADIANCE_HEIGHT", IRRADIANCE_HEIGHT),
    ]
}

/// Roughness r of chain level `level`.
pub fn level_roughness(level: u32) -> f32 {
    level as f32 / (PREFILTER_LEVELS - 1) as f32
}

/// Size of chain level `level`.
pub fn level_size(level: u32) -> (u32, u32) {
    (
        (PREFILTER_BASE_WIDTH >> level).max(1),
        (PREFILTER_BASE_HEIGHT >> level).max(1),
    )
}

/// Width × height of the irradiance map (the cosine lobe is broad: this
/// resolves it; bilinear lookups fill in between). Its rows sit at
/// θ = π·row/(height − 1), poles included (a floor faces the zenith: a
/// row half a texel off it was measured 3.7 % low there under the sky).
pub const IRRADIANCE_WIDTH: u32 = 64;
pub const IRRADIANCE_HEIGHT: u32 = 32;
/// The irradiance convolution reads the source mip no wider than this
/// (box-filtered, so a small sun keeps its power), and a coarser source is
/// resampled up to [`IRRADIANCE_MIN_SOURCE`] so each texel is integrated
/// over its area, not at its centre (the 1 × 1 uniform map).
const IRRADIANCE_MAX_SOURCE_WIDTH: u32 = 256;
const IRRADIANCE_MIN_SOURCE: (u32, u32) = (128, 64);

/// Irradiance `E(n) = ∫ L(l) max(n·l, 0) dl` on an equirectangular grid of
/// unit source-map directions n (before intensity and rotation), by direct
/// summation over a box-filtered source: exact up to the source's texels.
/// (SH9 was tried first: under the sky, whose sun carries half the power,
/// its ringing was 20–35 % of a Lambertian sphere's reference radiance on
/// the side away from the sun.)
#[derive(Clone, Debug, PartialEq)]
pub struct IrradianceMap {
    pub width: u32,
    pub height: u32,
    /// RGBA (A = 1), row-major, top row first.
    pub texels: Vec<[f32; 4]>,
}

impl IrradianceMap {
    /// Convolves `map` with the clamped cosine.
    pub fn convolve(map: &EnvironmentMap) -> Self {
        let mips = source_mips(map);
        let level = mips
            .iter()
            .find(|l| l.width <= IRRADIANCE_MAX_SOURCE_WIDTH)
            .unwrap_or(&mips[mips.len() - 1]);
        let (width, height) = (
            level.width.max(IRRADIANCE_MIN_SOURCE.0),
            level.height.max(IRRADIANCE_MIN_SOURCE.1),
        );
        // (direction, radiance × solid angle) of every source texel.
        let mut sources = Vec::with_capacity((width * height) as usize);
        for row in 0..height {
            let top = (PI * f64::from(row) / f64::from(height)).cos();
            let bottom = (PI * f64::from(row + 1) / f64::from(height)).cos();
            let solid_angle = 2.0 * PI / f64::from(width) * (top - bottom);
            let v = (f64::from(row) + 0.5) / f64::from(height);
            let level_row = (row * level.height / height).min(level.height - 1);
            for column in 0..width {
                let u = (f64::from(column) + 0.5) / f64::from(width);
                let level_column = (column * level.width / width).min(level.width - 1);
                let texel = level.texels[(level_row * level.width + level_column) as usize];
                let weight = [0, 1, 2].map(|c| f64::from(texel[c]) * solid_angle);
                if weight.iter().any(|w| *w > 0.0) {
                    sources.push((uv_to_direction(u, v), weight));
                }
            }
        }
        let mut texels = Vec::with_capacity((IRRADIANCE_WIDTH * IRRADIANCE_HEIGHT) as usize);
        for row in 0..IRRADIANCE_HEIGHT {
            for column in 0..IRRADIANCE_WIDTH {
                // Rows at θ = π·row/(H − 1): the first and last are the poles.
                let n = uv_to_direction(
                    (f64::from(column) + 0.5) / f64::from(IRRADIANCE_WIDTH),
                    f64::from(row) / f64::from(IRRADIANCE_HEIGHT - 1),
                );
                let mut e = [0.0f64; 3];
                for (l, weight) in &sources {
                    let cosine = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
                    if cosine > 0.0 {
                        for c in 0..3 {
                            e[c] += weight[c] * cosine;
                        }
                    }
                }
                let clamp = |v: f64| (v as f32).clamp(0.0, PREFILTER_MAX_RADIANCE);
                texels.push([clamp(e[0]), clamp(e[1]), clamp(e[2]), 1.0]);
            }
        }
        IrradianceMap {
            width: IRRADIANCE_WIDTH,
            height: IRRADIANCE_HEIGHT,
            texels,
        }
    }

    /// E(n) for a unit source-map direction n, bilinear (the mirror of
    /// `ibl_irradiance` in ibl_prefiltered.wgsl): columns at their centres,
    /// wrapping; rows at θ = π·row/(H − 1), so the poles are exact.
    pub fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        let (u, v) = super::map::direction_to_uv(n);
        let x = u * f64::from(self.width) - 0.5;
        let y = (v * f64::from(self.height - 1)).clamp(0.0, f64::from(self.height - 1));
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let w = i64::from(self.width);
        let at = |column: i64, row: f64| {
            let column = column.rem_euclid(w) as usize;
            let row = (row as usize).min(self.height as usize - 1);
            self.texels[row * self.width as usize + column].map(f64::from)
        };
        let (c0, c1) = (x0 as i64, x0 as i64 + 1);
        let mut out = [0.0; 3];
        for (c, value) in out.iter_mut().enumerate() {
            let top = at(c0, y0)[c] * (1.0 - fx) + at(c1, y0)[c] * fx;
            let bottom = at(c0, y0 + 1.0)[c] * (1.0 - fx) + at(c1, y0 + 1.0)[c] * fx;
            *value = top * (1.0 - fy) + bottom * fy;
        }
        out
    }
}

/// One level of the source pyramid: linear RGBA radiance, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceLevel {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
}

/// The map and its 2 × 2 box-filtered mips down to 1 × 1 (a side of 1
/// stays 1), radiance clamped to [`PREFILTER_MAX_RADIANCE`].
pub fn source_mips(map: &EnvironmentMap) -> Vec<SourceLevel> {
    let clamp = |v: f32| {
        if v.is_finite() {
            v.clamp(0.0, PREFILTER_MAX_RADIANCE)
        } else {
            0.0
        }
    };
    let mut levels = vec![SourceLevel {
        width: map.width,
        height: map.height,
        texels: map
            .texels
            .iter()
            .map(|t| [clamp(t[0]), clamp(t[1]), clamp(t[2]), 1.0])
            .collect(),
    }];
    while let Some(last) = levels.last()
        && (last.width > 1 || last.height > 1)
    {
        let (width, height) = ((last.width / 2).max(1), (last.height / 2).max(1));
        let at = |x: u32, y: u32| {
            let (x, y) = (x.min(last.width - 1), y.min(last.height - 1));
            last.texels[(y * last.width + x) as usize]
        };
        let mut texels = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            for x in 0..width {
                let (sx, sy) = (x * last.width / width, y * last.height / height);
                let (dx, dy) = (u32::from(last.width > 1), u32::from(last.height > 1));
                let quad = [
                    at(sx, sy),
                    at(sx + dx, sy),
                    at(sx, sy + dy),
                    at(sx + dx, sy + dy),
                ];
                let mut sum = [0.0f32; 4];
                for texel in quad {
                    for c in 0..4 {
                        sum[c] += 0.25 * texel[c];
                    }
                }
                texels.push(sum);
            }
        }
        levels.push(SourceLevel {
            width,
            height,
            texels,
        });
    }
    levels
}

#[cfg(test)]
#[path = "tests/prefilter.rs"]
mod tests;
