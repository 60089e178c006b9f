//! Built-in procedural textures: the colour and scalar maps the built-in
//! scenes bind, generated deterministically from a name (no files, no noise
//! crate). Each comes back as a [`TextureImage`] with
//! [`TextureSource::Builtin`], so a scene file can name it again.
//!
//! # Conventions
//! - Every texture is [`TEXTURE_SIZE`]² and tiles seamlessly in both
//!   directions. Pixel `(x, y)` samples the pattern at `u = (x + ½) / size`,
//!   `v = (y + ½) / size`; row 0 (the top) is `v ≈ 0`, as in
//!   [`crate::primitives`].
//! - Colour textures ([`is_scalar_texture`] false) hold sRGB-encoded bytes.
//!   Scalar textures hold linear values in red (copied to green and blue so
//!   they preview as grey; alpha is 255): bind them to the "replaces" slots of
//!   DESIGN.md §3.3, which read the red channel.

mod noise;
#[cfg(test)]
#[path = "tests/procedural.rs"]
mod tests;

use crate::scene::{TextureImage, TextureSource};
use noise::{fbm, hash01, noise, smoothstep};

/// Width and height of every built-in texture, in pixels.
pub const TEXTURE_SIZE: u32 = 512;

/// Names of all built-in textures, for [`builtin_texture`]:
/// - colour (sRGB): `checker` (two-tone 8 × 8, for the ground), `bricks`,
///   `wood` (grain rings), `marble`, `brushed` (fine grey streaks along `u`,
///   meant for a specular slot);
/// - scalar (linear, red): `roughness-stripes` (eight smooth bands of
///   0.05–0.6 for Ward α or Cook-Torrance m), `exponent-ramp` (0.05–1 for the
///   Blinn-Phong exponent × 255, i.e. 13–255), `ior-ramp` (Cook-Torrance
///   n × 255 in bands n = 2, 3, 4, 5, see below).
///
/// About `ior-ramp`: the n slot reads `value × 255` from an 8-bit texel, so
/// only whole indices of refraction can be stored; 1.2–1.9 cannot. The
/// texture therefore holds the whole values 2–5 (normal-incidence Fresnel
/// 0.11, 0.25, 0.36, 0.44): four clearly different reflectances. Use the n
/// uniform for glass-like 1.5.
pub const BUILTIN_TEXTURES: &[&str] = &[
    "checker",
    "bricks",
    "wood",
    "marble",
    "brushed",
    "roughness-stripes",
    "exponent-ramp",
    "ior-ramp",
];

/// Whether the built-in texture `name` is a linear scalar map (as opposed to
/// an sRGB colour map). `false` for unknown names.
pub fn is_scalar_texture(name: &str) -> bool {
    matches!(name, "roughness-stripes" | "exponent-ramp" | "ior-ramp")
}

/// The built-in texture `name` (one of [`BUILTIN_TEXTURES`]), or `None` for
/// an unknown name. The same name always gives the same bytes.
pub fn builtin_texture(name: &str) -> Option<TextureImage> {
    let pattern = pattern(name)?;
    let size = TEXTURE_SIZE;
    let mut rgba8 = Vec::with_capacity((size * size * 4) as usize);
    for y in 0..size {
        for x in 0..size {
            let u = (x as f32 + 0.5) / size as f32;
            let v = (y as f32 + 0.5) / size as f32;
            let [r, g, b] = pattern(u, v);
            rgba8.extend([to_byte(r), to_byte(g), to_byte(b), 255]);
        }
    }
    Some(TextureImage {
        source: TextureSource::Builtin(name.to_owned()),
        width: size,
        height: size,
        rgba8,
    })
}

/// A pattern: `(u, v)` → RGB in `[0, 1]` (sRGB-encoded for colour textures,
/// linear for scalar ones), periodic with period 1 in `u` and `v`.
type Pattern = fn(f32, f32) -> [f32; 3];

/// The pattern behind the built-in texture `name`.
fn pattern(name: &str) -> Option<Pattern> {
    Some(match name {
        "checker" => checker,
        "bricks" => bricks,
        "wood" => wood,
        "marble" => marble,
        "brushed" => |u, v| grey(brushed(u, v)),
        "roughness-stripes" => |u, _| grey(roughness_stripes(u)),
        "exponent-ramp" => |u, _| grey(exponent_ramp(u)),
        "ior-ramp" => |u, _| grey(ior_ramp(u)),
        _ => return None,
    })
}

