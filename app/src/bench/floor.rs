//! The floor microbenchmark of `ubershade bench --floor` (issue 15): for
//! each g-buffer precision, on the bench scene's own layout at the sweep's
//! size, the GPU time of a fullscreen pass that only writes the bytes the
//! geometry pass writes and of one that only reads the bytes the lighting
//! pass reads (`ubershade_renderer::passes::floor`). They are this
//! adapter's physical limit for moving the g-buffer: the summary states the
//! frame's passes as ratios to them.

use anyhow::Result;
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::passes::floor::FloorKind;
use ubershade_renderer::scene::{Precision, Scene, ViewSettings};

use super::record::FloorRecord;
use super::timing::{Timing, renderer_for, summarize, time_frames};

/// Measures the floor of each of `precisions` on `scene`'s layout at
/// `width × height`: `frames` timed passes of each kind after `warmup`.
pub fn measure_floor(
    gpu: &RenderDevice,
    scene: &Scene,
    (width, height): (u32, u32),
    precisions: &[Precision],
    (warmup, frames): (usize, usize),
    timing: &mut Timing,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<FloorRecord>> {
    let mut renderer = renderer_for(gpu, scene, scene.view, (width, height))?;
    let mut records = Vec::new();
    for &precision in precisions {
        let view = ViewSettings {
            precision,
            ..ViewSettings::default()
        };
        // One frame builds the precision's layout and targets.
        renderer.render(&scene.camera, &view)?;
        let layout = renderer.layout();
        let mut medians = [f64::NAN; 2];
        for (kind, median) in FloorKind::ALL.into_iter().zip(&mut medians) {
            let times = time_frames(
                &mut renderer,
                &mut timing.gpu,
                (warmup, frames.max(1)),
                |r| Ok(r.render_floor(kind)?),
            )?;
            *median = summarize(times).0;
            progress(&format!(
                "floor {} {}: {:.2} ms for {} B/px",
                precision.cli_name(),
                kind.name(),
                *median,
                kind.bytes_per_pixel(&layout)
            ));
        }
        records.push(FloorRecord {
            precision: precision.cli_name().into(),
            frames: frames.max(1) as u32,
            write_bytes_per_pixel: FloorKind::Write.bytes_per_pixel(&layout),
            write_ms: medians[0],
            read_bytes_per_pixel: FloorKind::Read.bytes_per_pixel(&layout),
            read_ms: medians[1],
        });
    }
    Ok(records)
}
