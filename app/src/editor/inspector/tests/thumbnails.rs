//! Tests of `inspector/thumbnails.rs`.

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
