// compute_fence.wgsl — the GL fence before a compute pass that reads the
// frame's render targets (passes/compute_fence.rs). Two dispatches of this
// entry write the same storage word, so wgpu orders them with a storage
// barrier; on GL that is a glMemoryBarrier, which makes the driver finish
// every render pass encoded before it.

@group(FENCE_GROUP) @binding(FENCE_BINDING_WORD) var<storage, read_write> fence_word: u32;

@compute @workgroup_size(1)
fn cs_fence() {
    fence_word = fence_word + 1u;
}