/// `[0, 1]` → byte, rounding to nearest.
fn to_byte(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn grey(x: f32) -> [f32; 3] {
    [x; 3]
}

fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
}

fn scale(c: [f32; 3], s: f32) -> [f32; 3] {
    c.map(|x| x * s)
}

/// 8 × 8 squares in two neutral tones (sRGB). The squares are exactly 64
/// pixels, so their edges fall on pixel borders and need no smoothing.
fn checker(u: f32, v: f32) -> [f32; 3] {
    const SQUARES: f32 = 8.0;
    let parity = ((u * SQUARES).floor() + (v * SQUARES).floor()).rem_euclid(2.0);
    if parity == 0.0 {
        [0.80, 0.80, 0.78]
    } else {
        [0.36, 0.37, 0.39]
    }
}

/// Running-bond bricks: 4 per row, 8 rows, mortar joints, per-brick hue.
fn bricks(u: f32, v: f32) -> [f32; 3] {
    const ROWS: f32 = 8.0;
    const PER_ROW: f32 = 4.0;
    const MORTAR: f32 = 0.06; // joint half-width, in row heights
    let y = v * ROWS;
    let row = y.floor();
    let x = u * PER_ROW + if row.rem_euclid(2.0) == 1.0 { 0.5 } else { 0.0 };
    let col = x.floor().rem_euclid(PER_ROW);
    // Distance to the nearest joint, in row heights (a brick is 2 rows wide).
    let dx = (x - x.floor()).min(x.ceil() - x) * (ROWS / PER_ROW) * 2.0;
    let dy = (y - row).min(row + 1.0 - y);
    let d = dx.min(dy);
    let px = ROWS / TEXTURE_SIZE as f32; // one pixel in row heights
    let in_brick = smoothstep(MORTAR - px, MORTAR + px, d);

    let (col, row) = (col as u32, row.rem_euclid(ROWS) as u32);
    let base = mix([0.55, 0.23, 0.15], [0.70, 0.36, 0.22], hash01(col, row, 7));
    let base = mix(base, [0.45, 0.20, 0.16], hash01(col, row, 8) * 0.5);
    let speckle = fbm(u, v, 32, 32, 3, 11);
    let grit = noise(u, v, 256, 256, 12);
    // Worn edges: slightly darker close to the mortar.
    let bevel = 0.82 + 0.18 * smoothstep(MORTAR, MORTAR + 0.12, d);
    let brick = scale(base, bevel * (0.80 + 0.30 * speckle + 0.10 * grit));
    let mortar = scale([0.70, 0.67, 0.62], 0.85 + 0.2 * fbm(u, v, 64, 64, 2, 13));
    mix(mortar, brick, in_brick)
}

/// Flat-sawn wood: growth rings as gently warped lines along `v`, each a
/// light early-wood band ending in a thin dark late-wood line, with fine
/// fibres and pores running along the grain.
fn wood(u: f32, v: f32) -> [f32; 3] {
    const RINGS: f32 = 11.0;
    let warp = 0.9 * (fbm(u, v, 2, 1, 3, 21) - 0.5) + 0.12 * (noise(u, v, 8, 3, 25) - 0.5);
    let r = u * RINGS + 2.5 * warp + 2.0 * fbm(u, 0.0, 3, 1, 2, 28);
    let t = r - r.floor();
    // Early wood darkens slowly across the ring; late wood is a thin band.
    let late = smoothstep(0.72, 0.9, t) * (1.0 - smoothstep(0.93, 1.0, t));
    let fibre = 0.6 * noise(u, v, 256, 6, 22) + 0.4 * noise(u, v, 512, 16, 23);
    let pores = smoothstep(0.78, 0.9, noise(u, v, 384, 48, 26)) * (0.4 + 0.6 * late);
    let ring_tone = hash01(r.floor().rem_euclid(RINGS) as u32, 0, 24);
    let light = mix([0.84, 0.64, 0.42], [0.78, 0.57, 0.36], ring_tone);
    let dark = [0.54, 0.33, 0.18];
    let tone = (0.25 * t + 0.75 * late + 0.12 * fibre).min(1.0);
    let c = mix(light, dark, tone);
    let c = mix(c, [0.40, 0.24, 0.13], 0.5 * pores);
    scale(c, 0.93 + 0.1 * fbm(u, v, 4, 2, 3, 27))
}

