//! Texture decoding and mip-map generation.
//!
//! Decoding goes through [`image::ImageReader`] with explicit [`image::Limits`]
//! (at most [`MAX_TEXTURE_DIMENSION`] pixels a side, [`MAX_TEXTURE_ALLOC`] bytes
//! of decoder allocations), and the RGBA8 result must fit the same budget, so
//! decompression bombs and absurd headers fail with an error instead of
//! exhausting memory. Every format the `image` build supports is accepted and
//! converted to 8-bit RGBA; 16-bit and float images are quantized (HDR values
//! are clamped to [0, 1]). A 0×0 image is an error.
//!
//! [`mip_chain`] builds the full mip chain down to 1×1 with an exact box filter
//! (odd sizes are handled by fractional pixel coverage, so 5×3 → 2×1 → 1×1). For
//! sRGB textures the filter runs in linear light; alpha is always linear and
//! colours are not premultiplied.

use std::io::{BufRead, Cursor, Seek};
use std::path::Path;

use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};

use crate::error::{RendererError, Result};
use crate::scene::{TextureImage, TextureSource};

/// Largest accepted texture width or height, in pixels.
pub const MAX_TEXTURE_DIMENSION: u32 = 16384;
/// Largest accepted decoder allocation (and decoded RGBA8 size), in bytes.
pub const MAX_TEXTURE_ALLOC: u64 = 512 * 1024 * 1024;

/// One level of a mip chain: `width * height * 4` RGBA8 bytes, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MipLevel {
    pub width: u32,
    pub height: u32,
    pub rgba8: Vec<u8>,
}

fn texture_error(source: &TextureSource, reason: impl std::fmt::Display) -> RendererError {
    RendererError::Texture {
        path: source.to_string(),
        reason: reason.to_string(),
    }
}

fn limits() -> Limits {
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_DIMENSION);
    limits.max_image_height = Some(MAX_TEXTURE_DIMENSION);
    limits.max_alloc = Some(MAX_TEXTURE_ALLOC);
    limits
}

/// Decodes an in-memory image (format guessed from its content) to RGBA8.
///
/// `source` is recorded in the result and named in errors.
pub fn decode_texture(bytes: &[u8], source: TextureSource) -> Result<TextureImage> {
    decode_with_hint(bytes, source, None)
}

/// Reads and decodes an image file to RGBA8. The format is guessed from the
/// content first, then from the file extension.
pub fn load_texture(path: &Path) -> Result<TextureImage> {
    let source = TextureSource::File(path.to_path_buf());
    let meta =
        std::fs::metadata(path).map_err(|e| texture_error(&source, format!("cannot open: {e}")))?;
    if !meta.is_file() {
        return Err(texture_error(&source, "not a regular file"));
    }
    if meta.len() > MAX_TEXTURE_ALLOC {
        return Err(texture_error(
            &source,
            format!(
                "file is {} bytes, more than the {MAX_TEXTURE_ALLOC}-byte limit",
                meta.len()
            ),
        ));
    }
    let bytes =
        std::fs::read(path).map_err(|e| texture_error(&source, format!("cannot read: {e}")))?;
    let hint = ImageFormat::from_path(path).ok();
    decode_with_hint(&bytes, source, hint)
}

fn decode_with_hint(
    bytes: &[u8],
    source: TextureSource,
    hint: Option<ImageFormat>,
) -> Result<TextureImage> {
    if bytes.is_empty() {
        return Err(texture_error(&source, "empty file"));
    }
    let mut reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| texture_error(&source, format!("cannot read: {e}")))?;
    if reader.format().is_none() {
        match hint {
            Some(format) => reader.set_format(format),
            None => return Err(texture_error(&source, "unrecognized image format")),
        }
    }
    let image = decode_limited(reader)
        .map_err(|e| texture_error(&source, format!("cannot decode: {e}")))?;
    let (width, height) = (image.width(), image.height());
    if width == 0 || height == 0 {
        return Err(texture_error(&source, format!("image is {width}×{height}")));
    }
    Ok(TextureImage {
        source,
        width,
        height,
        rgba8: image.into_rgba8().into_raw(),
    })
}

/// Decodes with [`limits`], and checks both the decoder's buffer and the
/// RGBA8 copy against the allocation budget before anything is allocated.
fn decode_limited<R: BufRead + Seek>(mut reader: ImageReader<R>) -> Result<DynamicImage, String> {
    reader.limits(limits());
    let decoder = reader.into_decoder().map_err(|e| e.to_string())?;
    let (width, height) = decoder.dimensions();
    if width == 0 || height == 0 {
        return Err(format!("image is {width}×{height}"));
    }
    let rgba8_bytes = u64::from(width) * u64::from(height) * 4;
    let needed = decoder.total_bytes().max(rgba8_bytes);
    if needed > MAX_TEXTURE_ALLOC {
        return Err(format!(
            "{width}×{height} image needs {needed} bytes, more than the {MAX_TEXTURE_ALLOC}-byte limit"
        ));
    }
    DynamicImage::from_decoder(decoder).map_err(|e| e.to_string())
}

