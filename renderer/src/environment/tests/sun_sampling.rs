//! Tests of `environment/sun_sampling.rs`.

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
            luminance(map.texels[i as usize].map(f64::from)) * map.texel_solid_angle(i / map.width)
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
