//! The split-sum's directional-albedo tables (Karis 2013; DESIGN.md §3.8,
//! the prefiltered path): per material model, the specular lobe's
//! directional albedo `A(n·v, r) = ∫ f_spec(l, v) max(n·l, 0) dl` on a grid
//! of n·v and roughness, so the fast path can scale the prefiltered radiance
//! by it. Computed once per process on the CPU by the f64 quadrature of
//! `reference/energy.rs` (the BRDFs are reciprocal, so the albedo of light
//! from `v` equals the albedo seen from `v`), and uploaded as is.
//!
//! # Axes
//! - n·v at cell centres `(i + 0.5) / ALBEDO_TABLE_COSINES`.
//! - Roughness `r = j / (ALBEDO_TABLE_ROUGHNESSES − 1)`, the lobe's width
//!   `α = r²` ([`lobe_alpha_to_params`] turns it into each model's own
//!   parameter; the shader uses the inverse, `brdf_sampling_alpha`).
//!
//! # Entries
//! `(scale, bias)`: the specular albedo of reflectance `ks` is
//! `ks · scale + bias`. For every model but GGX the lobe is linear in ks
//! (bias 0). GGX's Schlick Fresnel `ks + (1 − ks)(1 − v·h)⁵` splits into
//! `ks (A₀ − A₁) + A₁` (A₁ the albedo of the `(1 − v·h)⁵` term alone).
//!
//! # Slices
//! Laid out in the material-model table's order, each model taking the
//! slices its row's [`AlbedoSlices`] says ([`first_slice`]); the WGSL
//! `ibl_specular_albedo` is generated here ([`wgsl_module`]). Today: one
//! 2-D table per slice: Blinn-Phong; Cook-Torrance at the
//! [`ALBEDO_TABLE_FRESNEL_F0`] values of F0 = ((n − 1)/(n + 1))² (its
//! dielectric Fresnel is linear in nothing, so F0 is a third axis,
//! interpolated linearly); 1992 Ward; bounded Ward; GGX. Anisotropic Ward
//! and anisotropic GGX read the isotropic slice at the RMS width
//! α = √((αx² + αy²) / 2) (measured closer to their albedo than the
//! geometric mean: +22 % → see docs/environment.md), an approximation whose
//! error the white-furnace table measures.

use std::sync::OnceLock;

use crate::brdf_guards::N_RANGE;
use crate::brdf_params::BrdfParams;
use crate::material_models::{AlbedoSlices, MODELS, MaterialModelSpec};
use crate::reference::energy::directional_albedo;
use crate::scene::{MaterialModel, WardVariant};

/// Cells along n·v.
pub const ALBEDO_TABLE_COSINES: u32 = 32;
/// Cells along roughness r = √α.
pub const ALBEDO_TABLE_ROUGHNESSES: u32 = 16;
/// Cook-Torrance slices along F0.
pub const ALBEDO_TABLE_FRESNEL_SLICES: u32 = 5;
/// F0 = ((n − 1)/(n + 1))² of each Cook-Torrance slice (interpolated
/// linearly between them, clamped to the first and last). No slice at
/// F0 = 0: n = 1 has no Fresnel rise at grazing at all, and interpolating
/// towards it was measured to lose up to 88 % at grazing for n = 1.5.
pub const ALBEDO_TABLE_FRESNEL_F0: [f64; ALBEDO_TABLE_FRESNEL_SLICES as usize] =
    [0.02, 0.04, 0.08, 0.2, 1.0];
/// Polar nodes of each entry's quadrature (2·n² BRDF evaluations): the
/// table is interpolated far coarser than this resolves.
const QUADRATURE_NODES: usize = 32;

/// Slices a model of `kind` owns (0: none, or another model's).
const fn slices_of(kind: AlbedoSlices) -> u32 {
    match kind {
        AlbedoSlices::None | AlbedoSlices::SameAs(_) => 0,
        AlbedoSlices::LinearInKs | AlbedoSlices::SchlickSplit => 1,
        AlbedoSlices::FresnelF0 => ALBEDO_TABLE_FRESNEL_SLICES,
        AlbedoSlices::WardVariants => 2,
    }
}

