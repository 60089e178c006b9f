//! Named failure-mode tests of the CPU reference BRDFs (issue 4, item 4):
//! one test per place where a formula of DESIGN.md §3.4 breaks down, each
//! asserting the guarded behaviour (finite, ≥ 0, and the documented value
//! or bound), plus property tests (proptest) of non-negativity, finiteness,
//! Helmholtz reciprocity and the isotropic limit of anisotropic Ward
//! (`reference/tests/failure_mode_properties.rs`).
//!
//! The guards themselves are in [`crate::brdf_guards`]; the WGSL twin has the
//! same guards, so what holds here holds on the GPU up to f32 rounding.

use glam::DVec3;
use std::f64::consts::PI;

use super::brdf::{brdf_eval, brdf_ward_normalization};
use super::test_support::{all_variants, dir};
use crate::brdf_guards::{ALPHA_RANGE, EXPONENT_RANGE, M_RANGE, MIN_COSINE, N_RANGE};
use crate::brdf_params::BrdfParams;
use crate::scene::{MaterialModel, WardVariant};

#[path = "failure_mode_properties.rs"]
mod properties;

/// The shading frame of every named test.
const N: DVec3 = DVec3::Z;
const T: DVec3 = DVec3::X;
const B: DVec3 = DVec3::Y;

/// Defaults of `model` with a visible diffuse and specular term.
fn params(model: MaterialModel, variant: WardVariant) -> BrdfParams {
    BrdfParams {
        diffuse: [0.5, 0.25, 0.0],
        specular: [1.0, 0.5, 0.0],
        variant,
        ..BrdfParams::defaults(model)
    }
}

/// Finite and ≥ 0 in every channel.
fn assert_sane(f: DVec3, what: &str) {
    for c in f.to_array() {
        assert!(c.is_finite() && c >= 0.0, "{what}: {f:?}");
    }
}

/// `kd / π`: the Lambertian term every shaded model adds.
fn diffuse_of(p: &BrdfParams) -> DVec3 {
    DVec3::from_array(p.diffuse) / PI
}

#[test]
fn grazing_light_and_view_stay_finite() {
    // n·l and n·v at 1e-7 (below the n·v floor MIN_COSINE) and 1e-4 (at it).
    for (model, variant) in all_variants() {
        let p = params(model, variant);
        for cl in [1e-7, 1e-4] {
            for cv in [1e-7, 1e-4, 0.5, 1.0] {
                for phi in [0.0, 0.5 * PI, PI] {
                    let (l, v) = (dir(cl, 0.0), dir(cv, phi));
                    let f = brdf_eval(&p, N, T, B, l, v);
                    assert_sane(f, &format!("{model:?}/{variant:?} n·l={cl} n·v={cv}"));
                    if model == MaterialModel::Lambertian {
                        assert_eq!(f, diffuse_of(&p));
                    }
                }
            }
            // Light in or below the tangent plane: exactly 0 (the n·l > 0 test).
            for below in [0.0, -1e-7, -1e-4] {
                assert_eq!(
                    brdf_eval(&p, N, T, B, dir(below, 0.0), dir(cl, 1.0)),
                    DVec3::ZERO
                );
            }
        }
    }
}

/// `base` with every roughness α (Ward's α, αx, αy; GGX's αx, αy) = `a`.
fn with_alpha(base: &BrdfParams, a: f64) -> BrdfParams {
    BrdfParams {
        alpha: a,
        alpha_x: a,
        alpha_y: a,
        ..*base
    }
}

