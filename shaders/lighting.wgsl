// import: brdf
// lighting.wgsl — the point-light model of DESIGN.md §3.4.
//
// Needs the generated prelude (LIGHT_MIN_DISTANCE_SQUARED) and brdf.wgsl
// (BrdfParams, brdf_eval) before it. Declares no bindings and no entry points.
// The CPU reference (renderer/src/reference/lighting.rs) mirrors it in f64.

// The frame's shading constants (Rust: uniforms::ShadingUniform).
struct ShadingUniform {
    ambient: vec4<f32>,
    background: vec4<f32>,
    light_count: u32,
    // 1: the ubershader loops over its tile's list (light_culling.wgsl).
    tiled: u32,
    // Tiles per row (TILE_SIZE_PX tiles over the viewport width).
    tiles_x: u32,
    // Light indices each tile's list has room for.
    tile_capacity: u32,
    _pad: u32,
    // 1 when background pixels show the environment.
    environment_background: u32,
    // The environment passes compute radiance divided by this power of two
    // (EnvironmentMap::radiance_scale; 1 for every map below 2^14), and
    // f32's largest divided by it: see environment_denormalize.
    environment_scale: f32,
    environment_scale_limit: f32,
}

// A point light with finite range, in eye space.
//
// Layout (32 bytes, align 16; Rust: #[repr(C)] { [f32; 3], f32, [f32; 3], f32 }):
//   offset  0  position  vec3<f32>  eye-space position
//   offset 12  range     f32        r: nothing is lit at distance ≥ r
//   offset 16  color     vec3<f32>  linear RGB colour c
//   offset 28  intensity f32        I
struct PointLight {
    position: vec3<f32>,
    range: f32,
    color: vec3<f32>,
    intensity: f32,
}

// Irradiance from `light` at `position` (on a surface facing the light):
// E = I · c · clamp(1 − (d/r)⁴, 0, 1)² / max(d², LIGHT_MIN_DISTANCE_SQUARED).
// (d/r)⁴ is formed as (d²/r²)², without a square root. A light whose range is
// not > 0 (or NaN) lights nothing: d/r would be 0/0 there. The d² floor keeps
// a light sitting on the surface finite.
fn light_irradiance(light: PointLight, position: vec3<f32>) -> vec3<f32> {
    if !(light.range > 0.0) {
        return vec3<f32>(0.0);
    }
    let to_light = light.position - position;
    let d2 = dot(to_light, to_light);
    let q = d2 / (light.range * light.range);
    let window = clamp(1.0 - q * q, 0.0, 1.0);
    return light.intensity * light.color * (window * window) / max(d2, LIGHT_MIN_DISTANCE_SQUARED);
}

// f(l, v) · E · max(n·l, 0) for one light: the light's share of the outgoing
// radiance at `position` (eye space; v unit, towards the eye). A light
// contributes only where n·l > 0: the test on the unnormalized direction also
// rejects a light at the point itself (no direction, d² = 0), so l is only
// normalized when its length is > 0. The per-pixel range test comes first:
// a light a tile lists (or the naive loop visits) that cannot reach this
// point costs one distance test, not a BRDF. It changes no value: at d² ≥ r²
// the window of light_irradiance is exactly 0 (and a range that is not > 0,
// or NaN, fails the test as it lights nothing there).
fn light_contribution(p: BrdfParams, light: PointLight, position: vec3<f32>, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let to_light = light.position - position;
    let d2 = dot(to_light, to_light);
    if !(d2 < light.range * light.range) {
        return vec3<f32>(0.0);
    }
    if !(dot(n, to_light) > 0.0) || !(d2 > 0.0) {
        return vec3<f32>(0.0);
    }
    let l = to_light * inverseSqrt(d2);
    let nl = max(dot(n, l), 0.0);
    return brdf_eval(p, n, t, b, l, v) * light_irradiance(light, position) * nl;
}

