// import: gbuffer_read, surface_brdf, shading, fullscreen
// ubershader.wgsl — the fullscreen lighting pass. Reads g-buffer 1–4 at the
// pixel (gbuffer_read.wgsl: textureLoad at frag_coord, the wgpu form of the
// seed's texture2DRect(gl_FragCoord.xy)), dispatches on the material id, loops over
// every light of the storage buffer (no fixed maximum), or with tiled culling
// over its 16×16 tile's list, and writes linear radiance to g-buffer 6:
//   L = ambient · kd + Σ f(l, v) · E · max(n·l, 0).

@group(FULLSCREEN_GROUP) @binding(SHADING_BINDING_LIGHTS) var<storage, read> lights: array<PointLight>;
// A read-only storage buffer, not a uniform: lavapipe (Mesa 22.3) inlines
// uniform values that steer control flow into a shader it recompiles on every
// bind and never frees (docs/reliability-gpu.md, "The lavapipe leak").
@group(FULLSCREEN_GROUP) @binding(SHADING_BINDING_UNIFORM) var<storage, read> shading: ShadingUniform;
// The tiled light lists of light_culling.wgsl: per-tile counts, then each
// tile's indices (read only when shading.tiled is 1).
@group(FULLSCREEN_GROUP) @binding(SHADING_BINDING_TILE_LIGHTS) var<storage, read> tile_lights: array<u32>;

// The pixel's light list (shading.wgsl's light_loop_count / light_loop_index):
// every light, or its tile's list; a tile whose list overflowed
// (TILE_LIGHTS_OVERFLOW) loops over every light, so tiled stays exact.
var<private> pixel_light_count: u32;
var<private> pixel_light_base: u32;
var<private> pixel_lights_listed: bool;

fn select_pixel_lights(pixel: vec2<i32>) {
    pixel_light_count = shading.light_count;
    pixel_lights_listed = false;
    if shading.tiled == 0u {
        return;
    }
    let tile = vec2<u32>(pixel) / TILE_SIZE_PX;
    let tiles_y = (u32(reconstruct.viewport.y) + TILE_SIZE_PX - 1u) / TILE_SIZE_PX;
    let tile_index = tile.y * shading.tiles_x + tile.x;
    let count = tile_lights[tile_index];
    if count == TILE_LIGHTS_OVERFLOW {
        return;
    }
    pixel_light_count = count;
    pixel_light_base = shading.tiles_x * tiles_y + tile_index * shading.tile_capacity;
    pixel_lights_listed = true;
}

fn light_loop_count() -> u32 {
    return pixel_light_count;
}

fn light_loop_index(k: u32) -> u32 {
    if pixel_lights_listed {
        return tile_lights[pixel_light_base + k];
    }
    return k;
}

fn shade_surface(s: GbufferSurface) -> vec3<f32> {
    let model = abs(s.material_id);
    if model == MATERIAL_UNSHADED {
        return s.diffuse;
    }
    var t = vec3<f32>(0.0);
    var b = vec3<f32>(0.0);
    if surface_has_tangent(s) {
        t = surface_tangent(s);
        b = surface_bitangent(s);
    }
    return shade_lit(surface_brdf_params(s), s.diffuse, s.position, s.normal, t, b);
}

// Environment radiance computed in normalized units (the map divided by
// shading.environment_scale, EnvironmentMap::radiance_scale) as radiance:
// saturates at f32's largest instead of overflowing. Exact for a scale of 1.
fn environment_denormalize(x: vec3<f32>) -> vec3<f32> {
    return min(x, vec3<f32>(shading.environment_scale_limit)) * shading.environment_scale;
}

// Radiance the g-buffer's radiance slot holds: at most its largest finite
// value (GBUFFER_RADIANCE_MAX), so a very bright environment never stores +inf.
fn saturate_radiance(x: vec3<f32>) -> vec3<f32> {
    return min(x, vec3<f32>(GBUFFER_RADIANCE_MAX));
}

// The texel of a background pixel of an environment variant: the
// environment along the view ray (`radiance`, normalized) where
// shading.environment_background is 1, else the scene's background colour.
fn environment_background_texel(radiance: vec3<f32>) -> GbufferTexel {
    if shading.environment_background != 0u {
        return gbuffer_store(vec4<f32>(saturate_radiance(environment_denormalize(radiance)), 1.0));
    }
    return gbuffer_store(vec4<f32>(shading.background.rgb, 1.0));
}

// The texel of a surface of an environment variant: the point lights and
// ambient plus `environment_light` (normalized).
fn environment_surface_texel(s: GbufferSurface, environment_light: vec3<f32>) -> GbufferTexel {
    return gbuffer_store(vec4<f32>(saturate_radiance(shade_surface(s) + environment_denormalize(environment_light)), 1.0));
}

@fragment
fn fs_main(@builtin(position) frag_coord: vec4<f32>) -> @location(0) GbufferTexel {
    let pixel = vec2<i32>(frag_coord.xy);
    let s = gbuffer_load(pixel);
    select_pixel_lights(pixel);
    if s.material_id == MATERIAL_BACKGROUND {
        return gbuffer_store(vec4<f32>(shading.background.rgb, 1.0));
    }
    return gbuffer_store(vec4<f32>(shade_surface(s), 1.0));
}
