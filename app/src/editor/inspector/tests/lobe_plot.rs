//! Tests of `inspector/lobe_plot.rs`.

use super::*;
use crate::editor::inspector::tests::plot_harness;
use std::f64::consts::{FRAC_PI_2, PI};

fn params(model: MaterialModel) -> BrdfParams {
    BrdfParams::from_material(&Material::new("test", model))
}

#[test]
fn lambertian_lobe_is_kd_over_pi_cos_theta_a_circle() {
    let p = params(MaterialModel::Lambertian);
    let kd = luminance(DVec3::from_array(p.diffuse));
    let theta_i = 40f64.to_radians();
    let samples = lobe_samples(&p, theta_i, 0.0, 181);
    assert_eq!(samples.len(), 181);
    assert!((samples[0].0 + FRAC_PI_2).abs() < 1e-12);
    assert!((samples[180].0 - FRAC_PI_2).abs() < 1e-12);
    for &(theta, value) in &samples {
        let want = kd / PI * theta.cos();
        assert!(
            (value - want).abs() < 1e-12,
            "θo {theta}: {value} vs {want}"
        );
    }
    // In polar form: a circle of diameter kd/π through the origin,
    // centred on the normal.
    let radius = kd / PI / 2.0;
    for [x, y] in lobe_curve(&p, theta_i, 0.0, 181) {
        let distance = (x * x + (y - radius) * (y - radius)).sqrt();
        assert!(
            (distance - radius).abs() < 1e-12,
            "({x}, {y}) is off the circle"
        );
    }
}

#[test]
fn sharp_blinn_phong_peaks_in_the_mirror_direction() {
    let mut p = params(MaterialModel::BlinnPhong);
    p.exponent = 2000.0;
    p.specular = [1.0; 3];
    for degrees in [0.0f64, 20.0, 45.0, 70.0] {
        // 181 samples: 1° apart, so θo = θi is a sample.
        let samples = lobe_samples(&p, degrees.to_radians(), 0.0, 181);
        let (theta, value) = lobe_peak(&samples).unwrap_or((f64::NAN, 0.0));
        assert!(
            (theta.to_degrees() - degrees).abs() < 1e-9,
            "θi {degrees}°: peak at {}°",
            theta.to_degrees()
        );
        let diffuse_only = luminance(DVec3::from_array(p.diffuse)) / PI;
        assert!(
            value > 100.0 * diffuse_only,
            "the peak {value} is not specular"
        );
    }
}

#[test]
fn aniso_ward_planes_differ_unless_alphas_are_equal() {
    let mut p = params(MaterialModel::WardAniso);
    p.specular = [0.5; 3];
    let theta_i = 30f64.to_radians();
    let tn = |p: &BrdfParams| lobe_curve(p, theta_i, 0.0, 181);
    let bn = |p: &BrdfParams| lobe_curve(p, theta_i, FRAC_PI_2, 181);
    let max_difference = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
            .fold(0.0f64, f64::max)
    };

    p.alpha_x = 0.1;
    p.alpha_y = 0.4;
    let (a, b) = (tn(&p), bn(&p));
    assert!(
        max_difference(&a, &b) > 0.1,
        "the t–n and b–n lobes must differ"
    );
    // Both peak in the mirror direction (h = n) with the same value, but
    // the smaller roughness along t makes the t–n lobe the narrower one.
    let value = |c: &[[f64; 2]], i: usize| c[i][0].hypot(c[i][1]);
    let mirror = 90 + 30;
    assert!((value(&a, mirror) - value(&b, mirror)).abs() < 1e-9 * value(&a, mirror));
    assert!(value(&a, mirror + 15) < 0.5 * value(&b, mirror + 15));
    assert!(value(&a, mirror - 15) < 0.5 * value(&b, mirror - 15));

    p.alpha_y = 0.1;
    let (a, b) = (tn(&p), bn(&p));
    assert!(
        max_difference(&a, &b) < 1e-9,
        "equal alphas must give equal lobes"
    );
}

#[test]
fn every_model_gives_finite_non_negative_lobes() {
    for model in MaterialModel::ALL {
        for variant in [
            ubershade_renderer::scene::WardVariant::Ward1992,
            ubershade_renderer::scene::WardVariant::Bounded,
        ] {
            let mut p = params(model);
            p.variant = variant;
            for degrees in [0.0f64, 45.0, f64::from(MAX_THETA_I_DEGREES)] {
                for (theta, value) in lobe_samples(&p, degrees.to_radians(), 0.3, 91) {
                    assert!(
                        value.is_finite() && value >= 0.0,
                        "{model:?} θi {degrees}° θo {theta}: {value}"
                    );
                }
            }
        }
    }
    let unshaded = lobe_samples(&params(MaterialModel::Unshaded), 0.5, 0.0, 11);
    assert!(unshaded.iter().all(|&(_, v)| v == 0.0));
    assert_eq!(
        lobe_samples(&params(MaterialModel::Lambertian), 0.5, 0.0, 0).len(),
        2
    );
}

#[test]
fn the_plot_draws_every_model() {
    use egui_kittest::kittest::Queryable as _;
    for model in MaterialModel::ALL {
        let mut harness = plot_harness(model, lobe_plot);
        harness.run();
        if model == MaterialModel::Unshaded {
            assert_eq!(harness.query_all_by_label_contains("θi").count(), 0);
            continue;
        }
        assert!(harness.query_all_by_label_contains("θi (light)").count() > 0);
        harness.get_by_label_contains("peak f·cos θo");
        let aniso = harness.query_all_by_label_contains("plane azimuth").count() > 0;
        assert_eq!(aniso, model.needs_tangent(), "{model:?}");
    }
}

#[test]
fn plane_names_name_the_tangent_planes() {
    assert_eq!(plane_name(0.0, true), "φ = 0° (t–n plane)");
    assert_eq!(plane_name(90.0, true), "φ = 90° (b–n plane)");
    assert_eq!(plane_name(45.0, true), "φ = 45°");
    assert_eq!(plane_name(30.0, false), "");
}
