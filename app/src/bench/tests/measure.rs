//! Tests of `bench/measure.rs`.

use super::*;

#[test]
fn image_error_is_zero_for_equal_images_and_measures_a_difference() -> Result<()> {
    let (w, h) = (8, 8);
    let reference = vec![[0.25f32, 0.5, 0.75, 1.0]; (w * h) as usize];
    let same = image_error(&reference, &reference, w, h)?;
    assert_eq!((same.rmse, same.max_abs, same.flip_mean), (0.0, 0.0, 0.0));
    let mut test = reference.clone();
    test[0][1] += 0.3;
    let e = image_error(&reference, &test, w, h)?;
    assert!((e.max_abs - 0.3).abs() < 1e-6, "{e:?}");
    let expected_rmse = (0.3f64.powi(2) / (3 * w * h) as f64).sqrt();
    assert!((e.rmse - expected_rmse).abs() < 1e-6, "{e:?}");
    assert!(e.flip_mean > 0.0);
    // Pixels the reference does not cover are not compared.
    let mut uncovered = reference.clone();
    uncovered[0][3] = 0.0;
    assert_eq!(image_error(&uncovered, &test, w, h)?.max_abs, 0.0);
    Ok(())
}

#[test]
fn the_quick_sweep_is_the_issue_s_subset() {
    let quick = Sweep::quick(1280, 720);
    assert_eq!(quick.lights, [1, 256, 1024]);
    assert_eq!(
        quick.configurations.cullings,
        [Culling::Naive, Culling::Tiled]
    );
    assert_eq!(
        quick.configurations.precisions,
        [Precision::F32, Precision::Compact]
    );
    assert_eq!(quick.configurations.encodings, [NormalEncoding::Octahedral]);
    assert!(quick.configurations.frames >= 5);
    let full = Sweep::full(1280, 720);
    assert_eq!(full.lights, [1, 16, 64, 256, 1024, 4096]);
    assert!(full.configurations.frames >= 20);
}
