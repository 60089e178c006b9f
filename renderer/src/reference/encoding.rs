//! f64 mirrors of the three unit-vector encodings of `shaders/gbuffer.wgsl`
//! (octahedral, spheremap, reconstruct-z), and quantizers for the storage
//! formats a g-buffer channel can have (32-bit float, IEEE half, 16-bit and
//! 8-bit unorm of a value in [-1, 1]).
//!
//! Together they give the angular error of every encoding × storage pair
//! (`docs/accuracy-encodings.md`), and let a test decode a read-back
//! g-buffer exactly as the shader does.

use glam::{DVec2, DVec3};

use crate::scene::NormalEncoding;

/// Floor of |x| + |y| + |z| in the octahedral encode (a zero vector).
/// Injected into WGSL by the shader prelude.
pub const OCTAHEDRAL_MIN_L1_NORM: f64 = 1e-30;

/// Floor of `8 z + 8` in the spheremap encode: keeps the division finite
/// at n = (0, 0, −1). Injected into WGSL by the shader prelude.
pub const SPHEREMAP_MIN_DENOMINATOR: f64 = 1e-12;

/// ±1, never 0 (mirror of WGSL `sign_not_zero`).
fn sign_not_zero(v: f64) -> f64 {
    if v >= 0.0 { 1.0 } else { -1.0 }
}

/// Mirror of `octahedral_encode`: output in [-1, 1]².
pub fn octahedral_encode(n: DVec3) -> DVec2 {
    let p = DVec2::new(n.x, n.y) / (n.x.abs() + n.y.abs() + n.z.abs()).max(OCTAHEDRAL_MIN_L1_NORM);
    if n.z < 0.0 {
        DVec2::new(
            (1.0 - p.y.abs()) * sign_not_zero(p.x),
            (1.0 - p.x.abs()) * sign_not_zero(p.y),
        )
    } else {
        p
    }
}

/// Mirror of `octahedral_decode`.
pub fn octahedral_decode(e: DVec2) -> DVec3 {
    let mut v = DVec3::new(e.x, e.y, 1.0 - e.x.abs() - e.y.abs());
    if v.z < 0.0 {
        let x = (1.0 - v.y.abs()) * sign_not_zero(v.x);
        let y = (1.0 - v.x.abs()) * sign_not_zero(v.y);
        v = DVec3::new(x, y, v.z);
    }
    v.normalize()
}

/// Mirror of `spheremap_encode` (Lambert azimuthal equal-area): output in
/// the unit disk.
pub fn spheremap_encode(n: DVec3) -> DVec2 {
    let f = (8.0 * n.z + 8.0).max(SPHEREMAP_MIN_DENOMINATOR).sqrt();
    DVec2::new(n.x, n.y) / f * 2.0
}

/// Mirror of `spheremap_decode`.
pub fn spheremap_decode(e: DVec2) -> DVec3 {
    let fenc = e * 2.0;
    let f = fenc.dot(fenc);
    let g = (1.0 - f / 4.0).max(0.0).sqrt();
    DVec3::new(fenc.x * g, fenc.y * g, 1.0 - f / 2.0).normalize()
}

/// Mirror of `reconstruct_z_encode`: stores x and y.
pub fn reconstruct_z_encode(n: DVec3) -> DVec2 {
    DVec2::new(n.x, n.y)
}

/// Mirror of `reconstruct_z_decode`: rebuilds z ≥ 0, so it is wrong for
/// every normal with z < 0 (the failure is kept on purpose).
pub fn reconstruct_z_decode(e: DVec2) -> DVec3 {
    DVec3::new(e.x, e.y, (1.0 - e.dot(e)).max(0.0).sqrt()).normalize()
}

/// Mirror of `encode_unit_vector` for `encoding`.
pub fn encode(encoding: NormalEncoding, n: DVec3) -> DVec2 {
    match encoding {
        NormalEncoding::Octahedral => octahedral_encode(n),
        NormalEncoding::Spheremap => spheremap_encode(n),
        NormalEncoding::ReconstructZ => reconstruct_z_encode(n),
    }
}

/// Mirror of `decode_unit_vector` for `encoding`.
pub fn decode(encoding: NormalEncoding, e: DVec2) -> DVec3 {
    match encoding {
        NormalEncoding::Octahedral => octahedral_decode(e),
        NormalEncoding::Spheremap => spheremap_decode(e),
        NormalEncoding::ReconstructZ => reconstruct_z_decode(e),
    }
}

/// How one encoded component is stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Storage {
    /// 32-bit float (the `f32` precision).
    F32,
    /// IEEE 754 binary16, round to nearest even (the `f16` precision).
    F16,
    /// IEEE 754 binary16, round toward zero: what Mesa's llvmpipe does when
    /// it stores an f32 into an Rgba16Float attachment (Vulkan allows
    /// either rounding), measured by the encodings integration test.
    F16TowardZero,
    /// 16-bit unorm of (v + 1) / 2.
    Unorm16,
    /// 8-bit unorm of (v + 1) / 2.
    Unorm8,
}

impl Storage {
    /// Every storage, in table order.
    pub const ALL: [Storage; 5] = [
        Storage::F32,
        Storage::F16,
        Storage::F16TowardZero,
        Storage::Unorm16,
        Storage::Unorm8,
    ];

