//! Tiled light culling (issue 5, item 1; DESIGN.md §3.4): lights have a
//! finite range, so the tiled image equals the naive loop's.
//!
//! many-lights is rendered with naive and tiled culling, same camera and
//! light cloud, in every precision, on both backends; the final buffers
//! must be bit-equal on every channel (alpha included) of every pixel, dark
//! ones included. A light outside a tile contributes exactly zero there
//! (the range window is 0 beyond the range), and light_culling.wgsl writes
//! each tile's list in ascending light index, the naive loop's order,
//! whatever order its invocations ran in: the sums are the same sums.
//! (Before the lists were ordered, lights were appended in the order of
//! atomics: 67,846 of 230,400 f32 values differed by up to 7.6e-6, one
//! ulp at radiance 83.) The tile counts must show real culling (tiles see
//! a small share of the lights), and a light cloud whose every light
//! reaches every tile overflows the lists and still matches.

use anyhow::{Result, bail, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gbuffer::GbufferSlot;
use ubershade_renderer::passes::light_culling::{MAX_LIGHTS_PER_TILE, TILE_LIGHTS_OVERFLOW};
use ubershade_renderer::scene::{Culling, Precision, Scene, ViewSettings};
use ubershade_tests::{for_each_backend, render, texels};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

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

/// Tiled against naive on every channel of every pixel: the largest
/// absolute difference (and where), and how many values differ at all.
struct Difference {
    max_abs: f64,
    at: Option<(usize, usize, f32, f32)>,
    differing: usize,
    compared: usize,
}

impl Difference {
    fn of(naive: &[[f32; 4]], tiled: &[[f32; 4]]) -> Result<Difference> {
        ensure!(naive.len() == tiled.len(), "size mismatch");
        let mut difference = Difference {
            max_abs: 0.0,
            at: None,
            differing: 0,
            compared: 0,
        };
        for (pixel, (a, b)) in naive.iter().zip(tiled).enumerate() {
            for c in 0..4 {
                ensure!(
                    a[c].is_finite() && b[c].is_finite(),
                    "pixel {pixel} channel {c}: non-finite naive {} / tiled {}",
                    a[c],
                    b[c]
                );
                let abs = (f64::from(a[c]) - f64::from(b[c])).abs();
                difference.compared += 1;
                difference.differing += usize::from(a[c].to_bits() != b[c].to_bits());
                if abs > difference.max_abs {
                    difference.max_abs = abs;
                    difference.at = Some((pixel, c, a[c], b[c]));
                }
            }
        }
        Ok(difference)
    }

    fn check(&self, what: &str) -> Result<()> {
        ensure!(
            self.compared == WIDTH as usize * HEIGHT as usize * 4,
            "{what}: {} values compared, expected every channel of every pixel",
            self.compared
        );
        match self.at {
            Some((pixel, c, naive, tiled)) if self.differing > 0 => bail!(
                "{what}: tiled is not bit-equal to naive: {} of {} values differ, by up to {:e} \
                 (pixel ({}, {}) channel {c}: naive {naive} vs tiled {tiled})",
                self.differing,
                self.compared,
                self.max_abs,
                pixel % WIDTH as usize,
                pixel / WIDTH as usize,
            ),
            _ if self.differing > 0 => bail!(
                "{what}: {} values differ only in their bits (NaN or signed zero)",
                self.differing
            ),
            _ => Ok(()),
        }
    }
}

/// `scene` in f32 with naive and with tiled culling: their difference, the
/// tiled frame's per-tile light counts, and whether it was tiled.
fn naive_against_tiled_f32(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
) -> Result<(Difference, Vec<u32>, bool)> {
    let (naive, _, _) = final_buffer(context, scene, Precision::F32, Culling::Naive)?;
    let (tiled, tiled_frame, counts) =
        final_buffer(context, scene, Precision::F32, Culling::Tiled)?;
    Ok((Difference::of(&naive, &tiled)?, counts, tiled_frame))
}

/// Tiles whose list overflowed.
fn overflowed_tiles(counts: &[u32]) -> usize {
    counts
        .iter()
        .filter(|c| **c == TILE_LIGHTS_OVERFLOW)
        .count()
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
            let difference = Difference::of(&naive, &tiled)?;
            let listed: Vec<u32> = counts
                .iter()
                .copied()
                .filter(|c| *c != TILE_LIGHTS_OVERFLOW)
                .collect();
            let mean =
                listed.iter().map(|c| f64::from(*c)).sum::<f64>() / listed.len().max(1) as f64;
            let max = listed.iter().copied().max().unwrap_or(0);
            eprintln!(
                "{backend} {}: {} values, {} differ, max abs difference {:e}; \
                 lights per tile mean {mean:.1}, max {max} of {light_count} ({} tiles)",
                precision.cli_name(),
                difference.compared,
                difference.differing,
                difference.max_abs,
                counts.len()
            );
            difference.check(&format!("{backend} {}", precision.cli_name()))?;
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
        let (difference, counts, _) = naive_against_tiled_f32(context, &scene)?;
        let overflowed = overflowed_tiles(&counts);
        eprintln!(
            "{backend}: {overflowed} of {} tiles overflowed; {} values, {} differ, max abs difference {:e}",
            counts.len(),
            difference.compared,
            difference.differing,
            difference.max_abs
        );
        ensure!(overflowed > 0, "no tile overflowed");
        difference.check(&format!("{backend} overflowing tiles"))?;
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

/// More lights than one hit-mask chunk (`CULLING_HIT_WORDS` × 32 = 2,048):
/// the tile lists are built chunk by chunk and stay in index order, so
/// 4,096 lights are still bit-equal to naive, without overflowing.
#[test]
fn lights_beyond_one_mask_chunk_stay_bit_equal() -> Result<()> {
    let mut scene = builtin_scene("many-lights")?;
    let count = 4096u32;
    ensure!(
        count > ubershade_renderer::passes::light_culling::CULLING_HIT_WORDS * 32,
        "the scene must span two chunks"
    );
    if let Some(cloud) = &mut scene.light_cloud {
        // As the bench does: ranges shrink with √(64 / N), so tiles still
        // see a share of the lights.
        cloud.light_range *= (64.0f32 / count as f32).sqrt();
    }
    scene.set_light_cloud_count(count);
    for_each_backend(|backend, context| {
        let (difference, counts, tiled_frame) = naive_against_tiled_f32(context, &scene)?;
        ensure!(tiled_frame, "the frame was not tiled");
        let overflowed = overflowed_tiles(&counts);
        eprintln!(
            "{backend}: {count} lights, {overflowed} of {} tiles overflowed, max {} lights in a tile; {} values, {} differ",
            counts.len(),
            counts
                .iter()
                .filter(|c| **c != TILE_LIGHTS_OVERFLOW)
                .max()
                .unwrap_or(&0),
            difference.compared,
            difference.differing
        );
        ensure!(overflowed == 0, "{overflowed} tiles overflowed");
        difference.check(&format!("{backend} {count} lights"))
    })
}
