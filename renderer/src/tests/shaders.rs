//! Every program variant validates with naga, every import names a module,
//! and the prelude names each material once.

use super::*;

/// Parses and validates every WGSL program in every variant with naga,
/// so a broken shader fails `cargo test` even without a GPU.
#[test]
fn every_program_variant_validates() {
    let mut failures = Vec::new();
    for (program, layout) in all_variants() {
        let source = program.source(&layout);
        let result = naga::front::wgsl::parse_str(&source)
            .map_err(|e| e.emit_to_string(&source))
            .and_then(|module| {
                naga::valid::Validator::new(
                    naga::valid::ValidationFlags::all(),
                    naga::valid::Capabilities::all(),
                )
                .validate(&module)
                .map(|_| ())
                .map_err(|e| e.emit_to_string(&source))
            });
        if let Err(message) = result {
            failures.push(format!("{program:?} {layout:?}:\n{message}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_import_names_a_module() {
    use crate::material_models::wgsl;
    for (name, text) in MODULES {
        for import in imports_of(text) {
            assert!(
                module_text(import).is_some(),
                "shaders/{name}.wgsl imports `{import}`, which is no module"
            );
        }
    }
    for generated in [
        wgsl::BRDF_PARAMS_MODULE,
        wgsl::MATERIAL2_MODULE,
        crate::environment::albedo_table::IBL_ALBEDO_MODULE,
    ]
    .into_iter()
    .chain(ENVIRONMENT_VARIANTS.iter().map(|v| v.module))
    {
        let text = module_text(generated).unwrap_or_default();
        assert!(
            !text.is_empty(),
            "the generated module {generated} is empty"
        );
        assert!(imports_of(&text).iter().all(|i| module_text(i).is_some()));
    }
}

#[test]
fn prelude_names_every_material_once() {
    let prelude = prelude();
    for model in MaterialModel::ALL {
        let name = model.cli_name().to_uppercase().replace('-', "_");
        assert_eq!(
            prelude.matches(&format!("const MATERIAL_{name}:")).count(),
            1
        );
    }
}
