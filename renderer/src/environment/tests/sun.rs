//! Tests of `environment/sun.rs`.

use super::*;

fn power(map: &EnvironmentMap) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for row in 0..map.height {
        for column in 0..map.width {
            let t = map.texel(column, row);
            (0..3).for_each(|c| sum[c] += t[c] * map.texel_solid_angle(row));
        }
    }
    sum
}

/// The sky's sun is found where the sky puts it, with about half of the
/// sky's power; remainder + sun is the map's power exactly, and the
/// remainder has no texel near the sun's radiance.
#[test]
fn the_skys_sun_separates_and_keeps_the_power() {
    let sky = crate::environment::EnvironmentMap::sky();
    let split = separate_sun(&sky);
    assert!(!split.points.is_empty() && split.points.len() <= MAX_SUN_POINTS);
    assert!(
        (0.4..0.6).contains(&split.power_share),
        "the sun's share {}",
        split.power_share
    );
    let (whole, rest) = (power(&sky), power(&split.remainder));
    for c in 0..3 {
        let sun: f64 = split.points.iter().map(|p| p.power[c]).sum();
        assert!(
            ((rest[c] + sun) / whole[c] - 1.0).abs() < 1e-9,
            "channel {c}: remainder {} + sun {sun} ≠ map {}",
            rest[c],
            whole[c]
        );
    }
    let brightest_left = split
        .remainder
        .texels
        .iter()
        .map(|t| t[0])
        .fold(0.0f32, f32::max);
    assert!(
        brightest_left < 100.0,
        "the remainder keeps {brightest_left}"
    );
    assert!(
        !split.coarse.is_empty() && split.coarse.len() <= MAX_SUN_COARSE_POINTS,
        "{} coarse points",
        split.coarse.len()
    );
    for c in 0..3 {
        let fine: f64 = split.points.iter().map(|p| p.power[c]).sum();
        let coarse: f64 = split.coarse.iter().map(|p| p.power[c]).sum();
        assert!(
            (coarse / fine - 1.0).abs() < 1e-12,
            "channel {c}: the coarse points carry {coarse} of the fine points' {fine}"
        );
    }
    let radius = split.radius.to_degrees();
    let sky_radius = super::super::sky::SKY_SUN_RADIUS_DEG;
    assert!(
        (sky_radius..2.0 * sky_radius).contains(&radius),
        "the sun's radius {radius}° for a disc of {sky_radius}°"
    );
    let d = super::super::SKY_SUN_DIRECTION;
    for point in split.points.iter().chain(&split.coarse) {
        let cos: f64 = (0..3).map(|c| point.direction[c] * d[c]).sum();
        assert!(
            cos > (4.0f64).to_radians().cos(),
            "a point {cos} off the sun"
        );
    }
}

/// A uniform map and a map without a compact bright region have no sun.
#[test]
fn maps_without_a_compact_bright_source_stay_whole() {
    let uniform = EnvironmentMap::uniform([1.0; 3]);
    assert!(separate_sun(&uniform).points.is_empty());
    assert!(separate_sun(&uniform).coarse.is_empty());
    let mut gradient = EnvironmentMap {
        width: 64,
        height: 32,
        texels: vec![[0.0; 3]; 64 * 32],
    };
    for (i, t) in gradient.texels.iter_mut().enumerate() {
        *t = [1.0 + (i / 64) as f32; 3];
    }
    let split = separate_sun(&gradient);
    assert!(split.points.is_empty(), "a gradient has no sun");
    assert_eq!(split.remainder, gradient);
}
