// import: gbuffer, surface
// geometry.wgsl — the geometry pass: rasterizes every object and writes
// g-buffer textures 1–4 (diffuse, position, material 1, material 2) + depth.
// The vertex stage and the texture resolve live in surface.wgsl (shared with
// the forward reference pass); this file only packs the resolved surface.

@fragment
fn fs_main(in: VertexOutput, @builtin(front_facing) front_facing: bool) -> GbufferOutput {
    let r = resolve_surface(in, front_facing);
    var s: GbufferSurface;
    s.position = r.position;
    s.normal = r.normal;
    s.diffuse = r.diffuse;
    s.specular = r.specular;
    // The bitangent sign is folded into the id (tangent models only).
    let bitangent_sign = i32(r.bitangent_sign);
    s.material_id = select(r.model_id, r.model_id * bitangent_sign, model_needs_tangent(r.model_id));
    s.tangent_flagged = r.tangent_flagged;
    s.data = material2_pack(r.model_id, vec2<f32>(r.scalar0, r.scalar1), r.tangent, r.variant_bit);
    return gbuffer_pack(s);
}
