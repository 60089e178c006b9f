//! Texture decoding and mip-map generation.
//!
//! # Decoding
//! Decoding goes through [`image::ImageReader`] with explicit [`image::Limits`]
//! set from [`TextureLimits`]: the GPU's largest texture side
//! (`max_texture_dimension_2d`) and a memory cap. The format is guessed from
//! the content (a PNG named `.jpg` loads), the extension is only a fallback.
//! - An image with a side over the GPU's limit (but at most
//!   [`MAX_DOWNSCALE_FACTOR`] times it), or with more than
//!   [`MAX_TEXTURE_TEXELS`] texels, and within the memory cap, is downscaled
//!   (area average) to fit, with a warning.
//! - Anything larger, an image whose decoder buffer or RGBA8 copy would pass
//!   the memory cap (decompression bombs, absurd headers), a 0×0 image, an
//!   empty, unreadable or truncated-beyond-decoding file is an error naming
//!   the file. A JPEG without its end-of-image marker decodes (the missing
//!   rows are grey) with a warning that the file is truncated.
//! - Every format of the `image` build is accepted and converted to 8-bit
//!   RGBA: 16-bit channels are rounded to 8 bits, grey (1- to 16-bit) is
//!   replicated to RGB with opaque alpha, float (HDR) values are clamped to
//!   [0, 1].
//!
//! # Mips
//! [`mip_chain`] builds the full mip chain down to 1×1 with an exact box filter
//! (odd sizes are handled by fractional pixel coverage, so 5×3 → 2×1 → 1×1). For
//! sRGB textures the filter runs in linear light; alpha is always linear and
//! colours are not premultiplied. The first level is filtered straight from the
//! 8-bit image, so no float copy of a full-size image is ever made.

use std::io::{BufRead, Cursor, Seek};
use std::path::Path;

use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};

use crate::error::{RendererError, Result};
use crate::scene::{TextureImage, TextureSource};

/// Largest accepted decoder allocation (and decoded RGBA8 size), in bytes.
pub const MAX_TEXTURE_ALLOC: u64 = 512 * 1024 * 1024;

/// Most texels a texture keeps (8192², 256 MiB in RGBA8): larger images are
/// downscaled to fit, which bounds the memory of the upload (the image, its
/// mips and the driver's copies) well under 2 GiB.
pub const MAX_TEXTURE_TEXELS: u64 = 8192 * 8192;

/// How many times the GPU's largest texture side an image side may be and
/// still be downscaled to fit; larger ones are refused as absurd.
pub const MAX_DOWNSCALE_FACTOR: u32 = 4;

/// What texture decoding accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextureLimits {
    /// The largest texture side the GPU takes; larger images are downscaled.
    pub max_dimension: u32,
    /// Cap on decoder allocations and on the decoded RGBA8 image, in bytes.
    pub max_alloc: u64,
}

impl TextureLimits {
    /// The limits of a device created with `limits`.
    pub fn for_device(limits: &wgpu::Limits) -> Self {
        TextureLimits {
            max_dimension: limits.max_texture_dimension_2d.max(1),
            max_alloc: MAX_TEXTURE_ALLOC,
        }
    }

    /// The largest image side decoded at all (then downscaled).
    pub fn max_decoded_dimension(&self) -> u32 {
        self.max_dimension.saturating_mul(MAX_DOWNSCALE_FACTOR)
    }

    fn decoder_limits(&self) -> Limits {
        let mut limits = Limits::default();
        limits.max_image_width = Some(self.max_decoded_dimension());
        limits.max_image_height = Some(self.max_decoded_dimension());
        limits.max_alloc = Some(self.max_alloc);
        limits
    }
}

impl Default for TextureLimits {
    /// wgpu's default limits, which every adapter the renderer accepts meets
    /// (8192 a side); the editor and CLI use [`TextureLimits::for_device`].
    fn default() -> Self {
        TextureLimits::for_device(&wgpu::Limits::default())
    }
}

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

/// Decodes an in-memory image (format guessed from its content) to RGBA8.
///
/// `source` is recorded in the result and named in errors and in the
/// warnings pushed to `warnings` (downscaled, truncated).
pub fn decode_texture(
    bytes: &[u8],
    source: TextureSource,
    limits: &TextureLimits,
    warnings: &mut Vec<String>,
) -> Result<TextureImage> {
    decode_with_hint(bytes, source, None, limits, warnings)
}

/// Reads and decodes an image file to RGBA8 (see [`decode_texture`]). The
/// format is guessed from the content first, then from the file extension.
pub fn load_texture(
    path: &Path,
    limits: &TextureLimits,
    warnings: &mut Vec<String>,
) -> Result<TextureImage> {
    let source = TextureSource::File(path.to_path_buf());
    let bytes = super::read_limited(path, limits.max_alloc)
        .map_err(|cause| texture_error(&source, cause))?;
    let hint = ImageFormat::from_path(path).ok();
    decode_with_hint(&bytes, source, hint, limits, warnings)
}

