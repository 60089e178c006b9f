//! Tests of `material_models/wgsl.rs`.

use super::*;
use crate::material_models::MODELS;

/// The WGSL struct's member offsets, measured by naga's layouter, equal
/// the Rust offsets that fill `GpuBrdfParams`.
#[test]
fn gpu_layout_matches_the_generated_struct() {
    let source = format!(
        "fn brdf_clamp_scalar(x: f32, lo: f32, hi: f32) -> f32 {{ return x; }}\n{}{}",
        prelude_constants(&MODELS, |_| true),
        brdf_params_module(&MODELS)
    );
    let module = match naga::front::wgsl::parse_str(&source) {
        Ok(module) => module,
        Err(e) => panic!("{}", e.emit_to_string(&source)),
    };
    let mut layouter = naga::proc::Layouter::default();
    if let Err(e) = layouter.update(module.to_ctx()) {
        panic!("layout: {e}");
    }
    let Some((handle, ty)) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("BrdfParams"))
    else {
        panic!("BrdfParams is not generated");
    };
    let naga::TypeInner::Struct { members, .. } = &ty.inner else {
        panic!("BrdfParams is not a struct");
    };
    assert_eq!(
        layouter[handle].size as usize,
        GPU_BRDF_PARAMS_WORDS * 4,
        "struct size"
    );
    for p in Param::ALL {
        let member = members
            .iter()
            .find(|m| m.name.as_deref() == Some(p.name()))
            .unwrap_or_else(|| panic!("no member {}", p.name()));
        assert_eq!(
            member.offset as usize,
            gpu_word_offset(p) * 4,
            "offset of {}",
            p.name()
        );
    }
}
