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
//! One 2-D table per slice: Blinn-Phong; Cook-Torrance at the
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

/// The first slice of each model's table, in [`AlbedoTable::entries`] order.
pub const ALBEDO_SLICE_BLINN_PHONG: u32 = 0;
pub const ALBEDO_SLICE_COOK_TORRANCE: u32 = 1;
pub const ALBEDO_SLICE_WARD_1992: u32 = ALBEDO_SLICE_COOK_TORRANCE + ALBEDO_TABLE_FRESNEL_SLICES;
pub const ALBEDO_SLICE_WARD_BOUNDED: u32 = ALBEDO_SLICE_WARD_1992 + 1;
pub const ALBEDO_SLICE_GGX: u32 = ALBEDO_SLICE_WARD_BOUNDED + 1;
/// Slices in all.
pub const ALBEDO_SLICES: u32 = ALBEDO_SLICE_GGX + 1;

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

/// `(WGSL name, value)` of the table's constants.
pub fn wgsl_u32_constants() -> [(&'static str, u32); 9] {
    [
        ("ALBEDO_TABLE_COSINES", ALBEDO_TABLE_COSINES),
        ("ALBEDO_TABLE_ROUGHNESSES", ALBEDO_TABLE_ROUGHNESSES),
        ("ALBEDO_TABLE_FRESNEL_SLICES", ALBEDO_TABLE_FRESNEL_SLICES),
        ("ALBEDO_SLICE_BLINN_PHONG", ALBEDO_SLICE_BLINN_PHONG),
        ("ALBEDO_SLICE_COOK_TORRANCE", ALBEDO_SLICE_COOK_TORRANCE),
        ("ALBEDO_SLICE_WARD_1992", ALBEDO_SLICE_WARD_1992),
        ("ALBEDO_SLICE_WARD_BOUNDED", ALBEDO_SLICE_WARD_BOUNDED),
        ("ALBEDO_SLICE_GGX", ALBEDO_SLICE_GGX),
        ("ALBEDO_SLICES", ALBEDO_SLICES),
    ]
}

/// The specular-only parameters (kd = 0) of slice `slice` at lobe width
/// `alpha`; `ks` is the specular reflectance (GGX's F0).
pub fn lobe_alpha_to_params(slice: u32, alpha: f64, ks: [f64; 3]) -> BrdfParams {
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
    match slice {
        ALBEDO_SLICE_BLINN_PHONG => with(MaterialModel::BlinnPhong, WardVariant::Ward1992),
        ALBEDO_SLICE_WARD_1992 => with(MaterialModel::Ward, WardVariant::Ward1992),
        ALBEDO_SLICE_WARD_BOUNDED => with(MaterialModel::Ward, WardVariant::Bounded),
        ALBEDO_SLICE_GGX => with(MaterialModel::Ggx, WardVariant::Ward1992),
        _ => {
            let index = (slice - ALBEDO_SLICE_COOK_TORRANCE) as usize;
            let f0 = ALBEDO_TABLE_FRESNEL_F0[index.min(ALBEDO_TABLE_FRESNEL_F0.len() - 1)];
            let root = f0.sqrt();
            let n = if root < 1.0 {
                ((1.0 + root) / (1.0 - root)).min(N_RANGE.1)
            } else {
                N_RANGE.1
            };
            BrdfParams {
                n,
                ..with(MaterialModel::CookTorrance, WardVariant::Ward1992)
            }
        }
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
    if slice == ALBEDO_SLICE_GGX {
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
mod tests {
    use super::*;

    #[test]
    fn the_table_matches_the_quadrature_at_its_nodes_and_between_them() {
        let table = AlbedoTable::shared();
        assert_eq!(
            table.entries.len(),
            (ALBEDO_SLICES * ALBEDO_TABLE_ROUGHNESSES * ALBEDO_TABLE_COSINES) as usize
        );
        // A node: GGX at α = (5/15)², n·v of cell 20, against a finer quadrature.
        let (j, i) = (5, 20);
        let p = lobe_alpha_to_params(ALBEDO_SLICE_GGX, table_alpha(j), [1.0; 3]);
        let fine = directional_albedo(&p, table_cosine(i).acos(), 256)[0];
        let [scale, bias] = table.at(ALBEDO_SLICE_GGX, j, i);
        let got = f64::from(scale + bias);
        assert!(
            (got - fine).abs() < 2e-3,
            "GGX node: table {got} vs quadrature {fine}"
        );
        // Between nodes, the interpolation stays within 2 % for a smooth lobe.
        let cosine: f64 = 0.61;
        let r: f64 = 0.55;
        let p = lobe_alpha_to_params(ALBEDO_SLICE_WARD_BOUNDED, r * r, [1.0; 3]);
        let exact = directional_albedo(&p, cosine.acos(), 128)[0];
        let [scale, bias] = table.lookup(ALBEDO_SLICE_WARD_BOUNDED, cosine, r);
        assert!(
            ((scale + bias) - exact).abs() < 0.02 * exact,
            "bounded Ward between nodes: table {} vs quadrature {exact}",
            scale + bias
        );
    }

    #[test]
    fn ggx_splits_into_scale_and_bias_of_f0() {
        // ks·scale + bias at ks = 0.04 equals the albedo of F0 = 0.04.
        let table = AlbedoTable::shared();
        let (j, i) = (8, 10);
        let [scale, bias] = table.at(ALBEDO_SLICE_GGX, j, i);
        let p = lobe_alpha_to_params(ALBEDO_SLICE_GGX, table_alpha(j), [0.04; 3]);
        let want = directional_albedo(&p, table_cosine(i).acos(), QUADRATURE_NODES)[0];
        let got = f64::from(0.04 * scale + bias);
        assert!((got - want).abs() < 1e-5, "GGX F0 = 0.04: {got} vs {want}");
    }
}
