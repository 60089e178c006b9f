// import: ibl_prefiltered
// ibl_filtered.wgsl — the filtered path of environment light at a g-buffer
// surface (`--ibl filtered`, issue 26; renderer/src/passes/ibl_prefilter.rs
// builds its resources with the prefiltered path's):
//   L ≈ kd/π · E(n)                                  (the irradiance map)
//     + 1/N Σ_k f_s(l_k, v) L_rem(l_k) (n·l_k) / pdf(l_k)  (the specular lobe)
//     + Σ_j f_s(s_j, v) Φ_j (n·s_j)                  (the sun's points)
// - f_s = f − kd/π: the model's specular lobe (every model's f is kd/π plus
//   its lobe, brdf.wgsl).
// - l_k: N directions (N/2 for a lobe narrower than FILTERED_NARROW_LOBE_ALPHA
//   both ways) reflected about visible normals of the model's own
//   sampling lobe (brdf_sampling.wgsl: GGX's, the proxy width of the
//   others, anisotropic ones included), from one fixed Hammersley set, so
//   the image is deterministic and without noise. (A mixture with cosine
//   samples for broad lobes was tried and measured worse under the furnace:
//   docs/environment.md.)
// - L_rem: the remainder map (the map without its sun, environment/sun.rs),
//   read from its box-filtered pyramid at the level whose texel matches the
//   sample's share of the lobe, 1 / (N · pdf) (filtered importance sampling,
//   Křivánek & Colbert 2008): few samples, no fireflies.
// - s_j, Φ_j: the sun's points and their power (radiance × solid angle):
//   its coarse points (2 × 2 cells), or its fine ones (4 × 4) where the
//   lobe is narrower than half the sun or varies across the coarse points
//   by more than FILTERED_SUN_TOLERANCE of the pixel's light.
// Intensity and yaw are applied here, as in the prefiltered path.

// Levels added to the lod each sample's pdf implies (Křivánek & Colbert's
// footprint). 1 (their suggestion) blurred a compact bright source left in
// the remainder: the outdoor map's two 6° windows of radiance 40 took
// bounded anisotropic Ward 0.4 / 0.06 to 5.2 % mean error at 32 samples
// (1.3 % without the windows); at 0 it is 2.5 %, and every model under the
// sky and the outdoor map is within 2.9 % (docs/environment.md).
const FILTERED_LOD_BIAS: f32 = 0.0;

// A lobe whose sampling α is below this both ways takes half the samples:
// at 16 samples every such lobe of the per-model table is within 2.6 %
// (the 32-sample default's worst case is a wider anisotropic lobe).
const FILTERED_NARROW_LOBE_ALPHA: f32 = 0.25;

// The sun is refined to its fine points where the coarse points' spread
// of f_s·(n·l), times the sun's luminance (a bound of the coarse sum's
// error), exceeds this share of the pixel's light (docs/environment.md).
const FILTERED_SUN_TOLERANCE: f32 = 0.02;
struct FilteredSunPoint {
    // Unit source-map direction (xyz).
    direction: vec4<f32>,
    // Power, normalized units (rgb).
    power: vec4<f32>,
}

// Rust: passes::ibl_filtered::FilteredHeader, then the sun's points.
struct FilteredConstants {
    samples: u32,
    // The sun's coarse points, first in `points`.
    sun_coarse_points: u32,
    // The sun's fine points, after the coarse ones.
    sun_points: u32,
    // Solid angle of one texel of the pyramid's level 0 (4π / (w · h)).
    texel_solid_angle: f32,
    // Levels of the pyramid − 1.
    max_lod: f32,
    // A lobe narrower than this (sampling α) always takes the fine points.
    sun_refine_alpha: f32,
    // Luminance of the sun's whole power.
    sun_luminance: f32,
    points: array<FilteredSunPoint>,
}

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_FILTERED_SOURCE) var filtered_source: texture_2d<f32>;
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_FILTERED) var<storage, read> filtered: FilteredConstants;

// Van der Corput radical inverse in base 2 (the Hammersley set's second axis).
fn filtered_radical_inverse(bits: u32) -> f32 {
    return f32(reverseBits(bits)) * 2.3283064365386963e-10;
}

// f_s(l, v) (n·l) Φ of sun point j, 0 below the horizon.
fn filtered_sun_point(j: u32, p: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let point = filtered.points[j];
    let l = world_to_eye(environment_world_direction(point.direction.xyz));
    let nl = dot(n, l);
    if !(nl > 0.0) {
        return vec3<f32>(0.0);
    }
    return filtered_specular(p, n, t, b, l, v) * point.power.rgb * nl;
}

// The specular lobe f − kd/π of clamped parameters p.
fn filtered_specular(p: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    return max(brdf_eval(p, n, t, b, l, v) - brdf_lambertian(p.diffuse), vec3<f32>(0.0));
}

