//! Screenshot export (File → Export screenshot…, F12): a PNG of the current
//! view, either the viewport's last frame as it is or an offscreen render at
//! a chosen size, written atomically (temporary file, then rename).
//!
//! EXR (the linear final buffer) is refused with a clear error until the
//! renderer can write it. [`write_png`] is shared with `ubershade render`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use image::ImageEncoder;
use ubershade_renderer::gbuffer::ModelSet;
use ubershade_renderer::readback::ReadbackImage;
use ubershade_renderer::scene::Scene;
use ubershade_renderer::scene_file::write_atomic;
use ubershade_renderer::{Renderer, RendererConfig};

/// Writes a PNG of `scene`'s current view to `path` and returns where it
/// went (absolute). `size: None` reads back `renderer`'s last frame (the
/// viewport as shown); `Some((w, h))` renders offscreen at that size with
/// a second renderer on the same device, from `scene.camera` and
/// `scene.view`. A path without an extension gets `.png`.
pub fn export_png(
    renderer: &mut Renderer,
    scene: &Scene,
    size: Option<(u32, u32)>,
    path: &Path,
) -> Result<PathBuf> {
    let path = png_path(path)?;
    let image = match size {
        None => renderer
            .read_output()
            .with_context(|| format!("{}: cannot read the viewport back", path.display()))?,
        Some((width, height)) => {
            render_offscreen(renderer, scene, width, height).with_context(|| {
                format!(
                    "{}: cannot render the {width}x{height} screenshot",
                    path.display()
                )
            })?
        }
    };
    write_png(&image, &path)?;
    Ok(std::path::absolute(&path).unwrap_or(path))
}

/// Encodes an RGBA8 read-back as PNG in memory, then writes it to `path`
/// atomically: a reader sees the old file or the whole new one.
pub fn write_png(image: &ReadbackImage, path: &Path) -> Result<()> {
    let png = encode_png(image).with_context(|| format!("{}: cannot encode", path.display()))?;
    write_atomic(path, &png)?;
    Ok(())
}

/// The path to write: `.png` added when there is no extension; EXR and
/// other formats refused.
fn png_path(path: &Path) -> Result<PathBuf> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        None => Ok(path.with_extension("png")),
        Some("png") => Ok(path.to_path_buf()),
        Some("exr") => bail!(
            "{}: EXR export is not yet supported (the renderer cannot write EXR yet); \
             choose a .png name",
            path.display()
        ),
        Some(other) => bail!(
            "{}: cannot export .{other}; screenshots are .png files",
            path.display()
        ),
    }
}

/// One frame of `scene` at `width × height` by a fresh renderer sharing
/// `renderer`'s device and queue.
fn render_offscreen(
    renderer: &Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<ReadbackImage> {
    let config = RendererConfig {
        width,
        height,
        view: scene.view,
    };
    // The viewport's device, sharing its fault watch.
    let models = ModelSet::of_materials(&scene.materials);
    let mut offscreen = Renderer::on_device(&renderer.render_device(), config, models)?;
    offscreen.upload(scene)?;
    offscreen.render(&scene.camera, &scene.view)?;
    Ok(offscreen.read_output()?)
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
    use ubershade_renderer::builtin::builtin_scene;
    use ubershade_renderer::gpu::GpuContext;

    type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

    /// A Vulkan device, or `None` (with a note) when there is none and
    /// `UBERSHADE_REQUIRE_BACKENDS=1` is not set.
    fn device() -> std::result::Result<Option<GpuContext>, String> {
        let require = std::env::var("UBERSHADE_REQUIRE_BACKENDS").is_ok_and(|v| v == "1");
        match GpuContext::headless(eframe::egui_wgpu::wgpu::Backends::from_comma_list("vulkan")) {
            Ok(context) => Ok(Some(context)),
            Err(e) if require => Err(format!("the vulkan backend is required: {e}")),
            Err(e) => {
                eprintln!("NOTE: skipping the screenshot export test, no vulkan adapter: {e}");
                Ok(None)
            }
        }
    }

    fn temp_dir() -> std::io::Result<PathBuf> {
        let dir = std::env::temp_dir().join(format!("ubershade-shot-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)?;
        Ok(dir)
    }

    #[test]
    fn exports_match_the_renderer_at_both_sizes() -> TestResult {
        let Some(gpu) = device()? else {
            return Ok(());
        };
        let dir = temp_dir()?;
        let scene = builtin_scene("default")?;
        // The "viewport": 80x60, already showing a frame.
        let mut viewport = Renderer::for_scene(&gpu, &scene, scene.view, 80, 60)?;
        viewport.render(&scene.camera, &scene.view)?;
        let shown = viewport.read_output()?;

        let sized = export_png(
            &mut viewport,
            &scene,
            Some((64, 48)),
            &dir.join("sized.png"),
        )?;
        let decoded = image::open(&sized)?.to_rgba8();
        assert_eq!(decoded.dimensions(), (64, 48));
        let mut reference = Renderer::for_scene(&gpu, &scene, scene.view, 64, 48)?;
        reference.render(&scene.camera, &scene.view)?;
        let expected = reference.read_output()?;
        assert!(
            decoded.as_raw() == &expected.bytes,
            "the offscreen export equals a plain render of the same view"
        );

        let current = export_png(&mut viewport, &scene, None, &dir.join("current"))?;
        assert_eq!(current.extension().and_then(|e| e.to_str()), Some("png"));
        let decoded = image::open(&current)?.to_rgba8();
        assert_eq!(decoded.dimensions(), (80, 60));
        assert!(
            decoded.as_raw() == &shown.bytes,
            "the viewport export is the shown frame"
        );

        let names: Vec<_> = std::fs::read_dir(&dir)?
            .map(|e| e.map(|e| e.file_name()))
            .collect::<std::result::Result<_, _>>()?;
        assert_eq!(names.len(), 2, "no temporary file is left: {names:?}");
        let _ = std::fs::remove_dir_all(&dir);
        Ok(())
    }

    #[test]
    fn exr_and_other_formats_are_refused_by_name() {
        let exr = png_path(Path::new("out/shot.EXR"))
            .err()
            .map(|e| e.to_string());
        assert!(exr.as_deref().is_some_and(
            |e| e.contains("shot.EXR") && e.contains("EXR export is not yet supported")
        ));
        let jpg = png_path(Path::new("shot.jpg")).err().map(|e| e.to_string());
        assert!(jpg.is_some_and(|e| e.contains("shot.jpg")));
        assert!(png_path(Path::new("a.png")).is_ok_and(|p| p == Path::new("a.png")));
    }
}
