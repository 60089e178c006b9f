//! Tests of `files/screenshot.rs`.

use super::*;
use crate::editor::tests::{TestResult, for_each_backend};
use ubershade_renderer::builtin::builtin_scene;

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
        let temp = tempfile::tempdir()?;
        let dir = temp.path();
        let scene = builtin_scene("default")?;
        // The "viewport": 80x60, already showing a frame.
        let mut viewport = gpu.uploaded_renderer(&scene, scene.view, 80, 60)?;
        viewport.render(&scene.camera, &scene.view)?;
        let shown = viewport.readback().output()?;
        let shown_radiance = viewport.readback().final_radiance()?;
        let export = |viewport: &mut Renderer, size, name: &str| {
            export_screenshot(viewport, &scene, size, &dir.join(name))
        };

        let sized = export(&mut viewport, Some((64, 48)), "sized.png")?;
        let decoded = image::open(&sized)?.to_rgba8();
        assert_eq!(decoded.dimensions(), (64, 48));
        let mut reference = gpu.uploaded_renderer(&scene, scene.view, 64, 48)?;
        reference.render(&scene.camera, &scene.view)?;
        let expected = reference.readback().output()?;
        assert!(
            decoded.as_raw() == &expected.bytes,
            "the offscreen export equals a plain render of the same view"
        );
        let sized_exr = export(&mut viewport, Some((64, 48)), "sized.EXR")?;
        assert_exr_equals(&sized_exr, &reference.readback().final_radiance()?)?;

        let current = export(&mut viewport, None, "current")?;
        assert_eq!(current.extension().and_then(|e| e.to_str()), Some("png"));
        let decoded = image::open(&current)?.to_rgba8();
        assert_eq!(decoded.dimensions(), (80, 60));
        assert!(
            decoded.as_raw() == &shown.bytes,
            "the viewport export is the shown frame"
        );
        let current_exr = export(&mut viewport, None, "current.exr")?;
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

        let names = ubershade_renderer::testdata::file_names_in(dir)?;
        assert_eq!(names.len(), 4, "no temporary file is left: {names:?}");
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
