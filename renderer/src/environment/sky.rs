//! The built-in procedural sky: an HDR environment with a sun, made on the
//! CPU at load time as a [`SKY_WIDTH`] × [`SKY_HEIGHT`] map. Not a physical
//! sky model (no scattering is simulated); a shape chosen so that materials
//! read under it as under a clear day:
//!
//! - above the horizon, a gradient from a bright, pale horizon
//!   ([`SKY_HORIZON`]) to a deeper blue zenith ([`SKY_ZENITH`]), blended by
//!   √(ω·y), plus a glow around the sun, [`SKY_SUN_GLOW`] × e^(−γ / [`SKY_GLOW_WIDTH`])
//!   for the angle γ (radians) to the sun;
//! - the sun, a disc of angular radius [`SKY_SUN_RADIUS_DEG`] and radiance
//!   [`SKY_SUN_RADIANCE`], about 2,000× the sky and half of the
//!   map's power: the dynamic range that makes glossy and anisotropic lobes
//!   show as highlights;
//! - below the horizon, a dim ground ([`SKY_GROUND`]), reached through a
//!   thin blend band ([`SKY_HORIZON_BLEND`] in ω·y) so the horizon has no
//!   hard edge.
//!
//! Each texel is the mean of 4 × 4 evaluations inside it, so the sun's
//! rim is antialiased and its power on the map is the disc's power (the
//! map is made by `EnvironmentMap::from_radiance` from [`sky_radiance`]).

/// Map size of the sky: 0.7° per texel, about 25 texels in the sun.
pub const SKY_WIDTH: u32 = 512;
/// See [`SKY_WIDTH`].
pub const SKY_HEIGHT: u32 = 256;
/// Unit world direction to the sun: 35° above the horizon.
pub const SKY_SUN_DIRECTION: [f64; 3] = [0.579_228_5, 0.573_576_4, -0.579_228_5];
/// Angular radius of the sun's disc, degrees (the real sun's is 0.27°;
/// a larger disc is resolved by the map).
pub const SKY_SUN_RADIUS_DEG: f64 = 2.0;
/// Radiance of the sun's disc.
pub const SKY_SUN_RADIANCE: [f64; 3] = [2000.0, 1870.0, 1670.0];
/// Radiance at the horizon, and at the zenith.
pub const SKY_HORIZON: [f64; 3] = [1.1, 1.15, 1.2];
pub const SKY_ZENITH: [f64; 3] = [0.25, 0.45, 0.95];
/// Peak radiance of the glow around the sun, and its angular width (radians).
pub const SKY_SUN_GLOW: [f64; 3] = [3.0, 2.6, 2.0];
pub const SKY_GLOW_WIDTH: f64 = 0.12;
/// Radiance of the ground (below the horizon).
pub const SKY_GROUND: [f64; 3] = [0.22, 0.2, 0.18];
/// Width in ω·y of the blend from ground to sky.
pub const SKY_HORIZON_BLEND: f64 = 0.02;
/// Evaluations per texel side (`EnvironmentMap::from_radiance`).
pub const SKY_SUPERSAMPLES: u32 = 4;

fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
}

/// The sky's radiance in unit world direction `w`.
pub fn sky_radiance(w: [f64; 3]) -> [f64; 3] {
    let cos_sun = (0..3).map(|i| w[i] * SKY_SUN_DIRECTION[i]).sum::<f64>();
    let gamma = cos_sun.clamp(-1.0, 1.0).acos();
    if gamma <= SKY_SUN_RADIUS_DEG.to_radians() && w[1] > 0.0 {
        return SKY_SUN_RADIANCE;
    }
    let up = w[1].max(0.0);
    let glow = (-gamma / SKY_GLOW_WIDTH).exp();
    let gradient = mix(SKY_HORIZON, SKY_ZENITH, up.sqrt());
    let sky = [0, 1, 2].map(|i| gradient[i] + SKY_SUN_GLOW[i] * glow);
    let t = ((w[1] + SKY_HORIZON_BLEND) / SKY_HORIZON_BLEND).clamp(0.0, 1.0);
    mix(SKY_GROUND, sky, t)
}
