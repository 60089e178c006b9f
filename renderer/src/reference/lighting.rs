//! The point-light model of DESIGN.md §3.4 in f64: a mirror of
//! `shaders/lighting.wgsl` (same names, same guards; the reasons are there).

use glam::DVec3;

use super::brdf::brdf_eval;
use crate::brdf_guards::MIN_DISTANCE_SQUARED;
use crate::brdf_params::BrdfParams;

/// A point light with finite range, in eye space (WGSL `PointLight`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Eye-space position.
    pub position: DVec3,
    /// Range r: nothing is lit at distance ≥ r.
    pub range: f64,
    /// Linear RGB colour c.
    pub color: DVec3,
    /// Intensity I.
    pub intensity: f64,
}

/// E = I · c · clamp(1 − (d/r)⁴, 0, 1)² / max(d², 1e-4); 0 when r is not > 0.
pub fn light_irradiance(light: &PointLight, position: DVec3) -> DVec3 {
    if !(light.range > 0.0) {
        return DVec3::ZERO;
    }
    let to_light = light.position - position;
    let d2 = to_light.dot(to_light);
    let q = d2 / (light.range * light.range);
    let window = (1.0 - q * q).clamp(0.0, 1.0);
    light.intensity * light.color * (window * window) / d2.max(MIN_DISTANCE_SQUARED)
}

/// f(l, v) · E · max(n·l, 0) for one light; 0 unless n·l > 0 and the
/// point is within the light's range (the range test comes before the
/// BRDF, as in lighting.wgsl: beyond it the window is 0 anyway).
pub fn light_contribution(
    p: &BrdfParams,
    light: &PointLight,
    position: DVec3,
    n: DVec3,
    t: DVec3,
    b: DVec3,
    v: DVec3,
) -> DVec3 {
    let to_light = light.position - position;
    let d2 = to_light.dot(to_light);
    if !(n.dot(to_light) > 0.0) || !(d2 > 0.0) || !(d2 < light.range * light.range) {
        return DVec3::ZERO;
    }
    let l = to_light / d2.sqrt();
    let nl = n.dot(l).max(0.0);
    brdf_eval(p, n, t, b, l, v) * light_irradiance(light, position) * nl
}
