// gbuffer_read.wgsl — how the fullscreen passes (ubershader, view) read one
// g-buffer pixel: the bindings of slots 1–4, the depth buffer and the
// reconstruction constants, and `gbuffer_load`, which fetches and unpacks a
// pixel (gbuffer.wgsl). The compact layout rebuilds position from the
// reversed-Z depth here; the classic layouts bind depth but do not read it.
//
// Mirrored on the CPU by renderer/src/reference/deferred.rs
// (`reconstruct_position`).

// Eye-space position from depth (ReconstructUniform in renderer/src/uniforms.rs).
struct ReconstructUniform {
    // Projection entries (P[0][0], P[1][1], P[2][2], P[3][2]), column-major:
    // depth d = (P22·z + P32) / −z, so z = −P32 / (d + P22).
    unproject: vec4<f32>,
    // xy: viewport size in pixels.
    viewport: vec4<f32>,
}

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
    let ndc = vec2<f32>(
        (f32(pixel.x) + 0.5) / reconstruct.viewport.x * 2.0 - 1.0,
        1.0 - (f32(pixel.y) + 0.5) / reconstruct.viewport.y * 2.0,
    );
    let z = -reconstruct.unproject.w / (d + reconstruct.unproject.z);
    return vec3<f32>(ndc.x * -z / reconstruct.unproject.x, ndc.y * -z / reconstruct.unproject.y, z);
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
        gbuffer_fetch(textureLoad(gbuffer_material2, pixel, 0)),
        depth_position,
    );
}
