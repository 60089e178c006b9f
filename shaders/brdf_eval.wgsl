// import: brdf
// brdf_eval.wgsl — the GPU BRDF evaluator behind `ubershade brdf --backend gpu`
// (renderer/src/brdf_gpu.rs). Follows the prelude and brdf.wgsl.
//
// One invocation evaluates brdf_eval for one (l, v) pair in the shading frame
// n = +z, t = +x, b = +y. The host splits a batch into chunks of at most
// (max workgroups per dimension × workgroup size) pairs, so a 1-D dispatch
// always suffices; `count` is the number of pairs in the current chunk.

// Layout: params at offset 0 (80 bytes, see BrdfParams), count at 80; size 96.
struct EvalUniforms {
    params: BrdfParams,
    count: u32,
}

// Set by the host (brdf_gpu::WORKGROUP_SIZE) through the pipeline's override
// constants, so the number is written once, in Rust.
override BRDF_EVAL_WORKGROUP_SIZE: u32;

@group(0) @binding(0) var<uniform> uniforms: EvalUniforms;
// Two vec4 per pair: (l.xyz, 0) then (v.xyz, 0).
@group(0) @binding(1) var<storage, read> directions: array<vec4<f32>>;
// One vec4 per pair: (f.rgb, 0).
@group(0) @binding(2) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size(BRDF_EVAL_WORKGROUP_SIZE)
fn eval_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= uniforms.count {
        return;
    }
    let l = directions[2u * i].xyz;
    let v = directions[2u * i + 1u].xyz;
    let n = vec3<f32>(0.0, 0.0, 1.0);
    let t = vec3<f32>(1.0, 0.0, 0.0);
    let b = vec3<f32>(0.0, 1.0, 0.0);
    results[i] = vec4<f32>(brdf_eval(uniforms.params, n, t, b, l, v), 0.0);
}
