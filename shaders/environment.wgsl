// import: equirect
// environment.wgsl — the environment map on the GPU (renderer/src/environment):
// the radiance of a world direction (nearest texel, intensity and yaw applied),
// importance sampling by the tables of environment/sampling.rs and its
// density, and of the separated sun by those of environment/sun_sampling.rs.
// Mirrors EnvironmentMap::radiance, Environment::source_direction,
// EnvironmentDistribution::{sample, pdf} and SunTexels (f64 there). Declares
// the environment's bindings; imported by the reference path
// (ibl_reference.wgsl) and the prefiltered and filtered paths' shading.
//
// The map as the reference path integrates it is the remainder plus the
// sun's excess over it, texel by texel: `environment_sample` draws from the
// remainder's table (the whole map's when it has no sun), and
// `environment_sun_sample` from the sun's.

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
    // Texels of the separated sun (0: none), and SunTexels::total.
    sun_texels: u32,
    sun_total: f32,
    // Where the tables' guides start in `environment_cdf`.
    cdf_guide_offset: u32,
    pad: u32,
}

@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ENVIRONMENT) var<storage, read> environment: EnvironmentUniform;
// width × height texels (remainder rgb, slot), top row first, slot being
// 1 + the texel's place among the sun's texels (0 off the sun; the
// remainder is the map less the sun's excess, so the map itself off the
// sun); then the sun's `sun_texels` entries (excess rgb over the
// remainder, map texel index).
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_TEXELS) var<storage, read> environment_texels: array<vec4<f32>>;
// The remainder's row CDF (height + 1 entries), each row's column CDF
// (width + 1 each), then the sun's CDF (sun_texels + 1); then the guide of
// each (environment/cdf_guide.rs), in the same layout from
// `environment.cdf_guide_offset`.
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

// Radiance arriving from world direction w (intensity applied): the
// remainder plus, on the sun, its excess.
fn environment_radiance(w: vec3<f32>) -> vec3<f32> {
    let split = environment_split(w);
    return split.remainder + split.sun;
}

// What each sampling strategy of the reference path integrates along a
// direction, and the densities (per steradian) of drawing it.
struct EnvironmentSplit {
    // The remainder's radiance and the sun's excess (intensity applied).
    remainder: vec3<f32>,
    sun: vec3<f32>,
    remainder_pdf: f32,
    sun_pdf: f32,
}

// The remainder's density (per steradian) where it is `remainder`.
fn environment_remainder_pdf(remainder: vec3<f32>) -> f32 {
    return max(environment_luminance(remainder), environment.pdf_floor) / environment.pdf_total;
}

// The sun's density where its excess is `sun`.
fn environment_sun_pdf(sun: vec3<f32>) -> f32 {
    return environment_luminance(sun) / environment.sun_total;
}

// The split at map texel `index`.
fn environment_split_at(index: u32) -> EnvironmentSplit {
    let texel = environment_texels[index];
    var sun = vec3<f32>(0.0);
    var sun_pdf = 0.0;
    let slot = u32(texel.w);
    if slot > 0u {
        sun = environment_texels[environment.width * environment.height + slot - 1u].rgb;
        sun_pdf = environment_sun_pdf(sun);
    }
    return EnvironmentSplit(environment.intensity * texel.rgb, environment.intensity * sun, environment_remainder_pdf(texel.rgb), sun_pdf);
}

// The split along world direction w.
fn environment_split(w: vec3<f32>) -> EnvironmentSplit {
    return environment_split_at(environment_texel_index(environment_source_direction(w)));
}

// The last i in [first, first + count − 1) with cdf[i] ≤ x: a binary
// search between the bins its guide gives for the cells either side of
// x's (environment/cdf_guide.rs, which mirrors it), the same bin as a
// search over the whole table.
fn environment_cdf_bin(first: u32, count: u32, x: f32) -> u32 {
    let cells = count - 1u;
    let cell = min(u32(max(x, 0.0) * f32(cells)), cells - 1u);
    let guide = first + environment.cdf_guide_offset;
    var lo = u32(environment_cdf[guide + max(cell, 1u) - 1u]);
    var hi = min(u32(environment_cdf[guide + min(cell + 2u, cells)]) + 1u, cells);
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
    // The radiance the drawing strategy integrates there (intensity applied).
    radiance: vec3<f32>,
}

// The world direction at (t_row, t_column) ∈ [0, 1]² inside map texel
// (row, column), uniform in solid angle.
fn environment_texel_direction(row: u32, column: u32, t_row: f32, t_column: f32) -> vec3<f32> {
    let top = cos(PI * f32(row) / f32(environment.height));
    let bottom = cos(PI * f32(row + 1u) / f32(environment.height));
    let cos_theta = top + (bottom - top) * t_row;
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let phi = 2.0 * PI * ((f32(column) + t_column) / f32(environment.width) - 0.5);
    let source = vec3<f32>(sin_theta * sin(phi), cos_theta, -sin_theta * cos(phi));
    return environment_world_direction(source);
}

// Draws a world direction of the remainder from u ∈ [0, 1)²: a texel by the
// tables, then a direction uniform in solid angle inside it.
fn environment_sample(u: vec2<f32>) -> EnvironmentSample {
    let w = environment.width;
    let h = environment.height;
    let row = environment_cdf_bin(0u, h + 1u, u.x);
    let t_row = environment_bin_fraction(0u, row, u.x);
    let columns = h + 1u + row * (w + 1u);
    let column = environment_cdf_bin(columns, w + 1u, u.y);
    let t_column = environment_bin_fraction(columns, column, u.y);
    let remainder = environment_texels[row * w + column].rgb;
    return EnvironmentSample(environment_texel_direction(row, column, t_row, t_column), environment_remainder_pdf(remainder), environment.intensity * remainder);
}

// Draws a world direction of the sun from u ∈ [0, 1)² (the map must have
// one: environment.sun_texels > 0): one of its texels by its table, then a
// direction uniform in solid angle inside it.
fn environment_sun_sample(u: vec2<f32>) -> EnvironmentSample {
    let w = environment.width;
    let h = environment.height;
    let first = h + 1u + h * (w + 1u);
    let slot = environment_cdf_bin(first, environment.sun_texels + 1u, u.x);
    let t_row = environment_bin_fraction(first, slot, u.x);
    let entry = environment_texels[w * h + slot];
    let index = u32(entry.w);
    return EnvironmentSample(environment_texel_direction(index / w, index % w, t_row, u.y), environment_sun_pdf(entry.rgb), environment.intensity * entry.rgb);
}
