//! WGSL assembly. WGSL has no `#include`, so each program is the generated
//! prelude (every constant shared with Rust, each section provided by the
//! Rust module that owns it) followed by its entry module and every module
//! that one imports: each file of `shaders/` states its imports on its first
//! line, `// import: a, b` ([`imports_of`], [`modules_source`]). One module
//! per concern:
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
//! | `environment.wgsl` | the environment map: radiance, importance sampling (reference path) |
//! | `equirect.wgsl` | the equirectangular direction ↔ (u, v) mapping |
//! | `brdf_sampling.wgsl` | BRDF-side sampling of the reference path |
//! | `ibl_reference.wgsl` | the reference path (compute): MIS samples into per-pixel sums |
//! | `ibl_prefilter.wgsl` | the prefiltered path's radiance chain (once per environment) |
//! | `ibl_prefiltered.wgsl` | the prefiltered path at a surface: irradiance map, chain × albedo tables |
//! | `ibl_filtered.wgsl` | the filtered path at a surface: irradiance map, filtered importance sampling of the specular lobe, the separated sun |
//! | `environment_accumulation.wgsl` | the reference path's accumulated samples as the ubershader reads them (`environment_mean`) |
//! | `ubershader_environment`, `ubershader_prefiltered`, `ubershader_filtered` (generated) | the ubershader's environment variants: one entry each, generated from `environment_variants.rs`'s table (they differ only in where the environment's light comes from) |
//! | `ubershader_ibl_error.wgsl` | the ibl-error view's ubershader (prefiltered minus reference) |
//! | `brdf_params` (generated) | `struct BrdfParams`, its clamps, a surface's parameters (material-model table) |
//! | `material2` (generated) | g-buffer material 2 pack/unpack per model (material-model table) |
//! | `ggx_energy` (generated) | GGX's single-scattering albedo table and the multiple-scattering compensation (`brdf_multiscatter.rs`) |

use crate::gbuffer::{GbufferLayout, ModelSet};
use crate::material_models::{MODELS, MaterialModelSpec};
use crate::scene::{MaterialModel, NormalEncoding, Precision, ViewMode};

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
pub const TONEMAP_WGSL: &str = include_str!("../../shaders/tonemap.wgsl");
pub const SURFACE_BRDF_WGSL: &str = include_str!("../../shaders/surface_brdf.wgsl");
pub const ENVIRONMENT_WGSL: &str = include_str!("../../shaders/environment.wgsl");
pub const BRDF_SAMPLING_WGSL: &str = include_str!("../../shaders/brdf_sampling.wgsl");
pub const IBL_REFERENCE_WGSL: &str = include_str!("../../shaders/ibl_reference.wgsl");
pub const ENVIRONMENT_ACCUMULATION_WGSL: &str =
    include_str!("../../shaders/environment_accumulation.wgsl");
pub const EQUIRECT_WGSL: &str = include_str!("../../shaders/equirect.wgsl");
pub const IBL_PREFILTER_WGSL: &str = include_str!("../../shaders/ibl_prefilter.wgsl");
pub const IBL_PREFILTERED_WGSL: &str = include_str!("../../shaders/ibl_prefiltered.wgsl");
pub const UBERSHADER_IBL_ERROR_WGSL: &str = include_str!("../../shaders/ubershader_ibl_error.wgsl");
pub const IBL_FILTERED_WGSL: &str = include_str!("../../shaders/ibl_filtered.wgsl");
pub const FLOOR_WGSL: &str = include_str!("../../shaders/floor.wgsl");
pub const COMPUTE_FENCE_WGSL: &str = include_str!("../../shaders/compute_fence.wgsl");

/// Bits of `MaterialUniform::texture_flags`: a slot's `has_texture` flag.
pub const TEXTURE_FLAG_DIFFUSE: u32 = 1;
pub const TEXTURE_FLAG_SPECULAR: u32 = 2;
pub const TEXTURE_FLAG_SCALAR0: u32 = 4;
pub const TEXTURE_FLAG_SCALAR1: u32 = 8;
/// How many texture sets the flags can name (every subset of the four
/// slots): the mesh passes' pipelines per set (`passes/surface_pipelines.rs`).
pub const TEXTURE_FLAG_SETS: usize = (TEXTURE_FLAG_SCALAR1 << 1) as usize;

