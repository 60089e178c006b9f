// depth.wgsl — reversed-Z depth and eye space (no bindings): the
// constants that rebuild an eye-space point from a depth value, and the
// conversions the fullscreen passes (gbuffer_read.wgsl) and the tiled light
// culling (light_culling.wgsl) share. Mirrored on the CPU by
// renderer/src/reference/deferred.rs (`reconstruct_position`).

// Rust: uniforms::ReconstructUniform.
struct ReconstructUniform {
    // Projection entries (P[0][0], P[1][1], P[2][2], P[3][2]), column-major:
    // depth d = (P22·z + P32) / −z, so z = −P32 / (d + P22).
    unproject: vec4<f32>,
    // xy: viewport size in pixels.
    viewport: vec4<f32>,
}

// Eye-space z at reversed-Z depth `d`.
fn eye_z_from_depth(r: ReconstructUniform, d: f32) -> f32 {
    return -r.unproject.w / (d + r.unproject.z);
}

// NDC x, y of a point in framebuffer pixels (y down, pixel edges at
// integers, centres at +0.5).
fn ndc_from_pixel(r: ReconstructUniform, p: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(p.x / r.viewport.x * 2.0 - 1.0, 1.0 - p.y / r.viewport.y * 2.0);
}

// The eye-space point seen at NDC `ndc` at eye-space depth `z`.
fn eye_from_ndc(r: ReconstructUniform, ndc: vec2<f32>, z: f32) -> vec3<f32> {
    return vec3<f32>(ndc.x * -z / r.unproject.x, ndc.y * -z / r.unproject.y, z);
}
