// shading.wgsl — the light loop shared by the ubershader and the forward
// pass. It reads the program's `lights` (storage) and `shading` (uniform)
// bindings, which each of those programs declares in its own bind group.

// The frame's shading constants (Rust: uniforms::ShadingUniform).
struct ShadingUniform {
    ambient: vec4<f32>,
    background: vec4<f32>,
    light_count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// L = ambient · kd + Σ f(l, v) · E · max(n·l, 0) over every light: the light
// loop of the ubershader and of the forward pass. `lights` and `shading` are
// the calling program's bindings.
fn shade_lit(p: BrdfParams, diffuse: vec3<f32>, position: vec3<f32>, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    let v = normalize(-position);
    var radiance = shading.ambient.rgb * diffuse;
    for (var i = 0u; i < shading.light_count; i++) {
        radiance += light_contribution(p, lights[i], position, n, t, b, v);
    }
    return radiance;
}