/// `base` at α = each end of ALPHA_RANGE, checked finite and ≥ 0, and
/// checked to be what every α past that end (0, tiny, negative, −∞; above
/// 1, huge, +∞) evaluates as: the clamp.
fn alpha_clamp_ends(base: &BrdfParams, l: DVec3, v: DVec3, what: &str) -> [DVec3; 2] {
    let at = |a: f64| brdf_eval(&with_alpha(base, a), N, T, B, l, v);
    let ends = [at(ALPHA_RANGE.0), at(ALPHA_RANGE.1)];
    assert_sane(ends[0], &format!("{what}: α at its lower clamp"));
    assert_sane(ends[1], &format!("{what}: α at its upper clamp"));
    for a in [0.0, 1e-9, -1.0, 0.001, f64::NEG_INFINITY] {
        assert_eq!(at(a), ends[0], "{what}: α={a}");
    }
    for a in [1.5, 1e6, f64::INFINITY] {
        assert_eq!(at(a), ends[1], "{what}: α={a}");
    }
    ends
}

#[test]
fn alpha_to_zero_and_at_its_clamp() {
    // α below ALPHA_RANGE.0 (0, 1e-9, negative) evaluates as α = 0.005; above
    // 1 as 1. At the mirror direction (h = n, tan θh = 0) the lobe is the
    // bare normalization: 1992 `1/(4π α² sqrt(nl nv))`, finite at α = 0.005.
    for model in [MaterialModel::Ward, MaterialModel::WardAniso] {
        for variant in [WardVariant::Ward1992, WardVariant::Bounded] {
            let base = params(model, variant);
            let (l, v) = (dir(0.8, 0.0), dir(0.8, PI));
            let [at_min, _] = alpha_clamp_ends(&base, l, v, &format!("{model:?} {variant:?}"));
            let a = ALPHA_RANGE.0;
            let norm = brdf_ward_normalization(variant, a, a, N, l, v, 0.8, 0.8);
            let want = diffuse_of(&base) + DVec3::from_array(base.specular) * norm;
            assert!((at_min - want).abs().max_element() <= 1e-12 * want.max_element());
            if variant == WardVariant::Ward1992 {
                let expected = 1.0 / (4.0 * PI * a * a * 0.8);
                assert!((norm - expected).abs() <= 1e-12 * expected);
            }
            // Off the mirror direction the lobe at α = 0.005 underflows to 0:
            // only the diffuse term remains.
            let off = brdf_eval(&with_alpha(&base, 0.0), N, T, B, l, dir(0.8, 0.5 * PI));
            assert!((off - diffuse_of(&base)).abs().max_element() < 1e-12);
        }
    }
}

#[test]
fn ggx_alpha_to_zero_and_at_its_clamp() {
    // GGX clamps αx, αy into ALPHA_RANGE like Ward. At the mirror direction
    // (h = n) D = 1/(π αx αy): at α = 0.005 a sharp but finite peak, checked
    // here against §3.4 written out for this geometry.
    let base = params(MaterialModel::Ggx, WardVariant::Ward1992);
    let (l, v) = (dir(0.8, 0.0), dir(0.8, PI));
    let [at_min, at_max] = alpha_clamp_ends(&base, l, v, "GGX");
    for (a, got) in [(ALPHA_RANGE.0, at_min), (ALPHA_RANGE.1, at_max)] {
        let tan2 = (1.0 - 0.64) / 0.64;
        let lambda = (-1.0 + (1.0 + a * a * tan2).sqrt()) / 2.0;
        let g2 = 1.0 / (1.0 + 2.0 * lambda);
        let d = 1.0 / (PI * a * a);
        let ks = DVec3::from_array(base.specular);
        let f = ks + (DVec3::ONE - ks) * 0.2_f64.powi(5);
        let want = diffuse_of(&base) + f * d * g2 / (4.0 * 0.8 * 0.8);
        assert!(
            (got - want).abs().max_element() <= 1e-12 * want.max_element(),
            "GGX α={a}: {got} ≠ {want}"
        );
    }
    // Off the mirror direction the α = 0.005 lobe is tiny but finite
    // (GGX's tail is a power law, not Ward's exponential).
    let off = brdf_eval(&with_alpha(&base, 0.0), N, T, B, l, dir(0.8, 0.5 * PI));
    assert_sane(off, "GGX α=0 off the mirror direction");
    assert!((off - diffuse_of(&base)).abs().max_element() < 1e-3);
}

