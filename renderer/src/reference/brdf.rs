//! The BRDFs of DESIGN.md §3.4 in f64: a function-by-function mirror of
//! `shaders/brdf.wgsl` (same names, same guard order, same clamps). The
//! comments on the guards, and why each exists, are in the WGSL file; the
//! guard values come from [`crate::brdf_guards`] in both.
//!
//! n, t, b, l, v are unit vectors; n is the normal, t and b the tangent frame
//! (only the tangent models, anisotropic Ward and GGX, read them), l points to the light, v to the eye.

use glam::DVec3;
use std::f64::consts::PI;

use crate::brdf_guards::{
    MAX_DIRECTION_COMPONENT, MIN_COSINE, MIN_HALF_VECTOR_LENGTH_SQUARED, MIN_LIGHT_COSINE,
};
use crate::brdf_multiscatter::compensation;
use crate::brdf_params::BrdfParams;
use crate::material_models::Param;
use crate::scene::{MaterialModel, WardVariant};

/// WGSL `brdf_clamp_scalar`: `min(max(x, lo), hi)` for finite x; a NaN maps
/// to `lo` (tested explicitly, as the WGSL tests its bits), +∞ to `hi`, −∞ to
/// `lo`.
pub fn brdf_clamp_scalar(x: f64, (lo, hi): (f64, f64)) -> f64 {
    let y = if x.is_nan() { lo } else { x };
    let above = if y > lo { y } else { lo };
    if above < hi { above } else { hi }
}

/// Clamps every parameter into its documented range (material-model table;
/// colours per channel): the mirror of the generated WGSL `brdf_clamp_params`.
pub fn brdf_clamp_params(p: &BrdfParams) -> BrdfParams {
    let mut q = *p;
    for param in Param::ALL {
        let range = param.spec().range;
        q.set(param, p.get(param).map(|x| brdf_clamp_scalar(x, range)));
    }
    q
}

/// WGSL `brdf_direction_is_finite`: no component NaN or ±∞, and every
/// |component| ≤ [`MAX_DIRECTION_COMPONENT`].
pub fn brdf_direction_is_finite(d: DVec3) -> bool {
    d.to_array()
        .iter()
        .all(|c| c.is_finite() && c.abs() <= MAX_DIRECTION_COMPONENT)
}

/// h = normalize(l + v), or n when |l + v|² ≤ the guard (l ≈ −v).
pub fn brdf_half_vector(n: DVec3, l: DVec3, v: DVec3) -> DVec3 {
    let sum = l + v;
    let len2 = sum.dot(sum);
    if len2 <= MIN_HALF_VECTOR_LENGTH_SQUARED {
        return n;
    }
    sum / len2.sqrt()
}

/// tan²θh = |n × h|² / (n·h)², `nh` already clamped.
pub fn brdf_tan2_half(n: DVec3, h: DVec3, nh: f64) -> f64 {
    let s = n.cross(h);
    s.dot(s) / (nh * nh)
}

/// f = kd / π.
pub fn brdf_lambertian(kd: DVec3) -> DVec3 {
    kd / PI
}

/// (e + 8)/(8π) · (n·h)^e.
pub fn brdf_blinn_phong_lobe(nh: f64, e: f64) -> f64 {
    (e + 8.0) / (8.0 * PI) * nh.powf(e)
}

/// Beckmann D = exp(−tan²θh / m²) / (m² cos⁴θh).
pub fn brdf_beckmann_d(nh: f64, tan2: f64, m: f64) -> f64 {
    let m2 = m * m;
    let nh2 = nh * nh;
    (-tan2 / m2).exp() / (m2 * nh2 * nh2)
}

/// Dielectric unpolarized Fresnel, c = v·h, eta = n (index of refraction).
pub fn brdf_fresnel_dielectric(c: f64, eta: f64) -> f64 {
    let k = eta * eta - 1.0;
    let g = (k + c * c).sqrt();
    let gp = g + c;
    let gm = k / gp;
    let a = c * gp - 1.0;
    let d = c * gm + 1.0;
    0.5 * (gm * gm) / (gp * gp) * (1.0 + (a * a) / (d * d))
}

