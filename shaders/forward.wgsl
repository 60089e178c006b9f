// import: surface, shading
// forward.wgsl — the forward f32 reference pass: shades each fragment of
// the resolved surface (surface.wgsl) directly, with no g-buffer encode or
// decode, and writes linear radiance as f32 bits (Rgba32Uint: wgpu's GL
// backend cannot render to Rgba32Float). The shading is the ubershader's
// (ubershader.wgsl `shade_surface`): the same brdf.wgsl and lighting.wgsl,
// the same light storage buffer and shading constants,
//   L = ambient · kd + Σ f(l, v) · E · max(n·l, 0),
// with t and b given to the tangent models only, as the g-buffer stores them.
// Alpha is 1 on covered pixels; the pass clears it to 0 elsewhere.
// A second target (FORWARD_LOCATION_NORMAL) gets the resolved eye-space
// normal as f32 bits, alpha 1: the quantization-error view's reference.

@group(FORWARD_GROUP_SHADING) @binding(SHADING_BINDING_LIGHTS) var<storage, read> lights: array<PointLight>;
// Storage, not uniform: see ubershader.wgsl (the lavapipe leak).
@group(FORWARD_GROUP_SHADING) @binding(SHADING_BINDING_UNIFORM) var<storage, read> shading: ShadingUniform;

// The reference loops over every light, culled or not (shading.wgsl).
fn light_loop_count() -> u32 {
    return shading.light_count;
}

fn light_loop_index(k: u32) -> u32 {
    return k;
}

fn forward_shade(s: ResolvedSurface) -> vec3<f32> {
    if s.model_id == MATERIAL_UNSHADED {
        return s.diffuse;
    }
    var t = vec3<f32>(0.0);
    var b = vec3<f32>(0.0);
    if model_needs_tangent(s.model_id) {
        t = s.tangent;
        b = s.bitangent_sign * cross(s.normal, t);
    }
    let p = brdf_params_at(s.model_id, s.diffuse, s.specular, vec2<f32>(s.scalar0, s.scalar1), s.variant_bit);
    return shade_lit(p, s.diffuse, s.position, s.normal, t, b);
}

struct ForwardOutput {
    @location(0) radiance: vec4<u32>,
    @location(FORWARD_LOCATION_NORMAL) normal: vec4<u32>,
}

@fragment
fn fs_forward(in: VertexOutput, @builtin(front_facing) front_facing: bool) -> ForwardOutput {
    let s = resolve_surface(in, front_facing);
    var out: ForwardOutput;
    out.radiance = bitcast<vec4<u32>>(vec4<f32>(forward_shade(s), 1.0));
    out.normal = bitcast<vec4<u32>>(vec4<f32>(s.normal, 1.0));
    return out;
}