/// The slices of the models before `MODELS[index]`: its first slice when
/// it owns any. Slices follow the table's model order.
const fn slices_before(index: usize) -> u32 {
    let mut total = 0;
    let mut k = 0;
    while k < index {
        total += slices_of(MODELS[k].albedo_slices);
        k += 1;
    }
    total
}

/// Slices in all, in [`AlbedoTable::entries`] order.
pub const ALBEDO_SLICES: u32 = slices_before(MODELS.len());

/// The model whose slices `spec` reads (itself, or the one it names with
/// [`AlbedoSlices::SameAs`]).
fn slice_owner(spec: &MaterialModelSpec) -> &MaterialModelSpec {
    match spec.albedo_slices {
        AlbedoSlices::SameAs(owner) => owner.spec(),
        _ => spec,
    }
}

/// The first slice `model` reads (its owner's; 0 for a model without any).
pub fn first_slice(model: MaterialModel) -> u32 {
    slices_before(slice_owner(model.spec()).model as usize)
}

/// The model owning `slice` and the slice's index among that model's.
fn owner_of_slice(slice: u32) -> (MaterialModel, u32) {
    MODELS
        .iter()
        .enumerate()
        .find(|(k, spec)| {
            let first = slices_before(*k);
            (first..first + slices_of(spec.albedo_slices)).contains(&slice)
        })
        .map_or((MaterialModel::Ggx, 0), |(k, spec)| {
            (spec.model, slice - slices_before(k))
        })
}

/// The WGSL array `ALBEDO_TABLE_F0` of [`ALBEDO_TABLE_FRESNEL_F0`].
pub fn wgsl_f0_array() -> String {
    let values: Vec<String> = ALBEDO_TABLE_FRESNEL_F0
        .iter()
        .map(|v| crate::material_models::wgsl::wgsl_float(*v))
        .collect();
    format!(
        "const ALBEDO_TABLE_F0: array<f32, {}> = array<f32, {}>({});\n",
        values.len(),
        values.len(),
        values.join(", ")
    )
}

/// Where `f0` falls among the Cook-Torrance slices: (lower slice, weight
/// of the upper one), the mirror of ibl_prefiltered.wgsl's.
pub fn fresnel_position(f0: f64) -> (u32, f64) {
    let f = &ALBEDO_TABLE_FRESNEL_F0;
    let last = f.len() - 1;
    let x = f0.clamp(f[0], f[last]);
    let k = (1..last).rev().find(|&i| x >= f[i]).unwrap_or(0);
    (k as u32, (x - f[k]) / (f[k + 1] - f[k]))
}

/// `(WGSL name, value)` of the table's constants: its axes, each owning
/// model's first slice (`ALBEDO_SLICE_<MODEL>`) and the slice count.
pub fn wgsl_u32_constants() -> Vec<(String, u32)> {
    let mut constants = vec![
        ("ALBEDO_TABLE_COSINES".to_owned(), ALBEDO_TABLE_COSINES),
        (
            "ALBEDO_TABLE_ROUGHNESSES".to_owned(),
            ALBEDO_TABLE_ROUGHNESSES,
        ),
        (
            "ALBEDO_TABLE_FRESNEL_SLICES".to_owned(),
            ALBEDO_TABLE_FRESNEL_SLICES,
        ),
    ];
    for (k, spec) in MODELS.iter().enumerate() {
        if slices_of(spec.albedo_slices) > 0 {
            let name = format!("ALBEDO_SLICE_{}", spec.wgsl_name());
            constants.push((name, slices_before(k)));
        }
    }
    constants.push(("ALBEDO_SLICES".to_owned(), ALBEDO_SLICES));
    constants
}