/// G = min(1, 2(n·h)(n·v)/(v·h), 2(n·h)(n·l)/(v·h)).
pub fn brdf_cook_torrance_g(nh: f64, nv: f64, nl: f64, vh: f64) -> f64 {
    1.0_f64.min((2.0 * nh * nv / vh).min(2.0 * nh * nl / vh))
}

/// F·D·G / (π (n·l)(n·v)).
#[allow(clippy::too_many_arguments, reason = "mirrors the WGSL signature")]
pub fn brdf_cook_torrance_lobe(
    nh: f64,
    nv: f64,
    nl: f64,
    vh: f64,
    tan2: f64,
    m: f64,
    eta: f64,
) -> f64 {
    let f = brdf_fresnel_dielectric(vh, eta);
    let d = brdf_beckmann_d(nh, tan2, m);
    let g = brdf_cook_torrance_g(nh, nv, nl, vh);
    f * d * g / (PI * nl * nv)
}

/// The Ward normalization: 1992 `1/(4π αx αy sqrt(nl nv))` or bounded
/// `(H·H)/(π αx αy (H·n)⁴)`, H = l + v, H·n clamped.
#[allow(clippy::too_many_arguments, reason = "mirrors the WGSL signature")]
pub fn brdf_ward_normalization(
    variant: WardVariant,
    ax: f64,
    ay: f64,
    n: DVec3,
    l: DVec3,
    v: DVec3,
    nl: f64,
    nv: f64,
) -> f64 {
    if variant == WardVariant::Bounded {
        let big_h = l + v;
        let hn = big_h.dot(n).max(MIN_COSINE);
        let hn2 = hn * hn;
        return big_h.dot(big_h) / (PI * ax * ay * hn2 * hn2);
    }
    1.0 / (4.0 * PI * ax * ay * (nl * nv).sqrt())
}

/// exp(−tan²θh/α²) · normalization.
#[allow(clippy::too_many_arguments, reason = "mirrors the WGSL signature")]
pub fn brdf_ward_lobe(
    variant: WardVariant,
    alpha: f64,
    tan2: f64,
    n: DVec3,
    l: DVec3,
    v: DVec3,
    nl: f64,
    nv: f64,
) -> f64 {
    let e = (-tan2 / (alpha * alpha)).exp();
    e * brdf_ward_normalization(variant, alpha, alpha, n, l, v, nl, nv)
}

/// exp(−((h·t/αx)² + (h·b/αy)²)/(h·n)²) · normalization, `nh` clamped.
#[allow(clippy::too_many_arguments, reason = "mirrors the WGSL signature")]
pub fn brdf_ward_aniso_lobe(
    variant: WardVariant,
    ax: f64,
    ay: f64,
    nh: f64,
    h: DVec3,
    n: DVec3,
    t: DVec3,
    b: DVec3,
    l: DVec3,
    v: DVec3,
    nl: f64,
    nv: f64,
) -> f64 {
    let x = h.dot(t) / ax;
    let y = h.dot(b) / ay;
    let e = (-(x * x + y * y) / (nh * nh)).exp();
    e * brdf_ward_normalization(variant, ax, ay, n, l, v, nl, nv)
}

/// Smith Λ(ω) of anisotropic GGX, `wn` = ω·n already clamped:
/// (−1 + sqrt(1 + (αx²(ω·t)² + αy²(ω·b)²)/(ω·n)²)) / 2.
pub fn brdf_ggx_lambda(w: DVec3, t: DVec3, b: DVec3, ax: f64, ay: f64, wn: f64) -> f64 {
    let x = ax * w.dot(t);
    let y = ay * w.dot(b);
    (-1.0 + (1.0 + (x * x + y * y) / (wn * wn)).sqrt()) * 0.5
}

