//! GGX's multiple-scattering energy compensation (issue 26 part 4): the
//! energy a single-scattering microfacet lobe loses, restored as a
//! per-material option (`multiscatter: true`).
//!
//! # The form
//! Turquin 2019 ("Practical multiple scattering compensation for microfacet
//! models"): `f_ms = f_ss · (1 + F0 (1 − E(μo)) / E(μo))`, where `E(μ, α)` is
//! the directional albedo of the lobe with F = 1 seen from `n·v = μ`. With
//! F0 = 1 the compensated lobe reflects `E · (1/E) = 1` of the light at every
//! view and roughness (the white furnace); with F0 < 1 the extra energy is
//! scaled by F0, the leading term of the series of Fresnel-weighted bounces.
//! The factor depends on the view only, so importance sampling, the
//! prefiltered split sum and the filtered path all carry it as a constant
//! per pixel. Anisotropic lobes read the table at the RMS width
//! `√((αx² + αy²) / 2)`, the albedo table's approximation
//! (`environment/albedo_table.rs`).
//!
//! # The table
//! `E` on a grid of [`GGX_ENERGY_COSINES`] × [`GGX_ENERGY_ROUGHNESSES`]
//! nodes: μᵢ = max(i/(N − 1), [`MIN_COSINE`]) and r_j = j/(M − 1), α = max(r²,
//! α_min). Each entry is the deterministic visible-normal quadrature of
//! [`single_scatter_albedo`] (Heitz 2018's sampling of the visible normals,
//! on a midpoint grid of [`QUADRATURE_SIDE`]² points crowded towards the
//! disc's rim, where a narrow lobe's long tail lies: the integrand
//! `G2/G1(v)` is smooth and bounded). It is
//! computed once per process when first needed, written into a uniform
//! buffer that every program evaluating a BRDF binds (`passes/brdf_tables.rs`,
//! filled when a material first turns the compensation on; the generated
//! module `ggx_energy` declares it), and read back bilinearly by
//! [`single_scatter_albedo_lookup`], the CPU mirror of the shader's lookup.

use std::f64::consts::PI;
use std::sync::OnceLock;

use glam::DVec3;

use crate::brdf_guards::{ALPHA_RANGE, MIN_COSINE};

/// Nodes along n·v.
pub const GGX_ENERGY_COSINES: usize = 32;
/// Nodes along roughness r = √α.
pub const GGX_ENERGY_ROUGHNESSES: usize = 32;
const _: () = assert!((GGX_ENERGY_COSINES * GGX_ENERGY_ROUGHNESSES).is_multiple_of(4));
/// Points per side of each entry's visible-normal quadrature.
const QUADRATURE_SIDE: usize = 48;
/// The generated WGSL module's name (`// import: ggx_energy`).
pub const GGX_ENERGY_MODULE: &str = "ggx_energy";

/// n·v of node `i`.
fn node_cosine(i: usize) -> f64 {
    (i as f64 / (GGX_ENERGY_COSINES - 1) as f64).max(MIN_COSINE)
}

/// α of node `j`.
fn node_alpha(j: usize) -> f64 {
    let r = j as f64 / (GGX_ENERGY_ROUGHNESSES - 1) as f64;
    (r * r).max(ALPHA_RANGE.0)
}

/// Smith Λ of isotropic GGX for a direction at cosine `c` to the normal.
fn lambda(alpha: f64, c: f64) -> f64 {
    let c2 = c * c;
    let tan2 = (1.0 - c2).max(0.0) / c2;
    (-1.0 + (1.0 + alpha * alpha * tan2).sqrt()) * 0.5
}

/// The visible normal of isotropic GGX at `v` (n = +z) for the unit-square
/// point `(u1, u2)` (Heitz 2018, "Sampling the GGX distribution of visible
/// normals").
fn visible_normal(v: DVec3, alpha: f64, u1: f64, u2: f64) -> DVec3 {
    let vh = DVec3::new(alpha * v.x, alpha * v.y, v.z).normalize();
    let len2 = vh.x * vh.x + vh.y * vh.y;
    let t1 = if len2 > 0.0 {
        DVec3::new(-vh.y, vh.x, 0.0) / len2.sqrt()
    } else {
        DVec3::X
    };
    let t2 = vh.cross(t1);
    let r = u1.sqrt();
    let phi = 2.0 * PI * u2;
    let p1 = r * phi.cos();
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
    let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
    DVec3::new(alpha * nh.x, alpha * nh.y, nh.z.max(0.0)).normalize()
}

