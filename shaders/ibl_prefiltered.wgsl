// import: gbuffer_read, surface_brdf, brdf_sampling, environment, ibl_albedo
// ibl_prefiltered.wgsl — the prefiltered (split-sum) path of environment
// light at a g-buffer surface (DESIGN.md §3.8; renderer/src/passes/ibl_prefilter.rs):
//   L ≈ kd/π · E(n) + L_pre(R, r) · (ks · scale(n·v, r) + bias(n·v, r))
// - E(n): the irradiance map (a direct cosine convolution, environment/prefilter.rs);
// - L_pre: the prefiltered radiance chain at roughness r = √α, trilinear,
//   with α the model's lobe width as brdf_sampling_alpha maps it (the
//   reference path's proxy too), the RMS √((αx² + αy²)/2) for the
//   anisotropic models;
// - R: the mirror of v about n, or, for an anisotropic lobe, about a normal
//   bent towards the plane across the stretched direction (the bent
//   reflection vector; strength |αx − αy| / (αx + αy), faded in below r = 0.2);
// - (scale, bias): the directional-albedo tables (environment/albedo_table.rs).
// Intensity and yaw are applied at lookup: changing them re-filters nothing.
// Where this departs from the reference is measured (docs/environment.md).

// Irradiance E(d) on an equirectangular grid (environment/prefilter.rs).
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_IRRADIANCE) var irradiance_map: texture_2d<f32>;
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_PREFILTERED) var prefiltered_radiance: texture_2d<f32>;
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_PREFILTERED_SAMPLER) var prefiltered_sampler: sampler;
@group(FULLSCREEN_GROUP) @binding(IBL_BINDING_ALBEDO_TABLE) var<storage, read> albedo_table: array<vec2<f32>>;

// E(d) for a unit source-map direction d (before intensity), bilinear;
// the map's rows sit at θ = π·row/(IRRADIANCE_HEIGHT − 1), poles included
// (mirror of IrradianceMap::irradiance).
fn ibl_irradiance(d: vec3<f32>) -> vec3<f32> {
    let uv = equirect_uv(d);
    let rows = f32(IRRADIANCE_HEIGHT);
    let v = (uv.y * (rows - 1.0) + 0.5) / rows;
    return textureSampleLevel(irradiance_map, prefiltered_sampler, vec2<f32>(uv.x, v), 0.0).rgb;
}

fn ibl_albedo_entry(slice: u32, j: u32, i: u32) -> vec2<f32> {
    return albedo_table[(slice * ALBEDO_TABLE_ROUGHNESSES + j) * ALBEDO_TABLE_COSINES + i];
}

// Bilinear lookup of one slice (mirror of AlbedoTable::lookup).
fn ibl_albedo_slice(slice: u32, nv: f32, r: f32) -> vec2<f32> {
    let x = clamp(nv * f32(ALBEDO_TABLE_COSINES) - 0.5, 0.0, f32(ALBEDO_TABLE_COSINES - 1u));
    let y = clamp(r * f32(ALBEDO_TABLE_ROUGHNESSES - 1u), 0.0, f32(ALBEDO_TABLE_ROUGHNESSES - 1u));
    let i0 = u32(x);
    let j0 = u32(y);
    let i1 = min(i0 + 1u, ALBEDO_TABLE_COSINES - 1u);
    let j1 = min(j0 + 1u, ALBEDO_TABLE_ROUGHNESSES - 1u);
    let fx = x - f32(i0);
    let fy = y - f32(j0);
    let low = mix(ibl_albedo_entry(slice, j0, i0), ibl_albedo_entry(slice, j0, i1), fx);
    let high = mix(ibl_albedo_entry(slice, j1, i0), ibl_albedo_entry(slice, j1, i1), fx);
    return mix(low, high, fy);
}

// The albedo lookups of each kind of model (material_models/albedo_slices.rs);
// ibl_specular_albedo (generated: environment/albedo_table.rs) calls each
// model's kind on its slices.

// One slice, linear in ks.
fn ibl_albedo_linear(p: BrdfParams, slice: u32, nv: f32, r: f32) -> vec3<f32> {
    return p.specular * ibl_albedo_slice(slice, nv, r).x;
}

// The slices around F0 = ((n − 1)/(n + 1))², interpolated linearly (mirror
// of albedo_table::fresnel_position).
fn ibl_albedo_fresnel_f0(p: BrdfParams, slice: u32, nv: f32, r: f32) -> vec3<f32> {
    let root = (p.n - 1.0) / (p.n + 1.0);
    let f0s = ALBEDO_TABLE_F0;
    let last = ALBEDO_TABLE_FRESNEL_SLICES - 1u;
    let f0 = clamp(root * root, f0s[0], f0s[last]);
    var k = 0u;
    for (var i = 1u; i < last; i++) {
        if f0 >= f0s[i] { k = i; }
    }
    let w = (f0 - f0s[k]) / (f0s[k + 1u] - f0s[k]);
    let scale = mix(ibl_albedo_slice(slice + k, nv, r).x,
        ibl_albedo_slice(slice + k + 1u, nv, r).x, w);
    return p.specular * scale;
}

