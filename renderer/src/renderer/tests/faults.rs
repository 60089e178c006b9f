//! GPU fault tests of the renderer (issue 6, item 5) on every backend under
//! test: a broken shader variant met at a g-buffer layout switch (a
//! precision change or a scene with other material models) is reported and
//! the last good passes keep rendering; a variant only the GL backend
//! cannot translate is caught there by the Internal error scope; after
//! `Device::destroy` frames and read-backs fail with an error naming the
//! loss, and nothing panics.

use super::*;
use crate::builtin::builtin_scene;
use crate::gpu::test_contexts;
use crate::passes::fault_injection::{ShaderFault, inject};
use crate::readback::read_texture;
use crate::scene::Precision;
use crate::shaders::Program;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// Small targets: the tests check behaviour, not pixels.
const WIDTH: u32 = 64;
const HEIGHT: u32 = 48;

/// Renders one frame and reads its sRGB output back.
fn frame(renderer: &mut Renderer, scene: &Scene, view: &ViewSettings) -> Result<Vec<u8>> {
    renderer.render(&scene.camera, view)?;
    Ok(renderer.readback().output()?.bytes)
}

/// `view` at another precision than its own.
fn other_precision(view: ViewSettings) -> ViewSettings {
    let precision = if view.precision == Precision::Compact {
        Precision::F16
    } else {
        Precision::Compact
    };
    ViewSettings { precision, ..view }
}

#[test]
fn a_broken_variant_is_reported_and_the_last_good_passes_keep_rendering() -> TestResult {
    let scene = builtin_scene("default")?;
    for (backend, context) in test_contexts("the broken-variant test")? {
        let view = scene.view;
        let mut renderer = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
        let good = frame(&mut renderer, &scene, &view)?;
        let layout = renderer.layout();
        let pipelines = renderer.stats().pipeline_creations;
        let errors = renderer.gpu().uncaptured_error_count();
        let switched = other_precision(view);
        {
            let _fault = inject(Program::Ubershader, ShaderFault::Syntax);
            let error = match renderer.render(&scene.camera, &switched) {
                Ok(_) => return Err(format!("{backend}: the broken variant was accepted").into()),
                Err(e) => e.to_string(),
            };
            assert!(
                error.contains("Ubershader") && error.contains(switched.precision.cli_name()),
                "{backend}: the error names the program and the layout: {error}"
            );
            assert_eq!(renderer.layout(), layout, "{backend}: the layout in use");
            // Passes are built in order: the geometry pipeline was created
            // (and counted) before the ubershader's program failed.
            let after_failure = renderer.stats().pipeline_creations;
            assert_eq!(
                after_failure - pipelines,
                1,
                "{backend}: the failed switch counts the one pipeline it created"
            );
            assert!(
                renderer
                    .layout_fault()
                    .is_some_and(|f| f.contains("Ubershader")),
                "{backend}: the fault is kept: {:?}",
                renderer.layout_fault()
            );
            // Later frames asking for the broken layout render with the
            // last good passes, without retrying the build.
            let kept = frame(&mut renderer, &scene, &switched)?;
            assert!(kept == good, "{backend}: the previous image is rendered");
            assert_eq!(
                renderer.stats().pipeline_creations,
                after_failure,
                "{backend}: later frames do not retry the broken layout"
            );
        }
        assert_eq!(
            renderer.gpu().uncaptured_error_count(),
            errors,
            "{backend}: the error scopes caught the broken shader"
        );
        // The previous layout clears the fault; another layout builds.
        frame(&mut renderer, &scene, &view)?;
        assert_eq!(renderer.layout_fault(), None);
        let f16 = ViewSettings {
            precision: Precision::F16,
            ..view
        };
        frame(&mut renderer, &scene, &f16)?;
        assert_eq!(renderer.layout().precision, Precision::F16, "{backend}");
    }
    Ok(())
}