/// `E(μ, α)`: the directional albedo of isotropic GGX with F = 1 (D·G2 /
/// (4 (n·l)(n·v)), height-correlated Smith G2) seen from n·v = `mu`, by the
/// visible-normal quadrature: `E = ⟨G2(l, v) / G1(v)⟩` over the visible
/// normals, 0 where the mirrored `l` is below the horizon.
pub fn single_scatter_albedo(mu: f64, alpha: f64) -> f64 {
    let mu = mu.clamp(MIN_COSINE, 1.0);
    let v = DVec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
    let lambda_v = lambda(alpha, mu);
    let side = QUADRATURE_SIDE as f64;
    let (mut sum, mut total_weight) = (0.0, 0.0);
    for a in 0..QUADRATURE_SIDE {
        // u1 = 1 − w² (du1 = 2w dw): the nodes are even in the stretched
        // normal's height √(1 − u1) = w instead of in u1, so they reach the
        // disc's rim, where a narrow lobe keeps its long tail (the visible
        // normals leave the lobe's core only for 1 − u1 ≲ α²).
        let w = (a as f64 + 0.5) / side;
        let u1 = 1.0 - w * w;
        let weight = 2.0 * w;
        let mut ring = 0.0;
        for b in 0..QUADRATURE_SIDE {
            let h = visible_normal(v, alpha, u1, (b as f64 + 0.5) / side);
            let l = 2.0 * v.dot(h) * h - v;
            if l.z > 0.0 {
                let lambda_l = lambda(alpha, l.z.max(MIN_COSINE));
                ring += (1.0 + lambda_v) / (1.0 + lambda_v + lambda_l);
            }
        }
        sum += weight * ring;
        total_weight += weight;
    }
    // Normalized by the nodes' own weight (the midpoint rule's sum of 2w
    // is exact; kept so a change of substitution stays normalized).
    sum / (total_weight * side)
}

/// The table, row-major by roughness (entry `j · COSINES + i`), in f32 as
/// the shaders hold it. Computed once per process.
pub fn table() -> &'static [f32] {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut out = Vec::with_capacity(GGX_ENERGY_COSINES * GGX_ENERGY_ROUGHNESSES);
        for j in 0..GGX_ENERGY_ROUGHNESSES {
            for i in 0..GGX_ENERGY_COSINES {
                out.push(single_scatter_albedo(node_cosine(i), node_alpha(j)) as f32);
            }
        }
        out
    })
}

/// The width the table is read at: the RMS of the two widths.
pub fn lookup_alpha(alpha_x: f64, alpha_y: f64) -> f64 {
    ((alpha_x * alpha_x + alpha_y * alpha_y) * 0.5).sqrt()
}

/// Bilinear `E` from [`table`], the mirror of the shader's
/// `ggx_single_scatter_albedo`.
pub fn single_scatter_albedo_lookup(nv: f64, alpha: f64) -> f64 {
    let t = table();
    let x = nv.clamp(0.0, 1.0) * (GGX_ENERGY_COSINES - 1) as f64;
    let y = alpha.clamp(0.0, 1.0).sqrt() * (GGX_ENERGY_ROUGHNESSES - 1) as f64;
    let (i0, j0) = (
        (x.floor() as usize).min(GGX_ENERGY_COSINES - 2),
        (y.floor() as usize).min(GGX_ENERGY_ROUGHNESSES - 2),
    );
    let (fx, fy) = (x - i0 as f64, y - j0 as f64);
    let at = |i: usize, j: usize| f64::from(t[j * GGX_ENERGY_COSINES + i]);
    let row = |j: usize| at(i0, j) * (1.0 - fx) + at(i0 + 1, j) * fx;
    row(j0) * (1.0 - fy) + row(j0 + 1) * fy
}

