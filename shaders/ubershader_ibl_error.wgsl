// import: ubershader, environment_accumulation, ibl_prefiltered
// ubershader_ibl_error.wgsl — the ubershader of the ibl-error view (entry
// point fs_ibl_error; layout EnvironmentLighting::Compare): at each surface
// pixel the environment light of the prefiltered path and the reference
// path's running mean, written as (luminance of |prefiltered − reference|,
// luminance of the reference, luminance of the prefiltered, 1) for the view
// pass to map to a heat ramp (view.wgsl, VIEW_IBL_ERROR). No point light or
// ambient enters either term. Both terms are in the map's normalized units
// (environment_denormalize): the view shows their ratio, which the scale
// does not change (but for its floor on dark references). Background and unshaded pixels write 0.

@fragment
fn fs_ibl_error(@builtin(position) frag_coord: vec4<f32>) -> @location(0) GbufferTexel {
    let pixel = vec2<i32>(frag_coord.xy);
    let s = gbuffer_load(pixel);
    if s.material_id == MATERIAL_BACKGROUND || abs(s.material_id) == MATERIAL_UNSHADED {
        return gbuffer_store(vec4<f32>(0.0, 0.0, 0.0, 1.0));
    }
    let reference = environment_mean(pixel);
    let fast = ibl_prefiltered_at(s);
    let weights = vec3<f32>(0.2126, 0.7152, 0.0722);
    return gbuffer_store(vec4<f32>(dot(abs(fast - reference), weights), dot(reference, weights), dot(fast, weights), 1.0));
}
