//! Frame-time baseline (not a test): renders a built-in scene headless and
//! prints the median, min and max CPU time around submit + poll(wait) over
//! N frames after warm-up. `ubershade bench` (a later issue) supersedes it.
//!
//! `cargo run --release -p ubershade-renderer --example frame_time -- default 0 1280x720 20`
//! (scene, light count — 0 keeps the scene's lights —, size, frames).

use std::time::Instant;

use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gpu::GpuContext;

mod support;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene_name = args.first().map_or("default", String::as_str);
    let lights: u32 = args.get(1).map_or(Ok(0), |s| s.parse())?;
    let (width, height) = support::size_arg(args.get(2))?;
    let frames: usize = args.get(3).map_or(Ok(20), |s| s.parse::<usize>())?.max(1);

    let mut scene = builtin_scene(scene_name)?;
    if lights > 0 {
        scene.set_light_cloud_count(lights);
    }
    let gpu = GpuContext::headless_from_env()?;
    let mut renderer = gpu.uploaded_renderer(&scene, scene.view, width, height)?;
    for _ in 0..3 {
        renderer.render(&scene.camera, &scene.view)?;
        renderer.gpu().wait_idle()?;
    }
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let start = Instant::now();
        renderer.render(&scene.camera, &scene.view)?;
        renderer.gpu().wait_idle()?;
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "{} | {scene_name} | {} lights | {width}x{height} | {frames} frames | median {median:.2} ms, min {:.2} ms, max {:.2} ms",
        gpu.describe(),
        scene.all_lights().len(),
        times[0],
        times[times.len() - 1]
    );
    Ok(())
}
