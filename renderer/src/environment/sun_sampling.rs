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
mod tests {
    use super::*;
    use crate::environment::sun::separate_sun;

    /// The sky's sun becomes a table of its texels whose excess plus the
    /// remainder is the map, and whose density integrates to 1.
    #[test]
    fn the_sun_table_is_the_map_minus_the_remainder() {
        let map = crate::environment::EnvironmentMap::sky();
        let split = separate_sun(&map);
        let sun = SunTexels::new(&map, &split.remainder);
        assert!(
            sun.texels.len() > 4,
            "the sky's sun has {} texels of excess",
            sun.texels.len()
        );
        for t in &sun.texels {
            let whole = map.texels[t.index as usize];
            let rest = split.remainder.texels[t.index as usize];
            for c in 0..3 {
                let sum = f64::from(rest[c]) + t.excess[c];
                assert!(
                    (sum - f64::from(whole[c])).abs() <= 1e-6 * f64::from(whole[c]).max(1.0),
                    "texel {} channel {c}: remainder {} + excess {} ≠ map {}",
                    t.index,
                    rest[c],
                    t.excess[c],
                    whole[c]
                );
            }
        }
        let integral: f64 = sun
            .texels
            .iter()
            .map(|t| sun.pdf(t.index) * map.texel_solid_angle(t.index / map.width))
            .sum();
        assert!(
            (integral - 1.0).abs() < 1e-9,
            "the sun's density integrates to {integral}"
        );
        let map_power: f64 = (0..map.texels.len() as u32)
            .map(|i| {
                luminance(map.texels[i as usize].map(f64::from))
                    * map.texel_solid_angle(i / map.width)
            })
            .sum();
        let share = sun.total / map_power;
        assert!(
            (share / split.power_share - 1.0).abs() < 1e-4,
            "the sun's table holds {share} of the power, the separation {}",
            split.power_share
        );
    }

    /// A map without a sun gives an empty table: the reference path then
    /// samples the whole map alone.
    #[test]
    fn a_map_without_a_sun_has_no_sun_texels() {
        let map = EnvironmentMap::uniform([1.0, 1.0, 1.0]);
        let split = separate_sun(&map);
        let sun = SunTexels::new(&map, &split.remainder);
        assert!(sun.texels.is_empty() && sun.cdf.is_empty(), "{sun:?}");
        assert_eq!(sun.pdf(0), 0.0);
    }
}
