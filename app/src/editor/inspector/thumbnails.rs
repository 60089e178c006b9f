//! Small thumbnails of scene textures for the inspector's texture slots.
//!
//! A thumbnail is an egui texture made from a CPU downscale (longest side at
//! most [`THUMBNAIL_SIDE`] pixels) of the decoded [`TextureImage`], so it needs
//! no access to the renderer or its GPU textures. Thumbnails are cached by
//! [`TextureId`] and rebuilt when the image behind an id changes.

use std::collections::HashMap;

use eframe::egui;
use ubershade_renderer::scene::{TextureId, TextureImage};

/// Longest side of a thumbnail, in pixels.
pub const THUMBNAIL_SIDE: u32 = 64;

/// Most source samples taken along each axis of one thumbnail pixel: enough
/// for a smooth preview without reading every pixel of a large texture.
const MAX_SAMPLES_PER_AXIS: usize = 8;

/// What a cached thumbnail was made from; a mismatch rebuilds it (a new
/// scene may reuse the id for another image).
#[derive(Clone, Debug, PartialEq, Eq)]
struct ThumbnailKey {
    source: String,
    width: u32,
    height: u32,
    bytes: usize,
}

impl ThumbnailKey {
    fn of(image: &TextureImage) -> Self {
        ThumbnailKey {
            source: image.source.to_string(),
            width: image.width,
            height: image.height,
            bytes: image.rgba8.len(),
        }
    }
}

struct Thumbnail {
    key: ThumbnailKey,
    /// `None` when the image could not be downscaled (inconsistent size).
    handle: Option<egui::TextureHandle>,
}

/// GPU-free thumbnails of scene textures, cached by [`TextureId`].
#[derive(Default)]
pub struct Thumbnails {
    cache: HashMap<TextureId, Thumbnail>,
}

impl Thumbnails {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the thumbnail of `id` (its image was replaced); it is rebuilt
    /// when next shown.
    pub fn invalidate(&mut self, id: TextureId) {
        self.cache.remove(&id);
    }

    /// Forgets every thumbnail (after a new scene is loaded).
    pub fn clear(&mut self) {
        self.cache.clear();
    }

    /// The thumbnail of texture `id`, made from `image` on first use.
    /// `None` when the image's size does not match its pixel data.
    pub fn get(
        &mut self,
        ctx: &egui::Context,
        id: TextureId,
        image: &TextureImage,
    ) -> Option<&egui::TextureHandle> {
        let key = ThumbnailKey::of(image);
        let stale = self.cache.get(&id).is_none_or(|t| t.key != key);
        if stale {
            let handle = downscale_rgba8(image.width, image.height, &image.rgba8, THUMBNAIL_SIDE)
                .map(|(size, rgba)| {
                    let color_image = egui::ColorImage::from_rgba_unmultiplied(size, &rgba);
                    ctx.load_texture(
                        format!("thumbnail {id}: {}", key.source),
                        color_image,
                        egui::TextureOptions::LINEAR,
                    )
                });
            self.cache.insert(id, Thumbnail { key, handle });
        }
        self.cache.get(&id).and_then(|t| t.handle.as_ref())
    }
}