#[test]
fn beckmann_m_to_zero() {
    // m ≤ 0.01 evaluates as m = 0.01: D at h = n is 1/m² = 1e4, finite.
    let base = params(MaterialModel::CookTorrance, WardVariant::Ward1992);
    let (l, v) = (dir(0.6, 0.0), dir(0.6, PI));
    let at_min = brdf_eval(
        &BrdfParams {
            m: M_RANGE.0,
            ..base
        },
        N,
        T,
        B,
        l,
        v,
    );
    assert_sane(at_min, "m at its clamp");
    for m in [0.0, 1e-12, -3.0, f64::NAN] {
        assert_eq!(
            brdf_eval(&BrdfParams { m, ..base }, N, T, B, l, v),
            at_min,
            "m={m}"
        );
    }
    // Bound: F ≤ 1, G ≤ 1, D(h = n) = 1/m², so f ≤ kd/π + ks/(m² π nl nv).
    let bound = diffuse_of(&base).max_element() + 1.0 / (M_RANGE.0.powi(2) * PI * 0.36);
    assert!(at_min.max_element() <= bound);
    // About 14° off the mirror direction (θh ≈ 7°, tan²θh/m² ≈ 144) the
    // m = 0.01 lobe is below 1e-58: only the diffuse term remains.
    let off = brdf_eval(
        &BrdfParams { m: 0.0, ..base },
        N,
        T,
        B,
        l,
        dir(0.6, PI - 0.3),
    );
    assert!((off - diffuse_of(&base)).abs().max_element() < 1e-12);
}

#[test]
fn blinn_phong_exponent_zero_and_1e4() {
    let base = params(MaterialModel::BlinnPhong, WardVariant::Ward1992);
    let ks = DVec3::from_array(base.specular);
    let (l, v) = (dir(0.7, 0.0), dir(0.3, 2.0));
    // e = 0: (n·h)⁰ = 1 for every h, the lobe is the constant 8/(8π) = 1/π.
    for e in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
        let f = brdf_eval(
            &BrdfParams {
                exponent: e,
                ..base
            },
            N,
            T,
            B,
            l,
            v,
        );
        let want = diffuse_of(&base) + ks / PI;
        assert!((f - want).abs().max_element() <= 1e-15, "e={e}: {f}");
    }
    // e = 1e4 (and beyond, clamped) at the mirror direction: (1e4 + 8)/(8π).
    let (lm, vm) = (dir(0.7, 0.0), dir(0.7, PI));
    for e in [EXPONENT_RANGE.1, 1e5, f64::INFINITY] {
        let f = brdf_eval(
            &BrdfParams {
                exponent: e,
                ..base
            },
            N,
            T,
            B,
            lm,
            vm,
        );
        let want = diffuse_of(&base) + ks * (EXPONENT_RANGE.1 + 8.0) / (8.0 * PI);
        assert!(
            (f - want).abs().max_element() <= 1e-9 * want.max_element(),
            "e={e}: {f}"
        );
    }
    // 10° off the mirror direction, (n·h)^1e4 underflows harmlessly to 0.
    let off = brdf_eval(
        &BrdfParams {
            exponent: 1e4,
            ..base
        },
        N,
        T,
        B,
        lm,
        dir(0.7, 2.0),
    );
    assert_sane(off, "e=1e4 off-peak");
    assert!((off - diffuse_of(&base)).abs().max_element() < 1e-12);
}

