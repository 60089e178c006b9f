// color.wgsl — colour encoding of the output texture. The output format is
// a plain Rgba8Unorm holding sRGB-encoded values (so PNG files and egui,
// which expects gamma-encoded texels, read the bytes as they are, on every
// backend: GL cannot reinterpret an *Srgb texture as Unorm).

// IEC 61966-2-1 encode of a linear value, clamped to [0, 1].
fn linear_to_srgb(linear: vec3<f32>) -> vec3<f32> {
    let x = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let power = (1.0 + SRGB_OFFSET) * pow(x, vec3<f32>(1.0 / SRGB_GAMMA)) - SRGB_OFFSET;
    return select(power, x * SRGB_LINEAR_SLOPE, x <= vec3<f32>(SRGB_ENCODE_THRESHOLD));
}
