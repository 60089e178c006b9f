//! Tests of `environment/albedo_table.rs`.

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
    let p = lobe_alpha_to_params(first_slice(MaterialModel::Ggx), table_alpha(j), [1.0; 3]);
    let fine = directional_albedo(&p, table_cosine(i).acos(), 256)[0];
    let [scale, bias] = table.at(first_slice(MaterialModel::Ggx), j, i);
    let got = f64::from(scale + bias);
    assert!(
        (got - fine).abs() < 2e-3,
        "GGX node: table {got} vs quadrature {fine}"
    );
    // Between nodes, the interpolation stays within 2 % for a smooth lobe.
    let cosine: f64 = 0.61;
    let r: f64 = 0.55;
    let p = lobe_alpha_to_params(first_slice(MaterialModel::Ward) + 1, r * r, [1.0; 3]);
    let exact = directional_albedo(&p, cosine.acos(), 128)[0];
    let [scale, bias] = table.lookup(first_slice(MaterialModel::Ward) + 1, cosine, r);
    assert!(
        ((scale + bias) - exact).abs() < 0.02 * exact,
        "bounded Ward between nodes: table {} vs quadrature {exact}",
        scale + bias
    );
}

/// The slices follow the table's model order, each owning model taking
/// its kind's count; anisotropic Ward reads Ward's.
#[test]
fn slices_are_laid_out_from_the_model_table() {
    let mut next = 0;
    for spec in MODELS {
        if let AlbedoSlices::SameAs(owner) = spec.albedo_slices {
            assert_eq!(
                first_slice(spec.model),
                first_slice(owner),
                "{:?} reads {owner:?}'s slices",
                spec.model
            );
            continue;
        }
        let count = slices_of(spec.albedo_slices);
        if count > 0 {
            assert_eq!(
                first_slice(spec.model),
                next,
                "{:?}'s first slice follows the models before it",
                spec.model
            );
        }
        next += count;
    }
    assert_eq!(ALBEDO_SLICES, next, "slices in all");
    assert_eq!(
        slices_of(AlbedoSlices::FresnelF0),
        ALBEDO_TABLE_FRESNEL_SLICES
    );
    assert_eq!(slices_of(AlbedoSlices::WardVariants), 2);
    for slice in 0..ALBEDO_SLICES {
        let (owner, index) = owner_of_slice(slice);
        assert_eq!(first_slice(owner) + index, slice, "slice {slice}");
    }
}

/// The generated `ibl_specular_albedo` has one case per model, each
/// calling its kind's lookup on its owner's slices (0 only for a model
/// without a lobe), and no default of its own.
#[test]
fn every_model_has_its_own_albedo_case() {
    let source = wgsl_module(&MODELS);
    for spec in MODELS {
        let line = crate::material_models::wgsl::case_line(&source, &spec).unwrap_or_else(|| {
            panic!(
                "{:?} has no case in ibl_specular_albedo:\n{source}",
                spec.model
            )
        });
        let owner = slice_owner(&spec);
        let lobe = owner.albedo_slices != AlbedoSlices::None;
        assert_eq!(
            line.contains(&format!("ALBEDO_SLICE_{}", owner.wgsl_name())),
            lobe,
            "{:?}'s case does not read its slices: {line}",
            spec.model
        );
    }
    assert!(
        !source
            .lines()
            .any(|l| l.trim_start().starts_with("default")),
        "ibl_specular_albedo has a default case of its own:\n{source}"
    );
}

#[test]
fn ggx_splits_into_scale_and_bias_of_f0() {
    // ks·scale + bias at ks = 0.04 equals the albedo of F0 = 0.04.
    let table = AlbedoTable::shared();
    let (j, i) = (8, 10);
    let [scale, bias] = table.at(first_slice(MaterialModel::Ggx), j, i);
    let p = lobe_alpha_to_params(first_slice(MaterialModel::Ggx), table_alpha(j), [0.04; 3]);
    let want = directional_albedo(&p, table_cosine(i).acos(), QUADRATURE_NODES)[0];
    let got = f64::from(0.04 * scale + bias);
    assert!((got - want).abs() < 1e-5, "GGX F0 = 0.04: {got} vs {want}");
}
