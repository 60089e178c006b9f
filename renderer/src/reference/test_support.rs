//! Test helpers shared by the reference and GPU tests: random
//! directions and frames drawn from the workspace's SplitMix64.

use glam::DVec3;

use crate::scene::{MaterialModel, WardVariant};

pub(crate) use crate::random::SplitMix64;

/// Random directions and frames, for the reference and GPU tests.
impl SplitMix64 {
    /// Uniform in [lo, hi).
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform on the unit sphere (Archimedes: z uniform, azimuth uniform).
    pub(crate) fn sphere(&mut self) -> DVec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }

    /// Uniform on the unit sphere, restricted to `dot(d, axis) > min_cos`.
    pub(crate) fn sphere_above(&mut self, axis: DVec3, min_cos: f64) -> DVec3 {
        loop {
            let d = self.sphere();
            if d.dot(axis) > min_cos {
                return d;
            }
        }
    }

    /// A random right-handed orthonormal frame (n, t, b).
    pub(crate) fn frame(&mut self) -> (DVec3, DVec3, DVec3) {
        let n = self.sphere();
        let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
        let t0 = (helper - n * n.dot(helper)).normalize();
        let angle = self.range(0.0, std::f64::consts::TAU);
        let b0 = n.cross(t0);
        let t = t0 * angle.cos() + b0 * angle.sin();
        (n, t, n.cross(t))
    }
}

/// A unit vector with cosine `c` to +z and azimuth `phi`.
pub(crate) fn dir(c: f64, phi: f64) -> DVec3 {
    let s = (1.0 - c * c).max(0.0).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), c)
}

/// Every (model, Ward variant) pair; the variant only matters to the Wards.
pub(crate) fn all_variants() -> Vec<(MaterialModel, WardVariant)> {
    let mut out = Vec::new();
    for model in MaterialModel::ALL {
        out.push((model, WardVariant::Ward1992));
        if model.spec().ward_variant {
            out.push((model, WardVariant::Bounded));
        }
    }
    out
}