/// Anisotropic GGX specular F·D·G2 / (4 (n·l)(n·v)) with Trowbridge-Reitz D,
/// height-correlated Smith G2 and Schlick F (F0 = ks, per channel).
#[allow(clippy::too_many_arguments, reason = "mirrors the WGSL signature")]
pub fn brdf_ggx_lobe(
    ks: DVec3,
    ax: f64,
    ay: f64,
    nh: f64,
    h: DVec3,
    t: DVec3,
    b: DVec3,
    l: DVec3,
    v: DVec3,
    nl: f64,
    nv: f64,
    vh: f64,
) -> DVec3 {
    let x = h.dot(t) / ax;
    let y = h.dot(b) / ay;
    let q = x * x + y * y + nh * nh;
    let d = 1.0 / (PI * ax * ay * q * q);
    let g2 =
        1.0 / (1.0 + brdf_ggx_lambda(l, t, b, ax, ay, nl) + brdf_ggx_lambda(v, t, b, ax, ay, nv));
    let c = (1.0 - vh).clamp(0.0, 1.0);
    let c2 = c * c;
    let schlick = c2 * c2 * c;
    let f = ks + (DVec3::ONE - ks) * schlick;
    f * (d * g2 / (4.0 * nl * nv))
}

/// f(l, v) of `p_in`: 0 where n·l ≤ 0 (or NaN) and for
/// [`MaterialModel::Unshaded`]; 0 when n, l or v is non-finite (NaN or ±∞),
/// and for a tangent model (anisotropic Ward, GGX) when t or b is; finite and ≥ 0 everywhere else,
/// whatever the parameters (NaN → lower bound, ±∞ → bound).
pub fn brdf_eval(p_in: &BrdfParams, n: DVec3, t: DVec3, b: DVec3, l: DVec3, v: DVec3) -> DVec3 {
    let nl_raw = n.dot(l);
    if !(nl_raw > 0.0) || p_in.model == MaterialModel::Unshaded {
        return DVec3::ZERO;
    }
    if !brdf_direction_is_finite(n) || !brdf_direction_is_finite(l) || !brdf_direction_is_finite(v)
    {
        return DVec3::ZERO;
    }
    if p_in.model.needs_tangent() && !(brdf_direction_is_finite(t) && brdf_direction_is_finite(b)) {
        return DVec3::ZERO;
    }
    let p = brdf_clamp_params(p_in);
    let nl = nl_raw.max(MIN_LIGHT_COSINE);
    let nv = n.dot(v).max(MIN_COSINE);
    let h = brdf_half_vector(n, l, v);
    // WGSL's `min(max(dot(n, h), BRDF_MIN_COSINE), 1.0)`, line for line (the
    // directions are finite here, so no NaN reaches it either way).
    #[allow(clippy::manual_clamp)]
    let nh = n.dot(h).max(MIN_COSINE).min(1.0);
    let vh = v.dot(h).max(MIN_COSINE);
    let kd = DVec3::from_array(p.diffuse);
    let ks = DVec3::from_array(p.specular);
    let diffuse = brdf_lambertian(kd);
    match p.model {
        MaterialModel::Unshaded => DVec3::ZERO,
        MaterialModel::Lambertian => diffuse,
        MaterialModel::BlinnPhong => diffuse + ks * brdf_blinn_phong_lobe(nh, p.exponent),
        MaterialModel::CookTorrance => {
            let tan2 = brdf_tan2_half(n, h, nh);
            diffuse + ks * brdf_cook_torrance_lobe(nh, nv, nl, vh, tan2, p.m, p.n)
        }
        MaterialModel::Ward => {
            let tan2 = brdf_tan2_half(n, h, nh);
            diffuse + ks * brdf_ward_lobe(p.variant, p.alpha, tan2, n, l, v, nl, nv)
        }
        MaterialModel::WardAniso => {
            let lobe = brdf_ward_aniso_lobe(
                p.variant, p.alpha_x, p.alpha_y, nh, h, n, t, b, l, v, nl, nv,
            );
            diffuse + ks * lobe
        }
        MaterialModel::Ggx => {
            let lobe = brdf_ggx_lobe(ks, p.alpha_x, p.alpha_y, nh, h, t, b, l, v, nl, nv, vh);
            if p.multiscatter {
                diffuse + lobe * compensation(ks, nv, p.alpha_x, p.alpha_y)
            } else {
                diffuse + lobe
            }
        }
    }
}
