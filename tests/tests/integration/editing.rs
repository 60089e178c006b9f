//! Editing stays cheap (issue 5, item 5): a material edit writes at most
//! 1 KiB to the GPU and creates no pipeline, and a resize reallocates the
//! size-dependent targets only — no pipeline, no scene upload.

use anyhow::{Context, Result, ensure};
use ubershade_renderer::Edit;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::scene::MaterialModel;
use ubershade_tests::{for_each_backend, for_each_backend_on, render};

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
    for_each_backend_on("material-test", |backend, context, scene| {
        let mut renderer = render(context, scene, scene.view, 320, 180)?;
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
                renderer.readback().output()?.width == w,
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
