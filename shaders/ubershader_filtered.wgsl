// import: ubershader, ibl_filtered
// ubershader_filtered.wgsl — the ubershader of a scene lit by the filtered
// path (entry point fs_filtered): the point lights and ambient as in
// ubershader.wgsl plus ibl_filtered_at; background pixels show the
// environment where shading.environment_background is 1. Compiled only for a
// layout with EnvironmentLighting::Filtered.

@fragment
fn fs_filtered(@builtin(position) frag_coord: vec4<f32>) -> @location(0) GbufferTexel {
    let pixel = vec2<i32>(frag_coord.xy);
    let s = gbuffer_load(pixel);
    select_pixel_lights(pixel);
    if s.material_id == MATERIAL_BACKGROUND {
        return environment_background_texel(ibl_background(pixel));
    }
    return environment_surface_texel(s, ibl_filtered_at(s));
}
