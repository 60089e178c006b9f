// import: gbuffer_read
// environment_accumulation.wgsl — the reference path's accumulated samples
// (ibl_reference.wgsl) as the ubershader reads them: environment_mean is the
// mean at a pixel, Σ / N with the pixel's own count N (refinement slices and
// adaptive stopping give pixels different N), in the map's normalized units
// (environment_denormalize). Used by the reference variant
// (environment_variants.rs) and the ibl-error view; a scene without an
// environment never compiles this module.

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ACCUMULATION) var<storage, read> environment_accumulation: array<vec4<f32>>;

fn environment_mean(pixel: vec2<i32>) -> vec3<f32> {
    let width = u32(reconstruct.viewport.x);
    let index = 2u * (u32(pixel.y) * width + u32(pixel.x));
    let sums = environment_accumulation[index];
    return sums.rgb / max(sums.w, 1.0);
}
