//! Tiled light culling (issue 5, item 1; DESIGN.md §3.4): lights have a
//! finite range, so the tiled image equals the naive loop's.
//!
//! many-lights is rendered with naive and tiled culling, same camera and
//! light cloud, in every precision, on both backends; the final buffers
//! must agree within 1e-3 relative (f32) wherever the naive value is
//! ≥ 1e-3. f16 and compact store the final buffer as halves, so a
//! reordered sum can round to the neighbouring half: 2^-10 more. The tile
//! counts must show real culling (tiles see a small share of the lights),
//! and a light cloud whose every light reaches every tile overflows the
//! lists and still matches.

use anyhow::{Result, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gbuffer::GbufferSlot;
use ubershade_renderer::passes::light_culling::{MAX_LIGHTS_PER_TILE, TILE_LIGHTS_OVERFLOW};
use ubershade_renderer::scene::{Culling, Precision, Scene, ViewSettings};
use ubershade_tests::{for_each_backend, render, texels};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;
const VALUE_FLOOR: f64 = 1e-3;

fn bound(precision: Precision) -> f64 {
    match precision {
        Precision::F32 => 1e-3,
        Precision::F16 | Precision::Compact => 1e-3 + 2f64.powi(-10),
    }
}

/// The final buffer of `scene` with `culling`, and whether the frame was
/// tiled, and its per-tile light counts when it was.
fn final_buffer(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
    precision: Precision,
    culling: Culling,
) -> Result<(Vec<[f32; 4]>, bool, Vec<u32>)> {
    let view = ViewSettings {
        precision,
        culling,
        ..scene.view
    };
    let renderer = render(context, scene, view, WIDTH, HEIGHT)?;
    let layout = renderer.layout();
    let image = renderer.read_gbuffer(GbufferSlot::Final)?;
    let counts = if renderer.frame_tiled() {
        renderer.read_tile_light_counts()?
    } else {
        Vec::new()
    };
    Ok((
        texels(&layout, GbufferSlot::Final, &image)?,
        renderer.frame_tiled(),
        counts,
    ))
}

/// Max relative difference over values ≥ VALUE_FLOOR, and how many.
fn compare(naive: &[[f32; 4]], tiled: &[[f32; 4]]) -> Result<(f64, usize)> {
    ensure!(naive.len() == tiled.len(), "size mismatch");
    let (mut worst, mut compared) = (0.0f64, 0usize);
    for (a, b) in naive.iter().zip(tiled) {
        for c in 0..3 {
            let (want, got) = (f64::from(a[c]), f64::from(b[c]));
            ensure!(got.is_finite(), "non-finite tiled value {got}");
            if want >= VALUE_FLOOR {
                worst = worst.max((got - want).abs() / want);
                compared += 1;
            }
        }
    }
    Ok((worst, compared))
}

#[test]
fn tiled_culling_equals_the_naive_loop() -> Result<()> {
    let mut scene = builtin_scene("many-lights")?;
    scene.set_light_cloud_count(256);
    let light_count = scene.all_lights().len();
    ensure!(light_count == 256, "{light_count} lights");
    for_each_backend(|backend, context| {
        for precision in Precision::ALL {
            let (naive, naive_tiled, _) = final_buffer(context, &scene, precision, Culling::Naive)?;
            let (tiled, tiled_tiled, counts) =
                final_buffer(context, &scene, precision, Culling::Tiled)?;
            ensure!(
                !naive_tiled && tiled_tiled,
                "culling modes were not applied"
            );
            let (worst, compared) = compare(&naive, &tiled)?;
            let listed: Vec<u32> = counts
                .iter()
                .copied()
                .filter(|c| *c != TILE_LIGHTS_OVERFLOW)
                .collect();
            let mean =
                listed.iter().map(|c| f64::from(*c)).sum::<f64>() / listed.len().max(1) as f64;
            let max = listed.iter().copied().max().unwrap_or(0);
            eprintln!(
                "{backend} {}: {compared} values, max relative difference {worst:e}; \
                 lights per tile mean {mean:.1}, max {max} of {light_count} ({} tiles)",
                precision.cli_name(),
                counts.len()
            );
            ensure!(compared > 50_000, "too few lit values: {compared}");
            ensure!(
                worst <= bound(precision),
                "{backend} {precision:?}: tiled differs from naive by {worst:e}"
            );
            ensure!(
                listed.len() == counts.len(),
                "no tile should overflow at 256 lights"
            );
            ensure!(
                mean * 4.0 < light_count as f64,
                "culling keeps {mean} of {light_count} lights per tile on average"
            );
        }
        Ok(())
    })
}

#[test]
fn overflowing_tiles_fall_back_to_every_light_and_stay_exact() -> Result<()> {
    let mut scene = builtin_scene("many-lights")?;
    let count = MAX_LIGHTS_PER_TILE as usize + 100;
    scene.set_light_cloud_count(count as u32);
    // Every light reaches every visible point: every tile overflows.
    if let Some(cloud) = &mut scene.light_cloud {
        cloud.light_range = 100.0;
        cloud.light_intensity = 0.6 / count as f32 * 64.0;
    }
    scene.set_light_cloud_count(count as u32);
    for_each_backend(|backend, context| {
        let (naive, _, _) = final_buffer(context, &scene, Precision::F32, Culling::Naive)?;
        let (tiled, _, counts) = final_buffer(context, &scene, Precision::F32, Culling::Tiled)?;
        let overflowed = counts
            .iter()
            .filter(|c| **c == TILE_LIGHTS_OVERFLOW)
            .count();
        let (worst, compared) = compare(&naive, &tiled)?;
        eprintln!(
            "{backend}: {overflowed} of {} tiles overflowed; {compared} values, max relative difference {worst:e}",
            counts.len()
        );
        ensure!(overflowed > 0, "no tile overflowed");
        ensure!(worst <= bound(Precision::F32), "{backend}: {worst:e}");
        Ok(())
    })
}

#[test]
fn auto_culls_in_tiles_only_with_many_lights() -> Result<()> {
    let mut scene = builtin_scene("many-lights")?;
    for_each_backend(|_, context| {
        for (count, expected) in [
            (1u32, false),
            (
                ubershade_renderer::passes::light_culling::AUTO_TILED_MIN_LIGHTS as u32,
                true,
            ),
            (256, true),
        ] {
            scene.set_light_cloud_count(count);
            let (_, tiled, _) = final_buffer(context, &scene, Precision::F32, Culling::Auto)?;
            ensure!(tiled == expected, "{count} lights: tiled {tiled}");
        }
        Ok(())
    })
}
