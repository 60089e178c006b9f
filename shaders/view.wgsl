// view.wgsl — the view pass: turns the final buffer or any g-buffer channel
// into the output texture. Radiance and colour views are sRGB-encoded
// (color.wgsl); data and vector views write their value as it is. Vector views map every unit vector v to a distinct colour
// 0.5 + 0.5·v; pixels without the vector get a neutral grey checker, which
// no unit vector can produce (it would need v ≈ 0).

struct ViewUniform {
    mode: u32,
    // Linear multiplier on radiance (final views).
    exposure: f32,
    // The position view shows 0.5 + 0.5 · p / position_scale.
    position_scale: f32,
    _pad: u32,
}

@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_DIFFUSE) var gbuffer_diffuse: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_POSITION) var gbuffer_position: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_MATERIAL1) var gbuffer_material1: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_MATERIAL2) var gbuffer_material2: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_SILHOUETTE) var gbuffer_silhouette: texture_2d<f32>;
@group(FULLSCREEN_GROUP) @binding(GBUFFER_BINDING_FINAL) var gbuffer_final: texture_2d<GbufferScalar>;
@group(FULLSCREEN_GROUP) @binding(VIEW_BINDING_UNIFORM) var<uniform> view: ViewUniform;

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

@fragment
fn fs_main(@builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(frag_coord.xy);
    let diffuse = load(gbuffer_diffuse, pixel);
    let position = load(gbuffer_position, pixel);
    let material1 = load(gbuffer_material1, pixel);
    let material2 = load(gbuffer_material2, pixel);
    let s = gbuffer_unpack(diffuse, position, material1, material2);
    let background = s.material_id == MATERIAL_BACKGROUND;

    var colour = vec3<f32>(0.0);
    switch view.mode {
        case VIEW_FINAL: {
            colour = linear_to_srgb(load(gbuffer_final, pixel).rgb * view.exposure);
        }
        case VIEW_FINAL_BUFFER: {
            colour = linear_to_srgb(load(gbuffer_final, pixel).rgb);
        }
        // Diffuse is a linear colour: show it as that colour.
        case VIEW_DIFFUSE: { colour = linear_to_srgb(diffuse.rgb); }
        case VIEW_POSITION: {
            colour = (select(0.5 + 0.5 * position.rgb / view.position_scale, vec3<f32>(0.0), background));
        }
        // Red shows |id| / MATERIAL_ID_MAX so every model is distinguishable.
        case VIEW_MATERIAL1: {
            colour = (vec3<f32>(f32(abs(s.material_id)) / f32(MATERIAL_ID_MAX), material1.g, material1.b));
        }
        case VIEW_MATERIAL2: { colour = (abs(material2.rgb)); }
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
        default: { colour = neutral_pattern(pixel); }
    }
    return vec4<f32>(clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
