// import: gbuffer_read, brdf, color, tonemap, fullscreen
// view.wgsl — the view pass: turns the final buffer or any g-buffer channel
// into the output texture. Radiance and colour views are sRGB-encoded
// (color.wgsl); data and vector views write their value as it is. Vector views map every unit vector v to a distinct colour
// 0.5 + 0.5·v; pixels without the vector get a neutral grey checker, which
// no unit vector can produce (it would need v ≈ 0).
//
// Stability view (VIEW_STABILITY): a per-pixel heat map of where the
// shading's guards engage, from the g-buffer alone. Each covered pixel shows
// the colour of the first category that applies (STABILITY_COLOUR_*, in the
// order of renderer/src/shaders.rs STABILITY_CATEGORIES), else a dim grey
// that brightens with n·v; the background is black. The rules:
//   NDOTV      n·v < BRDF_MIN_COSINE, v = normalize(−position): brdf.wgsl
//              clamps n·v there (includes back-facing interpolated normals).
//   ENCODING   the decoded normal, re-encoded (and rounded to f16 where the
//              g-buffer stores halves) and decoded again, moves by more than
//              STABILITY_ENCODING_ERROR_DEG; for reconstruct-z also a decoded
//              z ≤ STABILITY_RECONSTRUCT_Z_CLAMP (z rebuilt at its clamp: the
//              true normal's sign of z cannot be known from the g-buffer).
//   PARAMETER  a stored material-2 scalar outside its range (generated
//              model_scalars_in_range; Ward alphas are clamped when packed,
//              so only a NaN shows there).
//   ALBEDO     an analytic estimate of directional albedo > 1, by the
//              model's albedo rule (material-model table, `AlbedoRule`;
//              docs/accuracy-brdf.md): unbounded 1992 Ward where
//              n·v < STABILITY_WARD_GRAZING_COSINE; normalized Blinn-Phong
//              with e > 0 where n·v > STABILITY_BLINN_PHONG_NORMAL_COSINE;
//              Cook-Torrance where STABILITY_COOK_TORRANCE_ALBEDO_FACTOR ·
//              F(n·v) > 1.
//   TANGENT    a tangent-model pixel whose tangent frame is a fallback:
//              a vertex of its triangle was flagged by tangent generation
//              (degenerate UVs; renderer/src/tangents.rs), carried in the
//              material id (gbuffer.wgsl, MATERIAL_ID_TANGENT_FLAGGED).
// A legend of one box per category (same order) fills the top-left corner.
//
// Quantization-error view (VIEW_QUANTIZATION_ERROR): the angle between the
// decoded g-buffer normal and the forward pass's f32 normal of the same
// frame (reference_normal, f32 bits), 0° black → red → yellow → white at
// QUANTIZATION_ERROR_MAX_DEG and above; pixels either pass leaves uncovered
// get the neutral checker. The legend is the ramp from 0° to the threshold.
//
// IBL-error view (VIEW_IBL_ERROR): |prefiltered − reference| / reference in
// luminance (ubershader_ibl_error.wgsl), the same ramp from 0 to
// IBL_ERROR_MAX_RELATIVE (white); the reference's luminance is floored at
// IBL_ERROR_REFERENCE_FLOOR so black surfaces do not divide by zero.

// The view mode this pipeline draws (VIEW_*): a pipeline-overridable
// constant, fixed when the pipeline is built (renderer/src/passes/view.rs
// builds one per mode, on the mode's first frame). Not a uniform or storage
// value: llvmpipe runs both sides of every branch on a value it cannot see
// at compile time, so a runtime mode cost the pass every mode's work (3×
// the final view's time, docs/performance-floor.md); and a uniform is what
// lavapipe inlines into the variants it leaks (docs/reliability-gpu.md).
override VIEW_MODE: u32;

struct ViewUniform {
    // Linear multiplier on radiance (the final view): 2^EV.
    exposure: f32,
    // The position view shows 0.5 + 0.5 · p / position_scale.
    position_scale: f32,
    // TONEMAP_* of the final view (tonemap.wgsl), after exposure.
    tonemap: u32,
    // 1 where the final texel holds the ibl-error view's terms (the
    // Compare layout), else 0.
    ibl_error_valid: u32,
}

@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_SILHOUETTE) var gbuffer_silhouette: texture_2d<f32>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_FINAL) var gbuffer_final: texture_2d<GbufferScalar>;
// A read-only storage buffer, not a uniform: lavapipe (Mesa 22.3) inlines
// uniform values that steer control flow into a shader it recompiles on every
// bind and never frees (docs/reliability-gpu.md, "The lavapipe leak").
@group(FULLSCREEN_GROUP) @binding(VIEW_BINDING_UNIFORM) var<storage, read> view: ViewUniform;
@group(FULLSCREEN_GROUP) @binding(VIEW_BINDING_REFERENCE_NORMAL) var reference_normal: texture_2d<u32>;

