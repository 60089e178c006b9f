//! Screenshot export (File → Export screenshot…, F12) and the files of
//! `ubershade render`: a PNG of what the screen shows (the sRGB output), or
//! an OpenEXR file of the final buffer's linear radiance as 32-bit float
//! RGBA (before exposure and tone mapping; DESIGN.md §4). Either the
//! viewport's last frame as it is or an offscreen render at a chosen size,
//! always written atomically (encoded in memory, temporary file, rename).
//! [`write_png`] and [`write_exr`] are shared with `ubershade render`.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use image::ImageEncoder;
use ubershade_renderer::readback::{RadianceImage, ReadbackImage};
use ubershade_renderer::scene::Scene;
use ubershade_renderer::scene_file::write_atomic;
use ubershade_renderer::{Renderer, RendererOptions};

/// What a screenshot file holds, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// `.png`: the sRGB output, as shown.
    Png,
    /// `.exr`: the final buffer's linear radiance, 32-bit float RGBA.
    Exr,
}

impl ImageFormat {
    /// The format `path` names by its extension (any case). A path without
    /// an extension is a PNG; any other extension is refused by name.
    pub fn of_path(path: &Path) -> Result<ImageFormat> {
        let extension = ubershade_renderer::loading::lowercase_extension(path);
        match extension.as_deref() {
            None | Some("png") => Ok(ImageFormat::Png),
            Some("exr") => Ok(ImageFormat::Exr),
            Some(other) => bail!(
                "{}: cannot write .{other}; images are .png (as shown) or .exr (linear radiance)",
                path.display()
            ),
        }
    }
}

/// Writes `scene`'s current view to `path` (PNG or EXR by extension) and
/// returns where it went (absolute). `size: None` reads back `renderer`'s
/// last frame (the viewport as shown); `Some((w, h))` renders offscreen at
/// that size with a second renderer on the same device, from
/// `scene.camera` and `scene.view`. A path without an extension gets
/// `.png`.
pub fn export_screenshot(
    renderer: &mut Renderer,
    scene: &Scene,
    size: Option<(u32, u32)>,
    path: &Path,
) -> Result<PathBuf> {
    let format = ImageFormat::of_path(path)?;
    let path = if path.extension().is_none() {
        path.with_extension("png")
    } else {
        path.to_path_buf()
    };
    let offscreen;
    let source: &Renderer = match size {
        None => renderer,
        Some((width, height)) => {
            offscreen = render_offscreen(renderer, scene, width, height).with_context(|| {
                format!(
                    "{}: cannot render the {width}x{height} screenshot",
                    path.display()
                )
            })?;
            &offscreen
        }
    };
    let readback = source.readback();
    let cannot_read = |what: &str| format!("{}: cannot read the {what} back", path.display());
    match format {
        ImageFormat::Png => {
            let image = readback.output().with_context(|| cannot_read("frame"))?;
            write_png(&image, &path)?;
        }
        ImageFormat::Exr => {
            let image = readback
                .final_radiance()
                .with_context(|| cannot_read("radiance"))?;
            write_exr(&image, &path)?;
        }
    }
    Ok(std::path::absolute(&path).unwrap_or(path))
}

/// Encodes an RGBA8 read-back as PNG in memory, then writes it to `path`
/// atomically: a reader sees the old file or the whole new one.
pub fn write_png(image: &ReadbackImage, path: &Path) -> Result<()> {
    let png = encode_png(image).with_context(|| format!("{}: cannot encode", path.display()))?;
    write_atomic(path, &png)?;
    Ok(())
}

/// Encodes linear radiance as an OpenEXR file of 32-bit float RGBA in
/// memory, then writes it to `path` atomically.
pub fn write_exr(image: &RadianceImage, path: &Path) -> Result<()> {
    let exr = encode_exr(image).with_context(|| format!("{}: cannot encode", path.display()))?;
    write_atomic(path, &exr)?;
    Ok(())
}

/// OpenEXR bytes of `image` (the `image` crate's encoder: f32 channels).
fn encode_exr(image: &RadianceImage) -> Result<Vec<u8>> {
    let expected = image.width as usize * image.height as usize;
    if image.rgba.len() != expected {
        return Err(anyhow!(
            "radiance of {}x{} has {} pixels, expected {expected}",
            image.width,
            image.height,
            image.rgba.len()
        ));
    }
    let floats: Vec<f32> = image.rgba.iter().flatten().copied().collect();
    let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_ne_bytes()).collect();
    let mut exr = Cursor::new(Vec::new());
    image::codecs::openexr::OpenExrEncoder::new(&mut exr).write_image(
        &bytes,
        image.width,
        image.height,
        image::ExtendedColorType::Rgba32F,
    )?;
    Ok(exr.into_inner())
}

/// A fresh renderer sharing `renderer`'s device and queue that has rendered
/// one frame of `scene` at `width × height`.
fn render_offscreen(
    renderer: &Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<Renderer> {
    let config = RendererOptions::for_scene(scene, scene.view, width, height);
    // The viewport's device, sharing its fault watch.
    let mut offscreen = Renderer::new(renderer.gpu(), config)?;
    offscreen.upload(scene)?;
    offscreen.render(&scene.camera, &scene.view)?;
    Ok(offscreen)
}

/// PNG bytes of an RGBA8 read-back (the output's bytes are already sRGB).
fn encode_png(image: &ReadbackImage) -> Result<Vec<u8>> {
    let expected = u64::from(image.width) * u64::from(image.height) * 4;
    if image.bytes.len() as u64 != expected {
        return Err(anyhow!(
            "read-back of {}x{} has {} bytes, expected {expected} ({:?})",
            image.width,
            image.height,
            image.bytes.len(),
            image.format
        ));
    }
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image(
        &image.bytes,
        image.width,
        image.height,
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(png)
}

#[cfg(test)]
#[path = "tests/screenshot.rs"]
mod tests;
