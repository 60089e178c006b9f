//! WGSL assembly. WGSL has no `#include`, so each program is the generated
//! prelude (every constant shared with Rust, written here once) followed by
//! the modules it uses from `shaders/`, one module per concern:
//!
//! | module | concern |
//! |---|---|
//! | `gbuffer.wgsl` | pack/unpack of every g-buffer channel and the normal encodings |
//! | `depth.wgsl` | reversed-Z depth ↔ eye space (`ReconstructUniform`) |
//! | `light_culling.wgsl` | tiled light culling (compute): per-tile light lists |
//! | `gbuffer_read.wgsl` | the fullscreen passes' g-buffer bindings, `gbuffer_load`, position from depth |
//! | `brdf.wgsl` | the BRDFs of DESIGN.md §3.4 and their guards |
//! | `shading.wgsl` | the light loop over a program's light bindings |
//! | `lighting.wgsl` | point lights and their finite-range falloff |
//! | `transforms.wgsl` | frame and object transforms of the mesh passes |
//! | `fullscreen.wgsl` | the fullscreen triangle of the screen-space passes |
//! | `surface.wgsl` | material bindings, the mesh vertex stage and the texture resolve (geometry, forward) |
//! | `geometry.wgsl` | the geometry pass (writes the g-buffer) |
//! | `forward.wgsl` | the forward f32 reference pass (shades without a g-buffer) |
//! | `ubershader.wgsl` | the fullscreen lighting pass |
//! | `color.wgsl` | sRGB encoding of the output texture |
//! | `view.wgsl` | the view pass (final image, g-buffer and vector views) |
//! | `wireframe.wgsl` | the line overlay |
//! | `depth_copy.wgsl` | depth → R32Uint bits, for depth read-backs |
//! | `brdf_eval.wgsl` | the compute BRDF evaluator behind `ubershade brdf --backend gpu` |

use crate::gbuffer::{GbufferLayout, ModelSet};
use crate::scene::{
    BACKGROUND_ID, MaterialModel, NormalEncoding, Precision, ViewMode, WardVariant,
};

pub const GBUFFER_WGSL: &str = include_str!("../../shaders/gbuffer.wgsl");
pub const BRDF_WGSL: &str = include_str!("../../shaders/brdf.wgsl");
pub const LIGHTING_WGSL: &str = include_str!("../../shaders/lighting.wgsl");
pub const SHADING_WGSL: &str = include_str!("../../shaders/shading.wgsl");
pub const TRANSFORMS_WGSL: &str = include_str!("../../shaders/transforms.wgsl");
pub const FULLSCREEN_WGSL: &str = include_str!("../../shaders/fullscreen.wgsl");
pub const SURFACE_WGSL: &str = include_str!("../../shaders/surface.wgsl");
pub const GEOMETRY_WGSL: &str = include_str!("../../shaders/geometry.wgsl");
pub const FORWARD_WGSL: &str = include_str!("../../shaders/forward.wgsl");
pub const UBERSHADER_WGSL: &str = include_str!("../../shaders/ubershader.wgsl");
pub const COLOR_WGSL: &str = include_str!("../../shaders/color.wgsl");
pub const DEPTH_WGSL: &str = include_str!("../../shaders/depth.wgsl");
pub const LIGHT_CULLING_WGSL: &str = include_str!("../../shaders/light_culling.wgsl");
pub const GBUFFER_READ_WGSL: &str = include_str!("../../shaders/gbuffer_read.wgsl");
pub const VIEW_WGSL: &str = include_str!("../../shaders/view.wgsl");
pub const WIREFRAME_WGSL: &str = include_str!("../../shaders/wireframe.wgsl");
pub const BRDF_EVAL_WGSL: &str = include_str!("../../shaders/brdf_eval.wgsl");
pub const DEPTH_COPY_WGSL: &str = include_str!("../../shaders/depth_copy.wgsl");

/// Bits of `MaterialUniform::texture_flags`: a slot's `has_texture` flag.
pub const TEXTURE_FLAG_DIFFUSE: u32 = 1;
pub const TEXTURE_FLAG_SPECULAR: u32 = 2;
pub const TEXTURE_FLAG_SCALAR0: u32 = 4;
pub const TEXTURE_FLAG_SCALAR1: u32 = 8;