// Grey checker for "no data here" (8-pixel cells).
fn neutral_pattern(pixel: vec2<i32>) -> vec3<f32> {
    let cell = (pixel.x / 8 + pixel.y / 8) & 1;
    return vec3<f32>(select(0.42, 0.58, cell == 0));
}

fn vector_colour(v: vec3<f32>) -> vec3<f32> {
    return 0.5 + 0.5 * v;
}

fn load(t: texture_2d<GbufferScalar>, pixel: vec2<i32>) -> vec4<f32> {
    return gbuffer_fetch(textureLoad(t, pixel, 0));
}

// Angle between two unit vectors in degrees (atan2: accurate near 0°).
fn angle_deg(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return degrees(atan2(length(cross(a, b)), dot(a, b)));
}

// 0 → black, 1/3 → red, 2/3 → yellow, 1 → white.
fn heat(t: f32) -> vec3<f32> {
    let x = 3.0 * clamp(t, 0.0, 1.0);
    return clamp(vec3<f32>(x, x - 1.0, x - 2.0), vec3<f32>(0.0), vec3<f32>(1.0));
}

// The encoding-error rule of the stability view (see the header).
fn stability_encoding_error(n: vec3<f32>) -> bool {
    let e = normal_storage_roundtrip(encode_unit_vector(n));
    let moved = angle_deg(n, decode_unit_vector(e)) > STABILITY_ENCODING_ERROR_DEG;
    let z_clamped = NORMAL_ENCODING == NORMAL_ENCODING_RECONSTRUCT_Z && n.z <= STABILITY_RECONSTRUCT_Z_CLAMP;
    return moved || z_clamped;
}

// The albedo > 1 rule of the stability view: the model's rule
// (model_albedo_rule, from the material-model table) at n·v.
fn stability_albedo_above_one(p: BrdfParams, nv: f32) -> bool {
    switch model_albedo_rule(p.model) {
        case ALBEDO_RULE_BLINN_PHONG_NEAR_NORMAL: {
            return p.exponent > 0.0 && nv > STABILITY_BLINN_PHONG_NORMAL_COSINE;
        }
        case ALBEDO_RULE_COOK_TORRANCE_FRESNEL: {
            let eta = clamp(p.n, BRDF_N_MIN, BRDF_N_MAX);
            return STABILITY_COOK_TORRANCE_ALBEDO_FACTOR * brdf_fresnel_dielectric(max(nv, BRDF_MIN_COSINE), eta) > 1.0;
        }
        case ALBEDO_RULE_WARD_1992_GRAZING: {
            return p.variant != WARD_VARIANT_BOUNDED && nv < STABILITY_WARD_GRAZING_COSINE;
        }
        default: { return false; }
    }
}

fn stability_colour(s: GbufferSurface) -> vec3<f32> {
    if s.material_id == MATERIAL_BACKGROUND {
        return vec3<f32>(0.0);
    }
    let model = abs(s.material_id);
    let nv = dot(s.normal, normalize(-s.position));
    let m2 = material2_unpack(model, s.data);
    let p = brdf_params_at(model, s.diffuse, s.specular, m2.scalars, m2.variant_bit);
    let shaded = model != MATERIAL_UNSHADED;
    if shaded && !(nv >= BRDF_MIN_COSINE) {
        return STABILITY_COLOUR_NDOTV;
    }
    if stability_encoding_error(s.normal) {
        return STABILITY_COLOUR_ENCODING;
    }
    if !model_scalars_in_range(model, m2.scalars) {
        return STABILITY_COLOUR_PARAMETER;
    }
    if s.tangent_flagged {
        return STABILITY_COLOUR_TANGENT;
    }
    if stability_albedo_above_one(p, nv) {
        return STABILITY_COLOUR_ALBEDO;
    }
    return vec3<f32>(0.1 + 0.3 * clamp(nv, 0.0, 1.0));
}

