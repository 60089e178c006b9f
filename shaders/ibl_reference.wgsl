// import: gbuffer_read, surface_brdf, brdf_sampling, environment, color, tonemap
// ibl_reference.wgsl — the reference path of environment light (DESIGN.md
// §3.8; renderer/src/passes/ibl_reference.rs): per pixel of the workgroup
// rows this dispatch covers (from `environment.row_start`),
// `environment.samples` more Monte Carlo samples of
// L_o = ∫ f(l, v) L_env(l) max(n·l, 0) dl, each one environment-sampled
// direction of the map's remainder, one sun-sampled direction of its
// separated sun (environment/sun_sampling.rs; none without a sun) and one
// BRDF-sampled direction, combined by multiple importance sampling (power
// heuristic) within each of the two integrals, added to the pixel's sums in `accumulation`: per pixel
// two vec4, (Σ estimate (rgb), N) and (Σ estimate² (rgb), Σ luminance²), so
// the mean, its variance and the pixel's own sample count N are kept (the
// sums start at zero: a restart clears the buffer). Sample k of a pixel
// uses the k-th point of a 4-D additive recurrence (Roberts' R4: fractional
// parts of k·α, α_i = φ₄^−i), shifted per pixel by a hash of its
// coordinates: deterministic and low-discrepancy.
//
// Adaptive stopping, by tiles (a workgroup's 8 × 8 pixels): a tile whose
// lit pixels all have at least IBL_ADAPTIVE_MIN_SAMPLES samples and an
// estimated error at most `environment.error_target` adds none (a target of
// 0 never stops). The error is where the eye sees it: the
// standard error of the mean luminance, carried through the view's
// exposure, tone map and sRGB encoding (half the display difference of
// mean ± one standard error, in [0, 1]), so a clipped highlight or a dark
// pixel stops sooner than a mid-grey one of the same relative noise. Each
// workgroup writes to `statistics` the sum of its lit pixels' errors, how
// many are lit and how many still sample: the renderer reads them back for
// the estimate the editor shows and stops on.
//
// Background pixels get the environment's radiance along their view ray,
// the same every sample, so the mean is exact.

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ACCUMULATION) var<storage, read_write> accumulation: array<vec4<f32>>;
// Per workgroup of the whole viewport (row-major): (Σ error, lit pixels,
// pixels still sampling, 0).
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_STATISTICS) var<storage, read_write> statistics: array<vec4<f32>>;

var<workgroup> group_error: atomic<u32>;
var<workgroup> group_lit: atomic<u32>;
var<workgroup> group_active: atomic<u32>;
var<workgroup> group_open: atomic<u32>;