// The 1992 slice, or the bounded one after it.
fn ibl_albedo_ward_variants(p: BrdfParams, slice: u32, nv: f32, r: f32) -> vec3<f32> {
    let variant = select(0u, 1u, p.variant == WARD_VARIANT_BOUNDED);
    return p.specular * ibl_albedo_slice(slice + variant, nv, r).x;
}

// Schlick's Fresnel: ks · scale + bias, compensated for multiple scattering
// where the variant says.
fn ibl_albedo_schlick(p: BrdfParams, slice: u32, nv: f32, r: f32) -> vec3<f32> {
    let e = ibl_albedo_slice(slice, nv, r);
    let albedo = p.specular * e.x + vec3<f32>(e.y);
    if p.variant == GGX_VARIANT_MULTISCATTER {
        // The compensation with this path's own E (the table at
        // F0 = 1, scale + bias; Fdez-Agüera 2019), so F0 = 1
        // reflects exactly what arrives.
        let single = e.x + e.y;
        let f0 = clamp(p.specular, vec3<f32>(0.0), vec3<f32>(1.0));
        return albedo * (vec3<f32>(1.0) + f0 * ((1.0 - single) / single));
    }
    return albedo;
}

// The reflection normal: n, bent for an anisotropic lobe (eye space).
fn ibl_reflection_normal(n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>, alpha: vec2<f32>, r: f32) -> vec3<f32> {
    let total = alpha.x + alpha.y;
    if !(total > 0.0) || dot(t, t) < 0.5 || dot(b, b) < 0.5 {
        return n;
    }
    let strength = abs(alpha.x - alpha.y) / total * min(5.0 * r, 1.0);
    // The lobe is stretched along the rougher direction.
    let stretched = select(b, t, alpha.x >= alpha.y);
    let across = cross(stretched, v);
    let bent = cross(across, stretched);
    if dot(bent, bent) < 1e-12 {
        return n;
    }
    return normalize(mix(n, normalize(bent), strength));
}

// Environment light at a surface (eye space; v towards the eye), intensity applied.
fn ibl_prefiltered_surface(p_in: BrdfParams, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    if p_in.model == MATERIAL_UNSHADED {
        return vec3<f32>(0.0);
    }
    let p = brdf_clamp_params(p_in);
    let diffuse = p.diffuse / PI * ibl_irradiance(environment_source_direction(eye_to_world(n)));
    let alpha = brdf_sampling_alpha(p);
    // A model without a specular lobe has width 0 (its table row).
    if !(alpha.x > 0.0) {
        return environment.intensity * diffuse;
    }
    // The RMS width (see albedo_table.rs); r = √α.
    let r = clamp(sqrt(sqrt(0.5 * (alpha.x * alpha.x + alpha.y * alpha.y))), 0.0, 1.0);
    let nv = max(dot(n, v), BRDF_MIN_COSINE);
    let reflection_normal = ibl_reflection_normal(n, t, b, v, alpha, r);
    let mirror = 2.0 * dot(v, reflection_normal) * reflection_normal - v;
    let uv = equirect_uv(environment_source_direction(eye_to_world(mirror)));
    let lod = r * f32(PREFILTER_LEVELS - 1u);
    let specular = textureSampleLevel(prefiltered_radiance, prefiltered_sampler, uv, lod).rgb;
    return environment.intensity * (diffuse + specular * ibl_specular_albedo(p, nv, r));
}

// The prefiltered environment light of g-buffer surface s.
fn ibl_prefiltered_at(s: GbufferSurface) -> vec3<f32> {
    var t = vec3<f32>(0.0);
    var b = vec3<f32>(0.0);
    if surface_has_tangent(s) {
        t = surface_tangent(s);
        b = surface_bitangent(s);
    }
    return ibl_prefiltered_surface(surface_brdf_params(s), s.normal, t, b, normalize(-s.position));
}

// The environment seen along pixel's view ray (the background).
fn ibl_background(pixel: vec2<i32>) -> vec3<f32> {
    let ndc = ndc_from_pixel(reconstruct, vec2<f32>(pixel) + 0.5);
    let ray = normalize(eye_from_ndc(reconstruct, ndc, -1.0));
    return environment_radiance(eye_to_world(ray));
}