/// Bind-group, binding and vertex-location numbers shared by Rust pipeline
/// layouts and WGSL (`@group(X)`, `@binding(X)`, `@location(X)`).
pub mod slots {
    pub const GEOMETRY_GROUP_FRAME: u32 = 0;
    pub const GEOMETRY_GROUP_OBJECT: u32 = 1;
    pub const GEOMETRY_GROUP_MATERIAL: u32 = 2;
    pub const FRAME_BINDING_UNIFORM: u32 = 0;
    pub const OBJECT_BINDING_UNIFORM: u32 = 0;
    /// The one bind group of the fullscreen passes (ubershader, view).
    pub const FULLSCREEN_GROUP: u32 = 0;
    pub const MATERIAL_BINDING_UNIFORM: u32 = 0;
    pub const MATERIAL_BINDING_DIFFUSE: u32 = 1;
    pub const MATERIAL_BINDING_SPECULAR: u32 = 2;
    pub const MATERIAL_BINDING_SCALAR0: u32 = 3;
    pub const MATERIAL_BINDING_SCALAR1: u32 = 4;
    pub const MATERIAL_BINDING_SAMPLER: u32 = 5;
    pub const VERTEX_LOCATION_POSITION: u32 = 0;
    pub const VERTEX_LOCATION_NORMAL: u32 = 1;
    pub const VERTEX_LOCATION_UV: u32 = 2;
    pub const VERTEX_LOCATION_TANGENT: u32 = 3;
    /// The g-buffer textures take bindings 0–5 (see `GbufferSlot::index`).
    pub const SHADING_BINDING_LIGHTS: u32 = 6;
    pub const SHADING_BINDING_UNIFORM: u32 = 7;
    pub const VIEW_BINDING_UNIFORM: u32 = 6;
    /// The forward pass's lights and shading constants (after the three
    /// geometry groups), at `SHADING_BINDING_LIGHTS` / `SHADING_BINDING_UNIFORM`.
    pub const FORWARD_GROUP_SHADING: u32 = 3;
    /// The view pass's forward-normal texture (quantization-error view).
    pub const VIEW_BINDING_REFERENCE_NORMAL: u32 = 7;
    /// The fullscreen passes' depth texture and reconstruction constants
    /// (gbuffer_read.wgsl), after every pass-specific binding.
    pub const GBUFFER_BINDING_DEPTH: u32 = 8;
    pub const GBUFFER_BINDING_RECONSTRUCT: u32 = 9;
    /// The ubershader's tiled light lists (light_culling.wgsl's output).
    pub const SHADING_BINDING_TILE_LIGHTS: u32 = 10;
    /// The light-culling compute pass's one bind group and its bindings.
    pub const CULLING_GROUP: u32 = 0;
    pub const CULLING_BINDING_DEPTH: u32 = 0;
    pub const CULLING_BINDING_LIGHTS: u32 = 1;
    pub const CULLING_BINDING_SHADING: u32 = 2;
    pub const CULLING_BINDING_RECONSTRUCT: u32 = 3;
    pub const CULLING_BINDING_TILE_LIGHTS: u32 = 4;
    /// The forward pass's second colour target: the eye-space normal.
    pub const FORWARD_LOCATION_NORMAL: u32 = 1;

