//! The ubershader's environment variants whose fragment entries differ only
//! in where a pixel's environment light comes from
//! ([`ENVIRONMENT_VARIANTS`]): one generated entry module each, instead of
//! a copied `ubershader_*.wgsl` file per path. Each entry shades the point
//! lights and ambient as `fs_main` does (`shaders/ubershader.wgsl`) and adds
//! its path's light at a surface; a background pixel shows its path's
//! radiance along the view ray (`environment_background_texel`). The
//! ibl-error view computes something else (`ubershader_ibl_error.wgsl`).

use super::Program;

/// One variant: its program, entry point, the module that lights it and
/// the two WGSL expressions that differ (of `s: GbufferSurface` and
/// `pixel: vec2<i32>`, in the map's normalized units).
#[derive(Clone, Copy, Debug)]
pub struct EnvironmentVariant {
    pub program: Program,
    /// The generated module's import name (the program's entry module).
    pub module: &'static str,
    pub entry_point: &'static str,
    /// The module whose functions the expressions call.
    pub light_module: &'static str,
    /// The environment light at a surface.
    pub surface_light: &'static str,
    /// A background pixel's radiance along its view ray.
    pub background: &'static str,
    /// What lights it, for the generated module's comment.
    pub about: &'static str,
}

/// Every generated variant: the reference path's running mean, the
/// prefiltered path and the filtered path.
pub const ENVIRONMENT_VARIANTS: [EnvironmentVariant; 3] = [
    EnvironmentVariant {
        program: Program::UbershaderEnvironment,
        module: "ubershader_environment",
        entry_point: "fs_environment",
        light_module: "environment_accumulation",
        surface_light: "environment_mean(pixel)",
        background: "environment_mean(pixel)",
        about: "the mean of the reference path's accumulated samples at the pixel",
    },
    EnvironmentVariant {
        program: Program::UbershaderPrefiltered,
        module: "ubershader_prefiltered",
        entry_point: "fs_prefiltered",
        light_module: "ibl_prefiltered",
        surface_light: "ibl_prefiltered_at(s)",
        background: "ibl_background(pixel)",
        about: "the prefiltered path (layout EnvironmentLighting::Prefiltered)",
    },
    EnvironmentVariant {
        program: Program::UbershaderFiltered,
        module: "ubershader_filtered",
        entry_point: "fs_filtered",
        light_module: "ibl_filtered",
        surface_light: "ibl_filtered_at(s)",
        background: "ibl_background(pixel)",
        about: "the filtered path (layout EnvironmentLighting::Filtered)",
    },
];

/// The variant of `program`, if it is one.
pub fn environment_variant(program: Program) -> Option<&'static EnvironmentVariant> {
    ENVIRONMENT_VARIANTS.iter().find(|v| v.program == program)
}

/// The generated module `name`, if it is a variant's.
pub fn environment_variant_module(name: &str) -> Option<String> {
    let v = ENVIRONMENT_VARIANTS.iter().find(|v| v.module == name)?;
    Some(format!(
        "// import: ubershader, {light_module}
// {module} (generated: shaders/environment_variants.rs): the ubershader
// lit also by {about}.
@fragment
fn {entry}(@builtin(position) frag_coord: vec4<f32>) -> @location(0) GbufferTexel {{
    let pixel = vec2<i32>(frag_coord.xy);
    let s = gbuffer_load(pixel);
    select_pixel_lights(pixel);
    if s.material_id == MATERIAL_BACKGROUND {{
        return environment_background_texel({background});
    }}
    return environment_surface_texel(s, {surface});
}}
",
        light_module = v.light_module,
        module = v.module,
        about = v.about,
        entry = v.entry_point,
        background = v.background,
        surface = v.surface_light,
    ))
}
