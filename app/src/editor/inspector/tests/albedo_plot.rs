//! Tests of `inspector/albedo_plot.rs`.

use super::*;
use crate::editor::inspector::tests::plot_harness;

fn params(model: MaterialModel) -> BrdfParams {
    BrdfParams::from_material(&Material::new("test", model))
}

/// GGX at F0 = 1, α = 1 with the compensation plots at 1 (within the
/// quadrature's accuracy and the table's 0.2 %) at every θ below 80°,
/// and its counterpart is the single-scattering curve, 1 − ln 2 at 0°.
#[test]
fn compensated_ggx_plots_both_curves() {
    let p = BrdfParams {
        diffuse: [0.0; 3],
        specular: [1.0; 3],
        alpha_x: 1.0,
        alpha_y: 1.0,
        multiscatter: true,
        ..params(MaterialModel::Ggx)
    };
    let mut state = AlbedoPlotState::default();
    let curve = state.curve_for(&p).to_vec();
    let Some(single) = state.counterpart_for(&p).map(<[_]>::to_vec) else {
        panic!("GGX has no single-scattering counterpart curve");
    };
    assert_eq!(
        state.recomputations(),
        1,
        "both curves come from one quadrature"
    );
    for ([deg, a], [_, a_single]) in curve.iter().zip(&single) {
        if *deg <= 80.0 {
            assert!(
                (a - 1.0).abs() < ACCURACY + 2e-3,
                "compensated GGX at θ {deg:.1}°: {a:.4}, not 1"
            );
        }
        assert!(
            a_single < a,
            "θ {deg:.1}°: single {a_single:.4} ≥ compensated {a:.4}"
        );
    }
    assert!(
        (single[0][1] - (1.0 - std::f64::consts::LN_2)).abs() < ACCURACY,
        "single scattering at 0°: {}",
        single[0][1]
    );
    assert!(
        !caption(&p, &curve).contains("exceeds"),
        "compensated GGX reported as a violation: {}",
        caption(&p, &curve)
    );
    let lambertian = params(MaterialModel::Lambertian);
    assert!(state.counterpart_for(&lambertian).is_none());
}

#[test]
fn lambertian_white_is_flat_at_one() {
    let p = BrdfParams {
        diffuse: [1.0; 3],
        ..params(MaterialModel::Lambertian)
    };
    let curve = albedo_curve(&p, THETA_SAMPLES, QUADRATURE);
    assert_eq!(curve.len(), THETA_SAMPLES);
    assert_eq!(curve[0][0], 0.0);
    assert!((curve[THETA_SAMPLES - 1][0] - MAX_THETA_I_DEGREES).abs() < 1e-12);
    for [deg, a] in curve {
        // ACCURACY: the quadrature's own error (1.0e-3 measured at 89.5°).
        assert!((a - 1.0).abs() < ACCURACY, "θi = {deg}°: {a}");
    }
}

#[test]
fn bounded_ward_curve_stays_at_most_one() {
    // Bounded Ward (kd = 0, ks = 1) is proven ≤ 1; the coarse quadrature
    // may overshoot by its own error, which EXCEED_TOLERANCE must cover.
    let mut worst = 0.0f64;
    for a in [0.005, 0.01, 0.05, 0.1, 0.2, 0.5, 1.0] {
        for model in [MaterialModel::Ward, MaterialModel::WardAniso] {
            let p = BrdfParams {
                diffuse: [0.0; 3],
                specular: [1.0; 3],
                variant: WardVariant::Bounded,
                alpha: a,
                alpha_x: a,
                alpha_y: (a * 4.0).min(1.0),
                ..params(model)
            };
            let curve = albedo_curve(&p, THETA_SAMPLES, QUADRATURE);
            let peak = curve_peak(&curve).map_or(f64::NAN, |p| p[1]);
            worst = worst.max(peak);
            assert!(peak <= 1.0 + EXCEED_TOLERANCE, "{model:?} α = {a}: {peak}");
            assert!(
                !caption(&p, &curve).contains("exceeds"),
                "{model:?} α = {a}"
            );
        }
    }
    println!("bounded Ward: worst plotted albedo {worst:.5}");
}

#[test]
fn caption_reports_the_known_violations() {
    let over = |p: BrdfParams| caption(&p, &albedo_curve(&p, THETA_SAMPLES, QUADRATURE));
    // §3.4 Cook-Torrance: A ≈ 4F near normal incidence with n = 255.
    let ct = BrdfParams {
        diffuse: [0.0; 3],
        specular: [1.0; 3],
        m: 0.3,
        n: 255.0,
        ..params(MaterialModel::CookTorrance)
    };
    let text = over(ct);
    assert!(
        text.contains("exceeds") && text.contains("Cook-Torrance"),
        "{text}"
    );
    let blinn = BrdfParams {
        diffuse: [0.0; 3],
        specular: [1.0; 3],
        exponent: 10.0,
        ..params(MaterialModel::BlinnPhong)
    };
    let text = over(blinn);
    let bright = BrdfParams {
        diffuse: [1.2; 3],
        ..params(MaterialModel::Lambertian)
    };
    let bright_text = over(bright);
    assert!(bright_text.contains("kd + ks is above 1"), "{bright_text}");
    assert!(
        text.contains("exceeds") && text.contains("Blinn-Phong"),
        "{text}"
    );
}

