// import: material2
// gbuffer.wgsl — every pack/unpack pair of the g-buffer, in one place.
//
// Slot numbers, the storage types (`GbufferTexel`, `GbufferPositionTexel`),
// `gbuffer_store` / `gbuffer_fetch` and their position-slot twins come from
// the generated prelude (renderer/src/gbuffer.rs).
//
// Channel layout (classic, DESIGN.md §3.2):
//   1 diffuse    rgb = diffuse colour after textures   a = encoded normal .x
//   2 position   rgb = eye-space position              a = encoded normal .y
//   3 material1  r = s · (material id + MATERIAL_ID_TANGENT_FLAGGED if the
//                tangent frame is a fallback), s the bitangent sign (both
//                for the tangent models, model_needs_tangent; other models
//                store the plain id)
//                gba = specular colour after textures
//   4 material2  model-specific, after textures: generated from the
//                material-model table (module `material2`,
//                renderer/src/material_models.rs `MaterialModelSpec::material2`;
//                docs/materials.md lists each model's channels)
//   5 silhouette unused: cleared to black
//   6 final      rgb = linear radiance (ubershader output)
//
// Compact layout (GBUFFER_POSITION_FROM_DEPTH): slots 1, 3, 4, 6 as above in
// f16 except that diffuse.a is unused (0); slot 2 holds the encoded normal
// as two 16-bit unorms (pack2x16unorm); position is rebuilt from the
// reversed-Z depth buffer (gbuffer_read.wgsl, `reconstruct_position`).

// Returns ±1, never 0, so an encoding never collapses a zero component.
fn sign_not_zero(v: vec2<f32>) -> vec2<f32> {
    return select(vec2<f32>(-1.0), vec2<f32>(1.0), v >= vec2<f32>(0.0));
}

// Octahedral encoding: Cigolle, Donow, Evangelakos, Mara, McGuire, Meyer,
// "A Survey of Efficient Representations for Independent Unit Vectors",
// JCGT 3(2), 2014. Output in [-1, 1]².
fn octahedral_encode(n: vec3<f32>) -> vec2<f32> {
    let p = n.xy / max(abs(n.x) + abs(n.y) + abs(n.z), OCTAHEDRAL_MIN_L1_NORM);
    if n.z < 0.0 {
        return (vec2<f32>(1.0) - abs(p.yx)) * sign_not_zero(p);
    }
    return p;
}

fn octahedral_decode(e: vec2<f32>) -> vec3<f32> {
    var v = vec3<f32>(e.x, e.y, 1.0 - abs(e.x) - abs(e.y));
    if v.z < 0.0 {
        let folded = (vec2<f32>(1.0) - abs(v.yx)) * sign_not_zero(v.xy);
        v = vec3<f32>(folded.x, folded.y, v.z);
    }
    return normalize(v);
}

// Lambert azimuthal equal-area projection ("spheremap"), in [-1, 1]².
fn spheremap_encode(n: vec3<f32>) -> vec2<f32> {
    let f = sqrt(max(8.0 * n.z + 8.0, SPHEREMAP_MIN_DENOMINATOR));
    return n.xy / f * 2.0;
}

fn spheremap_decode(e: vec2<f32>) -> vec3<f32> {
    let fenc = e * 2.0;
    let f = dot(fenc, fenc);
    let g = sqrt(max(1.0 - f / 4.0, 0.0));
    return normalize(vec3<f32>(fenc * g, 1.0 - f / 2.0));
}

// Stores x, y and rebuilds z ≥ 0. Wrong for back-facing eye-space normals
// (kept on purpose, to show that failure).
fn reconstruct_z_encode(n: vec3<f32>) -> vec2<f32> {
    return n.xy;
}

fn reconstruct_z_decode(e: vec2<f32>) -> vec3<f32> {
    return normalize(vec3<f32>(e, sqrt(max(1.0 - dot(e, e), 0.0))));
}

fn encode_unit_vector(n: vec3<f32>) -> vec2<f32> {
    switch NORMAL_ENCODING {
        case NORMAL_ENCODING_SPHEREMAP: { return spheremap_encode(n); }
        case NORMAL_ENCODING_RECONSTRUCT_Z: { return reconstruct_z_encode(n); }
        default: { return octahedral_encode(n); }
    }
}

// What storing an encoded vector's two components does to them (the
// stability view re-quantizes a re-encoded normal the same way).
fn normal_storage_roundtrip(e: vec2<f32>) -> vec2<f32> {
    switch GBUFFER_NORMAL_STORAGE {
        case NORMAL_STORAGE_F16: { return unpack2x16float(pack2x16float(e)); }
        case NORMAL_STORAGE_UNORM16: { return unpack2x16unorm(pack2x16unorm(e * 0.5 + 0.5)) * 2.0 - 1.0; }
        default: { return e; }
    }
}

