//! Cold start to first frame (not a test): the wall time of each phase from
//! `main`'s entry to the first finished headless frame, in ms. The time
//! before `main` (exec, dynamic linking) is not seen here; wrap the command
//! in `time` for it.
//!
//! `WGPU_BACKEND=vulkan cargo run --release -p ubershade-renderer --example cold_start -- default 1280x720`
//! (scene, size; `WGPU_BACKEND` picks the backend as in `frame_time`).

use std::time::Instant;

use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gpu::GpuContext;

mod support;

/// Wall time between consecutive marks, each printed with its phase name.
struct Phases {
    start: Instant,
    last: Instant,
}

impl Phases {
    fn new() -> Phases {
        let now = Instant::now();
        Phases {
            start: now,
            last: now,
        }
    }

    fn mark(&mut self, phase: &str) {
        let now = Instant::now();
        println!(
            "{phase:<28} {:>9.1} ms",
            (now - self.last).as_secs_f64() * 1e3
        );
        self.last = now;
    }

    fn total(&self) {
        println!(
            "{:<28} {:>9.1} ms",
            "total (main to first frame)",
            (self.last - self.start).as_secs_f64() * 1e3
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut phases = Phases::new();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene_name = args.first().map_or("default", String::as_str);
    let (width, height) = support::size_arg(args.get(1))?;

    let scene = builtin_scene(scene_name)?;
    phases.mark("builtin scene");
    let gpu = GpuContext::headless_from_env()?;
    phases.mark("GpuContext::headless");
    let mut renderer = gpu.uploaded_renderer(&scene, scene.view, width, height)?;
    phases.mark("Renderer::new + upload");
    renderer.render(&scene.camera, &scene.view)?;
    renderer.gpu().wait_idle()?;
    phases.mark("first render + wait_idle");
    phases.total();
    println!("{} | {scene_name} | {width}x{height}", gpu.describe());
    Ok(())
}
