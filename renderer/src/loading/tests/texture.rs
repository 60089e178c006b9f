//! Unit tests of texture decoding and mip chains.
use super::*;

fn image(width: u32, height: u32, rgba8: Vec<u8>) -> TextureImage {
    TextureImage {
        source: TextureSource::Builtin("test".to_owned()),
        width,
        height,
        rgba8,
    }
}

#[test]
fn mip_chain_sizes_for_odd_image() {
    let levels = mip_chain(&image(5, 3, vec![7; 5 * 3 * 4]), false);
    let sizes: Vec<(u32, u32)> = levels.iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, vec![(5, 3), (2, 1), (1, 1)]);
    for level in &levels {
        assert_eq!(level.rgba8.len(), (level.width * level.height * 4) as usize);
        // A constant image stays constant at every level (weights sum to 1).
        assert!(level.rgba8.iter().all(|&v| v == 7), "{level:?}");
    }
}

#[test]
fn mip_chain_of_1x1_is_one_level() {
    assert_eq!(mip_chain(&image(1, 1, vec![1, 2, 3, 4]), true).len(), 1);
    assert_eq!(mip_chain(&image(8, 1, vec![0; 32]), true).len(), 4);
}

#[test]
fn srgb_black_white_averages_in_linear_light() {
    let pixels = vec![
        0, 0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 0,
    ];
    let srgb = mip_chain(&image(2, 2, pixels.clone()), true);
    let top = &srgb[1].rgba8;
    assert!((187..=188).contains(&top[0]), "sRGB average {top:?}");
    assert_eq!(top[0], top[1]);
    assert_eq!(top[3], 128, "alpha is averaged linearly");
    let linear = mip_chain(&image(2, 2, pixels), false);
    assert_eq!(linear[1].rgba8[0], 128);
}

#[test]
fn box_filter_covers_odd_columns_fractionally() {
    // 3×1 → 1×1: the exact box filter weights all three pixels by 1/3.
    let levels = mip_chain(
        &image(
            3,
            1,
            [0, 0, 0, 255, 90, 90, 90, 255, 180, 180, 180, 255].to_vec(),
        ),
        false,
    );
    assert_eq!(levels[1].rgba8[0], 90);
}

#[test]
fn decode_png_roundtrip_and_errors() -> Result<(), Box<dyn std::error::Error>> {
    let mut png = Vec::new();
    image::RgbImage::from_raw(2, 1, vec![255, 0, 0, 0, 0, 255])
        .ok_or("bad buffer")?
        .write_to(&mut Cursor::new(&mut png), ImageFormat::Png)?;
    let limits = TextureLimits::default();
    let mut warnings = Vec::new();
    let tex = decode_texture(
        &png,
        TextureSource::Builtin("mem".to_owned()),
        &limits,
        &mut warnings,
    )?;
    assert_eq!((tex.width, tex.height), (2, 1));
    assert_eq!(tex.rgba8, vec![255, 0, 0, 255, 0, 0, 255, 255]);

    let err = decode_texture(
        b"not an image",
        TextureSource::Builtin("junk".to_owned()),
        &limits,
        &mut warnings,
    );
    assert!(
        matches!(&err, Err(e) if e.to_string().contains("junk")),
        "{err:?}"
    );
    let err = decode_texture(
        &png[..png.len() / 2],
        TextureSource::Builtin("half".to_owned()),
        &limits,
        &mut warnings,
    );
    assert!(err.is_err());
    Ok(())
}

/// `image` encoded as a PNG and decoded as the texture `name` under
/// `limits` (warnings dropped).
fn decode_png(
    image: &DynamicImage,
    name: &str,
    limits: &TextureLimits,
) -> Result<TextureImage, Box<dyn std::error::Error>> {
    Ok(decode_texture(
        &encode(image, ImageFormat::Png)?,
        source(name),
        limits,
        &mut Vec::new(),
    )?)
}

fn encode(image: &DynamicImage, format: ImageFormat) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    image.write_to(&mut Cursor::new(&mut bytes), format)?;
    Ok(bytes)
}

fn source(name: &str) -> TextureSource {
    TextureSource::Builtin(name.to_owned())
}

