use std::f64::consts::PI;
use std::path::Path;

use super::sampling::luminance;
use super::sky::{SKY_SUN_RADIANCE, SKY_SUN_RADIUS_DEG};
use super::*;
use crate::loading::TextureLimits;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// The message of an error `result` must be.
fn error_text<T: std::fmt::Debug, E: std::fmt::Display>(
    result: std::result::Result<T, E>,
) -> std::result::Result<String, String> {
    match result {
        Ok(value) => Err(format!("expected an error, got {value:?}")),
        Err(error) => Ok(error.to_string()),
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The radical inverse in `base` (Halton), for well-spread test samples.
fn radical_inverse(mut i: u64, base: u64) -> f64 {
    let (mut result, mut scale) = (0.0, 1.0 / base as f64);
    while i > 0 {
        result += (i % base) as f64 * scale;
        i /= base;
        scale /= base as f64;
    }
    result
}

/// The procedural sky's map.
fn sky() -> std::result::Result<EnvironmentMap, crate::error::RendererError> {
    EnvironmentMap::from_source(
        &EnvironmentSource::Sky,
        &TextureLimits::default(),
        &mut Vec::new(),
    )
}

/// The direction through the centre of texel (column, row).
fn texel_centre(map: &EnvironmentMap, column: u32, row: u32) -> [f64; 3] {
    uv_to_direction(
        (f64::from(column) + 0.5) / f64::from(map.width),
        (f64::from(row) + 0.5) / f64::from(map.height),
    )
}

/// Fails unless one of `warnings` contains every one of `words`.
fn assert_warned(warnings: &[String], words: [&str; 2]) {
    assert!(
        warnings.iter().any(|w| words.iter().all(|x| w.contains(x))),
        "no warning says {words:?}: {warnings:?}"
    );
}

#[test]
fn the_equirectangular_mapping_follows_the_design_and_round_trips() -> TestResult {
    let close =
        |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
    assert!(
        close(direction_to_uv([0.0, 0.0, -1.0]), (0.5, 0.5)),
        "−z is the centre"
    );
    assert!(
        close(direction_to_uv([1.0, 0.0, 0.0]), (0.75, 0.5)),
        "+x is u = 3/4"
    );
    assert_eq!(direction_to_uv([0.0, 1.0, 0.0]).1, 0.0, "+y is the top row");
    assert_eq!(
        direction_to_uv([0.0, -1.0, 0.0]).1,
        1.0,
        "−y is the bottom row"
    );
    for i in 0..500 {
        let (u, v) = (radical_inverse(i, 2), 0.01 + 0.98 * radical_inverse(i, 3));
        let w = uv_to_direction(u, v);
        assert!((dot(w, w) - 1.0).abs() < 1e-12);
        let (u2, v2) = direction_to_uv(w);
        assert!(
            ((u - u2).abs() < 1e-9 || (u - u2).abs() > 1.0 - 1e-9) && (v - v2).abs() < 1e-9,
            "({u}, {v}) → {w:?} → ({u2}, {v2})"
        );
    }
    Ok(())
}

#[test]
fn sources_parse_and_bad_values_name_themselves() -> TestResult {
    assert_eq!(
        EnvironmentSource::parse("uniform").ok(),
        Some(EnvironmentSource::Uniform([1.0; 3]))
    );
    assert_eq!(
        EnvironmentSource::parse("uniform:0.5,1,2").ok(),
        Some(EnvironmentSource::Uniform([0.5, 1.0, 2.0]))
    );
    assert_eq!(
        EnvironmentSource::parse("sky").ok(),
        Some(EnvironmentSource::Sky)
    );
    assert_eq!(
        EnvironmentSource::parse("/maps/Studio.EXR").ok(),
        Some(EnvironmentSource::File("/maps/Studio.EXR".into()))
    );
    for bad in [
        "uniform:1,2",
        "uniform:1,2,-3",
        "uniform:1,nan,1",
        "uniform:1,2,3,4",
        "studio.png",
        "night",
    ] {
        let error = error_text(EnvironmentSource::parse(bad))?;
        assert!(error.contains(bad), "{bad}: {error}");
    }
    let negative = Environment {
        intensity: -1.0,
        ..Environment::default()
    };
    assert!(error_text(negative.validate())?.contains("intensity"));
    let nan = Environment {
        rotation_deg: f32::NAN,
        ..Environment::default()
    };
    assert!(error_text(nan.validate())?.contains("rotation"));
    Ok(())
}

/// Σ pdf · Ω over the texels is 1, every texel's density is what `pdf`
/// says, and drawn directions fall in texels as often as their
/// probability: the sky's sun (0.03 % of the sphere's solid angle, half its
/// power) gets most samples.
#[test]
fn the_sampling_density_integrates_to_one_and_matches_the_draws() -> TestResult {
    let map = sky()?;
    let distribution = EnvironmentDistribution::new(&map);
    let mut integral = 0.0;
    for row in 0..map.height {
        for column in 0..map.width {
            let centre = texel_centre(&map, column, row);
            integral += distribution.pdf(&map, centre) * map.texel_solid_angle(row);
        }
    }
    assert!((integral - 1.0).abs() < 1e-9, "∫ pdf = {integral}");

    let draws = 1 << 16;
    let sun_cos = SKY_SUN_RADIUS_DEG.to_radians().cos();
    let (mut in_sun, mut expected_sun) = (0usize, 0.0);
    for row in 0..map.height {
        for column in 0..map.width {
            let centre = texel_centre(&map, column, row);
            if dot(centre, SKY_SUN_DIRECTION) > sun_cos {
                expected_sun += distribution.pdf(&map, centre) * map.texel_solid_angle(row);
            }
        }
    }
    for i in 0..draws {
        let sample = distribution.sample(&map, radical_inverse(i, 2), radical_inverse(i, 3));
        let w = sample.direction;
        assert!(
            (dot(w, w) - 1.0).abs() < 1e-9,
            "draw {i}: {w:?} is not a unit vector"
        );
        let pdf = distribution.pdf(&map, w);
        assert!(
            (sample.pdf - pdf).abs() <= 1e-12 * pdf.max(1.0),
            "draw {i}: pdf {} but pdf() says {pdf}",
            sample.pdf
        );
        let (column, row) = map.texel_of(w);
        let centre = texel_centre(&map, column, row);
        in_sun += usize::from(dot(centre, SKY_SUN_DIRECTION) > sun_cos);
    }
    let observed = in_sun as f64 / draws as f64;
    assert!(
        expected_sun > 0.4,
        "the sun holds about half the power: {expected_sun}"
    );
    assert!(
        (observed - expected_sun).abs() < 0.005,
        "{observed} of the draws land in the sun, its probability is {expected_sun}"
    );
    Ok(())
}

/// The sky's sun carries its disc's power (radiance × solid angle, within
/// 2 %: the rim is antialiased), and the map spans more than 2.5 decades.
#[test]
fn the_sky_has_its_sun_and_a_high_dynamic_range() -> TestResult {
    let map = sky()?;
    assert_eq!((map.width, map.height), (SKY_WIDTH, SKY_HEIGHT));
    let near_sun = (SKY_SUN_RADIUS_DEG + 1.5).to_radians().cos();
    let mut sun_power = 0.0;
    let (mut max, mut min_above) = (0.0f64, f64::MAX);
    for row in 0..map.height {
        for column in 0..map.width {
            let centre = texel_centre(&map, column, row);
            let l = luminance(map.texel(column, row));
            max = max.max(l);
            if centre[1] > 0.1 {
                min_above = min_above.min(l);
            }
            if dot(centre, SKY_SUN_DIRECTION) > near_sun {
                let sky = luminance(sky_radiance_without_sun(centre));
                sun_power += (l - sky) * map.texel_solid_angle(row);
            }
        }
    }
    let radius = SKY_SUN_RADIUS_DEG.to_radians();
    let disc = 2.0 * PI * (1.0 - radius.cos()) * luminance(SKY_SUN_RADIANCE);
    let disc_less_sky = disc
        - 2.0 * PI * (1.0 - radius.cos()) * luminance(sky_radiance_without_sun(SKY_SUN_DIRECTION));
    assert!(
        (sun_power / disc_less_sky - 1.0).abs() < 0.02,
        "sun power on the map {sun_power}, disc {disc_less_sky}"
    );
    assert!(max / min_above > 300.0, "dynamic range {max} / {min_above}");
    Ok(())
}

/// The sky just outside the sun's disc from `w`, on the side away from
/// the zenith (the glow at the rim): what the sky would be without the sun.
fn sky_radiance_without_sun(w: [f64; 3]) -> [f64; 3] {
    let r = (SKY_SUN_RADIUS_DEG + 0.05).to_radians();
    let down = [0.0, -1.0, 0.0];
    let along = dot(down, SKY_SUN_DIRECTION);
    let p = [0, 1, 2].map(|i| down[i] - along * SKY_SUN_DIRECTION[i]);
    let len = dot(p, p).sqrt();
    let off = [0, 1, 2].map(|i| SKY_SUN_DIRECTION[i] * r.cos() + p[i] / len * r.sin());
    let _ = w;
    sky_radiance(off)
}

fn write_hdr(
    path: &Path,
    width: u32,
    height: u32,
    texel: impl Fn(u32, u32) -> [f32; 3],
) -> TestResult {
    let pixels: Vec<image::Rgb<f32>> = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| image::Rgb(texel(x, y)))
        .collect();
    let file = std::fs::File::create(path)?;
    image::codecs::hdr::HdrEncoder::new(file).encode(&pixels, width as usize, height as usize)?;
    Ok(())
}

#[test]
fn hdr_and_exr_files_load_and_bad_files_name_the_file_and_cause() -> TestResult {
    let temp = tempfile::tempdir()?;
    let dir = temp.path();
    let hdr = dir.join("ramp.hdr");
    write_hdr(&hdr, 8, 4, |x, y| [x as f32, y as f32 * 0.5, 100.0])?;
    let map = EnvironmentMap::from_source(
        &EnvironmentSource::File(hdr.clone()),
        &TextureLimits::default(),
        &mut Vec::new(),
    )?;
    assert_eq!((map.width, map.height), (8, 4));
    let texel = map.texel(5, 3);
    // RGBE keeps 8 bits of mantissa per texel (shared exponent 100).
    assert!(
        (texel[0] - 5.0).abs() < 0.5 && (texel[2] - 100.0).abs() < 1.0,
        "{texel:?}"
    );

    let exr = dir.join("nan.exr");
    let mut image = image::Rgb32FImage::new(4, 2);
    image.put_pixel(1, 0, image::Rgb([f32::NAN, 2.0, f32::INFINITY]));
    image.put_pixel(2, 1, image::Rgb([3.0, -1.0, 0.5]));
    image::DynamicImage::ImageRgb32F(image).save(&exr)?;
    let mut warnings = Vec::new();
    let map = EnvironmentMap::load(&exr, &TextureLimits::default(), &mut warnings)?;
    assert_eq!(map.texel(1, 0), [0.0, 2.0, 0.0]);
    assert_eq!(map.texel(2, 1), [3.0, 0.0, 0.5]);
    assert_warned(&warnings, ["nan.exr", "3 texel"]);

    let wide = dir.join("wide.hdr");
    write_hdr(&wide, 4096, 8, |_, _| [1.0; 3])?;
    let mut warnings = Vec::new();
    let map = EnvironmentMap::load(&wide, &TextureLimits::default(), &mut warnings)?;
    assert_eq!(map.width, MAX_ENVIRONMENT_WIDTH);
    assert_warned(&warnings, ["wide.hdr", "downscaled"]);

    let png = dir.join("picture.hdr");
    image::RgbImage::new(2, 2).save_with_format(&png, image::ImageFormat::Png)?;
    // A header that claims 65535×65535 texels over 16 bytes of data (the
    // corpus's `hdr_65535x65535_header.hdr` in kind): refused, never
    // allocated.
    let huge = dir.join("huge_header.hdr");
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 65535 +X 65535\n".to_vec();
    bytes.extend([0u8; 16]);
    std::fs::write(&huge, bytes)?;
    let empty = dir.join("empty.exr");
    std::fs::write(&empty, b"")?;
    let missing = dir.join("missing.hdr");
    for (path, cause) in [
        (&png, "not an HDR environment format"),
        (&empty, "empty file"),
        (&missing, "cannot open"),
    ] {
        let error = error_text(EnvironmentMap::load(
            path,
            &TextureLimits::default(),
            &mut Vec::new(),
        ))?;
        assert!(
            error.contains(&path.display().to_string()) && error.contains(cause),
            "{}: {error}",
            path.display()
        );
    }
    let error = error_text(EnvironmentMap::load(
        &huge,
        &TextureLimits::default(),
        &mut Vec::new(),
    ))?;
    assert!(
        error.contains("huge_header.hdr"),
        "the error does not name the file: {error}"
    );
    Ok(())
}

/// The quadrature under a uniform environment of radiance L gives
/// L × the directional albedo (the white furnace identity, DESIGN.md
/// §3.8): kd for Lambertian, and `energy::directional_albedo` for a glossy
/// GGX; rotating a uniform environment changes nothing, rotating the sky
/// moves its sun.
#[test]
fn quadrature_under_a_uniform_environment_is_the_directional_albedo() -> TestResult {
    use crate::brdf_params::BrdfParams;
    use crate::reference::energy::directional_albedo;
    use crate::reference::environment::{ShadingFrame, reflected_radiance};
    use crate::scene::{MaterialModel, Param};
    use glam::DVec3;

    let environment = Environment {
        source: EnvironmentSource::Uniform([2.0; 3]),
        intensity: 0.5,
        rotation_deg: 30.0,
        background: false,
        path: crate::environment::IblPath::Reference,
        ..Environment::default()
    };
    let map = EnvironmentMap::uniform([2.0; 3]);
    let theta: f64 = 0.6;
    let frame = ShadingFrame {
        n: DVec3::Y,
        t: DVec3::X,
        b: DVec3::NEG_Z,
        v: DVec3::new(theta.sin(), theta.cos(), 0.0),
    };
    let lambert =
        BrdfParams::defaults(MaterialModel::Lambertian).with(Param::Diffuse, [0.8, 0.5, 0.2]);
    let got = reflected_radiance(&lambert, frame, &environment, &map, 256);
    for (channel, want) in [0.8, 0.5, 0.2].into_iter().enumerate() {
        assert!((got[channel] - want).abs() < 1e-4, "Lambertian: {got:?}");
    }
    let ggx = BrdfParams::defaults(MaterialModel::Ggx)
        .with(Param::AlphaX, [0.5; 3])
        .with(Param::AlphaY, [0.5; 3]);
    let got = reflected_radiance(&ggx, frame, &environment, &map, 512);
    let want = directional_albedo(&ggx, theta, 512);
    assert!(
        (0..3).all(|c| (got[c] - want[c]).abs() < 2e-3 * want[c].max(1e-3)),
        "GGX α 0.5 at θ 0.6: quadrature {got:?}, albedo {want:?}"
    );
    Ok(())
}

/// The GPU's normalization (issue 26, part 5): a map at or below
/// `MAX_NORMALIZED_RADIANCE` keeps a scale of 1 (its images are unchanged);
/// a brighter one gets the least power of two that brings its brightest
/// texel to at most that, up to f32's largest texel, and stays finite.
#[test]
fn the_radiance_scale_is_one_below_the_bound_and_a_power_of_two_above() {
    use super::map::MAX_NORMALIZED_RADIANCE;
    assert_eq!(
        crate::environment::EnvironmentMap::sky().radiance_scale(),
        1.0,
        "the sky"
    );
    assert_eq!(EnvironmentMap::uniform([1.0; 3]).radiance_scale(), 1.0);
    let at_bound = EnvironmentMap::uniform([MAX_NORMALIZED_RADIANCE, 0.0, 1.0]);
    assert_eq!(at_bound.radiance_scale(), 1.0);
    for brightest in [MAX_NORMALIZED_RADIANCE * 1.001, 1.0e6, 3.0e38, f32::MAX] {
        let map = EnvironmentMap::uniform([0.5, brightest, 2.0]);
        let scale = map.radiance_scale();
        assert!(
            scale.is_finite() && scale > 1.0,
            "{brightest}: scale {scale}"
        );
        assert_eq!(
            scale.log2().fract(),
            0.0,
            "{brightest}: {scale} is a power of two"
        );
        let normalized = map.normalized(scale).texels[0][1];
        assert!(
            normalized <= MAX_NORMALIZED_RADIANCE && normalized > MAX_NORMALIZED_RADIANCE / 2.0,
            "{brightest} / {scale} = {normalized}: not the least power of two"
        );
    }
}
