// import: brdf
// brdf_sampling.wgsl — the BRDF-side sampling strategy of the reference path
// (ibl_reference.wgsl). A mixture of two lobes:
// - with probability 1 − p_s, the cosine lobe about n (pdf n·l / π): the
//   diffuse term's shape, and a direction any BRDF can reflect from;
// - with probability p_s, a specular direction: h drawn from the GGX
//   distribution of visible normals (Heitz 2018, "Sampling the GGX
//   Distribution of Visible Normals") with the model's roughness as
//   (αx, αy), and l = reflect(−v, h); pdf = G1(v) D(h) / (4 n·v). That is
//   GGX's own lobe, and the proxy of the other models' lobes (α = m for
//   Cook-Torrance's Beckmann, Ward's α, αx, αy, and α = √(2 / (e + 2))
//   for Blinn-Phong's exponent e): a close shape is all the variance needs,
//   and the mixture's pdf below is what the estimator divides by, so it
//   stays unbiased whatever the proxy's fit.
// p_s is the specular reflectance's share of the luminance of
// specular + diffuse, kept in [BRDF_SAMPLING_MIN_LOBE_PROBABILITY,
// 1 − BRDF_SAMPLING_MIN_LOBE_PROBABILITY] when both lobes exist.

struct BrdfSample {
    l: vec3<f32>,
    pdf: f32,
}

// The sampling frame: t, b, n (t, b from the surface for tangent models).
struct BrdfSamplingFrame {
    t: vec3<f32>,
    b: vec3<f32>,
    n: vec3<f32>,
}

// An orthonormal frame around unit n (Duff et al. 2017).
fn brdf_sampling_basis(n: vec3<f32>) -> mat2x3<f32> {
    let sign = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    return mat2x3<f32>(
        vec3<f32>(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        vec3<f32>(b, sign + n.y * n.y * a, -n.y),
    );
}

// The BRDF-sampling frame: the surface's tangent frame where the model
// has one, else any frame about n (the sampled lobes are then isotropic).
fn brdf_sampling_frame(n: vec3<f32>, t: vec3<f32>, b: vec3<f32>) -> BrdfSamplingFrame {
    if dot(t, t) > 0.5 && dot(b, b) > 0.5 {
        return BrdfSamplingFrame(t, b, n);
    }
    let basis = brdf_sampling_basis(n);
    return BrdfSamplingFrame(basis[0], basis[1], n);
}

// The specular lobe's (αx, αy), brdf_sampling_alpha, is generated from the
// material-model table (renderer/src/material_models/lobe_width.rs).

fn brdf_sampling_luminance(rgb: vec3<f32>) -> f32 {
    return dot(max(rgb, vec3<f32>(0.0)), vec3<f32>(0.2126, 0.7152, 0.0722));
}

// p_s, the probability of the specular lobe (0 where v is below the
// surface: visible normals need n·v > 0).
fn brdf_specular_probability(p: BrdfParams, alpha: vec2<f32>, nv: f32) -> f32 {
    if alpha.x <= 0.0 || !(nv > 0.0) {
        return 0.0;
    }
    let specular = brdf_sampling_luminance(p.specular);
    let diffuse = brdf_sampling_luminance(p.diffuse);
    if !(specular > 0.0) {
        return 0.0;
    }
    if !(diffuse > 0.0) {
        return 1.0;
    }
    let share = specular / (specular + diffuse);
    return clamp(share, BRDF_SAMPLING_MIN_LOBE_PROBABILITY, 1.0 - BRDF_SAMPLING_MIN_LOBE_PROBABILITY);
}

// GGX D(h) for h in the sampling frame (z along n).
fn brdf_sampling_ggx_d(h: vec3<f32>, alpha: vec2<f32>) -> f32 {
    let s = h.x * h.x / (alpha.x * alpha.x) + h.y * h.y / (alpha.y * alpha.y) + h.z * h.z;
    return 1.0 / (PI * alpha.x * alpha.y * s * s);
}

// Smith G1 of GGX for v in the sampling frame.
fn brdf_sampling_ggx_g1(v: vec3<f32>, alpha: vec2<f32>) -> f32 {
    let a2 = (alpha.x * alpha.x * v.x * v.x + alpha.y * alpha.y * v.y * v.y) / (v.z * v.z);
    return 2.0 / (1.0 + sqrt(1.0 + a2));
}

// A visible normal for v (sampling frame, v.z > 0), Heitz 2018, listing 1.
fn brdf_sampling_visible_normal(v: vec3<f32>, alpha: vec2<f32>, u: vec2<f32>) -> vec3<f32> {
    let vh = normalize(vec3<f32>(alpha.x * v.x, alpha.y * v.y, v.z));
    let len2 = vh.x * vh.x + vh.y * vh.y;
    let t1 = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(-vh.y, vh.x, 0.0) * inverseSqrt(len2), len2 > 0.0);
    let t2 = cross(vh, t1);
    let r = sqrt(u.x);
    let phi = 2.0 * PI * u.y;
    let p1 = r * cos(phi);
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * sqrt(max(1.0 - p1 * p1, 0.0)) + s * r * sin(phi);
    let nh = p1 * t1 + p2 * t2 + sqrt(max(1.0 - p1 * p1 - p2 * p2, 0.0)) * vh;
    return normalize(vec3<f32>(alpha.x * nh.x, alpha.y * nh.y, max(nh.z, 0.0)));
}

