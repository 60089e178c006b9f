// import: gbuffer_read, surface_brdf, brdf_sampling, environment
// ibl_reference.wgsl — the reference path of environment light (DESIGN.md
// §3.8; renderer/src/passes/ibl_reference.rs): per pixel, `environment.samples`
// more Monte Carlo samples of L_o = ∫ f(l, v) L_env(l) max(n·l, 0) dl, each
// one environment-sampled and one BRDF-sampled direction combined by
// multiple importance sampling (power heuristic), added to the pixel's sums
// in `accumulation`: per pixel two vec4, Σ estimate (rgb) and Σ estimate²
// (rgb), so the mean and its variance can be read back. Sample k of a
// pixel uses the k-th point of a 4-D additive recurrence (Roberts' R4:
// fractional parts of k·α, α_i = φ₄^−i), shifted per pixel by a hash of its
// coordinates: deterministic and low-discrepancy. The first frame after a
// reset (sample_start 0) overwrites the sums.
//
// Background pixels get the environment's radiance along their view ray,
// the same every sample, so the mean is exact.

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ACCUMULATION) var<storage, read_write> accumulation: array<vec4<f32>>;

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

// One MIS sample at a surface (eye space; v towards the eye).
fn ibl_surface_sample(p: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>, u: vec4<f32>) -> vec3<f32> {
    var radiance = vec3<f32>(0.0);
    let frame = brdf_sampling_frame(n, t, b);
    // Environment sampling.
    let drawn = environment_sample(u.xy);
    let l_env = world_to_eye(drawn.direction);
    let nl_env = dot(n, l_env);
    if nl_env > 0.0 && drawn.pdf > 0.0 {
        let f = brdf_eval(p, n, t, b, l_env, v);
        let weight = ibl_power_heuristic(drawn.pdf, brdf_pdf(p, frame, v, l_env));
        radiance += f * environment_radiance(drawn.direction) * (nl_env * weight / drawn.pdf);
    }
    // BRDF sampling.
    let sampled = brdf_sample(p, frame, v, u.zw);
    let nl = dot(n, sampled.l);
    if nl > 0.0 && sampled.pdf > 0.0 {
        let world = eye_to_world(sampled.l);
        let f = brdf_eval(p, n, t, b, sampled.l, v);
        let weight = ibl_power_heuristic(sampled.pdf, environment_pdf(world));
        radiance += f * environment_radiance(world) * (nl * weight / sampled.pdf);
    }
    return radiance;
}

@compute @workgroup_size(IBL_WORKGROUP_SIZE, IBL_WORKGROUP_SIZE)
fn ibl_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(reconstruct.viewport.xy);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let pixel = vec2<i32>(id.xy);
    let index = 2u * (id.y * size.x + id.x);
    let s = gbuffer_load(pixel);
    var sum = vec3<f32>(0.0);
    var sum_sq = vec3<f32>(0.0);
    let model = abs(s.material_id);
    if s.material_id == MATERIAL_BACKGROUND {
        let ndc = ndc_from_pixel(reconstruct, vec2<f32>(pixel) + 0.5);
        let ray = normalize(eye_from_ndc(reconstruct, ndc, -1.0));
        let radiance = environment_radiance(eye_to_world(ray));
        sum = radiance * f32(environment.samples);
        sum_sq = radiance * radiance * f32(environment.samples);
    } else if model != MATERIAL_UNSHADED {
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
        for (var k = 0u; k < environment.samples; k++) {
            let estimate = ibl_surface_sample(p, s.normal, t, b, v, ibl_sequence(environment.sample_start + k, shift));
            sum += estimate;
            sum_sq += estimate * estimate;
        }
    }
    if environment.sample_start == 0u {
        accumulation[index] = vec4<f32>(sum, 0.0);
        accumulation[index + 1u] = vec4<f32>(sum_sq, 0.0);
    } else {
        accumulation[index] += vec4<f32>(sum, 0.0);
        accumulation[index + 1u] += vec4<f32>(sum_sq, 0.0);
    }
}
