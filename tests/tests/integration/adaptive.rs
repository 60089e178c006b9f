//! The scene-adaptive g-buffer (issue 5, item 2; DESIGN.md §3.2): the
//! layout allocates only what the scene's materials use, the shaders are
//! specialized to the models present, and switching a material to a model
//! not present yet re-specializes once, not every frame.

use anyhow::{Context, Result, ensure};
use ubershade_renderer::Edit;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gbuffer::{GbufferLayout, GbufferSlot, ModelSet};
use ubershade_renderer::scene::{MaterialModel, Precision};
use ubershade_tests::{for_each_backend, output_image, render};

#[test]
fn a_lambert_only_scene_has_no_material2_texture_and_no_tangent_stream() -> Result<()> {
    let scene = builtin_scene("many-lights")?;
    ensure!(
        scene
            .materials
            .iter()
            .all(|m| m.model == MaterialModel::Lambertian)
    );
    for_each_backend(|backend, context| {
        let renderer = render(context, &scene, scene.view, 160, 90)?;
        let layout = renderer.layout();
        ensure!(
            layout.models == ModelSet::from_models([MaterialModel::Lambertian]),
            "{backend}: layout serves {}",
            layout.models.describe()
        );
        ensure!(
            !layout.allocates(GbufferSlot::Material2),
            "material 2 allocated"
        );
        ensure!(!layout.has_tangents(), "tangent stream kept");
        let full = GbufferLayout::classic(Precision::F32);
        ensure!(
            layout.bytes_per_pixel() + 16 == full.bytes_per_pixel(),
            "{} B/px against {} for every model",
            layout.bytes_per_pixel(),
            full.bytes_per_pixel()
        );
        // The placeholder is not the viewport's size.
        let material2 = renderer.readback().gbuffer(GbufferSlot::Material2)?;
        ensure!(
            (material2.width, material2.height) == (1, 1),
            "material 2 is {}x{}",
            material2.width,
            material2.height
        );
        // Read-backs and the pixel probe decode it (material 2 reads zeros).
        let probe = ubershade_renderer::probe::probe_pixel(&renderer, 80, 60)?;
        ensure!(
            !probe.is_background(),
            "{backend}: the probed pixel is covered"
        );
        ensure!(probe.model == Some(MaterialModel::Lambertian));
        eprintln!("{backend}: {}", layout.describe());
        Ok(())
    })
}

#[test]
fn switching_to_a_new_model_re_specializes_once() -> Result<()> {
    let scene = builtin_scene("many-lights")?;
    let target = scene
        .objects
        .iter()
        .find(|o| o.name == "torus")
        .context("many-lights has a torus")?
        .material;
    for_each_backend(|backend, context| {
        let mut renderer = render(context, &scene, scene.view, 160, 90)?;
        let before = renderer.stats().pipeline_creations;
        let plain = output_image(&renderer)?;
        let mut material = scene.materials[target].clone();
        material.model = MaterialModel::WardAniso;
        material.specular = [0.8, 0.8, 0.8];
        material.alpha_x = 0.1;
        material.alpha_y = 0.5;
        renderer.apply(Edit::Material {
            index: target,
            material: Box::new(material.clone()),
        })?;
        renderer.render(&scene.camera, &scene.view)?;
        let after_switch = renderer.stats().pipeline_creations;
        let layout = renderer.layout();
        ensure!(
            layout.models.contains(MaterialModel::WardAniso) && layout.has_tangents(),
            "{backend}: the layout was not re-specialized: {}",
            layout.describe()
        );
        // Re-specializing builds the layout's passes once: geometry,
        // ubershader, view, wireframe and light culling (many-lights is
        // f32: no depth-copy pass). PipelineFactory counts what was created.
        ensure!(
            after_switch - before == 5,
            "{backend}: the switch to anisotropic Ward created {} pipelines, expected 5",
            after_switch - before
        );
        // Further frames and value edits within the new model set build nothing.
        for step in 0..5 {
            material.alpha_x = 0.1 + 0.1 * step as f32;
            renderer.apply(Edit::Material {
                index: target,
                material: Box::new(material.clone()),
            })?;
            renderer.render(&scene.camera, &scene.view)?;
        }
        ensure!(
            renderer.stats().pipeline_creations == after_switch,
            "{backend}: {} pipelines after the switch, {} later",
            after_switch,
            renderer.stats().pipeline_creations
        );
        let specular = output_image(&renderer)?;
        ensure!(
            specular != plain,
            "{backend}: the anisotropic Ward material changed nothing"
        );
        eprintln!(
            "{backend}: {before} pipelines, {after_switch} after the switch to anisotropic Ward, none after"
        );
        Ok(())
    })
}
