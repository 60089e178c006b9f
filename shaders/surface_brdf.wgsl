// import: gbuffer, brdf
// surface_brdf.wgsl — the BRDF parameters stored at a g-buffer pixel, for
// the passes that shade a read-back surface (the ubershader, the reference
// path). brdf_params_at and material2_unpack are generated from the
// material-model table; the f64 mirror is reference/deferred.rs.

fn surface_brdf_params(s: GbufferSurface) -> BrdfParams {
    let model = abs(s.material_id);
    let m2 = material2_unpack(model, s.data);
    return brdf_params_at(model, s.diffuse, s.specular, m2.scalars, m2.variant_bit);
}

