// transforms.wgsl — the per-frame and per-object transforms shared by the
// passes that rasterize meshes (geometry, wireframe).

struct FrameUniform {
    // Eye → clip.
    projection: mat4x4<f32>,
}

struct ObjectUniform {
    // Object → eye.
    model_view: mat4x4<f32>,
    // Inverse transpose of model_view's upper 3×3 (columns padded to vec4).
    normal_matrix: mat4x4<f32>,
    // x: sign of det(model_view): −1 when the transform mirrors, which
    // turns outside faces clockwise on screen.
    winding: vec4<f32>,
}

@group(GEOMETRY_GROUP_FRAME) @binding(FRAME_BINDING_UNIFORM) var<uniform> frame: FrameUniform;
@group(GEOMETRY_GROUP_OBJECT) @binding(OBJECT_BINDING_UNIFORM) var<uniform> object: ObjectUniform;