fn brdf_sampling_local(f: BrdfSamplingFrame, d: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(d, f.t), dot(d, f.b), dot(d, f.n));
}

// The mixture's density of l (per steradian).
fn brdf_pdf(p: BrdfParams, f: BrdfSamplingFrame, v: vec3<f32>, l: vec3<f32>) -> f32 {
    let nl = dot(f.n, l);
    if !(nl > 0.0) {
        return 0.0;
    }
    let alpha = brdf_sampling_alpha(p);
    let vl = brdf_sampling_local(f, v);
    let ps = brdf_specular_probability(p, alpha, vl.z);
    var pdf = (1.0 - ps) * nl / PI;
    if ps > 0.0 {
        let sum = v + l;
        let len2 = dot(sum, sum);
        if len2 > 0.0 {
            let h = brdf_sampling_local(f, sum * inverseSqrt(len2));
            if h.z > 0.0 {
                pdf += ps * brdf_sampling_ggx_g1(vl, alpha) * brdf_sampling_ggx_d(h, alpha) / (4.0 * vl.z);
            }
        }
    }
    return pdf;
}

// Draws l from the mixture with u ∈ [0, 1)²; pdf 0 marks no direction.
fn brdf_sample(p: BrdfParams, f: BrdfSamplingFrame, v: vec3<f32>, u_in: vec2<f32>) -> BrdfSample {
    let alpha = brdf_sampling_alpha(p);
    let vl = brdf_sampling_local(f, v);
    let ps = brdf_specular_probability(p, alpha, vl.z);
    var u = u_in;
    var l = vec3<f32>(0.0);
    if u.x < ps {
        // Reuse the choice's number, rescaled to [0, 1).
        u.x = u.x / ps;
        let h = brdf_sampling_visible_normal(vl, alpha, u);
        let hw = h.x * f.t + h.y * f.b + h.z * f.n;
        l = 2.0 * dot(v, hw) * hw - v;
    } else {
        u.x = (u.x - ps) / (1.0 - ps);
        let r = sqrt(u.x);
        let phi = 2.0 * PI * u.y;
        l = r * cos(phi) * f.t + r * sin(phi) * f.b + sqrt(max(1.0 - u.x, 0.0)) * f.n;
    }
    return BrdfSample(l, brdf_pdf(p, f, v, l));
}
