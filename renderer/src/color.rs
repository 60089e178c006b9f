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
mod tests {
    use super::*;

    #[test]
    fn encode_inverts_decode_on_every_byte() {
        for byte in 0..=255u8 {
            let encoded = f32::from(byte) / 255.0;
            let round_trip = linear_to_srgb(srgb_to_linear(encoded));
            assert!(
                (round_trip - encoded).abs() < 1e-5,
                "byte {byte}: {round_trip} vs {encoded}"
            );
        }
        // 0.5 linear is byte 188 (the classic gamma check).
        assert_eq!((linear_to_srgb(0.5) * 255.0).round(), 188.0);
    }
}