use crate::color::{linear_to_srgb, srgb_to_linear};

fn quantize(c: f32) -> u8 {
    // Clamped to [0, 255] first, so the cast never saturates unexpectedly.
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// For each destination pixel along one axis, the source pixels it covers and
/// their coverage weights (summing to 1): an exact box filter for any ratio.
fn box_weights(src: u32, dst: u32) -> Vec<Vec<(usize, f32)>> {
    let scale = f64::from(src) / f64::from(dst);
    (0..dst)
        .map(|d| {
            let start = f64::from(d) * scale;
            let end = f64::from(d + 1) * scale;
            let first = start.floor() as u32;
            let last = (end.ceil() as u32).min(src);
            (first..last)
                .filter_map(|s| {
                    let overlap = end.min(f64::from(s + 1)) - start.max(f64::from(s));
                    (overlap > 0.0).then(|| (s as usize, (overlap / scale) as f32))
                })
                .collect()
        })
        .collect()
}

/// Box-filters a linear RGBA f32 image of `w`×`h` down to `nw`×`nh`.
fn downsample(src: &[[f32; 4]], w: u32, h: u32, nw: u32, nh: u32) -> Vec<[f32; 4]> {
    let wx = box_weights(w, nw);
    let wy = box_weights(h, nh);
    let mut out = Vec::with_capacity(nw as usize * nh as usize);
    for row in &wy {
        for col in &wx {
            let mut acc = [0.0f32; 4];
            for &(sy, fy) in row {
                for &(sx, fx) in col {
                    if let Some(p) = src.get(sy * w as usize + sx) {
                        for (a, v) in acc.iter_mut().zip(p) {
                            *a += v * fx * fy;
                        }
                    }
                }
            }
            out.push(acc);
        }
    }
    out
}

/// The full mip chain of `image`, level 0 being the image itself, each next
/// level half the size (rounded down, at least 1) and box-filtered from the
/// previous one, down to 1×1.
///
/// With `srgb` the colour channels are decoded to linear light, averaged and
/// encoded again; alpha is averaged linearly. The filter keeps full float
/// precision from level to level and quantizes each level once. An image whose
/// byte length does not match its size yields level 0 only.
pub fn mip_chain(image: &TextureImage, srgb: bool) -> Vec<MipLevel> {
    let (mut w, mut h) = (image.width, image.height);
    let mut levels = vec![MipLevel {
        width: w,
        height: h,
        rgba8: image.rgba8.clone(),
    }];
    let expected = w as usize * h as usize * 4;
    if w == 0 || h == 0 || image.rgba8.len() != expected {
        return levels;
    }
    let lut: Vec<f32> = (0..=255u8)
        .map(|v| {
            let c = f32::from(v) / 255.0;
            if srgb { srgb_to_linear(c) } else { c }
        })
        .collect();
    let alpha = |v: u8| f32::from(v) / 255.0;
    let mut current: Vec<[f32; 4]> = image
        .rgba8
        .chunks_exact(4)
        .map(|p| {
            [
                lut[p[0] as usize],
                lut[p[1] as usize],
                lut[p[2] as usize],
                alpha(p[3]),
            ]
        })
        .collect();
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        current = downsample(&current, w, h, nw, nh);
        let encode = |c: f32| {
            if srgb {
                linear_to_srgb(c.clamp(0.0, 1.0))
            } else {
                c
            }
        };
        let rgba8 = current
            .iter()
            .flat_map(|p| {
                [
                    quantize(encode(p[0])),
                    quantize(encode(p[1])),
                    quantize(encode(p[2])),
                    quantize(p[3]),
                ]
            })
            .collect();
        levels.push(MipLevel {
            width: nw,
            height: nh,
            rgba8,
        });
        (w, h) = (nw, nh);
    }
    levels
}

#[cfg(test)]
mod tests {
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
        let tex = decode_texture(&png, TextureSource::Builtin("mem".to_owned()))?;
        assert_eq!((tex.width, tex.height), (2, 1));
        assert_eq!(tex.rgba8, vec![255, 0, 0, 255, 0, 0, 255, 255]);

        let err = decode_texture(b"not an image", TextureSource::Builtin("junk".to_owned()));
        assert!(
            matches!(&err, Err(e) if e.to_string().contains("junk")),
            "{err:?}"
        );
        let err = decode_texture(
            &png[..png.len() / 2],
            TextureSource::Builtin("half".to_owned()),
        );
        assert!(err.is_err());
        Ok(())
    }

    #[test]
    fn missing_texture_file_names_the_file() {
        let path = std::env::temp_dir().join("ubershade-no-such-texture-9f3a.png");
        match load_texture(&path) {
            Ok(_) => panic!("missing file decoded"),
            Err(e) => assert!(
                e.to_string().contains("ubershade-no-such-texture-9f3a.png"),
                "{e}"
            ),
        }
    }
}