// The view direction (sampling frame) the lobe's points are drawn for. At a
// silhouette an interpolated normal can face slightly away from the eye
// (n·v ≤ 0), where visible normals cannot be drawn: there v is bent onto
// the lit side at n·v = BRDF_MIN_COSINE, the BRDF's own clamp of n·v. Each
// point is still weighted by the density it was drawn with and the lobe
// evaluated with the true v, so the sum estimates the same integral (the
// reference path draws such pixels' specular lobe by the cosine instead).
fn filtered_sampling_view(vl: vec3<f32>) -> vec3<f32> {
    if vl.z >= BRDF_MIN_COSINE {
        return vl;
    }
    let across = length(vl.xy);
    let side = select(vec2<f32>(1.0, 0.0), vl.xy / across, across > 0.0);
    let sine = sqrt(1.0 - BRDF_MIN_COSINE * BRDF_MIN_COSINE);
    return vec3<f32>(side * sine, BRDF_MIN_COSINE);
}

// Environment light at a surface (eye space; v towards the eye), intensity applied.
fn ibl_filtered_surface(p_in: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    if p_in.model == MATERIAL_UNSHADED {
        return vec3<f32>(0.0);
    }
    let p = brdf_clamp_params(p_in);
    let diffuse = p.diffuse / PI * ibl_irradiance(environment_source_direction(eye_to_world(n)));
    let alpha = brdf_sampling_alpha(p);
    let frame = brdf_sampling_frame(n, t, b);
    let vl = filtered_sampling_view(brdf_sampling_local(frame, v));
    // A model without a specular lobe has width 0 (its table row).
    if !(alpha.x > 0.0) {
        return environment.intensity * diffuse;
    }
    // The view the points reflect about: v itself unless it was bent.
    let bent = vl.x * frame.t + vl.y * frame.b + vl.z * frame.n;
    let vs = select(bent, v, dot(n, v) >= BRDF_MIN_COSINE);
    var specular = vec3<f32>(0.0);
    let narrow = max(alpha.x, alpha.y) < FILTERED_NARROW_LOBE_ALPHA;
    let count = select(filtered.samples, max(filtered.samples / 2u, 1u), narrow);
    for (var k = 0u; k < count; k++) {
        let u = vec2<f32>((f32(k) + 0.5) / f32(count), filtered_radical_inverse(k));
        let h = brdf_sampling_visible_normal(vl, alpha, u);
        let hw = h.x * frame.t + h.y * frame.b + h.z * frame.n;
        let l = 2.0 * dot(vs, hw) * hw - vs;
        let nl = dot(n, l);
        if !(nl > 0.0) {
            continue;
        }
        let pdf = brdf_sampling_ggx_g1(vl, alpha) * brdf_sampling_ggx_d(h, alpha) / (4.0 * vl.z);
        if !(pdf > 0.0) {
            continue;
        }
        let lod = clamp(0.5 * log2(1.0 / (f32(count) * pdf * filtered.texel_solid_angle)) + FILTERED_LOD_BIAS, 0.0, filtered.max_lod);
        let uv = equirect_uv(environment_source_direction(eye_to_world(l)));
        let radiance = textureSampleLevel(filtered_source, prefiltered_sampler, uv, lod).rgb;
        specular += filtered_specular(p, n, t, b, l, v) * radiance * (nl / pdf);
    }
    specular /= f32(max(count, 1u));
    // The sun's coarse points, and the spread of f_s·(n·l) over them.
    var sun = vec3<f32>(0.0);
    var lobe_low = 3.0e38;
    var lobe_high = 0.0;
    let coarse = filtered.sun_coarse_points;
    for (var j = 0u; j < coarse; j++) {
        let light = filtered_sun_point(j, p, n, t, b, v);
        sun += light;
        let lobe = environment_luminance(light) / max(environment_luminance(filtered.points[j].power.rgb), 1e-30);
        lobe_low = min(lobe_low, lobe);
        lobe_high = max(lobe_high, lobe);
    }
    let light = environment_luminance(diffuse + specular + sun);
    let refine = min(alpha.x, alpha.y) < filtered.sun_refine_alpha
        || (lobe_high - lobe_low) * filtered.sun_luminance > FILTERED_SUN_TOLERANCE * light;
    // Where they are not enough, the fine points instead (a loop no pixel
    // of a group enters costs nothing on llvmpipe).
    let end = select(coarse, coarse + filtered.sun_points, refine);
    if refine {
        sun = vec3<f32>(0.0);
    }
    for (var j = coarse; j < end; j++) {
        sun += filtered_sun_point(j, p, n, t, b, v);
    }
    return environment.intensity * (diffuse + specular + sun);
}

// The filtered environment light of g-buffer surface s.
fn ibl_filtered_at(s: GbufferSurface) -> vec3<f32> {
    var t = vec3<f32>(0.0);
    var b = vec3<f32>(0.0);
    if surface_has_tangent(s) {
        t = surface_tangent(s);
        b = surface_bitangent(s);
    }
    return ibl_filtered_surface(surface_brdf_params(s), s.normal, t, b, normalize(-s.position));
}
