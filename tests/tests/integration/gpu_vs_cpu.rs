//! The ubershader against the CPU f64 reference: render material-test, read
//! back g-buffer 1–4, shade every pixel on the CPU from exactly those
//! values, and compare with the ubershader's final buffer.
//!
//! Bound: max relative error ≤ 1e-3 over every colour channel of every
//! pixel, background and dark pixels included, with the symmetric error
//! `|gpu − cpu| / max(|gpu|, |cpu|, 1e-3)` ([`RELATIVE_ERROR_FLOOR`]). The
//! GPU works in f32 (relative rounding ~6e-8 per operation); the largest
//! amplification is exp(−x) in Ward and Beckmann lobes (error ≈ x · ε with
//! x ≲ 40 before the lobe is negligible) and pow(n·h, e) in Blinn-Phong
//! (error ≈ e · ε with e ≤ 255 from the exponent texture): both stay below
//! 1e-4, so 1e-3 leaves a tenfold margin while still catching any formula,
//! guard or g-buffer layout mismatch (those show up as errors ≥ 1e-2).
//! Alpha is not radiance (the CPU reference has none) and is not compared.

use anyhow::{Result, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::reference::deferred::shade;
use ubershade_renderer::scene::MaterialModel;
use ubershade_tests::{ChannelComparison, RELATIVE_ERROR_FLOOR, for_each_backend, render};

const RELATIVE_BOUND: f64 = 1e-3;

#[test]
fn ubershader_matches_cpu_reference_on_material_test() -> Result<()> {
    let scene = builtin_scene("material-test")?;
    for_each_backend(|_, context| {
        let renderer = render(context, &scene, scene.view, 480, 270)?;
        let gbuffer = renderer.readback().gbuffer_all()?;
        let fin = &gbuffer.final_radiance;
        let lights = renderer
            .scene()
            .map(|s| s.eye_space_lights(&scene.camera))
            .unwrap_or_default();
        let (ambient, background) = renderer
            .scene()
            .map_or(([0.0; 3], [0.0; 3]), |s| s.ambient_and_background());
        let mut comparison = ChannelComparison::new(480, RELATIVE_ERROR_FLOOR);
        let mut models_seen = std::collections::BTreeSet::new();
        for (i, texel) in fin.iter().enumerate() {
            let surface = gbuffer.surface(i);
            models_seen.insert(surface.material_id.abs());
            let expected = shade(&surface, &lights, ambient, background);
            for c in 0..3 {
                comparison.add(i, c, f64::from(texel[c]), expected[c])?;
            }
        }
        eprintln!("{}, material ids {models_seen:?}", comparison.summary());
        comparison.check("ubershader vs CPU reference", RELATIVE_BOUND)?;
        ensure!(
            models_seen.len() == MaterialModel::ALL.len() + 1,
            "material-test must show the background and every model, saw {models_seen:?}"
        );
        ensure!(
            comparison.compared == fin.len() * 3,
            "{} values compared, expected every channel of {} pixels",
            comparison.compared,
            fin.len()
        );
        Ok(())
    })
}