/// Downscales an RGBA8 image so that its longest side is at most `max_side`
/// (images already that small are copied), averaging up to
/// [`MAX_SAMPLES_PER_AXIS`]² source pixels per output pixel.
///
/// Returns `[width, height]` and `width * height * 4` bytes, or `None` when
/// the image is empty or `rgba.len()` is not `width * height * 4`.
pub fn downscale_rgba8(
    width: u32,
    height: u32,
    rgba: &[u8],
    max_side: u32,
) -> Option<([usize; 2], Vec<u8>)> {
    let (w, h) = (width as usize, height as usize);
    if w == 0 || h == 0 || max_side == 0 || w.checked_mul(h)?.checked_mul(4)? != rgba.len() {
        return None;
    }
    let longest = w.max(h);
    let max_side = max_side as usize;
    let (out_w, out_h) = if longest <= max_side {
        (w, h)
    } else {
        // Rounded, at least 1: a 1000×10 strip becomes 64×1.
        let scaled = |side: usize| ((side * max_side + longest / 2) / longest).max(1);
        (scaled(w), scaled(h))
    };
    let mut out = Vec::with_capacity(out_w * out_h * 4);
    for oy in 0..out_h {
        let (y0, y1) = span(oy, out_h, h);
        for ox in 0..out_w {
            let (x0, x1) = span(ox, out_w, w);
            let mut sum = [0u32; 4];
            let mut count = 0u32;
            for y in (y0..y1).step_by(stride(y1 - y0)) {
                for x in (x0..x1).step_by(stride(x1 - x0)) {
                    let i = (y * w + x) * 4;
                    for (s, &v) in sum.iter_mut().zip(&rgba[i..i + 4]) {
                        *s += u32::from(v);
                    }
                    count += 1;
                }
            }
            // count ≥ 1: every span holds at least one pixel.
            let count = count.max(1);
            out.extend(sum.map(|s| ((s + count / 2) / count) as u8));
        }
    }
    Some(([out_w, out_h], out))
}

/// The source pixels `[start, end)` (never empty) behind output pixel `i`
/// of `out` along an axis of `src` pixels.
fn span(i: usize, out: usize, src: usize) -> (usize, usize) {
    let start = i * src / out;
    let end = ((i + 1) * src / out).max(start + 1).min(src);
    (start, end)
}

/// Step between samples so that at most [`MAX_SAMPLES_PER_AXIS`] are taken.
fn stride(len: usize) -> usize {
    len.div_ceil(MAX_SAMPLES_PER_AXIS).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, px: [u8; 4]) -> Vec<u8> {
        px.repeat((w * h) as usize)
    }

    fn down(w: u32, h: u32, rgba: &[u8], max_side: u32) -> ([usize; 2], Vec<u8>) {
        downscale_rgba8(w, h, rgba, max_side)
            .unwrap_or_else(|| panic!("a {w}x{h} image must downscale"))
    }

    #[test]
    fn inspector_thumbnail_small_image_is_copied() {
        let rgba: Vec<u8> = (0..2 * 3 * 4).map(|i| i as u8).collect();
        let (size, out) = down(2, 3, &rgba, 64);
        assert_eq!(size, [2, 3]);
        assert_eq!(out, rgba);
    }

    #[test]
    fn inspector_thumbnail_keeps_aspect_and_bound() {
        let (size, out) = down(1000, 10, &solid(1000, 10, [9, 8, 7, 255]), 64);
        assert_eq!(size, [64, 1]);
        assert_eq!(out.len(), 64 * 4);
        let (size, _) = down(256, 512, &solid(256, 512, [0; 4]), 64);
        assert_eq!(size, [32, 64]);
    }

    #[test]
    fn inspector_thumbnail_solid_colour_survives() {
        let (_, out) = down(300, 200, &solid(300, 200, [200, 100, 50, 255]), 64);
        assert!(out.chunks_exact(4).all(|p| p == [200, 100, 50, 255]));
    }

    #[test]
    fn inspector_thumbnail_averages() {
        // 2×1 black/white → 1×1 grey.
        let rgba = [0, 0, 0, 255, 255, 255, 255, 255];
        let (size, out) = down(2, 1, &rgba, 1);
        assert_eq!(size, [1, 1]);
        assert_eq!(out, [128, 128, 128, 255]);
    }

    #[test]
    fn inspector_thumbnail_rejects_bad_sizes() {
        assert!(downscale_rgba8(0, 4, &[], 64).is_none());
        assert!(downscale_rgba8(2, 2, &[0; 15], 64).is_none());
        assert!(downscale_rgba8(2, 2, &[0; 16], 0).is_none());
    }
}
