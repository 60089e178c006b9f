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
#[path = "tests/thumbnails.rs"]
mod tests;