/// Binding and location numbers shared by Rust and WGSL (`shaders/slots.rs`).
mod environment_variants;
#[cfg(test)]
#[path = "tests/shader_layouts.rs"]
pub(crate) mod layout_tests;
pub mod slots;
pub use environment_variants::{ENVIRONMENT_VARIANTS, EnvironmentVariant, environment_variant};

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
    stability(
        "NDOTV",
        "n·v clamp (n·v < BRDF_MIN_COSINE)",
        [1.0, 0.1, 0.1],
    ),
    stability(
        "ENCODING",
        "encoding error above threshold",
        [0.0, 0.9, 1.0],
    ),
    stability("PARAMETER", "parameter clamp", [1.0, 0.85, 0.0]),
    stability(
        "TANGENT",
        "flagged tangent (fallback frame, anisotropic Ward)",
        [0.2, 1.0, 0.2],
    ),
    stability("ALBEDO", "albedo > 1 (analytic estimate)", [1.0, 0.2, 1.0]),
];

/// One row of [`STABILITY_CATEGORIES`]: WGSL name, legend label, colour.
const fn stability(
    wgsl_name: &'static str,
    label: &'static str,
    colour: [f32; 3],
) -> StabilityCategory {
    StabilityCategory {
        wgsl_name,
        label,
        colour,
    }
}

/// Stability view: a re-encode of the decoded normal (quantized as the
/// storage quantizes) that moves it by more than this many degrees flags an
/// encoding error. 0.1° is above octahedral f16's measured max (0.06°).
pub const STABILITY_ENCODING_ERROR_DEG: f32 = 0.1;
/// Stability view, `reconstruct-z` only: a decoded z at or below this is
/// "at the clamp" (|xy| ≥ 1 within rounding, the sign of z is lost there).
pub const STABILITY_RECONSTRUCT_Z_CLAMP: f32 = 1e-3;
/// Quantization-error view: this angular error (degrees) and above is white
/// (0° black, the ramp black → red → yellow → white in between).
pub const QUANTIZATION_ERROR_MAX_DEG: f32 = 1.0;
/// IBL-error view: this relative error (|prefiltered − reference| over the
/// reference, in luminance) and above is white.
pub const IBL_ERROR_MAX_RELATIVE: f32 = 0.5;
/// IBL-error view: the least reference luminance divided by.
pub const IBL_ERROR_REFERENCE_FLOOR: f32 = 1e-3;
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

/// `const NAME: f32 = value;` for each pair.
fn f32_constants<V: Into<f64> + Copy>(pairs: &[(&str, V)]) -> String {
    pairs
        .iter()
        .map(|(name, value)| format!("const {name}: f32 = {};\n", wgsl_float((*value).into())))
        .collect()
}

/// `const NAME: u32 = value;` for each pair.
fn u32_constants(pairs: &[(&str, u32)]) -> String {
    pairs
        .iter()
        .map(|(name, value)| format!("const {name}: u32 = {value}u;\n"))
        .collect()
}