#[test]
fn sixteen_bit_and_grey_convert_to_rgba8() -> Result<(), Box<dyn std::error::Error>> {
    let limits = TextureLimits::default();
    let rgba16 = image::ImageBuffer::<image::Rgba<u16>, _>::from_raw(
        2,
        1,
        vec![65535, 32896, 0, 65535, 257, 0, 0, 0],
    )
    .ok_or("buffer")?;
    let png16 = encode(&DynamicImage::ImageRgba16(rgba16), ImageFormat::Png)?;
    let tex = decode_texture(&png16, source("rgba16"), &limits, &mut Vec::new())?;
    assert_eq!(tex.rgba8, vec![255, 128, 0, 255, 1, 0, 0, 0]);

    let grey16 = image::ImageBuffer::<image::Luma<u16>, _>::from_raw(1, 1, vec![65535u16])
        .ok_or("buffer")?;
    let png = encode(&DynamicImage::ImageLuma16(grey16), ImageFormat::Png)?;
    let tex = decode_texture(&png, source("grey16"), &limits, &mut Vec::new())?;
    assert_eq!(tex.rgba8, vec![255, 255, 255, 255]);

    let grey8 = image::GrayImage::from_raw(2, 1, vec![10, 200]).ok_or("buffer")?;
    let png = encode(&DynamicImage::ImageLuma8(grey8), ImageFormat::Png)?;
    let tex = decode_texture(&png, source("grey8"), &limits, &mut Vec::new())?;
    assert_eq!(tex.rgba8, vec![10, 10, 10, 255, 200, 200, 200, 255]);
    Ok(())
}

#[test]
fn format_comes_from_the_content_not_the_extension() -> Result<(), Box<dyn std::error::Error>> {
    let png = encode(
        &DynamicImage::ImageRgb8(image::RgbImage::from_pixel(3, 2, image::Rgb([1, 2, 3]))),
        ImageFormat::Png,
    )?;
    let path = std::env::temp_dir().join(format!("ubershade-png-named-{}.jpg", std::process::id()));
    std::fs::write(&path, &png)?;
    let loaded = load_texture(&path, &TextureLimits::default(), &mut Vec::new());
    std::fs::remove_file(&path)?;
    let tex = loaded?;
    assert_eq!((tex.width, tex.height), (3, 2));
    assert_eq!(tex.rgba8[..4], [1, 2, 3, 255]);
    Ok(())
}

#[test]
fn oversize_is_downscaled_and_absurd_refused() -> Result<(), Box<dyn std::error::Error>> {
    let limits = TextureLimits {
        max_dimension: 4,
        max_alloc: MAX_TEXTURE_ALLOC,
    };
    let wide = DynamicImage::ImageRgba8(image::RgbaImage::from_pixel(
        10,
        6,
        image::Rgba([50, 100, 150, 255]),
    ));
    let mut warnings = Vec::new();
    let tex = decode_texture(
        &encode(&wide, ImageFormat::Png)?,
        source("wide"),
        &limits,
        &mut warnings,
    )?;
    assert_eq!((tex.width, tex.height), (4, 2));
    assert_eq!(tex.rgba8.len(), 4 * 2 * 4);
    assert_eq!(
        tex.rgba8[..4],
        [50, 100, 150, 255],
        "area average of a flat image"
    );
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("wide") && warnings[0].contains("downscaled to 4×2"));

    let absurd = DynamicImage::ImageRgba8(image::RgbaImage::new(4 * MAX_DOWNSCALE_FACTOR + 1, 1));
    let err = decode_png(&absurd, "absurd", &limits);
    assert!(
        matches!(&err, Err(e) if e.to_string().contains("absurd")),
        "{err:?}"
    );

    let tight = TextureLimits {
        max_dimension: 4096,
        max_alloc: 1000,
    };
    let big = DynamicImage::ImageRgba8(image::RgbaImage::new(20, 20));
    let err = decode_png(&big, "bomb", &tight);
    assert!(
        matches!(&err, Err(e) if e.to_string().contains("bomb") && e.to_string().contains("1000")),
        "{err:?}"
    );
    Ok(())
}

#[test]
fn truncated_jpeg_decodes_with_a_warning() -> Result<(), Box<dyn std::error::Error>> {
    let gradient =
        image::RgbImage::from_fn(64, 64, |x, y| image::Rgb([x as u8 * 4, y as u8 * 4, 90]));
    let jpeg = encode(&DynamicImage::ImageRgb8(gradient), ImageFormat::Jpeg)?;
    let limits = TextureLimits::default();
    let mut warnings = Vec::new();
    decode_texture(&jpeg, source("whole"), &limits, &mut warnings)?;
    assert!(warnings.is_empty(), "{warnings:?}");
    let half = &jpeg[..jpeg.len() * 6 / 10];
    match decode_texture(half, source("half.jpg"), &limits, &mut warnings) {
        Ok(_) => assert!(
            warnings
                .iter()
                .any(|w| w.contains("half.jpg") && w.contains("truncated")),
            "{warnings:?}"
        ),
        Err(e) => assert!(e.to_string().contains("half.jpg"), "{e}"),
    }
    Ok(())
}

#[test]
fn missing_texture_file_names_the_file() {
    let path = std::env::temp_dir().join("ubershade-no-such-texture-9f3a.png");
    match load_texture(&path, &TextureLimits::default(), &mut Vec::new()) {
        Ok(_) => panic!("missing file decoded"),
        Err(e) => assert!(
            e.to_string().contains("ubershade-no-such-texture-9f3a.png"),
            "{e}"
        ),
    }
}
