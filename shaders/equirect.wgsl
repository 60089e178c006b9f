// equirect.wgsl — the equirectangular mapping of DESIGN.md §3.8 (mirror of
// environment::direction_to_uv / uv_to_direction): u = 0.5 + atan2(d.x, −d.z) / 2π,
// v = acos(d.y) / π, row 0 the zenith (+y).

fn equirect_uv(d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(0.5 + atan2(d.x, -d.z) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
}

// The unit direction of (u, v): the inverse of equirect_uv.
fn equirect_direction(uv: vec2<f32>) -> vec3<f32> {
    let theta = PI * uv.y;
    let phi = 2.0 * PI * (uv.x - 0.5);
    return vec3<f32>(sin(theta) * sin(phi), cos(theta), -sin(theta) * cos(phi));
}
