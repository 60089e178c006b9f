// import: gbuffer, depth
// gbuffer_read.wgsl — how the fullscreen passes (ubershader, view) read one
// g-buffer pixel: the bindings of slots 1–4, the depth buffer and the
// reconstruction constants, and `gbuffer_load`, which fetches and unpacks a
// pixel (gbuffer.wgsl). The compact layout rebuilds position from the
// reversed-Z depth here (depth.wgsl); the classic layouts bind depth but do
// not read it.
//
// Mirrored on the CPU by renderer/src/reference/deferred.rs
// (`reconstruct_position`).

@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_DIFFUSE) var gbuffer_diffuse: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_POSITION) var gbuffer_position: texture_2d<GbufferPositionScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_MATERIAL1) var gbuffer_material1: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_MATERIAL2) var gbuffer_material2: texture_2d<GbufferScalar>;
// Depth bound as an unfilterable float texture: GLSL has no textureLoad of
// depth textures (wgpu's GL backend refuses texture_depth_2d here).
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_DEPTH) var gbuffer_depth: texture_2d<f32>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_RECONSTRUCT) var<uniform> reconstruct: ReconstructUniform;

// The eye-space point seen at the centre of `pixel` at reversed-Z depth `d`.
fn reconstruct_position(pixel: vec2<i32>, d: f32) -> vec3<f32> {
    let ndc = ndc_from_pixel(reconstruct, vec2<f32>(pixel) + 0.5);
    return eye_from_ndc(reconstruct, ndc, eye_z_from_depth(reconstruct, d));
}

// Material 2, or zero where the layout has no material-2 texture (no
// model of the scene stores material data; the binding is a placeholder).
fn gbuffer_load_material2(pixel: vec2<i32>) -> vec4<f32> {
    if GBUFFER_HAS_MATERIAL2 {
        return gbuffer_fetch(textureLoad(gbuffer_material2, pixel, 0));
    }
    return vec4<f32>(0.0);
}

fn gbuffer_load(pixel: vec2<i32>) -> GbufferSurface {
    var depth_position = vec3<f32>(0.0);
    if GBUFFER_POSITION_FROM_DEPTH {
        depth_position = reconstruct_position(pixel, textureLoad(gbuffer_depth, pixel, 0).r);
    }
    return gbuffer_unpack(
        gbuffer_fetch(textureLoad(gbuffer_diffuse, pixel, 0)),
        gbuffer_fetch_position(textureLoad(gbuffer_position, pixel, 0)),
        gbuffer_fetch(textureLoad(gbuffer_material1, pixel, 0)),
        gbuffer_load_material2(pixel),
        depth_position,
    );
}