#[test]
fn index_of_refraction_one_has_no_specular() {
    // n = 1: no interface, F = 0 exactly, only the diffuse term. n < 1
    // (and NaN) clamps to 1; n beyond 255 clamps to 255 (F → 1).
    let base = params(MaterialModel::CookTorrance, WardVariant::Ward1992);
    for &(l, v) in &[
        (dir(0.6, 0.0), dir(0.6, PI)),
        (dir(0.9, 0.0), dir(0.2, 1.0)),
    ] {
        for eta in [N_RANGE.0, 0.5, 0.0, -2.0, f64::NAN] {
            let f = brdf_eval(&BrdfParams { n: eta, ..base }, N, T, B, l, v);
            assert_eq!(f, diffuse_of(&base), "n={eta}");
        }
        let at_max = brdf_eval(
            &BrdfParams {
                n: N_RANGE.1,
                ..base
            },
            N,
            T,
            B,
            l,
            v,
        );
        let beyond = brdf_eval(&BrdfParams { n: 1e9, ..base }, N, T, B, l, v);
        assert_sane(at_max, "n at its upper clamp");
        assert_eq!(at_max, beyond);
    }
}

#[test]
fn half_vector_perpendicular_to_normal() {
    // l + v in the tangent plane (n·h = 0, which forces n·v = −n·l) and
    // l = −v (h undefined, set to n). n·h is floored at MIN_COSINE.
    for (model, variant) in all_variants() {
        let p = params(model, variant);
        for cl in [1e-7, 1e-4, 0.5, 1.0] {
            let l = dir(cl, 0.3);
            for v in [dir(-cl, 0.3 + PI + 0.5), dir(-cl, 1.7), -l] {
                let f = brdf_eval(&p, N, T, B, l, v);
                assert_sane(f, &format!("{model:?}/{variant:?} h ⟂ n, l={l} v={v}"));
                if model == MaterialModel::Lambertian {
                    assert_eq!(f, diffuse_of(&p));
                }
            }
        }
    }
}

/// Degenerate tangent frames (t ∥ n, zero vectors) under lit geometries:
/// `(t, b, n·l, n·v, l, v)`, from near-normal to grazing.
fn degenerate_frames() -> Vec<(DVec3, DVec3, f64, f64, DVec3, DVec3)> {
    let frames = [
        (N, N),
        (N, DVec3::ZERO),
        (-N, B),
        (DVec3::ZERO, DVec3::ZERO),
    ];
    let geometries = [(0.9, 0.9, PI), (0.5, 0.2, 1.0), (1e-4, 1e-7, 2.0)];
    frames
        .iter()
        .flat_map(|&(t, b)| {
            geometries
                .iter()
                .map(move |&(cl, cv, phi)| (t, b, cl, cv, dir(cl, 0.0), dir(cv, phi)))
        })
        .collect()
}

#[test]
fn degenerate_tangent_parallel_to_normal() {
    // t ∥ n (a flagged or broken tangent): anisotropic Ward reads garbage
    // directions but stays finite, ≥ 0 and under its normalization, since
    // its exponential factor is in [0, 1].
    for variant in [WardVariant::Ward1992, WardVariant::Bounded] {
        let p = BrdfParams {
            alpha_x: 0.1,
            alpha_y: 0.4,
            ..params(MaterialModel::WardAniso, variant)
        };
        for (t, b, cl, cv, l, v) in degenerate_frames() {
            let f = brdf_eval(&p, N, t, b, l, v);
            assert_sane(f, &format!("{variant:?} t={t} b={b}"));
            let norm = brdf_ward_normalization(variant, 0.1, 0.4, N, l, v, cl, cv.max(MIN_COSINE));
            let bound = diffuse_of(&p).max_element() + norm * (1.0 + 1e-12);
            assert!(f.max_element() <= bound, "{variant:?} t={t}: {f} > {bound}");
        }
    }
}