/// Constants every program sees, each section provided by the Rust module
/// that owns the numbers: the material-model table (ids, which models the
/// program serves — `MODEL_PRESENT_*`, from `models` —, Ward variants,
/// albedo rules), the BRDF guards, colour, bindings, encodings, tiles,
/// tangents, wireframe and the view's stability and legend constants.
pub fn prelude_for(models: ModelSet) -> String {
    let [r, g, b] = WIREFRAME_COLOUR.map(|c| wgsl_float(f64::from(c)));
    let sections = [
        f32_constants(&[("PI", std::f64::consts::PI)]),
        crate::material_models::wgsl::prelude_constants(&MODELS, |m| models.contains(m.model)),
        f32_constants(&crate::brdf_guards::wgsl_constants()),
        u32_constants(&[
            ("TEXTURE_FLAG_DIFFUSE", TEXTURE_FLAG_DIFFUSE),
            ("TEXTURE_FLAG_SPECULAR", TEXTURE_FLAG_SPECULAR),
            ("TEXTURE_FLAG_SCALAR0", TEXTURE_FLAG_SCALAR0),
            ("TEXTURE_FLAG_SCALAR1", TEXTURE_FLAG_SCALAR1),
        ]),
        named_u32_constants(&view_mode_constants()),
        f32_constants(&crate::color::wgsl_constants()),
        named_u32_constants(&crate::tonemap::wgsl_u32_constants()),
        f32_constants(&crate::tonemap::wgsl_f32_constants()),
        u32_constants(&slots::ALL),
        f32_constants(&crate::gbuffer::wgsl_constants()),
        u32_constants(&crate::light_tiles::wgsl_u32_constants()),
        u32_constants(&crate::environment::reference_constants::wgsl_u32_constants()),
        f32_constants(&crate::environment::reference_constants::wgsl_f32_constants()),
        named_u32_constants(&crate::environment::albedo_table::wgsl_u32_constants()),
        crate::environment::albedo_table::wgsl_f0_array(),
        u32_constants(&crate::environment::prefilter::wgsl_u32_constants()),
        f32_constants(&crate::light_tiles::wgsl_f32_constants()),
        f32_constants(&[
            ("TANGENT_FLAGGED_W", TANGENT_FLAGGED_W),
            ("WIREFRAME_DEPTH_PULL", WIREFRAME_DEPTH_PULL),
        ]),
        format!("const WIREFRAME_COLOUR: vec3<f32> = vec3<f32>({r}, {g}, {b});\n"),
        view_overlay_constants(),
    ];
    let mut out = String::from("// ---- generated by renderer/src/shaders.rs: do not edit ----\n");
    for section in sections {
        out += &section;
    }
    out += "// ---- end of generated prelude ----\n";
    out
}

/// [`u32_constants`] of constants whose names are built at run time.
fn named_u32_constants(constants: &[(String, u32)]) -> String {
    let constants: Vec<(&str, u32)> = constants.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    u32_constants(&constants)
}

/// `VIEW_<MODE>`: each view mode's number.
fn view_mode_constants() -> Vec<(String, u32)> {
    ViewMode::ALL
        .iter()
        .map(|mode| {
            let name = mode.cli_name().to_uppercase().replace('-', "_");
            (format!("VIEW_{name}"), view_mode_number(*mode))
        })
        .collect()
}

/// What the views draw over the image: the stability view's colours and
/// thresholds, the error views' scales and the legend's box.
fn view_overlay_constants() -> String {
    let stability_colours: String = STABILITY_CATEGORIES
        .iter()
        .map(|category| {
            let [r, g, b] = category.colour.map(|c| wgsl_float(f64::from(c)));
            format!(
                "const STABILITY_COLOUR_{}: vec3<f32> = vec3<f32>({r}, {g}, {b});\n",
                category.wgsl_name
            )
        })
        .collect();
    let legend: String = [
        ("VIEW_LEGEND_WIDTH_PX", VIEW_LEGEND_WIDTH_PX),
        ("VIEW_LEGEND_HEIGHT_PX", VIEW_LEGEND_HEIGHT_PX),
        ("VIEW_LEGEND_MARGIN_PX", VIEW_LEGEND_MARGIN_PX),
        ("VIEW_LEGEND_BOX_PX", VIEW_LEGEND_BOX_PX),
        ("VIEW_LEGEND_GAP_PX", VIEW_LEGEND_GAP_PX),
    ]
    .iter()
    .map(|(name, value)| format!("const {name}: i32 = {value};\n"))
    .collect();
    let thresholds = f32_constants(&[
        ("STABILITY_ENCODING_ERROR_DEG", STABILITY_ENCODING_ERROR_DEG),
        (
            "STABILITY_RECONSTRUCT_Z_CLAMP",
            STABILITY_RECONSTRUCT_Z_CLAMP,
        ),
        ("QUANTIZATION_ERROR_MAX_DEG", QUANTIZATION_ERROR_MAX_DEG),
        ("IBL_ERROR_MAX_RELATIVE", IBL_ERROR_MAX_RELATIVE),
        ("IBL_ERROR_REFERENCE_FLOOR", IBL_ERROR_REFERENCE_FLOOR),
    ]);
    stability_colours + &thresholds + &legend
}

