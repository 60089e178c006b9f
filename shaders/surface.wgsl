// import: transforms
// surface.wgsl — the mesh-surface front end shared by the geometry pass
// (geometry.wgsl, which packs the result into the g-buffer) and the forward
// reference pass (forward.wgsl, which shades it directly): the material
// table's bindings, the vertex stage, and `resolve_surface`, which applies a
// material's textures to the interpolated surface. Both passes therefore draw
// the same triangles with the same transforms and see the same surface.
//
// Texture semantics (DESIGN.md §3.3): diffuse and specular textures multiply
// their uniform (sRGB views, so the sample is linear); a scalar texture's red
// channel times the slot's scale replaces the uniform.
//
// Needs the generated prelude and transforms.wgsl (frame, object) before it.

// The bound material's texture set: its `texture_flags` (TEXTURE_FLAG_*
// bits), fixed per pipeline (renderer/src/passes/surface_pipelines.rs: one
// pipeline per set, so the compiler drops the samples of unset slots;
// llvmpipe would otherwise run every slot's sample whatever the flags).
override MATERIAL_TEXTURE_FLAGS: u32;

struct MaterialUniform {
    // rgb: diffuse reflectance (the colour, for Unshaded).
    diffuse: vec4<f32>,
    // rgb: specular reflectance.
    specular: vec4<f32>,
    // x, y: scalar 0 and 1 uniforms (model-specific); z, w: their texture scales.
    scalars: vec4<f32>,
    model_id: i32,
    variant: u32,
    // The same as MATERIAL_TEXTURE_FLAGS (which the shader reads).
    texture_flags: u32,
    _pad: u32,
}

// Storage, not uniform: see ubershader.wgsl (the lavapipe leak).
@group(GEOMETRY_GROUP_MATERIAL) @binding(MATERIAL_BINDING_UNIFORM) var<storage, read> material: MaterialUniform;
@group(GEOMETRY_GROUP_MATERIAL) @binding(MATERIAL_BINDING_DIFFUSE) var diffuse_texture: texture_2d<f32>;
@group(GEOMETRY_GROUP_MATERIAL) @binding(MATERIAL_BINDING_SPECULAR) var specular_texture: texture_2d<f32>;
@group(GEOMETRY_GROUP_MATERIAL) @binding(MATERIAL_BINDING_SCALAR0) var scalar0_texture: texture_2d<f32>;
@group(GEOMETRY_GROUP_MATERIAL) @binding(MATERIAL_BINDING_SCALAR1) var scalar1_texture: texture_2d<f32>;
@group(GEOMETRY_GROUP_MATERIAL) @binding(MATERIAL_BINDING_SAMPLER) var material_sampler: sampler;

// `VertexInput` and `vertex_tangent(in)` come from the layout's prelude
// (renderer/src/gbuffer.rs): the tangent stream exists only where a model
// needs it (anisotropic Ward); elsewhere vertex_tangent is 0. Its xyz is
// the tangent, w the handedness ±1, or ±TANGENT_FLAGGED_W where the
// vertex's tangent frame is a fallback (renderer/src/gpu_scene.rs).

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) eye_position: vec3<f32>,
    @location(1) eye_normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) eye_tangent: vec3<f32>,
    @location(4) eye_bitangent: vec3<f32>,
    // 1 at a flagged vertex, 0 elsewhere: > 0 inside any triangle with one.
    @location(5) tangent_flag: f32,
    // The object's winding (EyeTransform::winding), the same at every vertex.
    @location(6) @interpolate(flat) winding: f32,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    let object = eye_transform(in.object + in.instance);
    let eye = object.position * vec4<f32>(in.position, 1.0);
    var out: VertexOutput;
    out.clip_position = frame.projection * eye;
    out.eye_position = eye.xyz;
    out.eye_normal = object.normal * in.normal;
    out.uv = in.uv;
    // Tangent and bitangent are surface directions: they transform with model_view.
    let tangent = vertex_tangent(in);
    out.eye_tangent = object.direction * tangent.xyz;
    let handedness = select(-1.0, 1.0, tangent.w >= 0.0);
    out.eye_bitangent = object.direction * (handedness * cross(in.normal, tangent.xyz));
    out.tangent_flag = select(0.0, 1.0, abs(tangent.w) >= TANGENT_FLAGGED_W);
    out.winding = object.winding;
    return out;
}

