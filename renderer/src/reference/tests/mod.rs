//! Tests of the CPU reference: the degenerate-input sweep (finite, ≥ 0),
//! agreement with a plain unguarded transcription of DESIGN.md §3.4, and the
//! light model.

use glam::DVec3;
use std::f64::consts::PI;

use super::brdf::brdf_eval;
use super::lighting::{PointLight, light_contribution, light_irradiance};
use super::test_support::SplitMix64;
use super::test_support::{all_variants, dir};
use crate::brdf_params::BrdfParams;
use crate::scene::{MaterialModel, WardVariant};

/// Parameter sets at, inside and beyond every clamp, and non-finite ones.
fn degenerate_params(model: MaterialModel, variant: WardVariant) -> Vec<BrdfParams> {
    let base = BrdfParams {
        diffuse: [0.5, 0.25, 0.0],
        specular: [1.0, 0.5, 0.0],
        variant,
        ..BrdfParams::defaults(model)
    };
    let specials = [
        0.0,
        -1.0,
        1e-9,
        1e-7,
        0.005,
        0.01,
        1.0,
        1.5,
        10.0,
        255.0,
        1e4,
        1e6,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut out = vec![base];
    for &x in &specials {
        out.push(BrdfParams {
            exponent: x,
            ..base
        });
        out.push(BrdfParams { m: x, ..base });
        out.push(BrdfParams { n: x, ..base });
        out.push(BrdfParams { alpha: x, ..base });
        out.push(BrdfParams { alpha_x: x, ..base });
        out.push(BrdfParams { alpha_y: x, ..base });
        out.push(BrdfParams {
            alpha_x: x,
            alpha_y: x,
            ..base
        });
        out.push(BrdfParams { m: x, n: x, ..base });
    }
    // Everything at its lower / upper clamp at once.
    out.push(BrdfParams {
        exponent: 0.0,
        m: 0.01,
        n: 1.0,
        alpha: 0.005,
        alpha_x: 0.005,
        alpha_y: 0.005,
        ..base
    });
    out.push(BrdfParams {
        exponent: 1e4,
        m: 1.0,
        n: 255.0,
        alpha: 1.0,
        alpha_x: 1.0,
        alpha_y: 1.0,
        ..base
    });
    // Negative reflectances are clamped to 0.
    out.push(BrdfParams {
        diffuse: [-1.0; 3],
        specular: [-1.0; 3],
        ..base
    });
    out
}

/// (n, t, b): the shading frame, a frame with t ∥ n, and one with t = b = 0.
fn degenerate_frames() -> Vec<(DVec3, DVec3, DVec3)> {
    vec![
        (DVec3::Z, DVec3::X, DVec3::Y),
        (DVec3::Z, DVec3::Z, DVec3::Z),
        (DVec3::Z, DVec3::ZERO, DVec3::ZERO),
        (DVec3::Z, -DVec3::Z, DVec3::X),
    ]
}

/// (l, v) pairs with n·l, n·v in {1, .., 1e-4, 1e-7, 0, −…} at several
/// azimuths, plus l = −v, h ⟂ n, l = v in the tangent plane.
fn degenerate_directions() -> Vec<(DVec3, DVec3)> {
    let cosines = [
        1.0, 0.5, 1e-2, 1e-4, 1e-7, 1e-12, 0.0, -1e-12, -1e-7, -1e-4, -0.5, -1.0,
    ];
    let azimuths = [0.0, 1e-7, 0.5 * PI, PI - 1e-7, PI, 1.5 * PI];
    let mut out = Vec::new();
    for &cl in &cosines {
        for &cv in &cosines {
            for &phi in &azimuths {
                out.push((dir(cl, 0.0), dir(cv, phi)));
            }
        }
        // l = −v exactly, and h ⟂ n (l + v in the tangent plane: n·v = −n·l).
        let l = dir(cl, 0.3);
        out.push((l, -l));
        out.push((l, dir(-cl, 0.3 + PI)));
        out.push((l, dir(-cl, 0.3 + PI + 1e-6)));
        // l = v (h = l).
        out.push((l, l));
    }
    out.push((DVec3::X, DVec3::X));
    out.push((DVec3::X, -DVec3::X));
    out
}

#[test]
fn degenerate_inputs_give_finite_non_negative_values() {
    let mut checked = 0usize;
    for (model, variant) in all_variants() {
        for p in degenerate_params(model, variant) {
            for &(n, t, b) in &degenerate_frames() {
                for &(l, v) in &degenerate_directions() {
                    let f = brdf_eval(&p, n, t, b, l, v);
                    for c in f.to_array() {
                        assert!(
                            c.is_finite() && c >= 0.0,
                            "{model:?}/{variant:?} gave {f:?} for {p:?} n={n} t={t} b={b} l={l} v={v}"
                        );
                    }
                    if !(n.dot(l) > 0.0) || model == MaterialModel::Unshaded {
                        assert_eq!(f, DVec3::ZERO, "{model:?}: no light where n·l ≤ 0 (l={l})");
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100_000, "the sweep shrank to {checked} cases");
}

/// DESIGN.md §3.4 written out plainly, without any guard, in local
/// coordinates of the frame: the independent oracle of the reference.
fn transcription(p: &BrdfParams, n: DVec3, t: DVec3, b: DVec3, l: DVec3, v: DVec3) -> DVec3 {
    let kd = DVec3::from_array(p.diffuse);
    let ks = DVec3::from_array(p.specular);
    let nl = n.dot(l);
    let nv = n.dot(v);
    let h = (l + v).normalize();
    let (hx, hy, hz) = (h.dot(t), h.dot(b), h.dot(n));
    let cos_h = hz;
    let tan2_h = (hx * hx + hy * hy) / (hz * hz);
    let big_h = l + v;
    let ward_norm = |ax: f64, ay: f64| match p.variant {
        WardVariant::Ward1992 => 1.0 / (4.0 * PI * ax * ay * (nl * nv).sqrt()),
        WardVariant::Bounded => big_h.dot(big_h) / (PI * ax * ay * big_h.dot(n).powi(4)),
    };
    match p.model {
        MaterialModel::Unshaded => DVec3::ZERO,
        MaterialModel::Lambertian => kd / PI,
        MaterialModel::BlinnPhong => {
            let e = p.exponent;
            kd / PI + ks * (e + 8.0) / (8.0 * PI) * cos_h.powf(e)
        }
        MaterialModel::CookTorrance => {
            let m = p.m;
            let d = (-tan2_h / (m * m)).exp() / (m * m * cos_h.powi(4));
            let c = v.dot(h);
            let g = (p.n * p.n + c * c - 1.0).sqrt();
            let f = 0.5 * (g - c).powi(2) / (g + c).powi(2)
                * (1.0 + (c * (g + c) - 1.0).powi(2) / (c * (g - c) + 1.0).powi(2));
            let geo = 1.0_f64
                .min(2.0 * cos_h * nv / v.dot(h))
                .min(2.0 * cos_h * nl / v.dot(h));
            kd / PI + ks * f * d * geo / (PI * nl * nv)
        }
        MaterialModel::Ward => {
            let a = p.alpha;
            kd / PI + ks * (-tan2_h / (a * a)).exp() * ward_norm(a, a)
        }
        MaterialModel::WardAniso => {
            let (ax, ay) = (p.alpha_x, p.alpha_y);
            let expo = -((hx / ax).powi(2) + (hy / ay).powi(2)) / (hz * hz);
            kd / PI + ks * expo.exp() * ward_norm(ax, ay)
        }
        MaterialModel::Ggx => {
            let (ax, ay) = (p.alpha_x, p.alpha_y);
            let d =
                1.0 / (PI * ax * ay * ((hx / ax).powi(2) + (hy / ay).powi(2) + hz * hz).powi(2));
            let lambda = |w: DVec3| {
                let (wx, wy, wz) = (w.dot(t), w.dot(b), w.dot(n));
                (-1.0 + (1.0 + (ax * ax * wx * wx + ay * ay * wy * wy) / (wz * wz)).sqrt()) / 2.0
            };
            let g2 = 1.0 / (1.0 + lambda(l) + lambda(v));
            let f = ks + (DVec3::ONE - ks) * (1.0 - v.dot(h)).powi(5);
            kd / PI + f * d * g2 / (4.0 * nl * nv)
        }
    }
}

/// Random parameters in the unclamped interior of every range. The exponent
/// stays ≤ 500 so that pow's amplification of the last-bit difference in n·h
/// between the two computations of h stays below 1e-12.
fn random_params(rng: &mut SplitMix64, model: MaterialModel, variant: WardVariant) -> BrdfParams {
    let diffuse = if rng.unit() < 0.5 {
        [0.0; 3]
    } else {
        [rng.unit(), rng.unit(), rng.unit()]
    };
    let specular = [rng.unit(), rng.unit(), rng.unit()];
    BrdfParams {
        model,
        color: [1.0; 3],
        diffuse,
        specular,
        exponent: rng.range(0.0, 500.0),
        m: rng.range(0.02, 1.0),
        n: rng.range(1.01, 3.0),
        alpha: rng.range(0.02, 1.0),
        alpha_x: rng.range(0.02, 1.0),
        alpha_y: rng.range(0.02, 1.0),
        variant,
        multiscatter: rng.unit() < 0.5,
    }
}

/// Values below this are compared absolutely (to 1e-12 of it). A lobe
/// exp(−x) turns the last-bit rounding of x into a relative error of about
/// x · 1e-16 in f: two correct f64 computations of x differ by that much, so
/// below 1e-100 (x > 230) the relative difference may exceed 1e-12. Such
/// values are zero for every use (f32 underflows at 1e-38).
const NEGLIGIBLE: f64 = 1e-100;

#[test]
fn reference_matches_plain_transcription() {
    let mut rng = SplitMix64(0x5EED_B00F);
    for (model, variant) in all_variants() {
        let mut nonzero = 0usize;
        for _ in 0..20_000 {
            // The transcription is of DESIGN.md §3.4's single-scattering
            // formulas (the compensation is tested in brdf_multiscatter.rs).
            let p = BrdfParams {
                multiscatter: false,
                ..random_params(&mut rng, model, variant)
            };
            let (n, t, b) = rng.frame();
            let l = rng.sphere_above(n, 0.01);
            let v = rng.sphere_above(n, 0.01);
            let got = brdf_eval(&p, n, t, b, l, v);
            let want = transcription(&p, n, t, b, l, v);
            for (g, w) in got.to_array().into_iter().zip(want.to_array()) {
                let scale = g.abs().max(w.abs());
                assert!(
                    (g - w).abs() <= 1e-12 * scale + NEGLIGIBLE * 1e-12,
                    "{model:?}/{variant:?}: reference {g:e} vs formula {w:e} (rel {:e}) for {p:?} n={n} t={t} b={b} l={l} v={v}",
                    (g - w).abs() / scale
                );
                if w > 1e-6 {
                    nonzero += 1;
                }
            }
        }
        if model != MaterialModel::Unshaded {
            assert!(
                nonzero > 10_000,
                "{model:?}/{variant:?}: only {nonzero} non-negligible values"
            );
        }
    }
}

#[test]
fn isotropic_ward_is_anisotropic_ward_with_equal_alphas() {
    let mut rng = SplitMix64(7);
    for variant in [WardVariant::Ward1992, WardVariant::Bounded] {
        for _ in 0..2_000 {
            let mut p = random_params(&mut rng, MaterialModel::Ward, variant);
            let (n, t, b) = rng.frame();
            let (l, v) = (rng.sphere_above(n, 0.01), rng.sphere_above(n, 0.01));
            let iso = brdf_eval(&p, n, t, b, l, v);
            p.model = MaterialModel::WardAniso;
            p.alpha_x = p.alpha;
            p.alpha_y = p.alpha;
            let aniso = brdf_eval(&p, n, t, b, l, v);
            assert!((iso - aniso).abs().max_element() <= 1e-12 * iso.max_element().max(1e-300));
        }
    }
}

#[test]
fn irradiance_follows_the_windowed_inverse_square_law() {
    let light = PointLight {
        position: DVec3::new(1.0, 2.0, -3.0),
        range: 4.0,
        color: DVec3::new(1.0, 0.5, 0.25),
        intensity: 10.0,
    };
    let mut rng = SplitMix64(11);
    for _ in 0..1_000 {
        let p = light.position + rng.sphere() * rng.range(0.0, 6.0);
        let d = (light.position - p).length();
        let window = (1.0 - (d / light.range).powi(4)).clamp(0.0, 1.0).powi(2);
        let want = light.intensity * light.color * window / (d * d).max(1e-4);
        let got = light_irradiance(&light, p);
        assert!((got - want).abs().max_element() <= 1e-12 * want.max_element() + 1e-300);
        if d >= light.range {
            assert_eq!(got, DVec3::ZERO, "lit beyond the range at d = {d}");
        }
    }
    // On the light itself: finite, d² floored.
    let at = light_irradiance(&light, light.position);
    assert!(at.is_finite() && (at.x - light.intensity / 1e-4).abs() <= 1e-6 * at.x);
    // No range, no light; NaN range, no light.
    for range in [0.0, -1.0, f64::NAN] {
        let dark = PointLight { range, ..light };
        assert_eq!(light_irradiance(&dark, DVec3::ZERO), DVec3::ZERO);
    }
}

#[test]
fn light_contribution_is_brdf_times_irradiance_times_cosine() {
    let p = BrdfParams::defaults(MaterialModel::BlinnPhong);
    let (n, t, b) = (DVec3::Z, DVec3::X, DVec3::Y);
    let v = dir(0.8, 1.0);
    let light = PointLight {
        position: DVec3::new(0.5, -0.2, 1.5),
        range: 10.0,
        color: DVec3::ONE,
        intensity: 3.0,
    };
    let l = light.position.normalize();
    let want = brdf_eval(&p, n, t, b, l, v) * light_irradiance(&light, DVec3::ZERO) * n.dot(l);
    let got = light_contribution(&p, &light, DVec3::ZERO, n, t, b, v);
    assert!(want.min_element() > 0.0);
    assert!((got - want).abs().max_element() <= 1e-12 * want.max_element());
    // Behind the surface, in its plane, or at the point itself: nothing.
    for position in [
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::new(3.0, 0.0, 0.0),
        DVec3::ZERO,
    ] {
        let l2 = PointLight { position, ..light };
        assert_eq!(
            light_contribution(&p, &l2, DVec3::ZERO, n, t, b, v),
            DVec3::ZERO
        );
    }
    // Unshaded is not lit.
    let u = BrdfParams::defaults(MaterialModel::Unshaded);
    assert_eq!(
        light_contribution(&u, &light, DVec3::ZERO, n, t, b, v),
        DVec3::ZERO
    );
}
