//! Bind-group, binding and vertex-location numbers shared by Rust pipeline
//! layouts and WGSL (`@group(X)`, `@binding(X)`, `@location(X)`).

pub const GEOMETRY_GROUP_FRAME: u32 = 0;
pub const GEOMETRY_GROUP_OBJECT: u32 = 1;
pub const GEOMETRY_GROUP_MATERIAL: u32 = 2;
pub const FRAME_BINDING_UNIFORM: u32 = 0;
pub const OBJECT_BINDING_TRANSFORMS: u32 = 0;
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
pub const VERTEX_LOCATION_OBJECT: u32 = 4;
pub const VERTEX_LOCATION_INSTANCE: u32 = 5;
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
/// The environment's bindings in the fullscreen group: the reference
/// path's per-pixel sums (also read by the environment ubershader), its
/// constants, the map's texels and its sampling tables.
pub const IBL_BINDING_ACCUMULATION: u32 = 11;
pub const IBL_BINDING_ENVIRONMENT: u32 = 12;
pub const IBL_BINDING_TEXELS: u32 = 13;
pub const IBL_BINDING_CDF: u32 = 14;
/// The prefiltered path's bindings in the fullscreen group: the irradiance
/// map, the radiance chain and its sampler, the
/// directional-albedo tables.
pub const IBL_BINDING_IRRADIANCE: u32 = 15;
pub const IBL_BINDING_PREFILTERED: u32 = 16;
pub const IBL_BINDING_PREFILTERED_SAMPLER: u32 = 17;
pub const IBL_BINDING_ALBEDO_TABLE: u32 = 18;
/// The filtered path's bindings in the fullscreen group: the remainder's
/// radiance pyramid (the map without its sun) and the path's constants with
/// the sun's points.
pub const IBL_BINDING_FILTERED_SOURCE: u32 = 19;
pub const IBL_BINDING_FILTERED: u32 = 20;
/// The BRDF's tables (GGX's single-scattering albedo,
/// `brdf_multiscatter.rs`): one binding in group 0 of every program that
/// evaluates a BRDF (the fullscreen group of the ubershader and the
/// reference path, the frame group of the forward pass, the BRDF
/// evaluator's group), numbered past every other binding of those groups.
pub const BRDF_GROUP_TABLES: u32 = 0;
pub const BRDF_BINDING_GGX_ENERGY: u32 = 21;
/// The reference path's per-workgroup statistics (estimated error, lit and
/// still-sampling pixels), in its fullscreen group, read back for the
/// adaptive stop (`renderer/environment_refine.rs`).
pub const IBL_BINDING_STATISTICS: u32 = 22;
const _: () =
    assert!(BRDF_GROUP_TABLES == FULLSCREEN_GROUP && BRDF_GROUP_TABLES == GEOMETRY_GROUP_FRAME);
/// The GL compute fence's one bind group and its storage word
/// (`passes/compute_fence.rs`).
pub const FENCE_GROUP: u32 = 0;
pub const FENCE_BINDING_WORD: u32 = 0;
/// The forward pass's second colour target: the eye-space normal.
pub const FORWARD_LOCATION_NORMAL: u32 = 1;

/// `(WGSL name, value)` of every slot above.
pub const ALL: [(&str, u32); 48] = [
    ("GEOMETRY_GROUP_FRAME", GEOMETRY_GROUP_FRAME),
    ("GEOMETRY_GROUP_OBJECT", GEOMETRY_GROUP_OBJECT),
    ("GEOMETRY_GROUP_MATERIAL", GEOMETRY_GROUP_MATERIAL),
    ("FRAME_BINDING_UNIFORM", FRAME_BINDING_UNIFORM),
    ("OBJECT_BINDING_TRANSFORMS", OBJECT_BINDING_TRANSFORMS),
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
    ("VERTEX_LOCATION_OBJECT", VERTEX_LOCATION_OBJECT),
    ("VERTEX_LOCATION_INSTANCE", VERTEX_LOCATION_INSTANCE),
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
    ("IBL_BINDING_ACCUMULATION", IBL_BINDING_ACCUMULATION),
    ("IBL_BINDING_ENVIRONMENT", IBL_BINDING_ENVIRONMENT),
    ("IBL_BINDING_TEXELS", IBL_BINDING_TEXELS),
    ("IBL_BINDING_CDF", IBL_BINDING_CDF),
    ("IBL_BINDING_IRRADIANCE", IBL_BINDING_IRRADIANCE),
    ("IBL_BINDING_PREFILTERED", IBL_BINDING_PREFILTERED),
    (
        "IBL_BINDING_PREFILTERED_SAMPLER",
        IBL_BINDING_PREFILTERED_SAMPLER,
    ),
    ("IBL_BINDING_ALBEDO_TABLE", IBL_BINDING_ALBEDO_TABLE),
    ("IBL_BINDING_FILTERED_SOURCE", IBL_BINDING_FILTERED_SOURCE),
    ("IBL_BINDING_FILTERED", IBL_BINDING_FILTERED),
    ("BRDF_GROUP_TABLES", BRDF_GROUP_TABLES),
    ("BRDF_BINDING_GGX_ENERGY", BRDF_BINDING_GGX_ENERGY),
    ("IBL_BINDING_STATISTICS", IBL_BINDING_STATISTICS),
    ("FENCE_GROUP", FENCE_GROUP),
    ("FENCE_BINDING_WORD", FENCE_BINDING_WORD),
];
