//! Built-in textures: shape, determinism, value ranges, seamless tiling, and
//! an optional PNG dump (`UBERSHADE_DUMP_TEXTURES=1`) for looking at them.

use super::*;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// Every built-in texture, generated once.
fn all() -> std::result::Result<Vec<TextureImage>, String> {
    BUILTIN_TEXTURES
        .iter()
        .map(|name| builtin_texture(name).ok_or_else(|| format!("{name} is listed but unknown")))
        .collect()
}

/// Red channel of pixel `(x, y)`.
fn red(t: &TextureImage, x: u32, y: u32) -> u8 {
    t.rgba8[((y * t.width + x) * 4) as usize]
}

#[test]
fn every_listed_texture_exists_with_its_size() -> TestResult {
    for t in all()? {
        assert_eq!(
            (t.width, t.height),
            (TEXTURE_SIZE, TEXTURE_SIZE),
            "{}",
            t.source
        );
        assert_eq!(
            t.rgba8.len(),
            (TEXTURE_SIZE * TEXTURE_SIZE * 4) as usize,
            "{}",
            t.source
        );
        assert!(
            t.rgba8.chunks_exact(4).all(|p| p[3] == 255),
            "{}: opaque",
            t.source
        );
        // Not a flat image: the pattern must vary.
        let (lo, hi) = t
            .rgba8
            .iter()
            .fold((255, 0), |(lo, hi), b| (lo.min(*b), hi.max(*b)));
        assert!(hi > lo, "{}: constant", t.source);
    }
    assert!(builtin_texture("no-such-texture").is_none());
    Ok(())
}

#[test]
fn textures_are_deterministic_and_named() {
    for name in BUILTIN_TEXTURES {
        let (a, b) = (builtin_texture(name), builtin_texture(name));
        assert!(a.is_some() && a == b, "{name}");
        if let Some(t) = a {
            assert_eq!(t.source, TextureSource::Builtin((*name).to_owned()));
        }
    }
}

#[test]
fn scalar_textures_stay_in_their_ranges() -> TestResult {
    let range = |name: &str| -> std::result::Result<(u8, u8), String> {
        let t = builtin_texture(name).ok_or(name.to_owned())?;
        assert!(
            t.rgba8
                .chunks_exact(4)
                .all(|p| p[0] == p[1] && p[1] == p[2]),
            "{name}: grey"
        );
        Ok(t.rgba8
            .iter()
            .step_by(4)
            .fold((255, 0), |(lo, hi), b| (lo.min(*b), hi.max(*b))))
    };
    // Ward α / Cook-Torrance m: 0.05..0.6 → bytes 13..153.
    assert_eq!(range("roughness-stripes")?, (13, 153));
    // Blinn-Phong exponent / 255: 0.05..1.
    let (lo, hi) = range("exponent-ramp")?;
    assert!(
        (13..=14).contains(&lo) && hi >= 250,
        "exponent-ramp {lo}..{hi}"
    );
    // Cook-Torrance n / 255: whole n from 2 to 5.
    assert_eq!(range("ior-ramp")?, (2, 5));
    for name in BUILTIN_TEXTURES {
        assert_eq!(
            is_scalar_texture(name),
            name.ends_with("-stripes") || name.ends_with("-ramp")
        );
    }
    Ok(())
}

#[test]
fn patterns_are_periodic_so_textures_tile() -> TestResult {
    // Sample each pattern at u, v and one period away in each direction:
    // the bytes must agree (up to f32 rounding of u ± 1 at hard edges).
    for name in BUILTIN_TEXTURES {
        let pattern = pattern(name).ok_or(*name)?;
        let mut mismatched = 0;
        for k in 0..4000 {
            let u = (k as f32 * 0.618_034).fract();
            let v = (k as f32 * 0.414_214 + 0.1).fract();
            let here = pattern(u, v).map(to_byte);
            for (du, dv) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
                let there = pattern(u + du, v + dv).map(to_byte);
                if here.iter().zip(there).any(|(a, b)| a.abs_diff(b) > 2) {
                    mismatched += 1;
                }
            }
        }
        assert!(
            mismatched <= 4,
            "{name}: {mismatched} of 16000 samples break the period"
        );
    }
    Ok(())
}

#[test]
fn brushed_streaks_run_along_u() -> TestResult {
    let t = builtin_texture("brushed").ok_or("brushed")?;
    let along_u = (1..t.width).map(|x| red(&t, x, 100).abs_diff(red(&t, x - 1, 100)) as u32);
    let along_v = (1..t.height).map(|y| red(&t, 100, y).abs_diff(red(&t, 100, y - 1)) as u32);
    let (du, dv): (u32, u32) = (along_u.sum(), along_v.sum());
    assert!(
        dv > 4 * du,
        "streaks should vary across v ({dv}) far more than along u ({du})"
    );
    Ok(())
}

/// Writes every texture to `temp_dir()/ubershade-<name>.png` (and a 2 × 2
/// tiled copy) when `UBERSHADE_DUMP_TEXTURES` is set, to look at them.
#[test]
fn dump_textures_when_asked() -> TestResult {
    if std::env::var_os("UBERSHADE_DUMP_TEXTURES").is_none() {
        return Ok(());
    }
    for t in all()? {
        let TextureSource::Builtin(name) = &t.source else {
            continue;
        };
        let dir = std::env::temp_dir();
        let (w, h) = (t.width, t.height);
        image::save_buffer(
            dir.join(format!("ubershade-{name}.png")),
            &t.rgba8,
            w,
            h,
            image::ColorType::Rgba8,
        )?;
        let tiled = image::RgbaImage::from_fn(2 * w, 2 * h, |x, y| {
            let i = (((y % h) * w + x % w) * 4) as usize;
            image::Rgba([t.rgba8[i], t.rgba8[i + 1], t.rgba8[i + 2], 255])
        });
        tiled.save(dir.join(format!("ubershade-{name}-tiled.png")))?;
        println!(
            "wrote {}",
            dir.join(format!("ubershade-{name}.png")).display()
        );
    }
    Ok(())
}
