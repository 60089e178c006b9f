//! Test helpers shared by the reference and GPU tests: a small deterministic
//! RNG (SplitMix64) and random directions and frames.

use glam::DVec3;

/// SplitMix64 (Steele, Lea & Flood 2014): tiny, fast, and the same sequence
/// on every machine, so a failing case can be replayed by its seed.
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), 53 random bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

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
