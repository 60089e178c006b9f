// tonemap.wgsl — tone mapping of exposed linear radiance to [0, 1]
// (renderer/src/tonemap.rs owns the operators, their ids TONEMAP_* and the
// ACES fit's coefficients, and mirrors tonemap_channel in f64).

// One channel; a negative or NaN value maps to 0 (the NaN test is on the
// bits: WGSL lets a compiler assume no NaN in float comparisons), and values
// are capped at TONEMAP_MAX_INPUT (∞/∞ otherwise).
fn tonemap_channel(value: f32, op: u32) -> f32 {
    let is_nan = (bitcast<u32>(value) & 0x7fffffffu) > 0x7f800000u;
    let x = select(clamp(value, 0.0, TONEMAP_MAX_INPUT), 0.0, is_nan);
    var y = x;
    switch op {
        case TONEMAP_REINHARD: { y = x / (1.0 + x); }
        case TONEMAP_ACES: {
            y = x * (TONEMAP_ACES_A * x + TONEMAP_ACES_B) / (x * (TONEMAP_ACES_C * x + TONEMAP_ACES_D) + TONEMAP_ACES_E);
        }
        default: {}
    }
    return min(y, 1.0);
}

fn tonemap(linear: vec3<f32>, op: u32) -> vec3<f32> {
    return vec3<f32>(tonemap_channel(linear.r, op), tonemap_channel(linear.g, op), tonemap_channel(linear.b, op));
}
