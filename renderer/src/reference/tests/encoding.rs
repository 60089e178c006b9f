//! Tests of `reference/encoding.rs`.

use super::*;

#[test]
fn f16_quantizer_matches_known_halves() {
    // Exact halves stay; 1 + 2^-11 is a tie and rounds to even (1).
    assert_eq!(quantize_f16(1.0), 1.0);
    assert_eq!(quantize_f16(-0.5), -0.5);
    assert_eq!(quantize_f16(1.0 + 2f64.powi(-11)), 1.0);
    assert_eq!(
        quantize_f16(1.0 + 3.0 * 2f64.powi(-11)),
        1.0 + 2f64.powi(-9)
    );
    // Smallest subnormal 2^-24, and overflow to infinity.
    assert_eq!(quantize_f16(2f64.powi(-24)), 2f64.powi(-24));
    assert_eq!(quantize_f16(65520.0), f64::INFINITY);
    assert_eq!(quantize_f16(65504.0), 65504.0);
    // Toward zero drops the remainder of the step (2^-10 just above 1).
    assert_eq!(quantize_f16_toward_zero(1.0 + 0.9 * 2f64.powi(-10)), 1.0);
    assert_eq!(quantize_f16_toward_zero(-1.0 - 0.9 * 2f64.powi(-10)), -1.0);
    // Agrees with an independent bit-level conversion (on f32 inputs,
    // so no double rounding).
    for i in 0..10_000 {
        let v = f64::from(((i as f64 * 0.000_731).sin() * 1.7) as f32);
        assert_eq!(
            quantize_f16(v),
            f64::from(half_round_trip(v as f32)),
            "v = {v}"
        );
    }
}

/// Independent f32 → binary16 → f32 by bit manipulation (normal range),
/// round to nearest even.
fn half_round_trip(v: f32) -> f32 {
    let bits = v.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 127;
    if exponent < -14 {
        // Subnormal halves: fixed step 2^-24.
        return (v / 2f32.powi(-24)).round_ties_even() * 2f32.powi(-24);
    }
    let drop = 13;
    let mask = (1u32 << drop) - 1;
    let low = bits & mask;
    let mut kept = bits & !mask;
    let half = 1u32 << (drop - 1);
    if low > half || (low == half && (kept >> drop) & 1 == 1) {
        kept += 1 << drop;
    }
    f32::from_bits(kept)
}

#[test]
fn every_encoding_round_trips_in_f64() {
    for encoding in NormalEncoding::ALL {
        for i in 0..1000 {
            let n = fibonacci_sphere(i, 1000);
            if encoding == NormalEncoding::ReconstructZ && n.z < 0.0 {
                continue;
            }
            let back = decode(encoding, encode(encoding, n));
            // f64 arithmetic only: 1e-6 rad catches any formula slip.
            assert!(angle_between(n, back) < 1e-6, "{encoding:?} at {n}");
        }
    }
}

#[test]
fn unorm_quantizer_has_the_right_step() {
    let step16 = 2.0 / 65535.0;
    assert_eq!(Storage::Unorm16.quantize(-1.0), -1.0);
    assert_eq!(Storage::Unorm16.quantize(1.0), 1.0);
    assert!((Storage::Unorm16.quantize(0.0)).abs() <= step16 / 2.0 + 1e-15);
    assert!((Storage::Unorm8.quantize(0.3) - 0.3).abs() <= 1.0 / 255.0 + 1e-15);
}