// A unit vector perpendicular to n (Duff et al. 2017), for degenerate tangents.
fn any_perpendicular(n: vec3<f32>) -> vec3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    return vec3<f32>(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
}

fn has_texture(flag: u32) -> bool {
    return (MATERIAL_TEXTURE_FLAGS & flag) != 0u;
}

// The surface at one fragment after the material's textures, in eye space.
struct ResolvedSurface {
    position: vec3<f32>,
    // Unit shading normal, flipped towards the viewer on back faces.
    normal: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    // MATERIAL_* id of the model (positive).
    model_id: i32,
    // Model-specific scalars (see MaterialUniform::scalars), after textures.
    scalar0: f32,
    scalar1: f32,
    // Unit tangent, Gram-Schmidt orthogonalized against `normal`.
    tangent: vec3<f32>,
    // ±1: sign(dot(cross(n, t), b)) of the interpolated bitangent.
    bitangent_sign: f32,
    // The tangent frame is a fallback: a flagged vertex, or an interpolated
    // tangent parallel to the normal (replaced by any_perpendicular).
    tangent_flagged: bool,
    variant_bit: bool,
}

// Applies the bound material to the interpolated vertex outputs. Must be
// called from uniform control flow (it samples with implicit derivatives).
fn resolve_surface(in: VertexOutput, front_facing: bool) -> ResolvedSurface {
    // Only the set's slots are sampled (an unset slot holds a 1×1 white
    // texture, never read); the condition is a pipeline constant, so the
    // samples stay in uniform control flow.
    var diffuse_sample = vec3<f32>(1.0);
    var specular_sample = vec3<f32>(1.0);
    var scalar0_sample = 0.0;
    var scalar1_sample = 0.0;
    if has_texture(TEXTURE_FLAG_DIFFUSE) {
        diffuse_sample = textureSample(diffuse_texture, material_sampler, in.uv).rgb;
    }
    if has_texture(TEXTURE_FLAG_SPECULAR) {
        specular_sample = textureSample(specular_texture, material_sampler, in.uv).rgb;
    }
    if has_texture(TEXTURE_FLAG_SCALAR0) {
        scalar0_sample = textureSample(scalar0_texture, material_sampler, in.uv).r;
    }
    if has_texture(TEXTURE_FLAG_SCALAR1) {
        scalar1_sample = textureSample(scalar1_texture, material_sampler, in.uv).r;
    }

    // Two-sided: a back face is shaded with the flipped normal. A mirroring
    // transform makes outside faces clockwise, so it swaps the test.
    let normal_length = length(in.eye_normal);
    var n = select(vec3<f32>(0.0, 0.0, 1.0), in.eye_normal / normal_length, normal_length > 1e-20);
    if front_facing != (in.winding > 0.0) {
        n = -n;
    }

    var s: ResolvedSurface;
    s.position = in.eye_position;
    s.normal = n;
    s.diffuse = material.diffuse.rgb * select(vec3<f32>(1.0), diffuse_sample, has_texture(TEXTURE_FLAG_DIFFUSE));
    s.specular = material.specular.rgb * select(vec3<f32>(1.0), specular_sample, has_texture(TEXTURE_FLAG_SPECULAR));
    s.model_id = material.model_id;
    s.scalar0 = select(material.scalars.x, scalar0_sample * material.scalars.z, has_texture(TEXTURE_FLAG_SCALAR0));
    s.scalar1 = select(material.scalars.y, scalar1_sample * material.scalars.w, has_texture(TEXTURE_FLAG_SCALAR1));

    // Gram-Schmidt the interpolated tangent against the shading normal.
    let t_raw = in.eye_tangent - n * dot(n, in.eye_tangent);
    let t_length = length(t_raw);
    let degenerate_tangent = !(t_length > 1e-12);
    s.tangent = select(t_raw / t_length, any_perpendicular(n), degenerate_tangent);
    s.bitangent_sign = select(-1.0, 1.0, dot(cross(n, s.tangent), in.eye_bitangent) >= 0.0);
    s.tangent_flagged = in.tangent_flag > 0.0 || degenerate_tangent;
    s.variant_bit = material.variant == MODEL_VARIANT_ON;
    return s;
}
