//! The one list of scene fields (`SCENE_FIELDS`, issue 27 part 2): every
//! field it says the renderer uploads (`Uploaded::Yes`), changed on
//! material-test, changes the rendered image on each backend. A field the
//! upload leaves out fails naming it. (The scene file's and the history's
//! side: `tests/save.rs`, the editor's `history` tests.)

use anyhow::{Result, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::scene::{SCENE_FIELDS, Scene, Uploaded};
use ubershade_tests::for_each_backend;

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

/// The final radiance of `scene` uploaded and rendered once.
fn render_final(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
) -> Result<Vec<[f32; 4]>> {
    let mut renderer = context.uploaded_renderer(scene, scene.view, WIDTH, HEIGHT)?;
    renderer.render(&scene.camera, &scene.view)?;
    Ok(renderer.readback().final_radiance()?.rgba)
}

#[test]
fn every_uploaded_scene_field_changes_the_image() -> Result<()> {
    for_each_backend(|backend, context| {
        let base = builtin_scene("material-test")?;
        let before = render_final(context, &base)?;
        let mut checked = 0;
        for field in SCENE_FIELDS.iter().filter(|f| f.uploaded == Uploaded::Yes) {
            let mut changed = base.clone();
            (field.change)(&mut changed);
            ensure!(
                (field.text)(&changed) != (field.text)(&base),
                "changing {} changes nothing in material-test",
                field.name
            );
            let after = render_final(context, &changed)?;
            let differing = before.iter().zip(&after).filter(|(a, b)| a != b).count();
            ensure!(
                differing > 0,
                "{backend}: the renderer does not upload {}: changed, the image is the same",
                field.name
            );
            checked += 1;
        }
        ensure!(checked >= 8, "only {checked} uploaded fields");
        Ok(())
    })
}