use crate::material_models::wgsl::wgsl_float;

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
    /// The reference path of environment light (compute; scenes with an
    /// environment only).
    IblReference,
    /// The ubershader plus the environment's mean (entry `fs_environment`).
    UbershaderEnvironment,
    /// The prefiltered path's radiance chain, one draw per level (entry
    /// `fs_prefilter`; once per environment).
    IblPrefilter,
    /// The ubershader plus the prefiltered path (entry `fs_prefiltered`).
    UbershaderPrefiltered,
    /// The `ibl-error` view's ubershader: prefiltered minus reference
    /// (entry `fs_ibl_error`).
    UbershaderIblError,
    /// The ubershader plus the filtered path (entry `fs_filtered`).
    UbershaderFiltered,
    /// The floor microbenchmark's write and read passes (entries
    /// `fs_floor_write`, `fs_floor_read`; `bench --floor` only).
    Floor,
    /// The GL fence before a compute pass that reads render targets
    /// (entry `cs_fence`; GL only).
    ComputeFence,
}

impl Program {
    pub const ALL: [Program; 16] = [
        Program::Geometry,
        Program::Ubershader,
        Program::View,
        Program::Wireframe,
        Program::BrdfEval,
        Program::Forward,
        Program::DepthCopy,
        Program::LightCulling,
        Program::IblReference,
        Program::UbershaderEnvironment,
        Program::IblPrefilter,
        Program::UbershaderPrefiltered,
        Program::UbershaderIblError,
        Program::UbershaderFiltered,
        Program::Floor,
        Program::ComputeFence,
    ];

    /// The module whose imports make up this program (after the prelude).
    pub fn entry_module(self) -> &'static str {
        if let Some(variant) = environment_variant(self) {
            return variant.module;
        }
        match self {
            Program::Geometry => "geometry",
            Program::Ubershader => "ubershader",
            Program::View => "view",
            Program::Wireframe => "wireframe",
            Program::BrdfEval => "brdf_eval",
            Program::DepthCopy => "depth_copy",
            Program::LightCulling => "light_culling",
            Program::IblReference => "ibl_reference",
            Program::IblPrefilter => "ibl_prefilter",
            Program::UbershaderIblError => "ubershader_ibl_error",
            // The environment variants (above).
            Program::UbershaderEnvironment
            | Program::UbershaderPrefiltered
            | Program::UbershaderFiltered => "ubershader",
            Program::Forward => "forward",
            Program::Floor => "floor",
            Program::ComputeFence => "compute_fence",
        }
    }

    /// Full WGSL source of this program for a g-buffer layout.
    pub fn source(self, layout: &GbufferLayout) -> String {
        let mut out = prelude_for(layout.models);
        out += &layout.wgsl_constants();
        out += &modules_source(&[self.entry_module()]);
        out
    }
}

/// Every WGSL module of `shaders/`, by import name (the file name without
/// `.wgsl`).
pub const MODULES: [(&str, &str); 31] = [
    ("gbuffer", GBUFFER_WGSL),
    ("brdf", BRDF_WGSL),
    ("lighting", LIGHTING_WGSL),
    ("shading", SHADING_WGSL),
    ("transforms", TRANSFORMS_WGSL),
    ("fullscreen", FULLSCREEN_WGSL),
    ("surface", SURFACE_WGSL),
    ("geometry", GEOMETRY_WGSL),
    ("forward", FORWARD_WGSL),
    ("ubershader", UBERSHADER_WGSL),
    ("color", COLOR_WGSL),
    ("depth", DEPTH_WGSL),
    ("light_culling", LIGHT_CULLING_WGSL),
    ("gbuffer_read", GBUFFER_READ_WGSL),
    ("view", VIEW_WGSL),
    ("wireframe", WIREFRAME_WGSL),
    ("brdf_eval", BRDF_EVAL_WGSL),
    ("depth_copy", DEPTH_COPY_WGSL),
    ("tonemap", TONEMAP_WGSL),
    ("surface_brdf", SURFACE_BRDF_WGSL),
    ("environment", ENVIRONMENT_WGSL),
    ("brdf_sampling", BRDF_SAMPLING_WGSL),
    ("ibl_reference", IBL_REFERENCE_WGSL),
    ("environment_accumulation", ENVIRONMENT_ACCUMULATION_WGSL),
    ("equirect", EQUIRECT_WGSL),
    ("ibl_prefilter", IBL_PREFILTER_WGSL),
    ("ibl_prefiltered", IBL_PREFILTERED_WGSL),
    ("ubershader_ibl_error", UBERSHADER_IBL_ERROR_WGSL),
    ("ibl_filtered", IBL_FILTERED_WGSL),
    ("floor", FLOOR_WGSL),
    ("compute_fence", COMPUTE_FENCE_WGSL),
];

