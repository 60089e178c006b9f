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
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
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
    match format {
        ImageFormat::Png => {
            let image = source
                .readback()
                .output()
                .with_context(|| format!("{}: cannot read the frame back", path.display()))?;
            write_png(&image, &path)?;
        }
        ImageFormat::Exr => {
            let image = source
                .readback()
                .final_radiance()
                .with_context(|| format!("{}: cannot read the radiance back", path.display()))?;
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
mod tests {
    use super::*;
    use crate::editor::tests::{TestResult, for_each_backend};
    use ubershade_renderer::builtin::builtin_scene;

    fn temp_dir() -> std::io::Result<PathBuf> {
        let dir = std::env::temp_dir().join(format!("ubershade-shot-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)?;
        Ok(dir)
    }

    /// Every RGBA value of an EXR file against the radiance read back:
    /// within 1e-6 relative (floor 1e-6): f32 written as f32 is exact.
    fn assert_exr_equals(path: &Path, expected: &RadianceImage) -> TestResult {
        let decoded = image::open(path)?;
        assert!(
            matches!(decoded, image::DynamicImage::ImageRgba32F(_)),
            "{}: an EXR of 32-bit float RGBA, not {:?}",
            path.display(),
            decoded.color()
        );
        let decoded = decoded.to_rgba32f();
        assert_eq!(decoded.dimensions(), (expected.width, expected.height));
        let mut worst = 0.0f64;
        for (got, want) in decoded.as_raw().iter().zip(expected.rgba.iter().flatten()) {
            let (got, want) = (f64::from(*got), f64::from(*want));
            worst = worst.max((got - want).abs() / got.abs().max(want.abs()).max(1e-6));
        }
        assert!(
            worst <= 1e-6,
            "{}: EXR differs from the final buffer by {worst:e} relative",
            path.display()
        );
        Ok(())
    }

    #[test]
    fn exports_match_the_renderer_at_both_sizes() -> TestResult {
        for_each_backend("the screenshot export test", |_, gpu| {
            let dir = temp_dir()?;
            let scene = builtin_scene("default")?;
            // The "viewport": 80x60, already showing a frame.
            let mut viewport = gpu.uploaded_renderer(&scene, scene.view, 80, 60)?;
            viewport.render(&scene.camera, &scene.view)?;
            let shown = viewport.readback().output()?;
            let shown_radiance = viewport.readback().final_radiance()?;

            let sized = export_screenshot(
                &mut viewport,
                &scene,
                Some((64, 48)),
                &dir.join("sized.png"),
            )?;
            let decoded = image::open(&sized)?.to_rgba8();
            assert_eq!(decoded.dimensions(), (64, 48));
            let mut reference = gpu.uploaded_renderer(&scene, scene.view, 64, 48)?;
            reference.render(&scene.camera, &scene.view)?;
            let expected = reference.readback().output()?;
            assert!(
                decoded.as_raw() == &expected.bytes,
                "the offscreen export equals a plain render of the same view"
            );
            let sized_exr = export_screenshot(
                &mut viewport,
                &scene,
                Some((64, 48)),
                &dir.join("sized.EXR"),
            )?;
            assert_exr_equals(&sized_exr, &reference.readback().final_radiance()?)?;

            let current = export_screenshot(&mut viewport, &scene, None, &dir.join("current"))?;
            assert_eq!(current.extension().and_then(|e| e.to_str()), Some("png"));
            let decoded = image::open(&current)?.to_rgba8();
            assert_eq!(decoded.dimensions(), (80, 60));
            assert!(
                decoded.as_raw() == &shown.bytes,
                "the viewport export is the shown frame"
            );
            let current_exr =
                export_screenshot(&mut viewport, &scene, None, &dir.join("current.exr"))?;
            assert_exr_equals(&current_exr, &shown_radiance)?;
            // Linear radiance, not the sRGB bytes: some value is above the
            // 8-bit range's top or between its steps.
            assert!(
                shown_radiance
                    .rgba
                    .iter()
                    .flatten()
                    .any(|v| (v * 255.0).fract().abs() > 1e-3),
                "the EXR holds linear floats"
            );

            let names: Vec<_> = std::fs::read_dir(&dir)?
                .map(|e| e.map(|e| e.file_name()))
                .collect::<std::result::Result<_, _>>()?;
            assert_eq!(names.len(), 4, "no temporary file is left: {names:?}");
            let _ = std::fs::remove_dir_all(&dir);
            Ok(())
        })
    }

    #[test]
    fn formats_come_from_the_extension_and_others_are_refused_by_name() {
        let format = |p: &str| ImageFormat::of_path(Path::new(p)).map_err(|e| e.to_string());
        assert_eq!(format("out/shot.EXR"), Ok(ImageFormat::Exr));
        assert_eq!(format("a.png"), Ok(ImageFormat::Png));
        assert_eq!(format("a"), Ok(ImageFormat::Png));
        let jpg = format("shot.jpg");
        assert!(
            jpg.as_ref()
                .is_err_and(|e| e.contains("shot.jpg") && e.contains(".exr")),
            "{jpg:?}"
        );
    }
}