// The legend's colour at `pixel`, or a negative red outside the legend.
fn legend_colour(pixel: vec2<i32>) -> vec3<f32> {
    if pixel.x >= VIEW_LEGEND_WIDTH_PX || pixel.y >= VIEW_LEGEND_HEIGHT_PX {
        return vec3<f32>(-1.0);
    }
    let p = pixel - vec2<i32>(VIEW_LEGEND_MARGIN_PX);
    if p.x < 0 || p.y < 0 || p.y >= VIEW_LEGEND_BOX_PX {
        return vec3<f32>(0.0);
    }
    if VIEW_MODE == VIEW_QUANTIZATION_ERROR || VIEW_MODE == VIEW_IBL_ERROR {
        let ramp = VIEW_LEGEND_WIDTH_PX - 2 * VIEW_LEGEND_MARGIN_PX;
        if p.x >= ramp {
            return vec3<f32>(0.0);
        }
        return heat((f32(p.x) + 0.5) / f32(ramp));
    }
    let step = VIEW_LEGEND_BOX_PX + VIEW_LEGEND_GAP_PX;
    if p.x % step >= VIEW_LEGEND_BOX_PX {
        return vec3<f32>(0.0);
    }
    switch p.x / step {
        case 0: { return STABILITY_COLOUR_NDOTV; }
        case 1: { return STABILITY_COLOUR_ENCODING; }
        case 2: { return STABILITY_COLOUR_PARAMETER; }
        case 3: { return STABILITY_COLOUR_TANGENT; }
        case 4: { return STABILITY_COLOUR_ALBEDO; }
        default: { return vec3<f32>(0.0); }
    }
}

// The output texel of `colour`.
fn view_output(colour: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

@fragment
fn fs_main(@builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(frag_coord.xy);
    // The final views read the final slot alone.
    if VIEW_MODE == VIEW_FINAL {
        return view_output(linear_to_srgb(tonemap(load(gbuffer_final, pixel).rgb * view.exposure, view.tonemap)));
    }
    if VIEW_MODE == VIEW_FINAL_BUFFER {
        return view_output(linear_to_srgb(load(gbuffer_final, pixel).rgb));
    }
    let s = gbuffer_load(pixel);
    let background = s.material_id == MATERIAL_BACKGROUND;

    var colour = vec3<f32>(0.0);
    switch VIEW_MODE {
        // Diffuse is a linear colour: show it as that colour.
        case VIEW_DIFFUSE: { colour = linear_to_srgb(s.diffuse); }
        case VIEW_POSITION: {
            colour = (select(0.5 + 0.5 * s.position / view.position_scale, vec3<f32>(0.0), background));
        }
        // Red shows |id| / MATERIAL_ID_MAX so every model is distinguishable;
        // green and blue are material 1's g and b (specular red and green).
        case VIEW_MATERIAL1: {
            colour = (vec3<f32>(f32(abs(s.material_id)) / f32(MATERIAL_ID_MAX), s.specular.r, s.specular.g));
        }
        case VIEW_MATERIAL2: { colour = (abs(s.data.rgb)); }
        case VIEW_SILHOUETTE: { colour = textureLoad(gbuffer_silhouette, pixel, 0).rgb; }
        case VIEW_NORMALS: {
            colour = (select(vector_colour(s.normal), neutral_pattern(pixel), background));
        }
        case VIEW_TANGENTS: {
            colour = (select(neutral_pattern(pixel), vector_colour(surface_tangent(s)), surface_has_tangent(s)));
        }
        case VIEW_BITANGENTS: {
            colour = (select(neutral_pattern(pixel), vector_colour(surface_bitangent(s)), surface_has_tangent(s)));
        }
        case VIEW_STABILITY: {
            colour = stability_colour(s);
            let legend = legend_colour(pixel);
            if legend.r >= 0.0 { colour = legend; }
        }
        case VIEW_QUANTIZATION_ERROR: {
            let reference = bitcast<vec4<f32>>(textureLoad(reference_normal, pixel, 0));
            let covered = reference.a > 0.5 && !background;
            colour = select(neutral_pattern(pixel), heat(angle_deg(s.normal, reference.xyz) / QUANTIZATION_ERROR_MAX_DEG), covered);
            let legend = legend_colour(pixel);
            if legend.r >= 0.0 { colour = legend; }
        }
        case VIEW_IBL_ERROR: {
            // ubershader_ibl_error.wgsl wrote (|Δ| luminance, reference
            // luminance, prefiltered luminance); without the Compare layout
            // (no environment) the texel is the plain final image, whose
            // reference channel means nothing: the checker shows instead.
            let e = load(gbuffer_final, pixel);
            let relative = e.r / max(e.g, IBL_ERROR_REFERENCE_FLOOR);
            colour = select(neutral_pattern(pixel), heat(relative / IBL_ERROR_MAX_RELATIVE), !background && view.ibl_error_valid != 0u);
            let legend = legend_colour(pixel);
            if legend.r >= 0.0 { colour = legend; }
        }
        default: { colour = neutral_pattern(pixel); }
    }
    return view_output(colour);
}
