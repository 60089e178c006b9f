//! The CPU half of the prefiltered path (DESIGN.md §3.8): the
//! environment's irradiance as nine spherical-harmonic coefficients
//! ([`IrradianceSh`], Ramamoorthi & Hanrahan 2001), and the box-filtered
//! mip pyramid of the map ([`source_mips`]) that the GPU prefilter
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
pub fn wgsl_u32_constants() -> [(&'static str, u32); 2] {
    [
        ("PREFILTER_LEVELS", PREFILTER_LEVELS),
        ("PREFILTER_SAMPLES", PREFILTER_SAMPLES),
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

/// The real spherical harmonics Y_lm, l ≤ 2, without their normalization:
/// 1, y, z, x, xy, yz, 3z² − 1, xz, x² − y² (the GPU evaluates these
/// polynomials; the normalization is folded into the coefficients).
fn sh_polynomials([x, y, z]: [f64; 3]) -> [f64; 9] {
    [
        1.0,
        y,
        z,
        x,
        x * y,
        y * z,
        3.0 * z * z - 1.0,
        x * z,
        x * x - y * y,
    ]
}

/// The normalization constant of each Y_lm above.
const SH_NORMALIZATION: [f64; 9] = [
    0.282_094_791_773_878_1,
    0.488_602_511_902_919_9,
    0.488_602_511_902_919_9,
    0.488_602_511_902_919_9,
    1.092_548_430_592_079_3,
    1.092_548_430_592_079_3,
    0.315_391_565_252_52,
    1.092_548_430_592_079_3,
    0.546_274_215_296_039_6,
];

/// The cosine lobe's convolution per band: π, 2π/3, π/4.
const SH_COSINE_BAND: [f64; 3] = [PI, 2.0 * PI / 3.0, PI / 4.0];

fn band(index: usize) -> usize {
    match index {
        0 => 0,
        1..=3 => 1,
        _ => 2,
    }
}

/// Irradiance `E(n) = ∫ L(l) max(n·l, 0) dl` in nine coefficients: `E(n) =
/// Σ coefficient_k · polynomial_k(n)` for a unit source-map direction n
/// (before intensity and rotation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IrradianceSh {
    pub coefficients: [[f64; 3]; 9],
}

impl IrradianceSh {
    /// Projects `map` onto the nine harmonics. Each texel is integrated by
    /// a midpoint rule in (cos θ, φ) with enough nodes that a coarse map
    /// (the 1 × 1 uniform one) is integrated over its area, not at its
    /// centre.
    pub fn project(map: &EnvironmentMap) -> Self {
        let nodes = 64u32.div_ceil(map.height).max(1);
        let mut projected = [[0.0f64; 3]; 9];
        for row in 0..map.height {
            let (top, bottom) = map.row_cosines(row);
            let weight = map.texel_solid_angle(row) / f64::from(nodes * nodes);
            for column in 0..map.width {
                let radiance = map.texel(column, row);
                for a in 0..nodes {
                    let cos_theta = top + (bottom - top) * (f64::from(a) + 0.5) / f64::from(nodes);
                    let v = cos_theta.clamp(-1.0, 1.0).acos() / PI;
                    for b in 0..nodes {
                        let u = (f64::from(column) + (f64::from(b) + 0.5) / f64::from(nodes))
                            / f64::from(map.width);
                        let y = sh_polynomials(uv_to_direction(u, v));
                        for k in 0..9 {
                            for c in 0..3 {
                                projected[k][c] += radiance[c] * y[k] * weight;
                            }
                        }
                    }
                }
            }
        }
        let mut coefficients = [[0.0; 3]; 9];
        for k in 0..9 {
            // L_lm = N_k ∫ L poly_k; E = Σ Â_l L_lm N_k poly_k.
            let scale = SH_COSINE_BAND[band(k)] * SH_NORMALIZATION[k] * SH_NORMALIZATION[k];
            coefficients[k] = projected[k].map(|p| p * scale);
        }
        IrradianceSh { coefficients }
    }

    /// E(n) for a unit source-map direction n.
    pub fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        let y = sh_polynomials(n);
        [0, 1, 2].map(|c| {
            self.coefficients
                .iter()
                .zip(y)
                .map(|(coefficient, poly)| coefficient[c] * poly)
                .sum()
        })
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
mod tests {
    use super::*;

    #[test]
    fn uniform_radiance_has_irradiance_pi_in_every_direction() {
        let sh = IrradianceSh::project(&EnvironmentMap::uniform([1.0, 0.5, 2.0]));
        for n in [
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0],
            [0.6, -0.8, 0.0],
        ] {
            let e = sh.irradiance(n);
            for (got, want) in e.iter().zip([1.0, 0.5, 2.0]) {
                assert!(
                    (got - PI * want).abs() < 1e-3 * PI * want,
                    "E({n:?}) = {got}, want π·{want}"
                );
            }
        }
    }

    #[test]
    fn a_bright_upper_hemisphere_lights_up_facing_normals_more() {
        // L = 1 above the horizon, 0 below: E(up) = π, E(down) = 0 and
        // E(horizontal) = π/2; SH9 rings near the step (the 9-term
        // truncation), within 0.1 π of these.
        let (w, h) = (64, 32);
        let texels = (0..h)
            .flat_map(|row| (0..w).map(move |_| if row < h / 2 { [1.0; 3] } else { [0.0; 3] }))
            .collect();
        let map = EnvironmentMap {
            width: w,
            height: h,
            texels,
        };
        let sh = IrradianceSh::project(&map);
        for (n, want) in [
            ([0.0, 1.0, 0.0], PI),
            ([0.0, -1.0, 0.0], 0.0),
            ([1.0, 0.0, 0.0], PI / 2.0),
        ] {
            let got = sh.irradiance(n)[0];
            assert!(
                (got - want).abs() < 0.1 * PI,
                "E({n:?}) = {got}, want {want}"
            );
        }
    }

    #[test]
    fn mips_halve_down_to_one_texel_and_keep_the_mean() {
        let map = EnvironmentMap {
            width: 8,
            height: 2,
            texels: (0..16).map(|i| [i as f32, 1.0, 0.0]).collect(),
        };
        let levels = source_mips(&map);
        let sizes: Vec<(u32, u32)> = levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(8, 2), (4, 1), (2, 1), (1, 1)]);
        let last = &levels[levels.len() - 1].texels[0];
        assert!((last[0] - 7.5).abs() < 1e-5, "mean {}", last[0]);
        assert_eq!(last[1], 1.0);
    }
}
