//! The WGSL the material-model table generates, and the byte layout of the
//! WGSL `struct BrdfParams` it shares with Rust ([`GPU_BRDF_PARAMS_WORDS`],
//! [`gpu_word_offset`]). Three pieces:
//!
//! - [`prelude_constants`]: material ids, which models a program serves,
//!   the Ward variants, the albedo rules and their thresholds, and the
//!   per-model predicates `model_needs_tangent`, `model_albedo_rule` (only
//!   constants: every program can take them);
//! - [`BRDF_PARAMS_MODULE`] (`brdf_params`): `struct BrdfParams`,
//!   `brdf_clamp_params`, `brdf_params_at` (a surface's places → the
//!   parameters), `model_scalars_in_range` and `brdf_sampling_alpha` (each
//!   model's lobe width, [`super::LobeWidth`]; needs brdf.wgsl's clamp);
//! - [`MATERIAL2_MODULE`] (`material2`): `struct Material2`,
//!   `material2_pack` / `material2_unpack` / `material2_encoded_tangent`,
//!   g-buffer material 2 per model (needs gbuffer.wgsl's encodings).

use std::fmt::Write as _;

use super::{
    AlbedoRule, BACKGROUND_ID, BLINN_PHONG_NORMAL_COSINE, COOK_TORRANCE_ALBEDO_FACTOR,
    MODEL_VARIANT_OFF, MODEL_VARIANT_ON, Material2Channel, MaterialModelSpec, Param, ParamKind,
    Place, WARD_GRAZING_COSINE, WardVariant, scalar_param,
};

/// Import name of the generated `BrdfParams` module.
pub const BRDF_PARAMS_MODULE: &str = "brdf_params";
/// Import name of the generated material-2 module.
pub const MATERIAL2_MODULE: &str = "material2";

/// Words (4 bytes) of the header of `BrdfParams`: model, variant, 2 padding.
const HEADER_WORDS: usize = 4;

const fn colour_count() -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < Param::COUNT {
        if matches!(Param::ALL[i].spec().kind, ParamKind::Colour) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// Size of the WGSL `struct BrdfParams` in 4-byte words: the header, one
/// 16-byte row per colour (vec3 + padding), one word per scalar, rounded up
/// to the struct's alignment of 16 bytes.
pub const GPU_BRDF_PARAMS_WORDS: usize = {
    let words = HEADER_WORDS + 4 * colour_count() + (Param::COUNT - colour_count());
    words.div_ceil(4) * 4
};

/// Word offset of `param` in `BrdfParams`: colours first (16 bytes each, in
/// table order), then scalars (4 bytes each, in table order).
pub fn gpu_word_offset(param: Param) -> usize {
    let before = &Param::ALL[..param.index()];
    let colours_before = before.iter().filter(|p| p.is_colour()).count();
    if param.is_colour() {
        HEADER_WORDS + 4 * colours_before
    } else {
        HEADER_WORDS + 4 * colour_count() + (before.len() - colours_before)
    }
}

/// A WGSL f32 literal that round-trips the value (f32 precision).
pub fn wgsl_float(value: f64) -> String {
    let text = format!("{:e}", value as f32);
    if text.contains('.') || text.contains('e') {
        text
    } else {
        format!("{text}.0")
    }
}

/// Constants and constant-only functions of the table, for every program.
/// `present` says which models the program serves (`MODEL_PRESENT_*`).
pub fn prelude_constants(
    models: &[MaterialModelSpec],
    present: impl Fn(&MaterialModelSpec) -> bool,
) -> String {
    let mut out = format!("const MATERIAL_BACKGROUND: i32 = {BACKGROUND_ID};\n");
    for spec in models {
        let name = spec.wgsl_name();
        let _ = writeln!(out, "const MATERIAL_{name}: i32 = {};", spec.id);
        let _ = writeln!(out, "const MODEL_PRESENT_{name}: bool = {};", present(spec));
    }
    let max_id = models.iter().map(|m| m.id).max().unwrap_or(0);
    let _ = writeln!(out, "const MATERIAL_ID_MAX: i32 = {max_id};");
    let _ = writeln!(
        out,
        "const MODEL_VARIANT_OFF: u32 = {MODEL_VARIANT_OFF}u;\nconst MODEL_VARIANT_ON: u32 = {MODEL_VARIANT_ON}u;\n\
         const WARD_VARIANT_1992: u32 = {}u;\nconst WARD_VARIANT_BOUNDED: u32 = {}u;\n\
         const GGX_VARIANT_MULTISCATTER: u32 = {MODEL_VARIANT_ON}u;",
        WardVariant::Ward1992.wgsl_id(),
        WardVariant::Bounded.wgsl_id()
    );
    for (i, rule) in AlbedoRule::ALL.iter().enumerate() {
        let _ = writeln!(out, "const ALBEDO_RULE_{}: u32 = {i}u;", rule.wgsl_name());
    }
    for (name, value) in [
        ("STABILITY_WARD_GRAZING_COSINE", WARD_GRAZING_COSINE),
        (
            "STABILITY_BLINN_PHONG_NORMAL_COSINE",
            BLINN_PHONG_NORMAL_COSINE,
        ),
        (
            "STABILITY_COOK_TORRANCE_ALBEDO_FACTOR",
            COOK_TORRANCE_ALBEDO_FACTOR,
        ),
    ] {
        let _ = writeln!(out, "const {name}: f32 = {};", wgsl_float(f64::from(value)));
    }
    let tangent_models: Vec<String> = models
        .iter()
        .filter(|m| m.needs_tangent)
        .map(|m| format!("model == MATERIAL_{}", m.wgsl_name()))
        .collect();
    let condition = if tangent_models.is_empty() {
        "false".to_owned()
    } else {
        tangent_models.join(" || ")
    };
    let _ = writeln!(
        out,
        "// Whether the model reads a tangent frame (the g-buffer stores its tangent and bitangent sign).\nfn model_needs_tangent(model: i32) -> bool {{\n    return {condition};\n}}"
    );
    out += "// The model's albedo rule (ALBEDO_RULE_*), for the stability view.\nfn model_albedo_rule(model: i32) -> u32 {\n    switch model {\n";
    for spec in models {
        let index = AlbedoRule::ALL
            .iter()
            .position(|r| *r == spec.albedo_rule)
            .unwrap_or(0);
        model_case(&mut out, spec, &format!(" return {index}u; "));
    }
    out += "        default: { return ALBEDO_RULE_NONE; }\n    }\n}\n";
    out
}

/// Appends `spec`'s case of a `switch model` whose body is `body`.
fn model_case(out: &mut String, spec: &MaterialModelSpec, body: &str) {
    let _ = writeln!(
        out,
        "        case MATERIAL_{}: {{{body}}}",
        spec.wgsl_name()
    );
}

/// The WGSL type of a parameter.
fn wgsl_type(param: Param) -> &'static str {
    if param.is_colour() {
        "vec3<f32>"
    } else {
        "f32"
    }
}