/// Import name of the generated `ibl_specular_albedo` module.
pub const IBL_ALBEDO_MODULE: &str = "ibl_albedo";

/// The `ibl_albedo` module: `ibl_specular_albedo(p, nv, r)`, the specular
/// albedo of clamped parameters `p`, one case per model calling its kind's
/// lookup (`shaders/ibl_prefiltered.wgsl`) on its owner's slices; the last
/// case is also the default, so no model falls through to an albedo of 0.
pub fn wgsl_module(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "// ibl_albedo (generated by renderer/src/environment/albedo_table.rs from the material-model table)\n\
         // The specular lobe's directional albedo at n·v and roughness r (clamped p).\n\
         fn ibl_specular_albedo(p: BrdfParams, nv: f32, r: f32) -> vec3<f32> {\n    switch p.model {\n",
    );
    out += &crate::material_models::wgsl::model_switch_cases(models, |spec| {
        let owner = slice_owner(spec);
        let slice = format!("ALBEDO_SLICE_{}", owner.wgsl_name());
        match owner.albedo_slices {
            AlbedoSlices::None | AlbedoSlices::SameAs(_) => "vec3<f32>(0.0)".to_owned(),
            AlbedoSlices::LinearInKs => format!("ibl_albedo_linear(p, {slice}, nv, r)"),
            AlbedoSlices::FresnelF0 => format!("ibl_albedo_fresnel_f0(p, {slice}, nv, r)"),
            AlbedoSlices::WardVariants => format!("ibl_albedo_ward_variants(p, {slice}, nv, r)"),
            AlbedoSlices::SchlickSplit => format!("ibl_albedo_schlick(p, {slice}, nv, r)"),
        }
    });
    out += "    }\n}\n";
    out
}

/// The specular-only parameters (kd = 0) of slice `slice` at lobe width
/// `alpha`; `ks` is the specular reflectance (GGX's F0).
pub fn lobe_alpha_to_params(slice: u32, alpha: f64, ks: [f64; 3]) -> BrdfParams {
    let (model, index) = owner_of_slice(slice);
    // The model at width α (its table row's lobe width, inverted).
    let with = |model: MaterialModel, variant: WardVariant| {
        let p = BrdfParams {
            diffuse: [0.0; 3],
            specular: ks,
            variant,
            ..BrdfParams::defaults(model)
        };
        model.spec().lobe_width.with_alpha(p, alpha)
    };
    match model.spec().albedo_slices {
        AlbedoSlices::WardVariants if index == 1 => with(model, WardVariant::Bounded),
        AlbedoSlices::FresnelF0 => {
            let index = index as usize;
            let f0 = ALBEDO_TABLE_FRESNEL_F0[index.min(ALBEDO_TABLE_FRESNEL_F0.len() - 1)];
            let root = f0.sqrt();
            let n = if root < 1.0 {
                ((1.0 + root) / (1.0 - root)).min(N_RANGE.1)
            } else {
                N_RANGE.1
            };
            BrdfParams {
                n,
                ..with(model, WardVariant::Ward1992)
            }
        }
        _ => with(model, WardVariant::Ward1992),
    }
}

/// n·v of cosine cell `i`.
pub fn table_cosine(i: u32) -> f64 {
    (f64::from(i) + 0.5) / f64::from(ALBEDO_TABLE_COSINES)
}

/// Lobe width α of roughness cell `j` (kept above 0: every model clamps
/// it to its own floor).
pub fn table_alpha(j: u32) -> f64 {
    let r = f64::from(j) / f64::from(ALBEDO_TABLE_ROUGHNESSES - 1);
    (r * r).max(1e-4)
}

/// The tables, `ALBEDO_SLICES × ALBEDO_TABLE_ROUGHNESSES ×
/// ALBEDO_TABLE_COSINES` entries, slice-major, then roughness, then n·v.
#[derive(Clone, Debug, PartialEq)]
pub struct AlbedoTable {
    pub entries: Vec<[f32; 2]>,
}

