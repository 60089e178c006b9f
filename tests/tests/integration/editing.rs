//! Editing stays cheap (issue 5, item 5): a material edit writes at most
//! 1 KiB to the GPU and creates no pipeline, and a resize reallocates the
//! size-dependent targets only — no pipeline, no scene upload. A switch
//! back to a g-buffer layout left recently (issue 15) takes its kept passes
//! and builds no pipeline either.

use anyhow::{Context, Result, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::scene::{MaterialModel, NormalEncoding, Precision, ViewMode, ViewSettings};
use ubershade_renderer::{Edit, KEPT_LAYOUTS};
use ubershade_tests::{for_each_backend, render};

/// DESIGN/issue bound on the bytes one material edit writes.
const MATERIAL_EDIT_MAX_BYTES: u64 = 1024;

#[test]
fn material_edits_write_at_most_a_kibibyte_and_build_no_pipeline() -> Result<()> {
    let scene = builtin_scene("default")?;
    let index = scene
        .materials
        .iter()
        .position(|m| m.model == MaterialModel::WardAniso)
        .context("default has an anisotropic Ward material")?;
    for_each_backend(|backend, context| {
        let mut renderer = render(context, &scene, scene.view, 160, 90)?;
        let pipelines = renderer.stats().pipeline_creations;
        let mut material = scene.materials[index].clone();
        let mut edits = Vec::new();
        for step in 0..20 {
            material.alpha_x = 0.05 + 0.04 * step as f32;
            edits.push(material.clone());
        }
        material.diffuse = [0.3, 0.1, 0.05];
        edits.push(material.clone());
        // A model switch within the models the scene already has.
        material.model = MaterialModel::Ward;
        edits.push(material.clone());
        for edit in edits {
            let before = renderer.stats().edit_upload_bytes;
            renderer.apply(Edit::Material {
                index,
                material: Box::new(edit),
            })?;
            let written = renderer.stats().edit_upload_bytes - before;
            ensure!(
                written > 0 && written <= MATERIAL_EDIT_MAX_BYTES,
                "{backend}: a material edit wrote {written} bytes"
            );
            renderer.render(&scene.camera, &scene.view)?;
            ensure!(
                renderer.stats().pipeline_creations == pipelines,
                "{backend}: an edit created a pipeline"
            );
        }
        Ok(())
    })
}

#[test]
fn a_resize_reallocates_only_the_size_dependent_targets() -> Result<()> {
    let scene = builtin_scene("material-test")?;
    for_each_backend(|backend, context| {
        let mut renderer = render(context, &scene, scene.view, 320, 180)?;
        let before = renderer.stats();
        for (w, h) in [(200, 120), (333, 77), (320, 180)] {
            renderer.resize(w, h);
            renderer.render(&scene.camera, &scene.view)?;
            ensure!(
                renderer.size() == (w, h),
                "{backend}: size {:?}",
                renderer.size()
            );
            ensure!(
                renderer.read_output()?.width == w,
                "{backend}: output not resized"
            );
        }
        let after = renderer.stats();
        ensure!(
            after.pipeline_creations == before.pipeline_creations,
            "{backend}: a resize created pipelines"
        );
        ensure!(
            after.edit_upload_bytes == before.edit_upload_bytes,
            "{backend}: a resize uploaded scene data"
        );
        ensure!(
            after.target_allocations == before.target_allocations + 3,
            "{backend}: {} target allocations for 3 resizes",
            after.target_allocations - before.target_allocations
        );
        Ok(())
    })
}

/// A switch back to a layout left recently builds no pipeline, and its
/// frame, after a resize in between, is byte for byte a fresh renderer's
/// (final and quantization-error views: the kept forward pass too). A
/// layout left more than [`KEPT_LAYOUTS`] layouts ago is built again.
#[test]
fn a_switch_back_to_a_recent_layout_builds_no_pipeline() -> Result<()> {
    let scene = builtin_scene("material-test")?;
    let start = scene.view;
    let quantization = ViewSettings {
        mode: ViewMode::QuantizationError,
        ..start
    };
    let other = |precision, encoding| ViewSettings {
        precision,
        encoding,
        ..start
    };
    let away = [
        other(Precision::F16, NormalEncoding::Octahedral),
        other(Precision::F32, NormalEncoding::Spheremap),
        other(Precision::F16, NormalEncoding::Spheremap),
        other(Precision::F32, NormalEncoding::ReconstructZ),
    ];
    assert!(
        away.len() > KEPT_LAYOUTS,
        "the test must outrun the kept layouts"
    );
    for_each_backend(|backend, context| {
        let (width, height) = (200, 120);
        let mut fresh = render(context, &scene, start, width, height)?;
        let fresh_final = fresh.read_output()?.bytes;
        fresh.render(&scene.camera, &quantization)?;
        let fresh_quantization = fresh.read_output()?.bytes;
        drop(fresh);

        let mut renderer = render(context, &scene, start, 160, 90)?;
        renderer.render(&scene.camera, &quantization)?;
        renderer.render(&scene.camera, &away[0])?;
        renderer.resize(width, height);
        let built = renderer.stats().pipeline_creations;
        for view in [start, quantization] {
            renderer.render(&scene.camera, &view)?;
            ensure!(
                renderer.stats().pipeline_creations == built,
                "{backend}: switching back to {:?} {:?} built {} pipelines; its passes were kept",
                view.precision,
                view.encoding,
                renderer.stats().pipeline_creations - built
            );
        }
        renderer.render(&scene.camera, &start)?;
        ensure!(
            renderer.read_output()?.bytes == fresh_final,
            "{backend}: the kept passes' final frame differs from a fresh renderer's"
        );
        renderer.render(&scene.camera, &quantization)?;
        ensure!(
            renderer.read_output()?.bytes == fresh_quantization,
            "{backend}: the kept passes' quantization-error frame differs from a fresh renderer's"
        );

        for view in &away {
            renderer.render(&scene.camera, view)?;
        }
        ensure!(
            renderer.kept_layouts().len() == KEPT_LAYOUTS,
            "{backend}: {} layouts kept, not {KEPT_LAYOUTS}",
            renderer.kept_layouts().len()
        );
        let before = renderer.stats().pipeline_creations;
        renderer.render(&scene.camera, &start)?;
        ensure!(
            renderer.stats().pipeline_creations > before,
            "{backend}: a layout left {} layouts ago was not built again",
            away.len()
        );
        Ok(())
    })
}
