//! The numeric guards of DESIGN.md §3.4, declared once. The CPU reference
//! uses them directly; [`crate::shaders`] injects them into WGSL.

/// n·v (and the other clamped cosines) never go below this.
pub const MIN_COSINE: f64 = 1e-4;
/// Floor of d² in the light falloff: `E = … / max(d², MIN_DISTANCE_SQUARED)`.
pub const MIN_DISTANCE_SQUARED: f64 = 1e-4;
/// Blinn-Phong exponent range.
pub const EXPONENT_RANGE: (f64, f64) = (0.0, 1e4);
/// Cook-Torrance Beckmann roughness range.
pub const M_RANGE: (f64, f64) = (0.01, 1.0);
/// Cook-Torrance index of refraction range.
pub const N_RANGE: (f64, f64) = (1.0, 255.0);
/// Ward roughness range (α, αx, αy).
pub const ALPHA_RANGE: (f64, f64) = (0.005, 1.0);
/// Floor of n·l once `n·l > 0` has been tested. It only keeps f32 products
/// such as `(n·l)(n·v)` from underflowing to 0 (a division by zero); it is far
/// below any n·l a test or a renderer meets, so the formulas stay exact there.
pub const MIN_LIGHT_COSINE: f64 = 1e-12;
/// Below this |l + v|², l ≈ −v and h = normalize(l + v) is undefined: h = n.
pub const MIN_HALF_VECTOR_LENGTH_SQUARED: f64 = 1e-12;

/// Upper bound of the reflectances kd and ks (lower bound 0). Far above any
/// physical reflectance (≤ 1); it only keeps an infinite kd or ks from making
/// f infinite, or NaN where it multiplies a lobe of 0.
pub const MAX_REFLECTANCE: f64 = 1e6;
/// A direction (n, t, b, l, v) is usable only when every component is finite
/// (not NaN, not ±∞) and `|x| ≤ MAX_DIRECTION_COMPONENT`. Directions are unit
/// vectors, so this never rejects a real one; it keeps non-directions (and the
/// f32 products that would overflow on them) out of the formulas.
pub const MAX_DIRECTION_COMPONENT: f64 = 1e6;

/// `(name, value)` of every guard, as injected into WGSL as `const NAME: f32`.
pub fn wgsl_constants() -> Vec<(&'static str, f64)> {
    vec![
        ("BRDF_MIN_COSINE", MIN_COSINE),
        ("LIGHT_MIN_DISTANCE_SQUARED", MIN_DISTANCE_SQUARED),
        ("BRDF_EXPONENT_MIN", EXPONENT_RANGE.0),
        ("BRDF_EXPONENT_MAX", EXPONENT_RANGE.1),
        ("BRDF_M_MIN", M_RANGE.0),
        ("BRDF_M_MAX", M_RANGE.1),
        ("BRDF_N_MIN", N_RANGE.0),
        ("BRDF_N_MAX", N_RANGE.1),
        ("BRDF_ALPHA_MIN", ALPHA_RANGE.0),
        ("BRDF_ALPHA_MAX", ALPHA_RANGE.1),
        ("BRDF_MIN_LIGHT_COSINE", MIN_LIGHT_COSINE),
        (
            "BRDF_MIN_HALF_LENGTH_SQUARED",
            MIN_HALF_VECTOR_LENGTH_SQUARED,
        ),
        ("BRDF_MAX_REFLECTANCE", MAX_REFLECTANCE),
        ("BRDF_MAX_DIRECTION_COMPONENT", MAX_DIRECTION_COMPONENT),
    ]
}