    /// `(WGSL name, value)` of every slot above.
    pub const ALL: [(&str, u32); 31] = [
        ("GEOMETRY_GROUP_FRAME", GEOMETRY_GROUP_FRAME),
        ("GEOMETRY_GROUP_OBJECT", GEOMETRY_GROUP_OBJECT),
        ("GEOMETRY_GROUP_MATERIAL", GEOMETRY_GROUP_MATERIAL),
        ("FRAME_BINDING_UNIFORM", FRAME_BINDING_UNIFORM),
        ("OBJECT_BINDING_UNIFORM", OBJECT_BINDING_UNIFORM),
        ("FULLSCREEN_GROUP", FULLSCREEN_GROUP),
        ("MATERIAL_BINDING_UNIFORM", MATERIAL_BINDING_UNIFORM),
        ("MATERIAL_BINDING_DIFFUSE", MATERIAL_BINDING_DIFFUSE),
        ("MATERIAL_BINDING_SPECULAR", MATERIAL_BINDING_SPECULAR),
        ("MATERIAL_BINDING_SCALAR0", MATERIAL_BINDING_SCALAR0),
        ("MATERIAL_BINDING_SCALAR1", MATERIAL_BINDING_SCALAR1),
        ("MATERIAL_BINDING_SAMPLER", MATERIAL_BINDING_SAMPLER),
        ("VERTEX_LOCATION_POSITION", VERTEX_LOCATION_POSITION),
        ("VERTEX_LOCATION_NORMAL", VERTEX_LOCATION_NORMAL),
        ("VERTEX_LOCATION_UV", VERTEX_LOCATION_UV),
        ("VERTEX_LOCATION_TANGENT", VERTEX_LOCATION_TANGENT),
        ("SHADING_BINDING_LIGHTS", SHADING_BINDING_LIGHTS),
        ("SHADING_BINDING_UNIFORM", SHADING_BINDING_UNIFORM),
        ("VIEW_BINDING_UNIFORM", VIEW_BINDING_UNIFORM),
        ("FORWARD_GROUP_SHADING", FORWARD_GROUP_SHADING),
        (
            "VIEW_BINDING_REFERENCE_NORMAL",
            VIEW_BINDING_REFERENCE_NORMAL,
        ),
        ("FORWARD_LOCATION_NORMAL", FORWARD_LOCATION_NORMAL),
        ("GBUFFER_BINDING_DEPTH", GBUFFER_BINDING_DEPTH),
        ("GBUFFER_BINDING_RECONSTRUCT", GBUFFER_BINDING_RECONSTRUCT),
        ("SHADING_BINDING_TILE_LIGHTS", SHADING_BINDING_TILE_LIGHTS),
        ("CULLING_GROUP", CULLING_GROUP),
        ("CULLING_BINDING_DEPTH", CULLING_BINDING_DEPTH),
        ("CULLING_BINDING_LIGHTS", CULLING_BINDING_LIGHTS),
        ("CULLING_BINDING_SHADING", CULLING_BINDING_SHADING),
        ("CULLING_BINDING_RECONSTRUCT", CULLING_BINDING_RECONSTRUCT),
        ("CULLING_BINDING_TILE_LIGHTS", CULLING_BINDING_TILE_LIGHTS),
    ];
}

/// |w| of a vertex in the GPU tangent stream whose tangent frame is a
/// fallback (handedness ±1 otherwise; `gpu_scene::tangent_stream`).
pub const TANGENT_FLAGGED_W: f32 = 2.0;

/// How far (in clip-space z per w) wireframe lines are pulled towards the eye.
pub const WIREFRAME_DEPTH_PULL: f32 = 2e-4;
/// Linear colour of wireframe lines.
pub const WIREFRAME_COLOUR: [f32; 3] = [1.0, 0.55, 0.08];

/// One category of the stability view (`VIEW_STABILITY` in view.wgsl).
/// Where several apply, the pixel shows the first of
/// [`STABILITY_CATEGORIES`] (that order is also the legend's, left to right).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityCategory {
    /// WGSL name of its colour constant (`STABILITY_COLOUR_<name>`).
    pub wgsl_name: &'static str,
    /// Label for the editor's legend.
    pub label: &'static str,
    /// The colour the view writes, as is (not sRGB-encoded): 0–1 per channel.
    pub colour: [f32; 3],
}

/// The stability view's categories, in priority (and legend) order. The
/// rules are documented in view.wgsl and docs/accuracy-stability.md.
pub const STABILITY_CATEGORIES: [StabilityCategory; 5] = [
    StabilityCategory {
        wgsl_name: "NDOTV",
        label: "n·v clamp (n·v < BRDF_MIN_COSINE)",
        colour: [1.0, 0.1, 0.1],
    },
    StabilityCategory {
        wgsl_name: "ENCODING",
        label: "encoding error above threshold",
        colour: [0.0, 0.9, 1.0],
    },
    StabilityCategory {
        wgsl_name: "PARAMETER",
        label: "parameter clamp",
        colour: [1.0, 0.85, 0.0],
    },
    StabilityCategory {
        wgsl_name: "TANGENT",
        label: "flagged tangent (fallback frame, anisotropic Ward)",
        colour: [0.2, 1.0, 0.2],
    },
    StabilityCategory {
        wgsl_name: "ALBEDO",
        label: "albedo > 1 (analytic estimate)",
        colour: [1.0, 0.2, 1.0],
    },
];

