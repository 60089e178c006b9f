//! The ubershader against the CPU f64 reference: render material-test, read
//! back g-buffer 1–4, shade every pixel on the CPU from exactly those
//! values, and compare with the ubershader's final buffer.
//!
//! Bound: max relative error ≤ 1e-3 wherever the reference is ≥ 1e-3. The
//! GPU works in f32 (relative rounding ~6e-8 per operation); the largest
//! amplification is exp(−x) in Ward and Beckmann lobes (error ≈ x · ε with
//! x ≲ 40 before the lobe is negligible) and pow(n·h, e) in Blinn-Phong
//! (error ≈ e · ε with e ≤ 255 from the exponent texture): both stay below
//! 1e-4, so 1e-3 leaves a tenfold margin while still catching any formula,
//! guard or g-buffer layout mismatch (those show up as errors ≥ 1e-2).
//! Values below 1e-3 are darker than one 8-bit output step and are skipped.

use anyhow::{Result, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::reference::deferred::shade;
use ubershade_tests::{for_each_backend, render};

const RELATIVE_BOUND: f64 = 1e-3;
const VALUE_FLOOR: f64 = 1e-3;

#[test]
fn ubershader_matches_cpu_reference_on_material_test() -> Result<()> {
    let scene = builtin_scene("material-test")?;
    for_each_backend(|_, context| {
        let renderer = render(context, &scene, scene.view, 480, 270)?;
        let gbuffer = renderer.read_gbuffer_all()?;
        let fin = &gbuffer.final_radiance;
        let lights = renderer.eye_space_lights(&scene.camera);
        let (ambient, background) = renderer.ambient_and_background();
        let (mut worst, mut compared, mut models_seen) =
            (0.0f64, 0usize, std::collections::BTreeSet::new());
        for (i, texel) in fin.iter().enumerate() {
            let surface = gbuffer.surface(i);
            models_seen.insert(surface.material_id.abs());
            let expected = shade(&surface, &lights, ambient, background);
            for c in 0..3 {
                let want = expected[c];
                let got = f64::from(texel[c]);
                ensure!(got.is_finite(), "pixel {i}: non-finite output {got}");
                if want >= VALUE_FLOOR {
                    let relative = (got - want).abs() / want;
                    if relative > worst {
                        worst = relative;
                    }
                    ensure!(
                        relative <= RELATIVE_BOUND,
                        "pixel {} ({}, {}) channel {c}: gpu {got} vs cpu {want} (relative {relative:e}), material id {}",
                        i,
                        i % 480,
                        i / 480,
                        surface.material_id
                    );
                    compared += 1;
                }
            }
        }
        eprintln!(
            "compared {compared} channel values, max relative error {worst:e}, material ids {models_seen:?}"
        );
        ensure!(
            models_seen.len() == 7,
            "material-test must show the background and all six models, saw {models_seen:?}"
        );
        ensure!(compared > 100_000, "too few pixels compared: {compared}");
        Ok(())
    })
}
