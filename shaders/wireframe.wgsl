// import: color, transforms
// wireframe.wgsl — the wireframe overlay: every triangle edge as a line
// list (no POLYGON_MODE_LINE, so it works on every backend), depth-tested
// against the geometry pass's depth and pulled slightly towards the eye so
// visible edges win over their own faces.

@vertex
fn vs_main(
    @location(VERTEX_LOCATION_POSITION) position: vec3<f32>,
    @location(VERTEX_LOCATION_OBJECT) object: u32,
    @location(VERTEX_LOCATION_INSTANCE) instance: u32,
) -> @builtin(position) vec4<f32> {
    var clip = frame.projection * eye_transform(object + instance).position * vec4<f32>(position, 1.0);
    // Reversed-Z: nearer is larger.
    clip.z = clip.z + WIREFRAME_DEPTH_PULL * clip.w;
    return clip;
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(linear_to_srgb(WIREFRAME_COLOUR), 1.0);
}
