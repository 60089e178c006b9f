//! Tests of `color.rs`.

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