#[test]
fn ggx_degenerate_tangent_parallel_to_normal() {
    // t ∥ n (or zero): GGX dots garbage directions into D and Λ, but D's
    // denominator keeps (h·n)⁴ ≥ BRDF_MIN_COSINE⁴ and Λ ≥ 0, so f stays
    // finite, ≥ 0 and below kd/π + D_max / (4 (n·l)(n·v)) with
    // D_max = 1/(π αx αy (n·h)⁴) and F ≤ 1.
    let p = BrdfParams {
        alpha_x: 0.1,
        alpha_y: 0.4,
        specular: [0.9, 0.5, 0.04],
        ..params(MaterialModel::Ggx, WardVariant::Ward1992)
    };
    for (t, b, cl, cv, l, v) in degenerate_frames() {
        let f = brdf_eval(&p, N, t, b, l, v);
        assert_sane(f, &format!("GGX t={t} b={b}"));
        let h = (l + v).normalize();
        let nh = N.dot(h).max(MIN_COSINE);
        let d_max = 1.0 / (PI * 0.1 * 0.4 * nh.powi(4));
        let bound =
            diffuse_of(&p).max_element() + d_max / (4.0 * cl * cv.max(MIN_COSINE)) * (1.0 + 1e-12);
        assert!(f.max_element() <= bound, "GGX t={t}: {f} > {bound}");
    }
}

#[test]
fn back_facing_interpolated_normals() {
    // An interpolated normal can face away from the eye (n·v < 0) while the
    // light is in front. The BRDF does not hide it: n·v is floored at
    // MIN_COSINE and the value is that of a view at n·v = 1e-4, finite and
    // ≥ 0; for Lambertian exactly kd/π. With the light behind: exactly 0.
    for (model, variant) in all_variants() {
        let p = params(model, variant);
        for cv in [-1e-4, -0.3, -1.0] {
            for phi in [0.0, PI] {
                let (l, v) = (dir(0.7, 0.0), dir(cv, phi));
                let f = brdf_eval(&p, N, T, B, l, v);
                assert_sane(f, &format!("{model:?}/{variant:?} n·v={cv}"));
                if model == MaterialModel::Lambertian {
                    assert_eq!(f, diffuse_of(&p));
                }
                assert_eq!(brdf_eval(&p, N, T, B, dir(-0.7, 0.0), v), DVec3::ZERO);
            }
        }
    }
}

#[test]
fn zero_length_normals_are_unlit() {
    // n = 0 (a normal that interpolated to nothing): n·l = 0, exactly 0.
    for (model, variant) in all_variants() {
        let p = params(model, variant);
        let (l, v) = (dir(0.7, 0.0), dir(0.7, PI));
        assert_eq!(brdf_eval(&p, DVec3::ZERO, T, B, l, v), DVec3::ZERO);
        assert_eq!(
            brdf_eval(&p, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, l, v),
            DVec3::ZERO
        );
    }
}

/// A NaN test's parameters of (`model`, `variant`) and its directions:
/// a light and a view above the surface, and the all-NaN vector.
fn nan_case(model: MaterialModel, variant: WardVariant) -> (BrdfParams, [DVec3; 3]) {
    let (l, v) = (dir(0.7, 0.0), dir(0.6, 2.5));
    (params(model, variant), [l, v, DVec3::splat(f64::NAN)])
}

#[test]
fn nan_inputs() {
    for (model, variant) in all_variants() {
        let (p, [l, v, nan3]) = nan_case(model, variant);
        // NaN normal or light direction: n·l is NaN, fails `n·l > 0`: 0.
        assert_eq!(brdf_eval(&p, nan3, T, B, l, v), DVec3::ZERO);
        assert_eq!(brdf_eval(&p, N, T, B, nan3, v), DVec3::ZERO);
        assert_eq!(
            brdf_eval(&p, N, T, B, DVec3::new(f64::NAN, 0.0, 1.0), v),
            DVec3::ZERO
        );
        // NaN parameters: every clamp maps NaN to its lower bound (f64::max,
        // WGSL max), so NaN roughness reads as the smoothest surface allowed.
        let nan_params = BrdfParams {
            exponent: f64::NAN,
            m: f64::NAN,
            n: f64::NAN,
            alpha: f64::NAN,
            alpha_x: f64::NAN,
            alpha_y: f64::NAN,
            diffuse: [f64::NAN; 3],
            specular: [f64::NAN; 3],
            ..p
        };
        let lows = BrdfParams {
            exponent: EXPONENT_RANGE.0,
            m: M_RANGE.0,
            n: N_RANGE.0,
            alpha: ALPHA_RANGE.0,
            alpha_x: ALPHA_RANGE.0,
            alpha_y: ALPHA_RANGE.0,
            diffuse: [0.0; 3],
            specular: [0.0; 3],
            ..p
        };
        let f = brdf_eval(&nan_params, N, T, B, l, v);
        assert_sane(f, &format!("{model:?}/{variant:?} NaN parameters"));
        assert_eq!(f, brdf_eval(&lows, N, T, B, l, v));
    }
}