fn decode_with_hint(
    bytes: &[u8],
    source: TextureSource,
    hint: Option<ImageFormat>,
    limits: &TextureLimits,
    warnings: &mut Vec<String>,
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
    let format = reader.format();
    let mut image = decode_limited(reader, limits)
        .map_err(|e| texture_error(&source, format!("cannot decode: {e}")))?;
    if format == Some(ImageFormat::Jpeg) && !jpeg_has_end_marker(bytes) {
        warnings.push(format!(
            "{source}: truncated JPEG (no end-of-image marker); the missing part decodes grey"
        ));
    }
    let (width, height) = (image.width(), image.height());
    let max = limits.max_dimension;
    let texels = u64::from(width) * u64::from(height);
    if width > max || height > max || texels > MAX_TEXTURE_TEXELS {
        let scale = (f64::from(max) / f64::from(width.max(height)))
            .min((MAX_TEXTURE_TEXELS as f64 / texels as f64).sqrt())
            .min(1.0);
        let fit = |side: u32| ((f64::from(side) * scale).floor() as u32).clamp(1, max);
        let (new_width, new_height) = (fit(width), fit(height));
        image = image.thumbnail_exact(new_width, new_height);
        warnings.push(format!(
            "{source}: {width}×{height} is larger than the GPU's {max}-pixel side or the \
             {MAX_TEXTURE_TEXELS}-texel budget; downscaled to {new_width}×{new_height}"
        ));
    }
    Ok(TextureImage {
        source,
        width: image.width(),
        height: image.height(),
        rgba8: image.into_rgba8().into_raw(),
    })
}

/// Whether JPEG data ends with its end-of-image marker (`FF D9`), allowing
/// for trailing padding bytes some writers append.
fn jpeg_has_end_marker(bytes: &[u8]) -> bool {
    let end = bytes
        .iter()
        .rposition(|b| !matches!(b, 0x00 | b'\n' | b'\r' | b' '))
        .map_or(0, |i| i + 1);
    bytes[..end].ends_with(&[0xFF, 0xD9])
}

/// Decodes with the decoder limits of `limits`, and checks both the
/// decoder's buffer and the RGBA8 copy against the memory cap before
/// anything is allocated.
pub(crate) fn decode_limited<R: BufRead + Seek>(
    mut reader: ImageReader<R>,
    limits: &TextureLimits,
) -> Result<DynamicImage, String> {
    reader.limits(limits.decoder_limits());
    let decoder = reader.into_decoder().map_err(|e| match e {
        image::ImageError::Limits(_) => format!(
            "the image's header asks for more than the limits ({} pixels a side, {} bytes)",
            limits.max_decoded_dimension(),
            limits.max_alloc
        ),
        e => e.to_string(),
    })?;
    let (width, height) = decoder.dimensions();
    if width == 0 || height == 0 {
        return Err(format!("image is {width}×{height}"));
    }
    let largest = limits.max_decoded_dimension();
    if width > largest || height > largest {
        return Err(format!(
            "{width}×{height} is absurd: more than {MAX_DOWNSCALE_FACTOR}× the GPU's {}-pixel limit",
            limits.max_dimension
        ));
    }
    let rgba8_bytes = u64::from(width) * u64::from(height) * 4;
    let needed = decoder.total_bytes().max(rgba8_bytes);
    if needed > limits.max_alloc {
        return Err(format!(
            "{width}×{height} image needs {needed} bytes, more than the {}-byte limit",
            limits.max_alloc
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

/// Box-filters a `w`×`h` image, read pixel by pixel (linear RGBA) through
/// `pixel(index)`, down to `nw`×`nh`.
fn downsample(
    pixel: impl Fn(usize) -> Option<[f32; 4]>,
    w: u32,
    h: u32,
    nw: u32,
    nh: u32,
) -> Vec<[f32; 4]> {
    let wx = box_weights(w, nw);
    let wy = box_weights(h, nh);
    let mut out = Vec::with_capacity(nw as usize * nh as usize);
    for row in &wy {
        for col in &wx {
            let mut acc = [0.0f32; 4];
            for &(sy, fy) in row {
                for &(sx, fx) in col {
                    if let Some(p) = pixel(sy * w as usize + sx) {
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
    let mut levels = vec![MipLevel {
        width: image.width,
        height: image.height,
        rgba8: image.rgba8.clone(),
    }];
    levels.extend(mip_levels_below(image, srgb));
    levels
}

/// [`mip_chain`] without level 0 (the image itself, which the upload takes
/// from `image` without a copy).
pub fn mip_levels_below(image: &TextureImage, srgb: bool) -> Vec<MipLevel> {
    let (mut w, mut h) = (image.width, image.height);
    let mut levels = Vec::new();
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
    // Level 1 reads the 8-bit image directly; later levels the float one.
    let from_rgba8 = |i: usize| {
        let p = image.rgba8.get(4 * i..4 * i + 4)?;
        Some([
            lut[p[0] as usize],
            lut[p[1] as usize],
            lut[p[2] as usize],
            alpha(p[3]),
        ])
    };
    let mut current: Vec<[f32; 4]> = Vec::new();
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        current = if levels.is_empty() {
            downsample(from_rgba8, w, h, nw, nh)
        } else {
            downsample(|i| current.get(i).copied(), w, h, nw, nh)
        };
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
#[path = "tests/texture.rs"]
mod tests;
