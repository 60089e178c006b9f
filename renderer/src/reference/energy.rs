//! Directional albedo of the CPU reference BRDFs (issue 4, item 5):
//! `A(θi) = ∫ f(l, v) cos θv dω_v` over the outgoing hemisphere, for light
//! arriving from `l` at polar angle θi. `A ≤ 1` is energy conservation; the
//! models that break it are measured in `docs/accuracy-brdf.md`.
//!
//! # Quadrature
//! The integral is taken over the half vector `h` instead of `v`
//! (`v = 2(l·h)h − l`, `dω_v = 4 (l·h) dω_h`), because every lobe of
//! DESIGN.md §3.4 is a function of θh centred on `n`: it stays at the same
//! place for every θi and every roughness. For each of `2·samples` azimuths
//! φh (midpoint rule, spectrally accurate for a smooth periodic integrand),
//! the polar range where `v` stays above the horizon, `θh ∈ [0, θmax(φh))`,
//! is found by bisection, so the horizon cut is integrated exactly instead of
//! being sampled. Over that range θh = θmax·u² with `samples` midpoint nodes
//! in u: the substitution crowds nodes near θh = 0, where the sharp lobes
//! (α = 0.005, exponent 10⁴) live, and keeps the integrand smooth in u, so
//! the error falls as 1/samples². Deterministic: no random numbers.
//!
//! The shading frame is `n = +z, t = +x, b = +y`; `l` lies in the xz-plane
//! (azimuth 0), so anisotropic Ward's αx is the roughness across the plane of
//! incidence's tangent `t`.

use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};

use super::brdf::brdf_eval;
use crate::brdf_params::BrdfParams;

/// Bisection steps for the horizon angle θmax(φh): 2⁻⁶⁰ of π/2, far below
/// any quadrature step.
const HORIZON_BISECTION_STEPS: usize = 60;

/// The half vector at polar angle `theta` and azimuth `(cos φ, sin φ)`.
fn half_vector(theta: f64, (cos_phi, sin_phi): (f64, f64)) -> DVec3 {
    let (s, c) = theta.sin_cos();
    DVec3::new(s * cos_phi, s * sin_phi, c)
}

/// `n·v` of the mirror of `l` about `h` (n = +z): `2(l·h)(n·h) − n·l`.
fn reflected_cosine(l: DVec3, h: DVec3) -> f64 {
    2.0 * l.dot(h) * h.z - l.z
}

/// The largest θh along azimuth `phi` whose reflected `v` is above the
/// horizon. At θh = 0 (h = n) `n·v = n·l > 0`; at θh = π/2 `n·v = −n·l < 0`;
/// `n·v` falls monotonically in between, so bisection finds the one crossing.
fn horizon_theta(l: DVec3, phi: (f64, f64)) -> f64 {
    let (mut lo, mut hi) = (0.0, FRAC_PI_2);
    for _ in 0..HORIZON_BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if reflected_cosine(l, half_vector(mid, phi)) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Directional albedo `∫ f(l, v) cos θv dω_v` of `params` (per RGB channel)
/// for light at polar angle `theta_i` (radians, in [0, π/2)), with the CPU
/// reference [`brdf_eval`] in the frame `n = +z, t = +x, b = +y`.
///
/// `samples` is the number of polar nodes; `2·samples` azimuths are used, so
/// the cost is `2·samples²` BRDF evaluations. 256 resolves every lobe the
/// parameter clamps allow to better than 1e-4 (see `docs/accuracy-brdf.md`).
/// Returns zeros for `samples == 0` or a `theta_i` that leaves no light
/// above the surface (n·l ≤ 0, NaN).
pub fn directional_albedo(params: &BrdfParams, theta_i: f64, samples: usize) -> [f64; 3] {
    directional_albedo_towards(
        params,
        DVec3::new(theta_i.sin(), 0.0, theta_i.cos()),
        samples,
    )
}

/// [`directional_albedo`] for light from any unit direction `l` of the
/// shading frame (n = +z, t = +x, b = +y): an anisotropic lobe's albedo
/// depends on the azimuth of `l` too. Zeros where `l.z ≤ 0`.
pub fn directional_albedo_towards(params: &BrdfParams, l: DVec3, samples: usize) -> [f64; 3] {
    if samples == 0 || !(l.z > 0.0) {
        return [0.0; 3];
    }
    let (n, t, b) = (DVec3::Z, DVec3::X, DVec3::Y);
    let azimuths = 2 * samples;
    let d_phi = 2.0 * PI / azimuths as f64;
    let d_u = 1.0 / samples as f64;
    let mut sum = DVec3::ZERO;
    for j in 0..azimuths {
        let phi = (j as f64 + 0.5) * d_phi;
        let phi = phi.sin_cos();
        let phi = (phi.1, phi.0);
        let theta_max = horizon_theta(l, phi);
        let mut ring = DVec3::ZERO;
        for k in 0..samples {
            let u = (k as f64 + 0.5) * d_u;
            let theta = theta_max * u * u;
            // dθ = 2 θmax u du.
            let jacobian = 2.0 * theta_max * u;
            let h = half_vector(theta, phi);
            let lh = l.dot(h);
            let v = 2.0 * lh * h - l;
            let nv = v.z;
            if !(nv > 0.0) {
                continue;
            }
            let f = brdf_eval(params, n, t, b, l, v);
            // f cos θv · dω_v, dω_v = 4 (l·h) sin θh dθh dφh.
            ring += f * (nv * 4.0 * lh * theta.sin() * jacobian);
        }
        sum += ring;
    }
    (sum * (d_u * d_phi)).to_array()
}

/// The radiance reflected towards the unit direction `v` of the shading
/// frame under uniform unit light, `∫ f(l, v) cos θl dω_l`: the white
/// furnace's value. Every single-scattering lobe is reciprocal, so this is
/// [`directional_albedo_towards`] of `v`; GGX's multiple-scattering
/// compensation is a factor of the view alone (`brdf_multiscatter.rs`),
/// applied to the lobe's part of it (the diffuse term's albedo is kd).
pub fn furnace_albedo_towards(params: &BrdfParams, v: DVec3, samples: usize) -> [f64; 3] {
    let single = BrdfParams {
        multiscatter: false,
        ..*params
    };
    let albedo = DVec3::from_array(directional_albedo_towards(&single, v, samples));
    if !params.uses_multiscatter() {
        return albedo.to_array();
    }
    let clamped = super::brdf::brdf_clamp_params(params);
    let kd = DVec3::from_array(clamped.diffuse);
    let ks = DVec3::from_array(clamped.specular);
    let factor = crate::brdf_multiscatter::compensation(
        ks,
        v.z.max(crate::brdf_guards::MIN_COSINE),
        clamped.alpha_x,
        clamped.alpha_y,
    );
    (kd + (albedo - kd) * factor).to_array()
}

#[cfg(test)]
#[path = "tests/energy.rs"]
mod tests;
