// import: fullscreen
// depth_copy.wgsl — copies the depth buffer into an R32Uint texture (the
// f32 bits), so it can be read back on adapters that cannot copy depth
// textures to buffers (wgpu's GL backend). Used by read-backs, not frames.

// An unfilterable float binding: GLSL cannot textureLoad a texture_depth_2d.
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_DEPTH) var depth_source: texture_2d<f32>;

@fragment
fn fs_main(@builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<u32> {
    let d = textureLoad(depth_source, vec2<i32>(frag_coord.xy), 0).r;
    return vec4<u32>(bitcast<u32>(d), 0u, 0u, 0u);
}
