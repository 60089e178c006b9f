//! What the per-pass timestamps cost (not a test): renders a built-in
//! scene headless with `FrameTiming::set_pass_timing` on and off, alternating
//! every `BATCH` frames so that a machine's changing load falls on both,
//! and prints the median wall time of a frame (render + wait for the GPU)
//! and the median whole-frame GPU time (`GpuTimer`) of each, and the last
//! frame's per-pass times.
//!
//! `WGPU_BACKEND=vulkan cargo run -p ubershade-renderer --example pass_timing_cost -- material-test 1280x720 6`
//! (scene, size, rounds of `BATCH` frames on and `BATCH` off).

use std::time::Instant;

use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gpu::GpuContext;

mod support;

/// Frames per setting before switching.
const BATCH: usize = 5;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene_name = args.first().map_or("material-test", String::as_str);
    let (width, height) = support::size_arg(args.get(1))?;
    let rounds: usize = args.get(2).map_or(Ok(6), |s| s.parse::<usize>())?.max(1);

    let scene = builtin_scene(scene_name)?;
    let gpu = GpuContext::headless_from_env()?;
    let mut renderer = gpu.uploaded_renderer(&scene, scene.view, width, height)?;
    for _ in 0..3 {
        renderer.render(&scene.camera, &scene.view)?;
        renderer.timing_mut().finish_frame_gpu_ms()?;
    }
    // [off, on]: wall ms, GPU frame ms.
    let mut wall = [Vec::new(), Vec::new()];
    let mut frame_gpu = [Vec::new(), Vec::new()];
    for _ in 0..rounds {
        for on in [false, true] {
            renderer.timing_mut().set_pass_timing(on)?;
            for _ in 0..BATCH {
                let start = Instant::now();
                renderer.render(&scene.camera, &scene.view)?;
                let gpu_ms = renderer.timing_mut().finish_frame_gpu_ms()?;
                wall[usize::from(on)].push(start.elapsed().as_secs_f64() * 1e3);
                if let Some(ms) = gpu_ms {
                    frame_gpu[usize::from(on)].push(f64::from(ms));
                }
            }
        }
    }
    let passes = renderer
        .timing()
        .pass_timings()
        .map(|t| {
            t.iter()
                .map(|p| format!("{} {:.2}", p.pass.key(), p.ms))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_else(|| "no GPU timestamps".into());
    let [wall_off, wall_on] = wall.map(median);
    let [gpu_off, gpu_on] = frame_gpu.map(median);
    println!(
        "{} | {scene_name} | {width}x{height} | {} frames each\n\
         pass timestamps off: frame {wall_off:.2} ms wall, {gpu_off:.2} ms GPU\n\
         pass timestamps on:  frame {wall_on:.2} ms wall, {gpu_on:.2} ms GPU (on/off wall {:.3}, GPU {:.3})\n\
         passes (ms): {passes}",
        gpu.describe(),
        rounds * BATCH,
        wall_on / wall_off,
        gpu_on / gpu_off,
    );
    Ok(())
}