// PCG hash (O'Neill), for the per-pixel shift of the sequence.
fn ibl_hash(x: u32) -> u32 {
    let state = x * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Point k of the shifted R4 sequence, in fixed point (exact wrap-around).
fn ibl_sequence(k: u32, shift: vec4<u32>) -> vec4<f32> {
    let alpha = vec4<u32>(IBL_R4_ALPHA_0, IBL_R4_ALPHA_1, IBL_R4_ALPHA_2, IBL_R4_ALPHA_3);
    let x = shift + k * alpha;
    // The top 24 bits: exact in f32, always < 1.
    return vec4<f32>(x >> vec4<u32>(8u)) * (1.0 / 16777216.0);
}

fn ibl_power_heuristic(a: f32, b: f32) -> f32 {
    let a2 = a * a;
    return a2 / (a2 + b * b);
}

// The share of an environment-drawn direction `drawn` (eye-space `l`) at
// a surface, its MIS weight against BRDF sampling applied.
fn ibl_light_sample(p: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>, frame: BrdfSamplingFrame, drawn: EnvironmentSample) -> vec3<f32> {
    let l = world_to_eye(drawn.direction);
    let nl = dot(n, l);
    if nl <= 0.0 || drawn.pdf <= 0.0 {
        return vec3<f32>(0.0);
    }
    let f = brdf_eval(p, n, t, b, l, v);
    let weight = ibl_power_heuristic(drawn.pdf, brdf_pdf(p, frame, v, l));
    return f * drawn.radiance * (nl * weight / drawn.pdf);
}

// One sample at a surface (eye space; v towards the eye): the remainder
// environment-sampled, the sun (when the map has one) sun-sampled, and one
// BRDF-sampled direction that counts towards both, each pair combined by
// MIS.
fn ibl_surface_sample(p: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>, u: vec4<f32>) -> vec3<f32> {
    let frame = brdf_sampling_frame(n, t, b);
    var radiance = ibl_light_sample(p, n, t, b, v, frame, environment_sample(u.xy));
    if environment.sun_texels > 0u {
        // The same two numbers, shifted: still uniform, and spread.
        radiance += ibl_light_sample(p, n, t, b, v, frame, environment_sun_sample(fract(u.xy + 0.5)));
    }
    let sampled = brdf_sample(p, frame, v, u.zw);
    let nl = dot(n, sampled.l);
    if nl > 0.0 && sampled.pdf > 0.0 {
        let split = environment_split(eye_to_world(sampled.l));
        let light = split.remainder * ibl_power_heuristic(sampled.pdf, split.remainder_pdf)
            + split.sun * ibl_power_heuristic(sampled.pdf, split.sun_pdf);
        let f = brdf_eval(p, n, t, b, sampled.l, v);
        radiance += f * light * (nl / sampled.pdf);
    }
    return radiance;
}

// A luminance (normalized units) as the view shows it, in [0, 1].
fn ibl_displayed(luminance: f32) -> f32 {
    let shown = tonemap_channel(luminance * environment.display_scale, environment.tonemap);
    return linear_to_srgb(vec3<f32>(shown)).x;
}

// The estimated display error of a pixel's mean from its sums (`sums` =
// (Σ rgb, N), `squares` = (Σ rgb², Σ luminance²)): half the displayed
// difference of mean ± one standard error; 1 below two samples.
fn ibl_displayed_error(sums: vec4<f32>, squares: vec4<f32>) -> f32 {
    let n = sums.w;
    if n < 2.0 {
        return 1.0;
    }
    let mean = brdf_sampling_luminance(sums.rgb) / n;
    let variance = max(squares.w / n - mean * mean, 0.0) * n / (n - 1.0);
    let error = sqrt(variance / n);
    return 0.5 * (ibl_displayed(mean + error) - ibl_displayed(max(mean - error, 0.0)));
}

// Whether a pixel's sums are under the target: at least
// IBL_ADAPTIVE_MIN_SAMPLES samples and an error at most it (never, without
// a target).
fn ibl_converged(sums: vec4<f32>, squares: vec4<f32>) -> bool {
    let target_error = environment.error_target;
    return target_error > 0.0 && sums.w >= f32(IBL_ADAPTIVE_MIN_SAMPLES)
        && ibl_displayed_error(sums, squares) <= target_error;
}

// Whether surface `s` takes environment samples (not the background, not
// unshaded).
fn ibl_lit(s: GbufferSurface) -> bool {
    return s.material_id != MATERIAL_BACKGROUND && abs(s.material_id) != MATERIAL_UNSHADED;
}

// Adds this dispatch's samples to pixel `id` (surface `s`, sums `sums_in`
// and `squares_in` at `index`; a lit one only while its tile is open);
// returns (its error, 1 if it is lit, 1 if it still samples).
fn ibl_pixel(id: vec2<u32>, index: u32, s: GbufferSurface, sums_in: vec4<f32>, squares_in: vec4<f32>, tile_open: bool) -> vec3<f32> {
    let pixel = vec2<i32>(id);
    var sums = sums_in;
    var squares = squares_in;
    let samples = environment.samples;
    let model = abs(s.material_id);
    if s.material_id == MATERIAL_BACKGROUND {
        let ndc = ndc_from_pixel(reconstruct, vec2<f32>(pixel) + 0.5);
        let ray = normalize(eye_from_ndc(reconstruct, ndc, -1.0));
        let radiance = environment_radiance(eye_to_world(ray));
        sums += vec4<f32>(radiance, 1.0) * f32(samples);
        squares += vec4<f32>(radiance * radiance, 0.0) * f32(samples);
        accumulation[index] = sums;
        accumulation[index + 1u] = squares;
        return vec3<f32>(0.0);
    }
    if model == MATERIAL_UNSHADED {
        accumulation[index] = sums + vec4<f32>(0.0, 0.0, 0.0, f32(samples));
        return vec3<f32>(0.0);
    }
    if !tile_open {
        return vec3<f32>(ibl_displayed_error(sums, squares), 1.0, 0.0);
    }
    let p = surface_brdf_params(s);
    var t = vec3<f32>(0.0);
    var b = vec3<f32>(0.0);
    if surface_has_tangent(s) {
        t = surface_tangent(s);
        b = surface_bitangent(s);
    }
    let v = normalize(-s.position);
    let seed = ibl_hash(id.x + ibl_hash(id.y));
    let shift = vec4<u32>(seed, ibl_hash(seed), ibl_hash(seed + 1u), ibl_hash(seed + 2u));
    let first = u32(sums.w);
    for (var k = 0u; k < samples; k++) {
        let estimate = ibl_surface_sample(p, s.normal, t, b, v, ibl_sequence(first + k, shift));
        let luminance = brdf_sampling_luminance(estimate);
        sums += vec4<f32>(estimate, 1.0);
        squares += vec4<f32>(estimate * estimate, luminance * luminance);
    }
    accumulation[index] = sums;
    accumulation[index + 1u] = squares;
    return vec3<f32>(ibl_displayed_error(sums, squares), 1.0, select(1.0, 0.0, ibl_converged(sums, squares)));
}

@compute @workgroup_size(IBL_WORKGROUP_SIZE, IBL_WORKGROUP_SIZE)
fn ibl_main(
    @builtin(local_invocation_index) local: u32,
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(local_invocation_id) within: vec3<u32>,
) {
    if local == 0u {
        atomicStore(&group_error, 0u);
        atomicStore(&group_lit, 0u);
        atomicStore(&group_active, 0u);
        atomicStore(&group_open, 0u);
    }
    workgroupBarrier();
    let size = vec2<u32>(reconstruct.viewport.xy);
    let group_row = group.y + environment.row_start;
    let id = vec2<u32>(group.x, group_row) * IBL_WORKGROUP_SIZE + within.xy;
    let inside = id.x < size.x && id.y < size.y;
    let index = 2u * (id.y * size.x + id.x);
    var s: GbufferSurface;
    var sums = vec4<f32>(0.0);
    var squares = vec4<f32>(0.0);
    if inside {
        s = gbuffer_load(vec2<i32>(id));
        sums = accumulation[index];
        squares = accumulation[index + 1u];
        if ibl_lit(s) && !ibl_converged(sums, squares) {
            atomicAdd(&group_open, 1u);
        }
    }
    workgroupBarrier();
    // The tile stops only once every one of its lit pixels is under the
    // target: a pixel whose few samples have not yet met a rare bright
    // direction (and so look converged) samples on with its neighbours.
    let tile_open = atomicLoad(&group_open) > 0u;
    if inside {
        let result = ibl_pixel(id, index, s, sums, squares, tile_open);
        atomicAdd(&group_error, u32(round(result.x * IBL_ERROR_FIXED_POINT)));
        atomicAdd(&group_lit, u32(result.y));
        atomicAdd(&group_active, u32(result.z));
    }
    workgroupBarrier();
    if local == 0u {
        let groups_x = (size.x + IBL_WORKGROUP_SIZE - 1u) / IBL_WORKGROUP_SIZE;
        statistics[group_row * groups_x + group.x] = vec4<f32>(
            f32(atomicLoad(&group_error)) / IBL_ERROR_FIXED_POINT,
            f32(atomicLoad(&group_lit)),
            f32(atomicLoad(&group_active)),
            0.0,
        );
    }
}