#[test]
fn a_scene_switch_to_a_broken_variant_keeps_the_previous_models() -> TestResult {
    let first = builtin_scene("many-lights")?;
    let second = builtin_scene("material-test")?;
    let (first_models, second_models) = (
        ModelSet::of_materials(&first.materials),
        ModelSet::of_materials(&second.materials),
    );
    assert_ne!(
        first_models, second_models,
        "the scenes need different layouts"
    );
    for (backend, context) in test_contexts("the scene-switch fault test")? {
        let view = first.view;
        let mut renderer = context.uploaded_renderer(&first, view, WIDTH, HEIGHT)?;
        frame(&mut renderer, &first, &view)?;
        {
            let _fault = inject(Program::Geometry, ShaderFault::Syntax);
            renderer.upload(&second)?;
            let error = match renderer.render(&second.camera, &second.view) {
                Ok(_) => return Err(format!("{backend}: the broken variant was accepted").into()),
                Err(e) => e.to_string(),
            };
            assert!(error.contains("Geometry"), "{backend}: {error}");
            assert_eq!(renderer.layout().models, first_models, "{backend}");
            // The new scene renders with the previous passes (tangent
            // streams follow the layout in use, so the frame is valid).
            let image = frame(&mut renderer, &second, &second.view)?;
            assert!(image.iter().any(|&b| b != 0), "{backend}: a blank frame");
        }
        renderer.upload(&second)?;
        frame(&mut renderer, &second, &second.view)?;
        assert_eq!(renderer.layout().models, second_models, "{backend}");
        assert_eq!(renderer.gpu().uncaptured_error_count(), 0, "{backend}");
    }
    Ok(())
}

#[test]
fn a_pipeline_gl_cannot_translate_is_caught_by_the_internal_scope() -> TestResult {
    let scene = builtin_scene("default")?;
    for (backend, context) in test_contexts("the internal-error scope test")? {
        let view = scene.view;
        let mut renderer = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
        let good = frame(&mut renderer, &scene, &view)?;
        let layout = renderer.layout();
        let switched = other_precision(view);
        let _fault = inject(Program::View, ShaderFault::GlUntranslatable);
        let result = renderer.render(&scene.camera, &switched).map(|_| ());
        if context.adapter.get_info().backend == wgpu::Backend::Gl {
            let error = result
                .err()
                .ok_or("GL built a pipeline with `flat, first` sampling")?
                .to_string();
            assert!(
                error.contains("view pipeline") && error.contains("internal error"),
                "{backend}: {error}"
            );
            assert_eq!(renderer.layout(), layout);
            assert!(frame(&mut renderer, &scene, &switched)? == good);
        } else {
            // Elsewhere the variant is valid: it builds and draws its tint.
            result?;
            assert_eq!(renderer.layout().precision, switched.precision);
            let image = renderer.readback().output()?.bytes;
            assert!(
                image.chunks_exact(4).all(|p| p == [255, 0, 255, 255]),
                "{backend}: the injected variant draws magenta"
            );
        }
        assert_eq!(renderer.gpu().uncaptured_error_count(), 0, "{backend}");
    }
    Ok(())
}

#[test]
fn a_destroyed_device_is_reported_and_nothing_panics() -> TestResult {
    let scene = builtin_scene("default")?;
    for (backend, context) in test_contexts("the device-lost test")? {
        let mut renderer = context.uploaded_renderer(&scene, scene.view, WIDTH, HEIGHT)?;
        frame(&mut renderer, &scene, &scene.view)?;
        assert_eq!(renderer.gpu().device_lost(), None);
        context.device.destroy();
        let lost = renderer
            .gpu()
            .device_lost()
            .ok_or("the loss was not noticed")?;
        assert!(lost.contains("destroyed"), "{backend}: {lost}");
        for result in [
            renderer.render(&scene.camera, &scene.view).map(|_| ()),
            renderer.readback().output().map(|_| ()),
            renderer.readback().gbuffer_all().map(|_| ()),
            renderer.gpu().wait_idle(),
        ] {
            let error = result.err().ok_or("a lost device did work")?.to_string();
            assert!(error.contains("lost"), "{backend}: {error}");
        }
        // The bare read-back (no renderer watch in front of it) fails too:
        // its map request fails or is dropped, and it does not block.
        let bare = read_texture(&context.device, &context.queue, &renderer.targets.output.0);
        eprintln!(
            "{backend}: bare read-back after destroy: {:?}",
            bare.as_ref().err()
        );
        assert!(
            bare.is_err(),
            "{backend}: a read-back on a destroyed device"
        );
    }
    Ok(())
}
