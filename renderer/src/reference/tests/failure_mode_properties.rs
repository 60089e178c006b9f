//! Property tests (proptest) of the CPU reference BRDFs over random
//! frames, directions and parameters far beyond their clamps:
//! non-negativity, finiteness, Helmholtz reciprocity and the isotropic
//! limit of anisotropic Ward.

use glam::DVec3;
use proptest::prelude::*;

use super::*;

/// A uniform direction on the unit sphere from (z, φ).
fn sphere(z: f64, phi: f64) -> DVec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// A right-handed orthonormal frame (n, t, b) from n's (z, φ) and a twist.
fn frame(z: f64, phi: f64, twist: f64) -> (DVec3, DVec3, DVec3) {
    let n = sphere(z, phi);
    let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t0 = (helper - n * n.dot(helper)).normalize();
    let b0 = n.cross(t0);
    let t = t0 * twist.cos() + b0 * twist.sin();
    (n, t, n.cross(t))
}

/// Parameters of `model`: anything from far below to far beyond each clamp.
fn arb_params(
    model: MaterialModel,
    variant: WardVariant,
    rgb: [f64; 6],
    scalars: [f64; 6],
) -> BrdfParams {
    BrdfParams {
        model,
        color: [1.0; 3],
        diffuse: [rgb[0], rgb[1], rgb[2]],
        specular: [rgb[3], rgb[4], rgb[5]],
        exponent: scalars[0],
        m: scalars[1],
        n: scalars[2],
        alpha: scalars[3],
        alpha_x: scalars[4],
        alpha_y: scalars[5],
        variant,
        // The compensation's factor multiplies the lobe: its guards too.
        multiscatter: true,
    }
}

/// A scalar parameter: mostly inside the ranges, sometimes out of them.
fn arb_scalar() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => 0.0..2.0_f64,
        1 => 0.0..2e4_f64,
        1 => -1.0..0.0_f64,
        1 => Just(0.0),
    ]
}

/// (z, φ) of a uniform direction on the unit sphere.
fn arb_unit() -> impl Strategy<Value = (f64, f64)> {
    (-1.0..=1.0_f64, 0.0..std::f64::consts::TAU)
}

/// (z, φ) of a direction above the guard floor: z in (2·MIN_COSINE, 1]
/// (twice the floor, so rounding of the frame cannot push it below).
fn arb_upper() -> impl Strategy<Value = (f64, f64)> {
    (2.0 * MIN_COSINE..=1.0_f64, 0.0..std::f64::consts::TAU)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2_000))]

    /// f ≥ 0 and finite for every model, any frame, any l and v.
    #[test]
    fn prop_non_negative_and_finite(
        rgb in prop::array::uniform6(0.0..2.0_f64),
        scalars in prop::array::uniform6(arb_scalar()),
        nf in arb_unit(), twist in 0.0..std::f64::consts::TAU,
        ld in arb_unit(), vd in arb_unit(),
    ) {
        let (n, t, b) = frame(nf.0, nf.1, twist);
        let (l, v) = (sphere(ld.0, ld.1), sphere(vd.0, vd.1));
        for (model, variant) in all_variants() {
            let p = arb_params(model, variant, rgb, scalars);
            let f = brdf_eval(&p, n, t, b, l, v);
            for c in f.to_array() {
                prop_assert!(c.is_finite() && c >= 0.0, "{:?}/{:?}: {}", model, variant, f);
            }
            if !(n.dot(l) > 0.0) {
                prop_assert_eq!(f, DVec3::ZERO);
            }
        }
    }

    /// Helmholtz reciprocity f(l, v) = f(v, l) within 1e-6 relative, where
    /// n·l and n·v both exceed MIN_COSINE: below it n·v is floored and n·l
    /// is not (its floor is 1e-12), so swapping l and v changes the inputs.
    /// Every model of §3.4 is symmetric in l and v otherwise: h, n·h and
    /// v·h = l·h are, Cook-Torrance's G = min(1, 2 nh nv/vh, 2 nh nl/vh)
    /// is, and so are both Ward normalizations.
    #[test]
    fn prop_helmholtz_reciprocity(
        rgb in prop::array::uniform6(0.0..2.0_f64),
        scalars in prop::array::uniform6(arb_scalar()),
        nf in arb_unit(), twist in 0.0..std::f64::consts::TAU,
        ld in arb_upper(), vd in arb_upper(),
    ) {
        let (n, t, b) = frame(nf.0, nf.1, twist);
        // Local directions with cosine in (MIN_COSINE, 1], into world space.
        let world = |d: DVec3| t * d.x + b * d.y + n * d.z;
        let (l, v) = (world(sphere(ld.0, ld.1)), world(sphere(vd.0, vd.1)));
        prop_assume!(n.dot(l) > MIN_COSINE && n.dot(v) > MIN_COSINE);
        for (model, variant) in all_variants() {
            // Without GGX's compensation: Turquin's factor is of the view
            // alone, so the compensated lobe is not reciprocal, by design.
            let p = BrdfParams { multiscatter: false, ..arb_params(model, variant, rgb, scalars) };
            let f_lv = brdf_eval(&p, n, t, b, l, v);
            let f_vl = brdf_eval(&p, n, t, b, v, l);
            let scale = f_lv.abs().max(f_vl.abs()).max_element();
            prop_assert!(
                (f_lv - f_vl).abs().max_element() <= 1e-6 * scale,
                "{:?}/{:?}: f(l,v)={} f(v,l)={}", model, variant, f_lv, f_vl
            );
        }
    }

    /// Anisotropic Ward with αx = αy = α is isotropic Ward, both variants
    /// (relative 1e-9: the two compute tan²θh by different roundings and the
    /// exponential turns that into a relative error of tan²θh/α² · 1e-16).
    #[test]
    fn prop_isotropic_limit(
        specular in prop::array::uniform3(0.0..2.0_f64),
        alpha in -0.1..1.5_f64,
        nf in arb_unit(), twist in 0.0..std::f64::consts::TAU,
        ld in arb_unit(), vd in arb_unit(),
    ) {
        let (n, t, b) = frame(nf.0, nf.1, twist);
        let (l, v) = (sphere(ld.0, ld.1), sphere(vd.0, vd.1));
        for variant in [WardVariant::Ward1992, WardVariant::Bounded] {
            let iso = BrdfParams {
                specular,
                alpha,
                alpha_x: 0.3,
                alpha_y: 0.7,
                diffuse: [0.0; 3],
                ..params(MaterialModel::Ward, variant)
            };
            let aniso = BrdfParams {
                model: MaterialModel::WardAniso,
                alpha_x: alpha,
                alpha_y: alpha,
                alpha: 0.3,
                ..iso
            };
            let fi = brdf_eval(&iso, n, t, b, l, v);
            let fa = brdf_eval(&aniso, n, t, b, l, v);
            let scale = fi.abs().max(fa.abs()).max_element();
            prop_assert!(
                (fi - fa).abs().max_element() <= 1e-9 * scale + 1e-300,
                "{:?} α={}: ward {} vs ward-aniso {}", variant, alpha, fi, fa
            );
        }
    }
}
