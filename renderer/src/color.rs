//! The sRGB transfer function (IEC 61966-2-1), declared once: the CPU mip
//! filter uses it here, and [`crate::shaders`] injects its constants into
//! `shaders/color.wgsl`.

/// Below this encoded value the decode is linear.
pub const SRGB_DECODE_THRESHOLD: f32 = 0.04045;
/// Below this linear value the encode is linear.
pub const SRGB_ENCODE_THRESHOLD: f32 = 0.003_130_8;
/// Slope of the linear segment.
pub const SRGB_LINEAR_SLOPE: f32 = 12.92;
/// Offset of the power segment.
pub const SRGB_OFFSET: f32 = 0.055;
/// Exponent of the power segment.
pub const SRGB_GAMMA: f32 = 2.4;

/// Decode: encoded [0, 1] → linear [0, 1].
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= SRGB_DECODE_THRESHOLD {
        c / SRGB_LINEAR_SLOPE
    } else {
        ((c + SRGB_OFFSET) / (1.0 + SRGB_OFFSET)).powf(SRGB_GAMMA)
    }
}

/// Encode: linear [0, 1] → encoded [0, 1].
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= SRGB_ENCODE_THRESHOLD {
        c * SRGB_LINEAR_SLOPE
    } else {
        (1.0 + SRGB_OFFSET) * c.powf(1.0 / SRGB_GAMMA) - SRGB_OFFSET
    }
}

/// `(WGSL name, value)` of the constants above.
pub fn wgsl_constants() -> [(&'static str, f32); 5] {
    [
        ("SRGB_DECODE_THRESHOLD", SRGB_DECODE_THRESHOLD),
        ("SRGB_ENCODE_THRESHOLD", SRGB_ENCODE_THRESHOLD),
        ("SRGB_LINEAR_SLOPE", SRGB_LINEAR_SLOPE),
        ("SRGB_OFFSET", SRGB_OFFSET),
        ("SRGB_GAMMA", SRGB_GAMMA),
    ]
}

#[cfg(test)]
#[path = "tests/color.rs"]
mod tests;