// ---------------------------------------------------------------------------
// Property tests.

/// Guarded (formerly a known gap): a NaN view direction `v` (a NaN eye-space
/// position) or a NaN tangent frame used to give NaN, because
/// `h = normalize(l + v)` stayed NaN through the `max` clamps. `brdf_eval`
/// and its WGSL twin now test every direction with `|x| ≤
/// MAX_DIRECTION_COMPONENT` (false for NaN and ±∞): a non-finite n, l or v
/// gives f = 0 for every model, a non-finite t or b gives f = 0 for
/// anisotropic Ward (the only model reading them). This asserts exactly 0.
#[test]
fn nan_view_or_tangent_direction() {
    for (model, variant) in all_variants() {
        let (p, [l, v, nan3]) = nan_case(model, variant);
        let what = format!("{model:?}/{variant:?}");
        assert_sane(brdf_eval(&p, N, T, B, l, nan3), &format!("{what} v = NaN"));
        assert_sane(
            brdf_eval(&p, N, nan3, nan3, l, v),
            &format!("{what} t = b = NaN"),
        );
        // The documented guarded values.
        let inf3 = DVec3::new(f64::INFINITY, 0.0, 1.0);
        for bad in [nan3, inf3, -inf3] {
            assert_eq!(
                brdf_eval(&p, N, T, B, l, bad),
                DVec3::ZERO,
                "{what} v = {bad}"
            );
            assert_eq!(
                brdf_eval(&p, N, T, B, bad, v),
                DVec3::ZERO,
                "{what} l = {bad}"
            );
            assert_eq!(
                brdf_eval(&p, bad, T, B, l, v),
                DVec3::ZERO,
                "{what} n = {bad}"
            );
            let tb = brdf_eval(&p, N, bad, B, l, v);
            if model.needs_tangent() {
                assert_eq!(tb, DVec3::ZERO, "{what} t = {bad}");
            } else {
                assert_eq!(tb, brdf_eval(&p, N, T, B, l, v), "{what} t = {bad}");
            }
        }
    }
}

/// The part of the NaN-direction gap that is guarded today: Lambertian and
/// Blinn-Phong ignore a NaN view direction or tangent frame's θh, and
/// nothing but the tangent models (anisotropic Ward, GGX) reads the tangent frame.
#[test]
fn nan_view_or_tangent_direction_where_guarded() {
    let nan3 = DVec3::splat(f64::NAN);
    for (model, variant) in all_variants() {
        let p = params(model, variant);
        let (l, v) = (dir(0.7, 0.0), dir(0.6, 2.5));
        if matches!(
            model,
            MaterialModel::Unshaded | MaterialModel::Lambertian | MaterialModel::BlinnPhong
        ) {
            assert_sane(
                brdf_eval(&p, N, T, B, l, nan3),
                &format!("{model:?} v = NaN"),
            );
        }
        if !model.needs_tangent() {
            assert_eq!(
                brdf_eval(&p, N, nan3, nan3, l, v),
                brdf_eval(&p, N, T, B, l, v)
            );
        }
    }
}
