// import: lighting
// shading.wgsl — the light loop shared by the ubershader and the forward
// pass. It reads the program's `lights` (storage) and `shading` (uniform)
// bindings, which each of those programs declares in its own bind group, and
// the program's `light_loop_count()` / `light_loop_index(k)`: which lights
// this pixel loops over (every light, or its tile's list: ubershader.wgsl).

// L = ambient · kd + Σ f(l, v) · E · max(n·l, 0) over the pixel's lights:
// the light loop of the ubershader and of the forward pass.
fn shade_lit(p: BrdfParams, diffuse: vec3<f32>, position: vec3<f32>, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    let v = normalize(-position);
    var radiance = shading.ambient.rgb * diffuse;
    let count = light_loop_count();
    for (var k = 0u; k < count; k++) {
        radiance += light_contribution(p, lights[light_loop_index(k)], position, n, t, b, v);
    }
    return radiance;
}
