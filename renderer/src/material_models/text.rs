//! The text the material-model table generates for people: the docs
//! table of `docs/materials.md` and `ubershade brdf --help`.

use super::Material2Channel::{Clamped, Scalar, TangentX, TangentY, VariantSigned, Zero};
use super::{
    MODELS, MaterialModelSpec, Param, ParamKind, TextureSemantics, WardVariant, scalar_param,
};

/// The docs table of every model (docs/materials.md holds it verbatim
/// between its `<!-- material table -->` markers; a test checks).
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| id | model | CLI name | parameters (default, clamp range) | texture slots | tangent frame | g-buffer material 2 |\n|---|---|---|---|---|---|---|\n",
    );
    for spec in MODELS {
        let params: Vec<String> = spec
            .params
            .iter()
            .map(|(p, _)| {
                let s = p.spec();
                let default = match s.kind {
                    ParamKind::Colour => {
                        format!("({}, {}, {})", s.default[0], s.default[1], s.default[2])
                    }
                    ParamKind::Scalar => format!("{}", s.default[0]),
                };
                format!("{} {default} [{}, {}]", s.name, s.range.0, s.range.1)
            })
            .collect();
        let slots: Vec<String> = spec
            .params
            .iter()
            .map(|(p, _)| {
                let s = p.spec();
                match s.semantics {
                    TextureSemantics::Multiplies => format!("{} (×)", s.texture.name()),
                    TextureSemantics::Replaces => {
                        format!("{} (replaces; × {})", s.texture.name(), s.default_scale)
                    }
                }
            })
            .collect();
        let material2: Vec<String> = spec
            .material2
            .iter()
            .map(|c| match *c {
                Zero => "0".to_owned(),
                Scalar(k) | Clamped(k) | VariantSigned(k) => {
                    let name = scalar_param(&spec, k).map_or("?", Param::name);
                    match c {
                        Clamped(_) => format!("clamped {name}"),
                        VariantSigned(_) if spec.multiscatter => {
                            format!("±{name} (sign: multiscatter)")
                        }
                        VariantSigned(_) => format!("±{name} (sign: variant)"),
                        _ => name.to_owned(),
                    }
                }
                TangentX => "tangent.x".to_owned(),
                TangentY => "tangent.y".to_owned(),
            })
            .collect();
        let variant = variant_names(&spec);
        out += &format!(
            "| {} | {} | `{}` | {}{variant} | {} | {} | {} |\n",
            spec.id,
            spec.display_name,
            spec.cli_name,
            params.join("; "),
            slots.join(", "),
            if spec.needs_tangent { "yes" } else { "no" },
            material2.join(", ")
        );
    }
    out
}

/// The text of `ubershade brdf --help` after the options: every model with
/// the parameters it reads, then every parameter with its kind, default,
/// clamp range and meaning.
pub fn cli_help() -> String {
    let mut out = String::from("Models (--material) and the parameters each reads:\n");
    for spec in MODELS {
        let params: Vec<&str> = spec.params.iter().map(|(p, _)| p.name()).collect();
        let variant = variant_names(&spec);
        out += &format!(
            "  {:<14} {}: {}{variant}\n",
            spec.cli_name,
            spec.display_name,
            params.join(", ")
        );
    }
    out += "\nParameters (--param NAME=VALUE; default; clamp range, applied at evaluation):\n";
    for p in Param::ALL {
        let s = p.spec();
        let (value, default) = match s.kind {
            ParamKind::Colour => (
                "r,g,b",
                format!("{},{},{}", s.default[0], s.default[1], s.default[2]),
            ),
            ParamKind::Scalar => ("x", format!("{}", s.default[0])),
        };
        out += &format!(
            "  {:<9} {value:<6} default {default:<12} [{}, {}]  {}\n",
            s.name, s.range.0, s.range.1, s.doc
        );
    }
    let variants: Vec<&str> = WardVariant::ALL.iter().map(|v| v.cli_name()).collect();
    out += &format!(
        "  variant   {}  (the Ward models; default {})\n",
        variants.join("|"),
        WardVariant::default().cli_name()
    );
    out +=
        "  multiscatter on|off  (GGX; default off) the multiple-scattering energy compensation\n";
    out
}

/// The non-numeric settings a model reads after its parameters: the Ward
/// variant, GGX's multiple-scattering compensation.
fn variant_names(spec: &MaterialModelSpec) -> String {
    let mut out = String::new();
    if spec.ward_variant {
        out += ", variant";
    }
    if spec.multiscatter {
        out += ", multiscatter";
    }
    out
}