/// Turquin's factor `1 + F0 (1 − E) / E` per channel, for reflectance `f0`
/// (clamped into [0, 1]: a reflectance past 1 has no bounce series, and
/// the factor stays at most 1/E) seen from n·v = `nv` at widths `alpha_x`,
/// `alpha_y`.
pub fn compensation(f0: DVec3, nv: f64, alpha_x: f64, alpha_y: f64) -> DVec3 {
    let e = single_scatter_albedo_lookup(nv, lookup_alpha(alpha_x, alpha_y));
    DVec3::ONE + f0.clamp(DVec3::ZERO, DVec3::ONE) * ((1.0 - e) / e)
}

/// The generated WGSL module: the table's binding (group 0 of every
/// program that evaluates a BRDF, `passes/brdf_tables.rs`) and the two
/// functions mirroring [`single_scatter_albedo_lookup`] and [`compensation`].
/// (A constant array in the shader source was measured first: lavapipe
/// lowers its dynamic indexing to branch trees, and a 320×240 material-test
/// render went from 1.0 s to over ten minutes of pipeline compilation; a
/// 4×4 table still cost +0.9 s.)
pub fn wgsl_module() -> String {
    format!(
        "// ggx_energy (generated by renderer/src/brdf_multiscatter.rs)\n\
         // E(n·v, α) of GGX with F = 1, for the multiple-scattering compensation.\n\
         const GGX_ENERGY_COSINES: u32 = {}u;\nconst GGX_ENERGY_ROUGHNESSES: u32 = {}u;\n\
         // A uniform array of vec4 (16-byte stride): entry k is [k / 4][k % 4].\n\
         @group(BRDF_GROUP_TABLES) @binding(BRDF_BINDING_GGX_ENERGY) var<uniform> ggx_energy: array<vec4<f32>, {}>;\n\n\
         {}",
        GGX_ENERGY_COSINES,
        GGX_ENERGY_ROUGHNESSES,
        GGX_ENERGY_COSINES * GGX_ENERGY_ROUGHNESSES / 4,
        WGSL_FUNCTIONS
    )
}

/// The lookup and the factor, in WGSL.
const WGSL_FUNCTIONS: &str = "fn ggx_energy_at(i: u32, j: u32) -> f32 {
    let k = j * GGX_ENERGY_COSINES + i;
    return ggx_energy[k / 4u][k % 4u];
}

// Bilinear E at n·v and α (clamped to the table).
fn ggx_single_scatter_albedo(nv: f32, alpha: f32) -> f32 {
    let x = clamp(nv, 0.0, 1.0) * f32(GGX_ENERGY_COSINES - 1u);
    let y = sqrt(clamp(alpha, 0.0, 1.0)) * f32(GGX_ENERGY_ROUGHNESSES - 1u);
    let i0 = min(u32(floor(x)), GGX_ENERGY_COSINES - 2u);
    let j0 = min(u32(floor(y)), GGX_ENERGY_ROUGHNESSES - 2u);
    let fx = x - f32(i0);
    let fy = y - f32(j0);
    let row0 = mix(ggx_energy_at(i0, j0), ggx_energy_at(i0 + 1u, j0), fx);
    let row1 = mix(ggx_energy_at(i0, j0 + 1u), ggx_energy_at(i0 + 1u, j0 + 1u), fx);
    return mix(row0, row1, fy);
}

// Turquin 2019's factor 1 + F0 (1 − E) / E, the table read at the RMS width,
// F0 clamped into [0, 1] (a reflectance past 1 has no bounce series).
fn ggx_multiscatter_compensation(f0: vec3<f32>, nv: f32, alpha_x: f32, alpha_y: f32) -> vec3<f32> {
    let e = ggx_single_scatter_albedo(nv, sqrt((alpha_x * alpha_x + alpha_y * alpha_y) * 0.5));
    return vec3<f32>(1.0) + clamp(f0, vec3<f32>(0.0), vec3<f32>(1.0)) * ((1.0 - e) / e);
}
";

#[cfg(test)]
#[path = "tests/brdf_multiscatter.rs"]
mod tests;
