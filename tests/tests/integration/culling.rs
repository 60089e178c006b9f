//! Tiled light culling (issue 5, item 1; DESIGN.md §3.4): lights have a
//! finite range, so the tiled image equals the naive loop's. The same holds
//! for the 2.5D depth masks (`tiled-2.5d`, issue 15), which list a subset of
//! the bounds' lights.
//!
//! many-lights is rendered with naive and both tiled cullings, same camera and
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
use ubershade_renderer::passes::light_culling::{
    AUTO_TILED_MIN_LIGHTS, MAX_LIGHTS_PER_TILE, TILE_LIGHTS_OVERFLOW, TileCulling,
};
use ubershade_renderer::scene::{Culling, Precision, Scene, ViewMode, ViewSettings};
use ubershade_tests::{for_each_backend, render, texels};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// The tiled cullings, each with the mode its frames must use.
const TILED: [(Culling, TileCulling); 2] = [
    (Culling::Tiled, TileCulling::Bounds),
    (Culling::Tiled25D, TileCulling::DepthMask),
];

/// A frame's final buffer, how it culled its tiles (if it did), and its
/// per-tile light counts when it did.
type CulledFrame = (Vec<[f32; 4]>, Option<TileCulling>, Vec<u32>);

/// The final buffer of `scene` with `culling`, how the frame culled its
/// tiles (if it did), and its per-tile light counts when it did.
fn final_buffer(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
    precision: Precision,
    culling: Culling,
) -> Result<CulledFrame> {
    let view = ViewSettings {
        precision,
        culling,
        ..scene.view
    };
    let renderer = render(context, scene, view, WIDTH, HEIGHT)?;
    let layout = renderer.layout();
    let image = renderer.readback().gbuffer(GbufferSlot::Final)?;
    let counts = if renderer.stats().tile_culling.is_some() {
        renderer.readback().tile_light_counts()?
    } else {
        Vec::new()
    };
    Ok((
        texels(&layout, GbufferSlot::Final, &image)?,
        renderer.stats().tile_culling,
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

/// `scene` in f32 with naive and with `culling`: their difference, the
/// tiled frame's per-tile light counts, and how it culled its tiles.
fn naive_against_tiled_f32(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
    culling: Culling,
) -> Result<(Difference, Vec<u32>, Option<TileCulling>)> {
    let (naive, _, _) = final_buffer(context, scene, Precision::F32, Culling::Naive)?;
    let (tiled, tiled_frame, counts) = final_buffer(context, scene, Precision::F32, culling)?;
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
    if let Some(cloud) = &mut scene.light_cloud {
        // As the bench does: ranges shrink with √(64 / N).
        cloud.light_range *= (64.0f32 / 256.0).sqrt();
    }
    scene.set_light_cloud_count(256);
    let light_count = scene.all_lights().len();
    ensure!(light_count == 256, "{light_count} lights");
    for_each_backend(|backend, context| {
        for precision in Precision::ALL {
            let (naive, naive_tiled, _) = final_buffer(context, &scene, precision, Culling::Naive)?;
            ensure!(naive_tiled.is_none(), "naive culled in tiles");
            let mut listed_per_mode = Vec::new();
            for (culling, mode) in TILED {
                let what = format!("{backend} {} {}", precision.cli_name(), culling.cli_name());
                let (tiled, tiled_mode, counts) =
                    final_buffer(context, &scene, precision, culling)?;
                ensure!(
                    tiled_mode == Some(mode),
                    "{what}: the frame culled as {tiled_mode:?}"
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
                    "{what}: {} values, {} differ, max abs difference {:e}; \
                     lights per tile mean {mean:.2}, max {max} of {light_count} ({} tiles)",
                    difference.compared,
                    difference.differing,
                    difference.max_abs,
                    counts.len()
                );
                difference.check(&what)?;
                ensure!(
                    listed.len() == counts.len(),
                    "{what}: no tile should overflow at 256 lights"
                );
                ensure!(
                    mean * 8.0 < light_count as f64,
                    "{what}: culling keeps {mean} of {light_count} lights per tile on average"
                );
                listed_per_mode.push(listed);
            }
            // The depth mask only removes lights: no tile lists more than
            // with the bounds alone, and many-lights' tiles that span a
            // sphere and the ground behind it list fewer.
            let (bounds, masked) = (&listed_per_mode[0], &listed_per_mode[1]);
            let what = format!("{backend} {}", precision.cli_name());
            if let Some(tile) = bounds.iter().zip(masked).position(|(b, m)| m > b) {
                bail!(
                    "{what}: tile {tile} lists {} lights with the depth mask, {} without",
                    masked[tile],
                    bounds[tile]
                );
            }
            let (bounds_sum, masked_sum): (u32, u32) = (bounds.iter().sum(), masked.iter().sum());
            eprintln!(
                "{what}: light-tile pairs: bounds {bounds_sum}, depth mask {masked_sum} ({:.1} % fewer)",
                100.0 * (1.0 - f64::from(masked_sum) / f64::from(bounds_sum.max(1)))
            );
            ensure!(
                masked_sum < bounds_sum,
                "{what}: the depth mask lists {masked_sum} lights over all tiles, the bounds {bounds_sum}: \
                 it removed none"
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
        for (culling, _) in TILED {
            let what = format!("{backend} {}", culling.cli_name());
            let (difference, counts, _) = naive_against_tiled_f32(context, &scene, culling)?;
            let overflowed = overflowed_tiles(&counts);
            eprintln!(
                "{what}: {overflowed} of {} tiles overflowed; {} values, {} differ, max abs difference {:e}",
                counts.len(),
                difference.compared,
                difference.differing,
                difference.max_abs
            );
            ensure!(overflowed > 0, "{what}: no tile overflowed");
            difference.check(&format!("{what} overflowing tiles"))?;
        }
        Ok(())
    })
}

#[test]
fn auto_follows_the_measured_crossovers() -> Result<()> {
    let mut scene = builtin_scene("many-lights")?;
    for_each_backend(|_, context| {
        for (count, expected) in [
            (1, None),
            (AUTO_TILED_MIN_LIGHTS - 1, None),
            (AUTO_TILED_MIN_LIGHTS, Some(TileCulling::Bounds)),
            (1024, Some(TileCulling::Bounds)),
        ] {
            scene.set_light_cloud_count(count as u32);
            let (_, culled, _) = final_buffer(context, &scene, Precision::F32, Culling::Auto)?;
            ensure!(
                culled == expected,
                "{count} lights: auto culled as {culled:?}, not {expected:?}"
            );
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
        for (culling, mode) in TILED {
            let backend = format!("{backend} {}", culling.cli_name());
            let (difference, counts, tiled_frame) =
                naive_against_tiled_f32(context, &scene, culling)?;
            ensure!(
                tiled_frame == Some(mode),
                "{backend}: culled as {tiled_frame:?}"
            );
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
            ensure!(overflowed == 0, "{backend}: {overflowed} tiles overflowed");
            difference.check(&format!("{backend} {count} lights"))?;
        }
        Ok(())
    })
}

/// Frames of the repeat test per configuration and backend, and of its
/// position-view configuration on GL: that one still raced there until the
/// light culling fenced its depth read (`passes/compute_fence.rs`). Without
/// the fence it failed in 4 of 5 runs of 600 frames (at frames 55, 121 and
/// 331), with it in none of 5.
const REPEATED_FRAMES: usize = 50;
const REPEATED_POSITION_FRAMES_GL: usize = 600;

/// The configuration that was sometimes wrong on GL (issues 25 and 26): a
/// compact frame culled in tiles, rendered [`REPEATED_FRAMES`] times on one
/// renderer, must come out bit-equal every time. The camera alternates
/// between two views (each read-back is compared with the first of its
/// view), and one to three frames go back to back before a read-back, so
/// a culling pass that read the depth of the frame before, or depth not
/// yet written, makes other tiles and a visible difference rather than the
/// same image. At the repro's size and light count (547×389,
/// 64 lights); `auto` is tiled there. Every precision, on both backends;
/// the position view (its view pass samples depth, the pending scene that
/// hid the geometry pass's write from llvmpipe) for
/// [`REPEATED_POSITION_FRAMES_GL`] on GL.
#[test]
fn a_tiled_frame_repeats_bit_equal_over_many_frames() -> Result<()> {
    const SIZE: (u32, u32) = (547, 389);
    let mut scene = builtin_scene("many-lights")?;
    scene.set_light_cloud_count(64);
    let mut turned = scene.camera;
    turned.yaw += 0.7;
    turned.distance *= 0.8;
    let cameras = [scene.camera, turned];
    for_each_backend(|backend, context| {
        for (precision, culling, mode, frames) in [
            (
                Precision::Compact,
                Culling::Tiled,
                ViewMode::Final,
                REPEATED_FRAMES,
            ),
            (
                Precision::Compact,
                Culling::Auto,
                ViewMode::Final,
                REPEATED_FRAMES,
            ),
            (
                Precision::F32,
                Culling::Tiled,
                ViewMode::Final,
                REPEATED_FRAMES,
            ),
            // A g-buffer view samples depth in the view pass too (compact
            // rebuilds positions from it), as every view did before d65f6e4.
            (
                Precision::Compact,
                Culling::Tiled,
                ViewMode::Position,
                if backend == "gl" {
                    REPEATED_POSITION_FRAMES_GL
                } else {
                    REPEATED_FRAMES
                },
            ),
        ] {
            let view = ViewSettings {
                precision,
                culling,
                mode,
                ..scene.view
            };
            let mut renderer = context.uploaded_renderer(&scene, view, SIZE.0, SIZE.1)?;
            let mut firsts: Vec<Vec<[f32; 4]>> = Vec::new();
            let (mut frame, mut read) = (0, 0);
            while frame < frames {
                // One to three frames of a view back to back (submitted
                // without waiting, as an editor's frames are), then the
                // last is read back.
                let camera = &cameras[read % cameras.len()];
                for _ in 0..=read % 3 {
                    renderer.render(camera, &view)?;
                    frame += 1;
                }
                ensure!(
                    renderer.stats().tile_culling.is_some(),
                    "{backend}: {culling:?} did not cull in tiles"
                );
                let image = renderer.readback().gbuffer(GbufferSlot::Final)?;
                let final_buffer = texels(&renderer.layout(), GbufferSlot::Final, &image)?;
                read += 1;
                let Some(first) = firsts.get((read - 1) % cameras.len()) else {
                    firsts.push(final_buffer);
                    continue;
                };
                let difference = Difference::of(first, &final_buffer)?;
                if difference.differing > 0 {
                    bail!(
                        "{backend}, {precision:?} {culling:?} {mode:?}: frame {frame} (read-back {read}) differs from the first \
                         frame of its view in {} of {} values (max |diff| {:.3e} at {:?}): \
                         the frame is not deterministic",
                        difference.differing,
                        difference.compared,
                        difference.max_abs,
                        difference.at
                    );
                }
            }
            println!("{backend}: {precision:?} {culling:?} {mode:?}: {frames} frames bit-equal");
        }
        Ok(())
    })
}