#[test]
fn coarse_quadrature_error_on_the_sharpest_lobes() {
    // The error behind ACCURACY: QUADRATURE nodes against the 256-node
    // reference (itself within 1e-4, renderer/src/reference/energy.rs)
    // on the narrowest lobes the clamps allow and on Lambertian.
    let specular = |model| BrdfParams {
        diffuse: [0.0; 3],
        specular: [1.0; 3],
        ..params(model)
    };
    let cases = [
        (
            "lambertian kd=1",
            BrdfParams {
                diffuse: [1.0; 3],
                ..params(MaterialModel::Lambertian)
            },
        ),
        (
            "bounded ward α=0.005",
            BrdfParams {
                alpha: 0.005,
                variant: WardVariant::Bounded,
                ..specular(MaterialModel::Ward)
            },
        ),
        (
            "ward1992 α=0.005",
            BrdfParams {
                alpha: 0.005,
                variant: WardVariant::Ward1992,
                ..specular(MaterialModel::Ward)
            },
        ),
        (
            "blinn-phong e=1e4",
            BrdfParams {
                exponent: 1e4,
                ..specular(MaterialModel::BlinnPhong)
            },
        ),
        (
            "cook-torrance m=0.01",
            BrdfParams {
                m: 0.01,
                ..specular(MaterialModel::CookTorrance)
            },
        ),
        (
            "bounded ward α=0.2",
            BrdfParams {
                alpha: 0.2,
                variant: WardVariant::Bounded,
                ..specular(MaterialModel::Ward)
            },
        ),
    ];
    let mut worst = 0.0f64;
    for (label, p) in cases {
        for deg in [0.0, 45.0, 80.0, MAX_THETA_I_DEGREES] {
            let coarse = directional_albedo(&p, f64::to_radians(deg), QUADRATURE)[0];
            let fine = directional_albedo(&p, f64::to_radians(deg), 256)[0];
            let error = (coarse - fine).abs() / fine.max(1.0);
            worst = worst.max(error);
            println!("{label} θi={deg}°: {coarse:.5} vs {fine:.5} (rel. {error:.1e})");
            assert!(error <= ACCURACY, "{label} θi={deg}°: {coarse} vs {fine}");
        }
    }
    println!("worst relative error at {QUADRATURE} nodes: {worst:.2e}");
}

#[test]
fn the_cache_recomputes_only_when_params_change() {
    let mut state = AlbedoPlotState::default();
    let mut p = params(MaterialModel::Ward);
    assert_eq!(state.recomputations(), 0);
    let first = state.curve_for(&p).to_vec();
    assert_eq!(state.recomputations(), 1);
    for _ in 0..5 {
        assert_eq!(state.curve_for(&p), first.as_slice());
    }
    assert_eq!(state.recomputations(), 1, "unchanged params recomputed");
    p.alpha *= 0.5;
    let second = state.curve_for(&p).to_vec();
    assert_eq!(state.recomputations(), 2);
    assert_ne!(first, second);
    state.curve_for(&p);
    assert_eq!(state.recomputations(), 2);
}

#[test]
fn curve_cost_fits_a_slider_drag() {
    // Report-only timing (not asserted: shared CI machines vary). The
    // brief's budget is ~20 ms per curve in a debug build.
    for model in [
        MaterialModel::Lambertian,
        MaterialModel::BlinnPhong,
        MaterialModel::CookTorrance,
        MaterialModel::Ward,
        MaterialModel::WardAniso,
    ] {
        let p = params(model);
        let start = std::time::Instant::now();
        let curve = albedo_curve(&p, THETA_SAMPLES, QUADRATURE);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        println!("{model:?}: {THETA_SAMPLES} θi × {QUADRATURE} nodes in {ms:.1} ms");
        assert!(curve.iter().all(|p| p[1].is_finite() && p[1] >= 0.0));
    }
}

#[test]
fn the_plot_draws_every_model() {
    use egui_kittest::kittest::Queryable as _;
    for model in MaterialModel::ALL {
        let mut harness = plot_harness(model, albedo_plot);
        harness.run();
        if model == MaterialModel::Unshaded {
            harness.get_by_label_contains("no albedo to plot");
            assert_eq!(harness.state().1.recomputations(), 0);
            continue;
        }
        harness.get_by_label_contains("directional albedo:");
        assert!(
            harness.query_all_by_label_contains(LIMIT_LABEL).count() > 0,
            "{model:?}: no limit line in the legend"
        );
        // Several frames, one computation: the cache holds across frames.
        assert_eq!(harness.state().1.recomputations(), 1, "{model:?}");
    }
}
