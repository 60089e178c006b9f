//! Tests of `tonemap.rs`.

use super::*;

#[test]
fn every_operator_maps_zero_to_zero_and_stays_in_unit_range_and_monotonic() {
    for op in ToneMap::ALL {
        assert_eq!(op.apply(0.0), 0.0, "{op:?} at 0");
        assert_eq!(op.apply(-3.0), 0.0, "{op:?} at -3");
        assert_eq!(op.apply(f64::NAN), 0.0, "{op:?} at NaN");
        assert!(op.apply(f64::INFINITY) > 0.999_999, "{op:?} at +inf");
        let mut previous = 0.0;
        for i in 1..=4000 {
            let x = f64::from(i) * 0.01;
            let y = op.apply(x);
            assert!((0.0..=1.0).contains(&y), "{op:?}({x}) = {y}");
            assert!(y >= previous, "{op:?} falls at {x}: {y} < {previous}");
            previous = y;
        }
    }
}

#[test]
fn operators_have_their_textbook_values() {
    assert_eq!(ToneMap::Clamp.apply(0.25), 0.25);
    assert_eq!(ToneMap::Clamp.apply(7.0), 1.0);
    assert_eq!(ToneMap::Reinhard.apply(1.0), 0.5);
    assert_eq!(ToneMap::Reinhard.apply(3.0), 0.75);
    // ACES fit at 1: 2.54 / 3.16; it saturates past about 10.
    // (f32 coefficients: within 1e-6.)
    assert!((ToneMap::Aces.apply(1.0) - 2.54 / 3.16).abs() < 1e-6);
    assert_eq!(ToneMap::Aces.apply(20.0), 1.0);
    assert_eq!(exposure_scale(0.0), 1.0);
    assert_eq!(exposure_scale(-2.0), 0.25);
}