/// Every module the material-model table generates, by import name: each
/// holds per-model functions (one case per model of the table).
pub const MODEL_TABLE_MODULES: [&str; 4] = [
    crate::material_models::wgsl::BRDF_PARAMS_MODULE,
    crate::material_models::wgsl::MATERIAL2_MODULE,
    crate::material_models::BRDF_LOBES_MODULE,
    crate::environment::albedo_table::IBL_ALBEDO_MODULE,
];

/// The source of [`MODEL_TABLE_MODULES`]' module `name` generated from the
/// table `models` ([`MODELS`] in every program; a longer table in the test
/// that adds a throwaway model).
pub fn model_table_module(name: &str, models: &[MaterialModelSpec]) -> Option<String> {
    use crate::material_models::wgsl;
    match name {
        wgsl::BRDF_PARAMS_MODULE => Some(wgsl::brdf_params_module(models)),
        wgsl::MATERIAL2_MODULE => Some(wgsl::material2_module(models)),
        crate::material_models::BRDF_LOBES_MODULE => {
            Some(crate::material_models::brdf_lobes_module(models))
        }
        crate::environment::albedo_table::IBL_ALBEDO_MODULE => {
            Some(crate::environment::albedo_table::wgsl_module(models))
        }
        _ => None,
    }
}

/// The source of module `name`: a file of `shaders/`, or one generated
/// (from the material-model table, or the GGX energy table).
fn module_text(name: &str) -> Option<String> {
    if name == crate::brdf_multiscatter::GGX_ENERGY_MODULE {
        return Some(crate::brdf_multiscatter::wgsl_module());
    }
    if let Some(text) = environment_variants::environment_variant_module(name) {
        return Some(text);
    }
    model_table_module(name, &MODELS).or_else(|| {
        MODULES
            .iter()
            .find(|(module, _)| *module == name)
            .map(|(_, text)| (*text).to_owned())
    })
}

/// The imports a module states: every line `// import: a, b` (names
/// separated by commas or spaces). This is the whole convention: a module
/// names what it uses, [`modules_source`] includes each once.
pub fn imports_of(text: &str) -> Vec<&str> {
    text.lines()
        .filter_map(|line| line.trim().strip_prefix("// import:"))
        .flat_map(|names| names.split([',', ' ']))
        .filter(|name| !name.is_empty())
        .collect()
}

/// The modules `roots` import, transitively, each once, every module after
/// the modules it imports (WGSL does not need that order; it keeps the
/// program readable), then the roots. An unknown import is left out here and
/// fails `every_program_variant_validates` as an undefined name; the test
/// `every_import_names_a_module` names it.
pub fn modules_source(roots: &[&str]) -> String {
    fn visit(name: &str, seen: &mut Vec<String>, out: &mut String) {
        if seen.iter().any(|s| s == name) {
            return;
        }
        seen.push(name.to_owned());
        let Some(text) = module_text(name) else {
            return;
        };
        for import in imports_of(&text) {
            visit(import, seen, out);
        }
        *out += &text;
        out.push('\n');
    }
    let mut seen = Vec::new();
    let mut out = String::new();
    for root in roots {
        visit(root, &mut seen, &mut out);
    }
    out
}

/// The prelude for `models` and the modules `roots` import (no g-buffer
/// layout constants): for programs outside the renderer's passes, such as
/// the BRDF evaluator and tests.
pub fn compose(models: ModelSet, roots: &[&str]) -> String {
    prelude_for(models) + &modules_source(roots)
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
#[path = "tests/shaders.rs"]
mod tests;