/// Stability view: a re-encode of the decoded normal (quantized as the
/// storage quantizes) that moves it by more than this many degrees flags an
/// encoding error. 0.1° is above octahedral f16's measured max (0.06°).
pub const STABILITY_ENCODING_ERROR_DEG: f32 = 0.1;
/// Stability view, `reconstruct-z` only: a decoded z at or below this is
/// "at the clamp" (|xy| ≥ 1 within rounding, the sign of z is lost there).
pub const STABILITY_RECONSTRUCT_Z_CLAMP: f32 = 1e-3;
/// Stability view, albedo > 1: unbounded 1992 Ward (isotropic and
/// anisotropic) is flagged where n·v < cos 89.9°, where accuracy-brdf.md
/// measures directional albedo 1.48–2.02 (α ≥ 0.5) and above.
pub const STABILITY_WARD_GRAZING_COSINE: f32 = 1.745_328_4e-3;
/// Stability view, albedo > 1: normalized Blinn-Phong with exponent e > 0 is
/// flagged where n·v > cos 10°; accuracy-brdf.md measures A(0°) > 1 for
/// every e in (0, 1e4], falling below 1 by θ ≈ 10°–30°.
pub const STABILITY_BLINN_PHONG_NORMAL_COSINE: f32 = 0.984_807_7;
/// Stability view, albedo > 1: Cook-Torrance's f is 4× the energy-conserving
/// microfacet form (accuracy-brdf.md), so A(θ) ≈ 4·F(θ); flagged where
/// this factor × F(n·v) > 1.
pub const STABILITY_COOK_TORRANCE_ALBEDO_FACTOR: f32 = 4.0;
/// Quantization-error view: this angular error (degrees) and above is white
/// (0° black, the ramp black → red → yellow → white in between).
pub const QUANTIZATION_ERROR_MAX_DEG: f32 = 1.0;
/// The view pass's legend (stability and quantization-error views) fills
/// the top-left `VIEW_LEGEND_WIDTH_PX × VIEW_LEGEND_HEIGHT_PX` pixels.
pub const VIEW_LEGEND_WIDTH_PX: u32 = 160;
/// See [`VIEW_LEGEND_WIDTH_PX`].
pub const VIEW_LEGEND_HEIGHT_PX: u32 = 32;
/// Inset of the legend's boxes (or ramp) from the legend's edges.
pub const VIEW_LEGEND_MARGIN_PX: u32 = 8;
/// Side of one legend box (and height of the ramp).
pub const VIEW_LEGEND_BOX_PX: u32 = 16;
/// Gap between legend boxes.
pub const VIEW_LEGEND_GAP_PX: u32 = 4;

/// The view.wgsl number of a view mode (`VIEW_<NAME>` in WGSL).
pub const fn view_mode_number(mode: ViewMode) -> u32 {
    mode as u32
}

/// Constants every program sees, for a program that serves every material
/// model (the BRDF evaluator): see [`prelude_for`].
pub fn prelude() -> String {
    prelude_for(ModelSet::ALL)
}

