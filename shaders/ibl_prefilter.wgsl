// import: fullscreen, equirect
// ibl_prefilter.wgsl — the prefiltered path's radiance chain
// (renderer/src/passes/ibl_prefilter.rs): one fullscreen draw per chain
// level writes, at each texel's direction d, the environment filtered by the
// GGX lobe of that level's roughness with n = v = d (Karis 2013's split-sum
// assumption): Σ L(l) (n·l) / Σ (n·l) over PREFILTER_SAMPLES directions l
// reflected about GGX-distributed half vectors (a Hammersley set, the same
// for every texel). Each sample reads the source's mip whose texel matches
// the sample's share of the lobe's solid angle (filtered importance
// sampling, Křivánek & Colbert 2008), so few samples leave no fireflies.
// Level 0 (r = 0, a mirror) is the source resampled to the level's size.

struct PrefilterLevel {
    // GGX α of this level (r²).
    alpha: f32,
    // Source mip whose texels match one texel of this level (level 0).
    mirror_lod: f32,
    // Solid angle of one source texel at mip 0 (4π / (width · height)).
    source_texel_solid_angle: f32,
    // Mips of the source − 1.
    source_max_lod: f32,
    // This level's size in texels.
    width: f32,
    height: f32,
    _pad0: f32,
    _pad1: f32,
}

@group(0) @binding(0) var prefilter_source: texture_2d<f32>;
@group(0) @binding(1) var prefilter_sampler: sampler;
@group(0) @binding(2) var<uniform> prefilter: PrefilterLevel;

// Van der Corput radical inverse in base 2 (the Hammersley set's second axis).
fn prefilter_radical_inverse(bits_in: u32) -> f32 {
    return f32(reverseBits(bits_in)) * 2.3283064365386963e-10;
}

@fragment
fn fs_prefilter(@builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = frag_coord.xy / vec2<f32>(prefilter.width, prefilter.height);
    let n = equirect_direction(uv);
    if prefilter.alpha <= 0.0 {
        return vec4<f32>(textureSampleLevel(prefilter_source, prefilter_sampler, uv, prefilter.mirror_lod).rgb, 1.0);
    }
    // A frame about n.
    let up = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(n.y) > 0.999);
    let t = normalize(cross(up, n));
    let b = cross(n, t);
    let a2 = prefilter.alpha * prefilter.alpha;
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var k = 0u; k < PREFILTER_SAMPLES; k++) {
        let u = vec2<f32>((f32(k) + 0.5) / f32(PREFILTER_SAMPLES), prefilter_radical_inverse(k));
        // GGX half vector: cos²θh = (1 − u) / (1 + (α² − 1) u).
        let cos2 = (1.0 - u.x) / (1.0 + (a2 - 1.0) * u.x);
        let cos_h = sqrt(cos2);
        let sin_h = sqrt(max(1.0 - cos2, 0.0));
        let phi = 2.0 * PI * u.y;
        let h = sin_h * cos(phi) * t + sin_h * sin(phi) * b + cos_h * n;
        let l = 2.0 * dot(n, h) * h - n;
        let nl = dot(n, l);
        if nl > 0.0 {
            // pdf of l: D(h) (n·h) / (4 v·h) = D(h) / 4 with v = n.
            let d = a2 / (PI * pow(cos2 * (a2 - 1.0) + 1.0, 2.0));
            let sample_solid_angle = 4.0 / (f32(PREFILTER_SAMPLES) * d);
            let lod = clamp(0.5 * log2(sample_solid_angle / prefilter.source_texel_solid_angle) + 1.0, 0.0, prefilter.source_max_lod);
            sum += textureSampleLevel(prefilter_source, prefilter_sampler, equirect_uv(l), lod).rgb * nl;
            weight += nl;
        }
    }
    return vec4<f32>(sum / max(weight, 1e-6), 1.0);
}