/// The component `k` (0 or 1) of a `vec2<f32>` named `name`.
fn scalar_component(name: &str, k: usize) -> String {
    format!("{name}.{}", ['x', 'y'][k.min(1)])
}

/// The `brdf_params` module (see the module docs).
pub fn brdf_params_module(models: &[MaterialModelSpec]) -> String {
    [
        brdf_params_struct(),
        brdf_clamp_params_fn(),
        brdf_params_at_fn(models),
        model_scalars_in_range_fn(models),
        brdf_sampling_alpha_fn(models),
    ]
    .concat()
}

/// `brdf_sampling_alpha`: every model's lobe width (its table row's
/// [`super::LobeWidth`]). The last model's case is also the switch's
/// default (WGSL needs one), so no model falls through to a width of 0.
pub fn brdf_sampling_alpha_fn(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "\n// The GGX width (αx, αy) each model's lobe is sampled and looked up with\n// (its table row's lobe width; 0: no specular lobe).\nfn brdf_sampling_alpha(p_in: BrdfParams) -> vec2<f32> {\n    let p = brdf_clamp_params(p_in);\n    switch p.model {\n",
    );
    out += &model_switch_cases(models, |spec| spec.lobe_width.wgsl());
    out += "    }\n}\n";
    out
}

/// The cases of a `switch` on the model that returns `value(spec)` for
/// each model of the table `models`: one case per model, the last also the
/// default (WGSL needs one), so no model falls through to a value of its
/// own. Every generated per-model switch is written with it.
pub fn model_switch_cases(
    models: &[MaterialModelSpec],
    value: impl Fn(&MaterialModelSpec) -> String,
) -> String {
    let mut out = String::new();
    for (k, spec) in models.iter().enumerate() {
        let default = if k + 1 == models.len() {
            ", default"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "        case MATERIAL_{}{default}: {{ return {}; }}",
            spec.wgsl_name(),
            value(spec)
        );
    }
    out
}

/// The line of the generated `source` that opens `spec`'s case (`case
/// MATERIAL_<NAME>:` or `case MATERIAL_<NAME>, default:`), for the tests
/// that read a generated switch.
pub fn case_line<'a>(source: &'a str, spec: &MaterialModelSpec) -> Option<&'a str> {
    let case = format!("case MATERIAL_{}", spec.wgsl_name());
    source.lines().find(|l| {
        let l = l.trim_start();
        l.starts_with(&format!("{case}:")) || l.starts_with(&format!("{case},"))
    })
}

