//! Small deterministic building blocks for the procedural textures: an
//! integer hash, periodic value noise and its fractal sum. Everything is
//! periodic over the unit square, so textures built from it tile.

/// A well-mixed 32-bit hash of a lattice point and a seed (multiply-xorshift
/// finalizer; the constants are odd numbers with good avalanche behaviour).
fn hash(x: u32, y: u32, seed: u32) -> u32 {
    let mut h = x.wrapping_mul(0x8da6_b343)
        ^ y.wrapping_mul(0xd816_3841)
        ^ seed.wrapping_mul(0xcb1a_b31f).wrapping_add(0x9e37_79b9);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7feb_352d);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846c_a68b);
    h ^= h >> 16;
    h
}

/// [`hash`] as a float in `[0, 1)`.
pub(super) fn hash01(x: u32, y: u32, seed: u32) -> f32 {
    (hash(x, y, seed) >> 8) as f32 / (1u32 << 24) as f32
}

/// Hermite smoothstep of `x` between `e0` and `e1`, clamped to `[0, 1]`.
pub(super) fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Value noise in `[0, 1]` over a lattice of `cells_u` × `cells_v` cells
/// covering the unit square, wrapping at its edges (so it tiles). Quintic
/// interpolation keeps it smooth to the second derivative.
pub(super) fn noise(u: f32, v: f32, cells_u: u32, cells_v: u32, seed: u32) -> f32 {
    let (cu, cv) = (cells_u.max(1), cells_v.max(1));
    let (x, y) = (u * cu as f32, v * cv as f32);
    let (fx, fy) = (x.floor(), y.floor());
    let (tx, ty) = (fade(x - fx), fade(y - fy));
    let ix = (fx as i64).rem_euclid(i64::from(cu)) as u32;
    let iy = (fy as i64).rem_euclid(i64::from(cv)) as u32;
    let (jx, jy) = ((ix + 1) % cu, (iy + 1) % cv);
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    lerp(
        lerp(hash01(ix, iy, seed), hash01(jx, iy, seed), tx),
        lerp(hash01(ix, jy, seed), hash01(jx, jy, seed), tx),
        ty,
    )
}

/// `6t⁵ − 15t⁴ + 10t³`.
fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// Fractal sum of `octaves` layers of [`noise`], each with twice the cells
/// and half the amplitude of the previous one, normalized to `[0, 1]`.
pub(super) fn fbm(u: f32, v: f32, cells_u: u32, cells_v: u32, octaves: u32, seed: u32) -> f32 {
    let (mut sum, mut amplitude, mut total) = (0.0, 1.0, 0.0);
    for o in 0..octaves.max(1) {
        let scale = 1u32 << o.min(16);
        sum += amplitude
            * noise(
                u,
                v,
                cells_u.saturating_mul(scale),
                cells_v.saturating_mul(scale),
                seed.wrapping_add(o),
            );
        total += amplitude;
        amplitude *= 0.5;
    }
    sum / total
}