/// White marble: soft grey clouds and turbulent grey-green veins, with
/// fainter secondary veins that fade in and out.
fn marble(u: f32, v: f32) -> [f32; 3] {
    let turb = turbulence(u, v, 2, 6, 31);
    let phase = (2.0 * u + v) * std::f32::consts::TAU + 3.2 * turb;
    let vein = (1.0 - phase.sin().abs()).powf(9.0);
    let phase2 = (u - 3.0 * v) * std::f32::consts::TAU + 4.0 * turbulence(u, v, 3, 6, 32);
    let mask = smoothstep(0.45, 0.75, fbm(u, v, 3, 3, 3, 34));
    let vein2 = (1.0 - phase2.sin().abs()).powf(16.0) * mask;
    let cloud = fbm(u, v, 4, 4, 5, 33);
    let base = mix(
        [0.83, 0.83, 0.81],
        [0.96, 0.95, 0.93],
        smoothstep(0.25, 0.75, cloud),
    );
    let c = mix(base, [0.34, 0.38, 0.38], 0.8 * vein);
    mix(c, [0.55, 0.58, 0.58], 0.55 * vein2)
}

/// Sum of `octaves` layers of `|2·noise − 1|` (Perlin's "turbulence"), in
/// `[0, 1]`: creases where the noise crosses ½ give marble its veins.
fn turbulence(u: f32, v: f32, cells: u32, octaves: u32, seed: u32) -> f32 {
    let (mut sum, mut total) = (0.0, 0.0);
    for o in 0..octaves {
        let amplitude = 0.5_f32.powi(o as i32);
        let c = cells << o;
        sum += amplitude * (2.0 * noise(u, v, c, c, seed + o) - 1.0).abs();
        total += amplitude;
    }
    sum / total
}

/// Brushed metal: fine streaks running along `u` (sRGB grey, 0.45–0.8).
fn brushed(u: f32, v: f32) -> f32 {
    let streaks = 0.5 * noise(u, v, 6, 256, 41)
        + 0.3 * noise(u, v, 12, 512, 42)
        + 0.2 * noise(u, v, 3, 128, 43);
    let smudge = fbm(u, v, 3, 3, 3, 44);
    0.45 + 0.25 * streaks + 0.10 * smudge
}

/// Eight bands across `u` with α in 0.05–0.6 and soft borders; periodic,
/// so neighbours always differ and the wrap has no seam.
fn roughness_stripes(u: f32) -> f32 {
    const LEVELS: [f32; 8] = [0.05, 0.1, 0.2, 0.35, 0.6, 0.45, 0.3, 0.15];
    let x = u * LEVELS.len() as f32;
    let band = x.floor().rem_euclid(LEVELS.len() as f32) as usize % LEVELS.len();
    let next = (band + 1) % LEVELS.len();
    // Blend over the last 6% of each band into the next one.
    let t = smoothstep(0.94, 1.0, x - x.floor());
    LEVELS[band] + (LEVELS[next] - LEVELS[band]) * t
}

/// 0.05 → 1 → 0.05 across `u`, geometric (even steps in log exponent),
/// so the Blinn-Phong exponent (×255) spans about 13 to 255.
fn exponent_ramp(u: f32) -> f32 {
    let t = 1.0 - (2.0 * (u - u.floor()) - 1.0).abs();
    0.05 * 20.0_f32.powf(t)
}

/// Bands of n = 2, 3, 4, 5, 4, 3 across `u`, stored as n / 255.
fn ior_ramp(u: f32) -> f32 {
    const N: [f32; 6] = [2.0, 3.0, 4.0, 5.0, 4.0, 3.0];
    N[(u * N.len() as f32).floor().rem_euclid(N.len() as f32) as usize % N.len()] / 255.0
}