/// Constants every program sees: π, material ids and which of them the
/// program serves (`MODEL_PRESENT_*`, from `models`), Ward variants, the
/// BRDF guards, and texture flag bits.
pub fn prelude_for(models: ModelSet) -> String {
    let mut out = String::from("// ---- generated by renderer/src/shaders.rs: do not edit ----\n");
    out += &format!("const PI: f32 = {:?};\n", std::f64::consts::PI as f32);
    out += &format!("const MATERIAL_BACKGROUND: i32 = {BACKGROUND_ID};\n");
    for model in MaterialModel::ALL {
        let name = model.cli_name().to_uppercase().replace('-', "_");
        out += &format!("const MATERIAL_{name}: i32 = {};\n", model.id());
        out += &format!(
            "const MODEL_PRESENT_{name}: bool = {};\n",
            models.contains(model)
        );
    }
    out += &format!(
        "const MATERIAL_ID_MAX: i32 = {};\n",
        MaterialModel::ALL.iter().map(|m| m.id()).max().unwrap_or(0)
    );
    out += &format!(
        "const WARD_VARIANT_1992: u32 = {}u;\nconst WARD_VARIANT_BOUNDED: u32 = {}u;\n",
        WardVariant::Ward1992 as u32,
        WardVariant::Bounded as u32
    );
    for (name, value) in crate::brdf_guards::wgsl_constants() {
        out += &format!("const {name}: f32 = {};\n", wgsl_float(value));
    }
    for (name, value) in [
        ("TEXTURE_FLAG_DIFFUSE", TEXTURE_FLAG_DIFFUSE),
        ("TEXTURE_FLAG_SPECULAR", TEXTURE_FLAG_SPECULAR),
        ("TEXTURE_FLAG_SCALAR0", TEXTURE_FLAG_SCALAR0),
        ("TEXTURE_FLAG_SCALAR1", TEXTURE_FLAG_SCALAR1),
    ] {
        out += &format!("const {name}: u32 = {value}u;\n");
    }
    for mode in ViewMode::ALL {
        let name = mode.cli_name().to_uppercase().replace('-', "_");
        out += &format!("const VIEW_{name}: u32 = {}u;\n", view_mode_number(mode));
    }
    for (name, value) in crate::color::wgsl_constants() {
        out += &format!("const {name}: f32 = {};\n", wgsl_float(f64::from(value)));
    }
    for (name, value) in slots::ALL {
        out += &format!("const {name}: u32 = {value}u;\n");
    }
    out += &format!(
        "const OCTAHEDRAL_MIN_L1_NORM: f32 = {};\n",
        wgsl_float(crate::gbuffer::OCTAHEDRAL_MIN_L1_NORM)
    );
    out += &format!(
        "const SPHEREMAP_MIN_DENOMINATOR: f32 = {};\n",
        wgsl_float(crate::reference::encoding::SPHEREMAP_MIN_DENOMINATOR)
    );
    out += &format!(
        "const TILE_SIZE_PX: u32 = {}u;\nconst CULLING_GROUP_SIDE: u32 = {}u;\nconst TILE_LIGHTS_OVERFLOW: u32 = {}u;\nconst CULLING_HIT_WORDS: u32 = {}u;\n",
        crate::passes::light_culling::TILE_SIZE_PX,
        crate::passes::light_culling::CULLING_GROUP_SIDE,
        crate::passes::light_culling::TILE_LIGHTS_OVERFLOW,
        crate::passes::light_culling::CULLING_HIT_WORDS
    );
    out += &format!(
        "const TILED_CULLING_POSITION_SLACK: f32 = {};\nconst DEPTH_CLEAR: f32 = {};\n",
        wgsl_float(f64::from(
            crate::passes::light_culling::TILED_CULLING_POSITION_SLACK
        )),
        wgsl_float(f64::from(crate::gbuffer::DEPTH_CLEAR))
    );
    out += &format!(
        "const TANGENT_FLAGGED_W: f32 = {};\n",
        wgsl_float(f64::from(TANGENT_FLAGGED_W))
    );
    out += &format!(
        "const WIREFRAME_DEPTH_PULL: f32 = {};\n",
        wgsl_float(f64::from(WIREFRAME_DEPTH_PULL))
    );
    let [r, g, b] = WIREFRAME_COLOUR.map(|c| wgsl_float(f64::from(c)));
    out += &format!("const WIREFRAME_COLOUR: vec3<f32> = vec3<f32>({r}, {g}, {b});\n");
    for category in STABILITY_CATEGORIES {
        let [r, g, b] = category.colour.map(|c| wgsl_float(f64::from(c)));
        out += &format!(
            "const STABILITY_COLOUR_{}: vec3<f32> = vec3<f32>({r}, {g}, {b});\n",
            category.wgsl_name
        );
    }
    for (name, value) in [
        ("STABILITY_ENCODING_ERROR_DEG", STABILITY_ENCODING_ERROR_DEG),
        (
            "STABILITY_RECONSTRUCT_Z_CLAMP",
            STABILITY_RECONSTRUCT_Z_CLAMP,
        ),
        (
            "STABILITY_WARD_GRAZING_COSINE",
            STABILITY_WARD_GRAZING_COSINE,
        ),
        (
            "STABILITY_BLINN_PHONG_NORMAL_COSINE",
            STABILITY_BLINN_PHONG_NORMAL_COSINE,
        ),
        (
            "STABILITY_COOK_TORRANCE_ALBEDO_FACTOR",
            STABILITY_COOK_TORRANCE_ALBEDO_FACTOR,
        ),
        ("QUANTIZATION_ERROR_MAX_DEG", QUANTIZATION_ERROR_MAX_DEG),
    ] {
        out += &format!("const {name}: f32 = {};\n", wgsl_float(f64::from(value)));
    }
    for (name, value) in [
        ("VIEW_LEGEND_WIDTH_PX", VIEW_LEGEND_WIDTH_PX),
        ("VIEW_LEGEND_HEIGHT_PX", VIEW_LEGEND_HEIGHT_PX),
        ("VIEW_LEGEND_MARGIN_PX", VIEW_LEGEND_MARGIN_PX),
        ("VIEW_LEGEND_BOX_PX", VIEW_LEGEND_BOX_PX),
        ("VIEW_LEGEND_GAP_PX", VIEW_LEGEND_GAP_PX),
    ] {
        out += &format!("const {name}: i32 = {value};\n");
    }
    out += "// ---- end of generated prelude ----\n";
    out
}

