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

use anyhow::Result;
use ubershade_tests::{check_against_cpu_shading, for_each_backend_on, render};

const RELATIVE_BOUND: f64 = 1e-3;

#[test]
fn ubershader_matches_cpu_reference_on_material_test() -> Result<()> {
    for_each_backend_on("material-test", |_, context, scene| {
        let renderer = render(context, scene, scene.view, 480, 270)?;
        check_against_cpu_shading(
            &renderer,
            &scene.camera,
            ("ubershader vs CPU reference", RELATIVE_BOUND),
        )?;
        Ok(())
    })
}