fn decode_unit_vector(e: vec2<f32>) -> vec3<f32> {
    switch NORMAL_ENCODING {
        case NORMAL_ENCODING_SPHEREMAP: { return spheremap_decode(e); }
        case NORMAL_ENCODING_RECONSTRUCT_Z: { return reconstruct_z_decode(e); }
        default: { return octahedral_decode(e); }
    }
}

// One g-buffer pixel, unpacked.
struct GbufferSurface {
    // Signed: |id| is the model, the sign is the bitangent sign s (tangent models).
    material_id: i32,
    // The tangent frame is a fallback (tangent models only).
    tangent_flagged: bool,
    diffuse: vec3<f32>,
    position: vec3<f32>,
    normal: vec3<f32>,
    specular: vec3<f32>,
    // Raw material 2 (see the layout above).
    data: vec4<f32>,
}

// The geometry pass's colour outputs.
struct GbufferOutput {
    @location(GBUFFER_LOCATION_DIFFUSE) diffuse: GbufferTexel,
    @location(GBUFFER_LOCATION_POSITION) position: GbufferPositionTexel,
    @location(GBUFFER_LOCATION_MATERIAL1) material1: GbufferTexel,
    @location(GBUFFER_LOCATION_MATERIAL2) material2: GbufferTexel,
}

// Material 1's red channel: the id with the tangent flag and bitangent sign.
fn material1_id_pack(s: GbufferSurface) -> f32 {
    let model = abs(s.material_id);
    let flagged = select(0, MATERIAL_ID_TANGENT_FLAGGED, s.tangent_flagged && model_needs_tangent(model));
    let sign_s = select(1, -1, s.material_id < 0);
    return f32(sign_s * (model + flagged));
}

fn gbuffer_pack(s: GbufferSurface) -> GbufferOutput {
    let n = encode_unit_vector(s.normal);
    var out: GbufferOutput;
    if GBUFFER_POSITION_FROM_DEPTH {
        out.diffuse = gbuffer_store(vec4<f32>(s.diffuse, 0.0));
        out.position = gbuffer_store_position(vec4<f32>(n, 0.0, 0.0));
    } else {
        out.diffuse = gbuffer_store(vec4<f32>(s.diffuse, n.x));
        out.position = gbuffer_store_position(vec4<f32>(s.position, n.y));
    }
    out.material1 = gbuffer_store(vec4<f32>(material1_id_pack(s), s.specular));
    out.material2 = gbuffer_store(s.data);
    return out;
}

// The inverse of gbuffer_pack. `position_slot` is gbuffer_fetch_position of
// slot 2; `depth_position` is the position rebuilt from depth (used only by
// the compact layout).
fn gbuffer_unpack(diffuse: vec4<f32>, position_slot: vec4<f32>, material1: vec4<f32>, material2: vec4<f32>,
                  depth_position: vec3<f32>) -> GbufferSurface {
    var s: GbufferSurface;
    let raw_id = i32(round(material1.r));
    let flagged = abs(raw_id) >= MATERIAL_ID_TANGENT_FLAGGED;
    let sign_s = select(1, -1, raw_id < 0);
    s.material_id = sign_s * (abs(raw_id) - select(0, MATERIAL_ID_TANGENT_FLAGGED, flagged));
    s.tangent_flagged = flagged;
    s.diffuse = diffuse.rgb;
    if GBUFFER_POSITION_FROM_DEPTH {
        s.position = depth_position;
        s.normal = decode_unit_vector(position_slot.xy);
    } else {
        s.position = position_slot.rgb;
        s.normal = decode_unit_vector(vec2<f32>(diffuse.a, position_slot.a));
    }
    s.specular = material1.gba;
    s.data = material2;
    return s;
}

// Whether the pixel stores a tangent (the tangent models: model_needs_tangent).
fn surface_has_tangent(s: GbufferSurface) -> bool {
    return model_needs_tangent(abs(s.material_id));
}

fn surface_tangent(s: GbufferSurface) -> vec3<f32> {
    return decode_unit_vector(material2_encoded_tangent(abs(s.material_id), s.data));
}

// b = s · cross(n, t), with s the sign stored in the material id.
fn surface_bitangent(s: GbufferSurface) -> vec3<f32> {
    let sign_s = select(1.0, -1.0, s.material_id < 0);
    return sign_s * cross(s.normal, surface_tangent(s));
}