/// A WGSL f32 literal that round-trips the value (f32 precision).
fn wgsl_float(value: f64) -> String {
    let v = value as f32;
    let text = format!("{v:e}");
    if text.contains('.') || text.contains('e') {
        text
    } else {
        format!("{text}.0")
    }
}

/// The programs the renderer builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Program {
    Geometry,
    Ubershader,
    View,
    Wireframe,
    BrdfEval,
    /// The forward f32 reference pass.
    Forward,
    /// Depth → R32Uint, for read-backs.
    DepthCopy,
    /// Tiled light culling (compute).
    LightCulling,
}

impl Program {
    pub const ALL: [Program; 8] = [
        Program::Geometry,
        Program::Ubershader,
        Program::View,
        Program::Wireframe,
        Program::BrdfEval,
        Program::Forward,
        Program::DepthCopy,
        Program::LightCulling,
    ];

    /// The modules after the prelude, in order.
    fn modules(self) -> &'static [&'static str] {
        match self {
            Program::Geometry => &[GBUFFER_WGSL, TRANSFORMS_WGSL, SURFACE_WGSL, GEOMETRY_WGSL],
            Program::Ubershader => &[
                GBUFFER_WGSL,
                DEPTH_WGSL,
                GBUFFER_READ_WGSL,
                BRDF_WGSL,
                LIGHTING_WGSL,
                SHADING_WGSL,
                FULLSCREEN_WGSL,
                UBERSHADER_WGSL,
            ],
            Program::View => &[
                GBUFFER_WGSL,
                DEPTH_WGSL,
                GBUFFER_READ_WGSL,
                BRDF_WGSL,
                COLOR_WGSL,
                FULLSCREEN_WGSL,
                VIEW_WGSL,
            ],
            Program::Wireframe => &[COLOR_WGSL, TRANSFORMS_WGSL, WIREFRAME_WGSL],
            Program::BrdfEval => &[BRDF_WGSL, BRDF_EVAL_WGSL],
            Program::DepthCopy => &[FULLSCREEN_WGSL, DEPTH_COPY_WGSL],
            Program::LightCulling => &[BRDF_WGSL, LIGHTING_WGSL, DEPTH_WGSL, LIGHT_CULLING_WGSL],
            Program::Forward => &[
                BRDF_WGSL,
                LIGHTING_WGSL,
                SHADING_WGSL,
                TRANSFORMS_WGSL,
                SURFACE_WGSL,
                FORWARD_WGSL,
            ],
        }
    }

    /// Full WGSL source of this program for a g-buffer layout.
    pub fn source(self, layout: &GbufferLayout) -> String {
        let mut out = prelude_for(layout.models);
        out += &layout.wgsl_constants();
        for module in self.modules() {
            out += module;
            out.push('\n');
        }
        out
    }
}

/// Every (program, layout) pair the renderer can build, for validation.
pub fn all_variants() -> Vec<(Program, GbufferLayout)> {
    let mut out = Vec::new();
    for program in Program::ALL {
        for precision in Precision::ALL {
            for encoding in NormalEncoding::ALL {
                for models in [
                    ModelSet::ALL,
                    ModelSet::from_models([MaterialModel::Lambertian]),
                    ModelSet::from_models([MaterialModel::Unshaded, MaterialModel::BlinnPhong]),
                ] {
                    out.push((program, GbufferLayout::new(precision, encoding, models)));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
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
}