    /// Name for tables.
    pub const fn name(self) -> &'static str {
        match self {
            Storage::F32 => "f32",
            Storage::F16 => "f16",
            Storage::F16TowardZero => "f16-rtz",
            Storage::Unorm16 => "unorm16",
            Storage::Unorm8 => "unorm8",
        }
    }

    /// The stored value of `v` (a component in [-1, 1] for the unorms; any
    /// value for the floats), read back as f64.
    pub fn quantize(self, v: f64) -> f64 {
        match self {
            Storage::F32 => f64::from(v as f32),
            Storage::F16 => quantize_f16(v),
            Storage::F16TowardZero => quantize_f16_toward_zero(v),
            Storage::Unorm16 => quantize_unorm(v, f64::from(u16::MAX)),
            Storage::Unorm8 => quantize_unorm(v, f64::from(u8::MAX)),
        }
    }

    /// Both components of an encoded vector, quantized.
    pub fn quantize2(self, e: DVec2) -> DVec2 {
        DVec2::new(self.quantize(e.x), self.quantize(e.y))
    }
}

/// Largest finite binary16 value.
pub const F16_MAX: f64 = 65504.0;
/// Smallest positive normal binary16 value, 2^-14.
const F16_MIN_NORMAL_EXPONENT: i32 = -14;
/// Explicit mantissa bits of binary16.
const F16_MANTISSA_BITS: i32 = 10;

/// `v` rounded to the nearest IEEE binary16 (ties to even), as f64.
/// Magnitudes that round above [`F16_MAX`] become ±∞, as a GPU store does.
pub fn quantize_f16(v: f64) -> f64 {
    quantize_f16_with(v, f64::round_ties_even)
}

/// `v` rounded toward zero to an IEEE binary16, as f64 (above [`F16_MAX`]:
/// ±∞, like [`quantize_f16`]).
pub fn quantize_f16_toward_zero(v: f64) -> f64 {
    quantize_f16_with(v, f64::trunc)
}

/// `v` quantized to the binary16 grid, `round` choosing the grid point
/// from `v` in units of the local step.
fn quantize_f16_with(v: f64, round: fn(f64) -> f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    // Unbiased binary exponent of |v|, read exactly from the f64 bits.
    let biased = ((v.to_bits() >> 52) & 0x7ff) as i32;
    let exponent = if biased == 0 { -1022 } else { biased - 1023 };
    let step_exponent = exponent.max(F16_MIN_NORMAL_EXPONENT) - F16_MANTISSA_BITS;
    let step = 2f64.powi(step_exponent);
    let rounded = round(v / step) * step;
    if rounded.abs() > F16_MAX {
        f64::INFINITY.copysign(v)
    } else {
        rounded
    }
}

/// `v` ∈ [-1, 1] stored as a unorm with `levels` = 2^bits − 1 steps over
/// [-1, 1] (round to nearest), read back.
fn quantize_unorm(v: f64, levels: f64) -> f64 {
    let u = (((v.clamp(-1.0, 1.0) + 1.0) * 0.5) * levels).round();
    u / levels * 2.0 - 1.0
}

/// Angle between two vectors in radians, `atan2(|a × b|, a · b)` (accurate
/// at every angle, unlike `acos`).
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// The round trip of `n` through `encoding` and `storage`.
pub fn round_trip(encoding: NormalEncoding, storage: Storage, n: DVec3) -> DVec3 {
    decode(encoding, storage.quantize2(encode(encoding, n)))
}

/// Point `i` of an `count`-point Fibonacci sphere (uniform, deterministic).
pub fn fibonacci_sphere(i: usize, count: usize) -> DVec3 {
    let golden_angle = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let z = 1.0 - (2.0 * i as f64 + 1.0) / count as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = golden_angle * i as f64;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Lowest eye-space n.z that a view ray within `half_angle` (radians) of −z
/// can see: n is visible when n · (−d) > 0 for some such d, which is the
/// spherical cap n.z > cos(90° + half_angle) = −sin(half_angle).
pub fn lowest_visible_z(half_angle: f64) -> f64 {
    -half_angle.sin()
}

/// Mean and max angular error, in degrees, over a set of unit vectors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// Mean angular error (degrees).
    pub mean_deg: f64,
    /// Max angular error (degrees).
    pub max_deg: f64,
    /// The vector with the max error.
    pub worst: DVec3,
    /// How many vectors were measured.
    pub count: usize,
}

/// Error of `encoding` × `storage` over the Fibonacci sphere of `count`
/// points, keeping the points with n.z > `min_z` (−1 or below: all).
pub fn measure(encoding: NormalEncoding, storage: Storage, count: usize, min_z: f64) -> ErrorStats {
    let mut stats = ErrorStats::default();
    let mut sum = 0.0;
    for i in 0..count {
        let n = fibonacci_sphere(i, count);
        if n.z <= min_z {
            continue;
        }
        let error = angle_between(n, round_trip(encoding, storage, n)).to_degrees();
        sum += error;
        stats.count += 1;
        if error > stats.max_deg || stats.count == 1 {
            stats.max_deg = error;
            stats.worst = n;
        }
    }
    stats.mean_deg = if stats.count == 0 {
        0.0
    } else {
        sum / stats.count as f64
    };
    stats
}

#[cfg(test)]
#[path = "tests/encoding.rs"]
mod tests;
