//! The reference's reference for environment light (issue 13, item 2): the
//! radiance a surface point reflects from an environment,
//! L_o(v) = ∫ f(l, v) L_env(l) max(n·l, 0) dl, by deterministic quadrature
//! over the map's texels in f64. Each texel is split into `subdivisions²`
//! cells of equal solid angle (equal steps in φ and in cos θ) and the
//! integrand is taken at each cell's centre; the map's radiance is constant
//! over a texel (nearest lookup), so only f · cos varies inside one.
//!
//! Directions are world space (+y up); the environment's intensity and
//! rotation apply as in [`crate::environment::Environment`].

use glam::DVec3;

use super::brdf::brdf_eval;
use crate::brdf_params::BrdfParams;
use crate::environment::{Environment, EnvironmentMap};

/// The surface a quadrature shades: world-space unit vectors.
#[derive(Clone, Copy, Debug)]
pub struct ShadingFrame {
    pub n: DVec3,
    pub t: DVec3,
    pub b: DVec3,
    /// Towards the eye.
    pub v: DVec3,
}

/// L_o(v) from `environment` (its map `map`), by quadrature with
/// `subdivisions²` cells per texel.
pub fn reflected_radiance(
    params: &BrdfParams,
    frame: ShadingFrame,
    environment: &Environment,
    map: &EnvironmentMap,
    subdivisions: u32,
) -> [f64; 3] {
    let n_cells = subdivisions.max(1);
    let cells = f64::from(n_cells);
    let d_phi = 2.0 * std::f64::consts::PI / (f64::from(map.width) * cells);
    // The inverse of Environment::source_direction: source → world.
    let (s, c) = f64::from(environment.rotation_deg).to_radians().sin_cos();
    let to_world = |w: [f64; 3]| DVec3::new(c * w[0] + s * w[2], w[1], -s * w[0] + c * w[2]);
    let mut sum = DVec3::ZERO;
    for row in 0..map.height {
        let (top, bottom) = map.row_cosines(row);
        let d_cos = (top - bottom) / cells;
        let mut row_sum = DVec3::ZERO;
        for k in 0..n_cells {
            let cos_theta = top - (f64::from(k) + 0.5) * d_cos;
            let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
            for column in 0..map.width {
                let radiance = DVec3::from_array(map.texel(column, row));
                if radiance == DVec3::ZERO {
                    continue;
                }
                let mut texel_sum = DVec3::ZERO;
                for m in 0..n_cells {
                    let u =
                        (f64::from(column) + (f64::from(m) + 0.5) / cells) / f64::from(map.width);
                    let phi = 2.0 * std::f64::consts::PI * (u - 0.5);
                    let l = to_world([sin_theta * phi.sin(), cos_theta, -sin_theta * phi.cos()]);
                    let nl = frame.n.dot(l);
                    if nl > 0.0 {
                        texel_sum += brdf_eval(params, frame.n, frame.t, frame.b, l, frame.v) * nl;
                    }
                }
                row_sum += texel_sum * radiance;
            }
        }
        // Every cell of the row spans d_phi × d_cos steradians.
        sum += row_sum * (d_phi * d_cos);
    }
    (sum * f64::from(environment.intensity)).to_array()
}