/// `struct BrdfParams`: the header, colours (16-byte rows), scalars.
fn brdf_params_struct() -> String {
    let mut out = String::from(
        "// brdf_params (generated by renderer/src/material_models/wgsl.rs from the material-model table)\n\
         // The parameters of one BRDF evaluation. Colours take a 16-byte row each\n\
         // (vec3 + padding), scalars 4 bytes; Rust: brdf_params::GpuBrdfParams.\n\
         struct BrdfParams {\n    model: i32,\n    variant: u32,\n    header_pad0: u32,\n    header_pad1: u32,\n",
    );
    for p in Param::ALL.iter().filter(|p| p.is_colour()) {
        let _ = writeln!(
            out,
            "    {}: vec3<f32>,\n    {}_pad: f32,",
            p.name(),
            p.name()
        );
    }
    for p in Param::ALL.iter().filter(|p| !p.is_colour()) {
        let _ = writeln!(out, "    {}: {},", p.name(), wgsl_type(*p));
    }
    out += "}\n\n";
    out
}

/// `brdf_clamp_params`: every parameter into its range.
fn brdf_clamp_params_fn() -> String {
    let mut out = String::from(
        "// Clamps every parameter into its documented range (brdf.wgsl explains\n// brdf_clamp_scalar's NaN handling).\nfn brdf_clamp_params(p: BrdfParams) -> BrdfParams {\n    var q = p;\n",
    );
    for p in Param::ALL {
        let (lo, hi) = p.spec().range;
        let (lo, hi) = (wgsl_float(lo), wgsl_float(hi));
        let name = p.name();
        if p.is_colour() {
            let _ = writeln!(
                out,
                "    q.{name} = vec3<f32>(brdf_clamp_scalar(p.{name}.x, {lo}, {hi}), brdf_clamp_scalar(p.{name}.y, {lo}, {hi}), brdf_clamp_scalar(p.{name}.z, {lo}, {hi}));"
            );
        } else {
            let _ = writeln!(
                out,
                "    q.{name} = brdf_clamp_scalar(p.{name}, {lo}, {hi});"
            );
        }
    }
    out += "    return q;\n}\n\n";
    out
}

/// `brdf_params_at`: each model's parameters from their places.
fn brdf_params_at_fn(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "// The parameters of a surface of `model` from its places: the colour of\n// g-buffer 1 (`diffuse`), material 1's (`specular`), the two scalars and the\n// model's variant bit (MODEL_VARIANT_ON: bounded Ward, compensated GGX).\n// Parameters the model does not read are 0.\nfn brdf_params_at(model: i32, diffuse: vec3<f32>, specular: vec3<f32>, scalars: vec2<f32>, variant_bit: bool) -> BrdfParams {\n    var p: BrdfParams;\n    p.model = model;\n    p.variant = select(MODEL_VARIANT_OFF, MODEL_VARIANT_ON, variant_bit);\n    switch model {\n",
    );
    for spec in models {
        let mut body = String::new();
        for (param, place) in spec.params {
            let value = match place {
                Place::Diffuse => "diffuse".to_owned(),
                Place::Specular => "specular".to_owned(),
                Place::Scalar0 | Place::Scalar1 => {
                    scalar_component("scalars", place.scalar_index().unwrap_or(0))
                }
            };
            let _ = write!(body, " p.{} = {value};", param.name());
        }
        model_case(&mut out, spec, &format!("{body} "));
    }
    out += "        default: {}\n    }\n    return p;\n}\n\n";
    out
}

/// `model_scalars_in_range`: the stability view's parameter-clamp rule.
fn model_scalars_in_range_fn(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "// Whether both scalars of `model` lie inside their documented ranges\n// (the stability view's parameter-clamp rule; a NaN is out of range).\nfn model_scalars_in_range(model: i32, scalars: vec2<f32>) -> bool {\n    switch model {\n",
    );
    for spec in models {
        let tests: Vec<String> = (0..2)
            .filter_map(|k| {
                let p = scalar_param(spec, k)?;
                let (lo, hi) = p.spec().range;
                let x = scalar_component("scalars", k);
                Some(format!(
                    "({x} >= {} && {x} <= {})",
                    wgsl_float(lo),
                    wgsl_float(hi)
                ))
            })
            .collect();
        if !tests.is_empty() {
            model_case(&mut out, spec, &format!(" return {}; ", tests.join(" && ")));
        }
    }
    out += "        default: { return true; }\n    }\n}\n";
    out
}

