//! Issue 4, item 8: the deferred path with an f32 g-buffer and octahedral
//! normals equals the forward f32 reference path
//! ([`Renderer::render_forward`]) on every built-in scene, on every backend.
//!
//! Bound: max relative error ≤ 1e-3 over every colour channel of every
//! pixel (dark and background pixels included), with the symmetric error
//! `|deferred − forward| / max(|deferred|, |forward|, 1e-3)`. Why it holds:
//! - The f32 g-buffer stores f32 bits (`Rgba32Uint`), so diffuse, specular,
//!   eye-space position, the material id and the model's scalars arrive at
//!   the ubershader exactly as the geometry pass computed them.
//! - The only lossy steps left are the octahedral encode/decode of the normal
//!   (and of the anisotropic Ward tangent): in f32 the round trip errs by
//!   ≈ 1e-7 rad, which moves n·l, n·h and the lobes by ≈ 1e-7 relative
//!   (times the lobe sharpness: a Blinn-Phong exponent e ≤ 255 or a Ward
//!   exp(−x) with x ≲ 40 amplify it to ≲ 3e-5), far below 1e-3.
//! - Rasterization is identical: both passes run the same vertex stage
//!   (`shaders/surface.wgsl`) on the same vertex buffers with the same
//!   transform uniforms, the same two-sided state and the same `Less` depth
//!   test in the same draw order, so they produce the same fragments and the
//!   same depth winners; the fragments then resolve their materials with the
//!   same function. The test checks this: a pixel is background in the
//!   deferred image (material id 0) exactly where the forward pass left it
//!   uncovered (alpha 0), with no silhouette pixels excluded, and the
//!   background radiance is identical.
//! - Both shade with the same brdf.wgsl / lighting.wgsl and the same light
//!   buffer, so what remains is f32 rounding in differently compiled
//!   programs (≈ 1e-7 per operation).
//!
//! 1e-3 thus leaves a margin of over 30× over the expected error while any
//! real divergence (a different normal, a dropped texture, a missing
//! light) shows up as ≥ 1e-2; below the 1e-3 floor an absolute 1e-6 is
//! allowed, so light added to a dark pixel fails too.
//!
//! Measured (320×180, lavapipe / llvmpipe GL, Mesa llvmpipe LLVM 15): max
//! relative error 1.6e-5 / 1.5e-5 on `default`, 1.4e-6 / 1.3e-6 on
//! `many-lights`, 2.2e-5 / 3.5e-5 on `material-test`; means 3e-8 – 9e-8;
//! coverage and background identical on every pixel. A 1 % change of the
//! forward Blinn-Phong exponent fails the test.

use anyhow::{Result, ensure};
use ubershade_renderer::builtin::{builtin_names, builtin_scene};
use ubershade_renderer::gbuffer::GbufferSlot;
use ubershade_renderer::passes::surface_pipelines::pipelines_per_pass;
use ubershade_renderer::scene::{NormalEncoding, Precision, ViewSettings};
use ubershade_tests::{ChannelComparison, RELATIVE_ERROR_FLOOR, for_each_backend, render, texels};

const RELATIVE_BOUND: f64 = 1e-3;
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

#[test]
fn deferred_f32_octahedral_equals_forward_on_every_builtin_scene() -> Result<()> {
    let view = ViewSettings {
        precision: Precision::F32,
        encoding: NormalEncoding::Octahedral,
        ..ViewSettings::default()
    };
    for_each_backend(|backend, context| {
        for name in builtin_names() {
            let scene = builtin_scene(name)?;
            let mut renderer = render(context, &scene, view, WIDTH, HEIGHT)?;
            let layout = renderer.layout();
            ensure!(
                (layout.precision, layout.encoding) == (Precision::F32, NormalEncoding::Octahedral)
            );
            let deferred = texels(
                &layout,
                GbufferSlot::Final,
                &renderer.readback().gbuffer(GbufferSlot::Final)?,
            )?;
            let material1 = texels(
                &layout,
                GbufferSlot::Material1,
                &renderer.readback().gbuffer(GbufferSlot::Material1)?,
            )?;
            let before = renderer.stats().pipeline_creations;
            renderer.render_forward(&scene.camera)?;
            let forward = renderer.readback().forward()?.rgba;
            // One forward pipeline per texture set of the scene.
            let forward_pipelines = pipelines_per_pass(&scene.materials);
            ensure!(
                renderer.stats().pipeline_creations == before + forward_pipelines,
                "the forward frame built {} pipelines, not {forward_pipelines}",
                renderer.stats().pipeline_creations - before
            );
            renderer.render_forward(&scene.camera)?;
            ensure!(
                renderer.stats().pipeline_creations == before + forward_pipelines,
                "a second forward frame builds no pipeline"
            );
            ensure!(deferred.len() == forward.len(), "size mismatch");
            let mut comparison = ChannelComparison::new(WIDTH as usize, RELATIVE_ERROR_FLOOR);
            let mut covered = 0usize;
            for (i, (d, f)) in deferred.iter().zip(&forward).enumerate() {
                let (x, y) = (i as u32 % WIDTH, i as u32 / WIDTH);
                let background = material1[i][0] == 0.0;
                ensure!(
                    background == (f[3] == 0.0),
                    "{name}: pixel ({x}, {y}) deferred background {background} but forward alpha {}",
                    f[3]
                );
                ensure!(
                    !background || d[..3] == f[..3],
                    "{name}: background pixel ({x}, {y}): deferred {d:?} vs forward {f:?}"
                );
                covered += usize::from(!background);
                for c in 0..3 {
                    comparison.add(i, c, f64::from(d[c]), f64::from(f[c]))?;
                }
            }
            eprintln!(
                "{backend} {name}: {covered} covered pixels; {}",
                comparison.summary()
            );
            comparison.check(&format!("{name}: deferred vs forward"), RELATIVE_BOUND)?;
            ensure!(
                comparison.compared == deferred.len() * 3,
                "{name}: {} values compared, expected every channel of {} pixels",
                comparison.compared,
                deferred.len()
            );
        }
        Ok(())
    })
}
