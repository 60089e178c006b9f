// import: ubershader
// ubershader_environment.wgsl — the ubershader of a scene with an
// environment (entry point fs_environment): the point lights and ambient as
// in ubershader.wgsl, plus the mean of the reference path's accumulated
// samples (ibl_reference.wgsl) at the pixel, Σ / N with the pixel's own
// count N (refinement slices and adaptive stopping give pixels different N);
// background pixels show the environment where shading.environment_background
// is 1. The mean is in the map's normalized units (environment_denormalize).
// A scene without an environment never compiles this module.

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ACCUMULATION) var<storage, read> environment_accumulation: array<vec4<f32>>;

fn environment_mean(pixel: vec2<i32>) -> vec3<f32> {
    let width = u32(reconstruct.viewport.x);
    let index = 2u * (u32(pixel.y) * width + u32(pixel.x));
    let sums = environment_accumulation[index];
    return sums.rgb / max(sums.w, 1.0);
}

@fragment
fn fs_environment(@builtin(position) frag_coord: vec4<f32>) -> @location(0) GbufferTexel {
    let pixel = vec2<i32>(frag_coord.xy);
    let s = gbuffer_load(pixel);
    select_pixel_lights(pixel);
    if s.material_id == MATERIAL_BACKGROUND {
        return environment_background_texel(environment_mean(pixel));
    }
    return environment_surface_texel(s, environment_mean(pixel));
}
