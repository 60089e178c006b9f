// import: equirect
// environment.wgsl — the environment map on the GPU (renderer/src/environment):
// the radiance of a world direction (nearest texel, intensity and yaw applied),
// importance sampling by the tables of environment/sampling.rs and its
// density. Mirrors EnvironmentMap::radiance, Environment::source_direction
// and EnvironmentDistribution::{sample, pdf} (f64 there). Declares the
// environment's bindings; imported by the reference path (ibl_reference.wgsl)
// and the prefiltered path's shading (ibl_prefiltered.wgsl).

// Rust: passes::ibl_reference::EnvironmentUniform.
struct EnvironmentUniform {
    // Columns of the eye → world rotation (the inverse view rotation).
    eye_to_world_x: vec4<f32>,
    eye_to_world_y: vec4<f32>,
    eye_to_world_z: vec4<f32>,
    // Map size in texels.
    width: u32,
    height: u32,
    // The first workgroup row this dispatch covers, and samples it adds
    // per pixel (ibl_reference.wgsl).
    row_start: u32,
    samples: u32,
    // Radiance scale, and cos / sin of the yaw.
    intensity: f32,
    rotation_cos: f32,
    rotation_sin: f32,
    // EnvironmentDistribution::floor and ::total.
    pdf_floor: f32,
    pdf_total: f32,
    // A pixel whose estimated display error is at most this stops
    // sampling (0: never), the display being the view's exposure (times
    // the radiance scale) and tone map (ibl_reference.wgsl).
    error_target: f32,
    display_scale: f32,
    tonemap: u32,
}

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ENVIRONMENT) var<storage, read> environment: EnvironmentUniform;
// width × height texels (rgb, 0), top row first.
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_TEXELS) var<storage, read> environment_texels: array<vec4<f32>>;
// The row CDF (height + 1 entries), then each row's column CDF (width + 1 each).
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_CDF) var<storage, read> environment_cdf: array<f32>;

fn eye_to_world(d: vec3<f32>) -> vec3<f32> {
    return d.x * environment.eye_to_world_x.xyz + d.y * environment.eye_to_world_y.xyz + d.z * environment.eye_to_world_z.xyz;
}

fn world_to_eye(w: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(w, environment.eye_to_world_x.xyz), dot(w, environment.eye_to_world_y.xyz), dot(w, environment.eye_to_world_z.xyz));
}

// The source-map direction a world direction sees: R_y(−yaw) w.
fn environment_source_direction(w: vec3<f32>) -> vec3<f32> {
    let c = environment.rotation_cos;
    let s = environment.rotation_sin;
    return vec3<f32>(c * w.x - s * w.z, w.y, s * w.x + c * w.z);
}

// The world direction of a source-map direction: R_y(yaw) d.
fn environment_world_direction(d: vec3<f32>) -> vec3<f32> {
    let c = environment.rotation_cos;
    let s = environment.rotation_sin;
    return vec3<f32>(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
}

fn environment_luminance(rgb: vec3<f32>) -> f32 {
    return dot(rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// Index of the texel holding source direction d.
fn environment_texel_index(d: vec3<f32>) -> u32 {
    let uv = equirect_uv(d);
    let u = uv.x;
    let v = uv.y;
    let w = i32(environment.width);
    let h = i32(environment.height);
    let column = ((i32(floor(u * f32(w))) % w) + w) % w;
    let row = clamp(i32(floor(v * f32(h))), 0, h - 1);
    return u32(row * w + column);
}

// Radiance arriving from world direction w (intensity applied).
fn environment_radiance(w: vec3<f32>) -> vec3<f32> {
    let texel = environment_texels[environment_texel_index(environment_source_direction(w))].rgb;
    return environment.intensity * texel;
}

// Density (per steradian) of drawing world direction w.
fn environment_pdf(w: vec3<f32>) -> f32 {
    let texel = environment_texels[environment_texel_index(environment_source_direction(w))].rgb;
    return max(environment_luminance(texel), environment.pdf_floor) / environment.pdf_total;
}

// The last i in [first, first + count − 1) with cdf[i] ≤ x (binary search).
fn environment_cdf_bin(first: u32, count: u32, x: f32) -> u32 {
    var lo = 0u;
    var hi = count - 1u;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if environment_cdf[first + mid] <= x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

fn environment_bin_fraction(first: u32, i: u32, x: f32) -> f32 {
    let a = environment_cdf[first + i];
    let b = environment_cdf[first + i + 1u];
    if b > a {
        return clamp((x - a) / (b - a), 0.0, 1.0);
    }
    return 0.5;
}

struct EnvironmentSample {
    // World direction, unit.
    direction: vec3<f32>,
    pdf: f32,
}

// Draws a world direction from u ∈ [0, 1)²: a texel by the tables, then a
// direction uniform in solid angle inside it.
fn environment_sample(u: vec2<f32>) -> EnvironmentSample {
    let w = environment.width;
    let h = environment.height;
    let row = environment_cdf_bin(0u, h + 1u, u.x);
    let t_row = environment_bin_fraction(0u, row, u.x);
    let columns = h + 1u + row * (w + 1u);
    let column = environment_cdf_bin(columns, w + 1u, u.y);
    let t_column = environment_bin_fraction(columns, column, u.y);
    let top = cos(PI * f32(row) / f32(h));
    let bottom = cos(PI * f32(row + 1u) / f32(h));
    let cos_theta = top + (bottom - top) * t_row;
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let phi = 2.0 * PI * ((f32(column) + t_column) / f32(w) - 0.5);
    let source = vec3<f32>(sin_theta * sin(phi), cos_theta, -sin_theta * cos(phi));
    let direction = environment_world_direction(source);
    return EnvironmentSample(direction, environment_pdf(direction));
}