/// The pack expression of one material-2 channel.
fn pack_channel(spec: &MaterialModelSpec, channel: Material2Channel) -> String {
    let range = |k: usize| {
        let (lo, hi) = scalar_param(spec, k).map_or((0.0, 0.0), |p| p.spec().range);
        (wgsl_float(lo), wgsl_float(hi))
    };
    match channel {
        Material2Channel::Zero => "0.0".to_owned(),
        Material2Channel::Scalar(k) => scalar_component("scalars", k),
        Material2Channel::Clamped(k) => {
            let (lo, hi) = range(k);
            format!("clamp({}, {lo}, {hi})", scalar_component("scalars", k))
        }
        Material2Channel::VariantSigned(k) => {
            let (lo, hi) = range(k);
            format!(
                "variant_sign * clamp({}, {lo}, {hi})",
                scalar_component("scalars", k)
            )
        }
        Material2Channel::TangentX => "t.x".to_owned(),
        Material2Channel::TangentY => "t.y".to_owned(),
    }
}

const CHANNELS: [char; 4] = ['x', 'y', 'z', 'w'];

/// The `material2` module (see the module docs).
pub fn material2_module(models: &[MaterialModelSpec]) -> String {
    [
        material2_pack_fn(models),
        material2_unpack_fn(models),
        material2_tangent_fn(models),
    ]
    .concat()
}

/// `struct Material2` and `material2_pack`.
fn material2_pack_fn(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "// material2 (generated by renderer/src/material_models/wgsl.rs from the material-model table)\n\
         // G-buffer material 2 per model. A model's two scalars are stored after\n\
         // textures; a Ward model's and GGX's last width carries the variant bit in\n\
         // its sign (negative = bounded Ward or compensated GGX, clamped ≥ its range's lower bound > 0 first, so\n\
         // the sign is unambiguous); tangent models store the encoded tangent.\n\
         struct Material2 {\n    scalars: vec2<f32>,\n    variant_bit: bool,\n}\n\n\
         fn material2_pack(model: i32, scalars: vec2<f32>, tangent: vec3<f32>, variant_bit: bool) -> vec4<f32> {\n    let variant_sign = select(1.0, -1.0, variant_bit);\n    switch model {\n",
    );
    for spec in models.iter().filter(|m| m.needs_material2()) {
        let channels: Vec<String> = spec
            .material2
            .iter()
            .map(|c| pack_channel(spec, *c))
            .collect();
        let tangent = if spec.needs_tangent {
            " let t = encode_unit_vector(tangent);"
        } else {
            ""
        };
        let channels = channels.join(", ");
        model_case(
            &mut out,
            spec,
            &format!("{tangent} return vec4<f32>({channels}); "),
        );
    }
    out += "        default: { return vec4<f32>(0.0); }\n    }\n}\n\n";
    out
}

/// `material2_unpack`: the model's scalars and the variant sign.
fn material2_unpack_fn(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "// The inverse of material2_pack (the tangent: material2_encoded_tangent).\nfn material2_unpack(model: i32, data: vec4<f32>) -> Material2 {\n    var out = Material2(vec2<f32>(0.0), false);\n    switch model {\n",
    );
    for spec in models.iter().filter(|m| m.needs_material2()) {
        let mut body = String::new();
        for (c, channel) in spec.material2.iter().enumerate() {
            let data = format!("data.{}", CHANNELS[c]);
            match *channel {
                Material2Channel::Scalar(k) | Material2Channel::Clamped(k) => {
                    let _ = write!(body, " {} = {data};", scalar_component("out.scalars", k));
                }
                Material2Channel::VariantSigned(k) => {
                    let _ = write!(
                        body,
                        " {} = abs({data}); out.variant_bit = {data} < 0.0;",
                        scalar_component("out.scalars", k)
                    );
                }
                _ => {}
            }
        }
        model_case(&mut out, spec, &format!("{body} "));
    }
    out += "        default: {}\n    }\n    return out;\n}\n\n";
    out
}

/// `material2_encoded_tangent`: where each tangent model keeps its tangent.
fn material2_tangent_fn(models: &[MaterialModelSpec]) -> String {
    let mut out = String::from(
        "// The encoded tangent a tangent model stores (0 for the others).\nfn material2_encoded_tangent(model: i32, data: vec4<f32>) -> vec2<f32> {\n    switch model {\n",
    );
    for spec in models.iter().filter(|m| m.needs_tangent) {
        let at = |wanted: Material2Channel| {
            let c = spec
                .material2
                .iter()
                .position(|c| *c == wanted)
                .unwrap_or(0);
            format!("data.{}", CHANNELS[c])
        };
        let (x, y) = (
            at(Material2Channel::TangentX),
            at(Material2Channel::TangentY),
        );
        model_case(&mut out, spec, &format!(" return vec2<f32>({x}, {y}); "));
    }
    out += "        default: { return vec2<f32>(0.0); }\n    }\n}\n";
    out
}

#[cfg(test)]
#[path = "tests/wgsl.rs"]
mod tests;