fn entry(slice: u32, j: u32, i: u32) -> [f32; 2] {
    let alpha = table_alpha(j);
    let theta = table_cosine(i).acos();
    if owner_of_slice(slice).0.spec().albedo_slices == AlbedoSlices::SchlickSplit {
        // R: F = 1 (A₀); G: F = (1 − v·h)⁵ (A₁).
        let a = directional_albedo(
            &lobe_alpha_to_params(slice, alpha, [1.0, 0.0, 0.0]),
            theta,
            QUADRATURE_NODES,
        );
        [(a[0] - a[1]) as f32, a[1] as f32]
    } else {
        let a = directional_albedo(
            &lobe_alpha_to_params(slice, alpha, [1.0; 3]),
            theta,
            QUADRATURE_NODES,
        );
        [a[0] as f32, 0.0]
    }
}

impl AlbedoTable {
    /// Computes every entry (on every core).
    pub fn compute() -> Self {
        let rows: Vec<(u32, u32)> = (0..ALBEDO_SLICES)
            .flat_map(|s| (0..ALBEDO_TABLE_ROUGHNESSES).map(move |j| (s, j)))
            .collect();
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(rows.len());
        let chunk = rows.len().div_ceil(threads.max(1));
        let computed: Vec<Vec<[f32; 2]>> = std::thread::scope(|scope| {
            let handles: Vec<_> = rows
                .chunks(chunk)
                .map(|part| {
                    scope.spawn(move || {
                        part.iter()
                            .flat_map(|&(s, j)| {
                                (0..ALBEDO_TABLE_COSINES).map(move |i| entry(s, j, i))
                            })
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_default())
                .collect()
        });
        AlbedoTable {
            entries: computed.into_iter().flatten().collect(),
        }
    }

    /// The process's table (computed on first use).
    pub fn shared() -> &'static AlbedoTable {
        static TABLE: OnceLock<AlbedoTable> = OnceLock::new();
        TABLE.get_or_init(AlbedoTable::compute)
    }

    /// Entry (slice, roughness cell j, cosine cell i).
    pub fn at(&self, slice: u32, j: u32, i: u32) -> [f32; 2] {
        let index = (slice * ALBEDO_TABLE_ROUGHNESSES + j) * ALBEDO_TABLE_COSINES + i;
        self.entries
            .get(index as usize)
            .copied()
            .unwrap_or([0.0; 2])
    }

    /// Bilinear lookup at n·v `cosine` and roughness `r` (both clamped to
    /// the grid), the mirror of `ibl_albedo_slice` in ibl_prefiltered.wgsl.
    pub fn lookup(&self, slice: u32, cosine: f64, r: f64) -> [f64; 2] {
        let x = (cosine * f64::from(ALBEDO_TABLE_COSINES) - 0.5)
            .clamp(0.0, f64::from(ALBEDO_TABLE_COSINES - 1));
        let y = (r * f64::from(ALBEDO_TABLE_ROUGHNESSES - 1))
            .clamp(0.0, f64::from(ALBEDO_TABLE_ROUGHNESSES - 1));
        let (i0, j0) = (x.floor() as u32, y.floor() as u32);
        let (i1, j1) = (
            (i0 + 1).min(ALBEDO_TABLE_COSINES - 1),
            (j0 + 1).min(ALBEDO_TABLE_ROUGHNESSES - 1),
        );
        let (fx, fy) = (x - f64::from(i0), y - f64::from(j0));
        let get = |j, i| self.at(slice, j, i).map(f64::from);
        let mix = |a: [f64; 2], b: [f64; 2], t: f64| [0, 1].map(|c| a[c] + (b[c] - a[c]) * t);
        mix(
            mix(get(j0, i0), get(j0, i1), fx),
            mix(get(j1, i0), get(j1, i1), fx),
            fy,
        )
    }
}

#[cfg(test)]
#[path = "tests/albedo_table.rs"]
mod tests;
