// transforms.wgsl — the per-frame and per-object transforms shared by the
// passes that rasterize meshes (geometry, forward, wireframe).
//
// Objects are drawn in batches (renderer/src/draw_batches.rs): a vertex's
// object is its `object` stream entry (merged meshes) plus its instance's
// entry (instanced meshes), an index into the object table.

struct FrameUniform {
    // Eye → clip.
    projection: mat4x4<f32>,
    // World → eye.
    view: mat4x4<f32>,
    // Inverse transpose of view's upper 3×3 (columns padded to vec4).
    view_normal: mat4x4<f32>,
    // x: sign of det(view).
    view_winding: vec4<f32>,
}

struct ObjectTransform {
    // Object → world.
    model: mat4x4<f32>,
}

@group(GEOMETRY_GROUP_FRAME) @binding(FRAME_BINDING_UNIFORM) var<uniform> frame: FrameUniform;
@group(GEOMETRY_GROUP_OBJECT) @binding(OBJECT_BINDING_TRANSFORMS) var<storage, read> objects: array<ObjectTransform>;

// An object's transforms, object → eye.
struct EyeTransform {
    position: mat4x4<f32>,
    // Surface directions (tangents) transform with the upper 3×3.
    direction: mat3x3<f32>,
    // Normals: the inverse transpose of `direction`, up to a positive scale.
    normal: mat3x3<f32>,
    // Sign of det(direction): −1 when the transform mirrors, which turns
    // outside faces clockwise on screen.
    winding: f32,
}

fn upper3(m: mat4x4<f32>) -> mat3x3<f32> {
    return mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
}

fn eye_transform(object: u32) -> EyeTransform {
    let model = objects[object].model;
    let m = upper3(model);
    // The cofactor matrix is det(m) · inverse-transpose(m); times sign(det)
    // it transforms normals as the inverse transpose does (they are
    // normalized after interpolation), and exists for every matrix.
    let cofactor = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    let det = dot(m[0], cofactor[0]);
    let model_winding = select(1.0, -1.0, det < 0.0);
    var t: EyeTransform;
    t.position = frame.view * model;
    t.direction = upper3(frame.view) * m;
    t.normal = upper3(frame.view_normal) * (cofactor * model_winding);
    t.winding = model_winding * frame.view_winding.x;
    return t;
}
