//! The reference path's own sampling of a separated sun (issue 26 part 3):
//! the map is the remainder plus the sun's excess over it, texel by texel
//! ([`super::sun::separate_sun`]), so the reflected radiance is the sum of
//! two integrals. The reference path (`shaders/ibl_reference.wgsl`) takes
//! one sample of each per sample, each combined with the BRDF sample by
//! multiple importance sampling: the remainder from its own
//! [`super::EnvironmentDistribution`], the sun from [`SunTexels`]. A sun
//! drawn in every sample, rather than in about half of them by the mixture
//! of one table over the whole map, leaves the sky's smooth remainder as
//! the noise. Both are exact in texels: nothing is approximated, so the
//! estimate converges to the same image.

use super::map::EnvironmentMap;
use super::sampling::luminance;

/// One texel of the sun: its index in the map (row-major) and the radiance
/// it holds above the remainder (rgb, > 0 in luminance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunTexel {
    pub index: u32,
    pub excess: [f64; 3],
}

/// The sun's texels with a table to draw one ∝ luminance(excess) × solid
/// angle, then a direction uniform in solid angle inside it (as
/// [`super::EnvironmentDistribution`] does over the whole map).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SunTexels {
    pub texels: Vec<SunTexel>,
    /// `texels.len() + 1` entries, 0 first, 1 last (empty without a sun).
    pub cdf: Vec<f64>,
    /// Σ luminance(excess) × solid angle over the texels.
    pub total: f64,
}

impl SunTexels {
    /// The texels where `map` exceeds `remainder` (none: an empty table).
    pub fn new(map: &EnvironmentMap, remainder: &EnvironmentMap) -> Self {
        let mut texels = Vec::new();
        let mut cdf = vec![0.0];
        let mut total = 0.0;
        for (index, (whole, rest)) in map.texels.iter().zip(&remainder.texels).enumerate() {
            let excess = [0, 1, 2].map(|c| (f64::from(whole[c]) - f64::from(rest[c])).max(0.0));
            let weight = luminance(excess);
            if weight > 0.0 {
                let row = index as u32 / map.width;
                total += weight * map.texel_solid_angle(row);
                cdf.push(total);
                texels.push(SunTexel {
                    index: index as u32,
                    excess,
                });
            }
        }
        if texels.is_empty() {
            return SunTexels::default();
        }
        for c in &mut cdf {
            *c /= total;
        }
        SunTexels { texels, cdf, total }
    }

    /// The density (per steradian) of drawing a direction in map texel
    /// `index`: luminance(excess) / total there, 0 off the sun.
    pub fn pdf(&self, index: u32) -> f64 {
        match self.texels.binary_search_by_key(&index, |t| t.index) {
            Ok(slot) => luminance(self.texels[slot].excess) / self.total,
            Err(_) => 0.0,
        }
    }
}

#[cfg(test)]
#[path = "tests/sun_sampling.rs"]
mod tests;
