//! Load timing of one big OBJ (issue 16's targets, a benchmark, not a test):
//! `tobj` alone with the renderer's options, then [`load_obj`] (tobj plus
//! the renderer's checks and repairs), then the seed tangents, each timed,
//! with the process's peak resident memory after each step (Linux VmHWM)
//! and the loaded mesh's in-memory size.
//!
//! `cargo run --release -p ubershade-renderer --example load_scale -- FILE.obj`

use std::path::PathBuf;
use std::time::Instant;

use ubershade_renderer::loading::{OBJ_LOAD_OPTIONS, load_obj};
use ubershade_renderer::tangents::compute_seed;

/// The peak resident memory so far, in MiB (0 where /proc is absent).
fn peak_mib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kib| kib / 1024)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path: PathBuf = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .ok_or("usage: load_scale FILE.obj")?;
    let start = Instant::now();
    let parsed = tobj::load_obj(&path, &OBJ_LOAD_OPTIONS)
        .map_err(|e| format!("{}: cannot parse OBJ: {e}", path.display()))?;
    let tobj_s = start.elapsed().as_secs_f64();
    drop(parsed);
    println!("tobj alone: {tobj_s:.2} s (peak so far {} MiB)", peak_mib());
    let start = Instant::now();
    let mut model = load_obj(&path)?;
    let load_s = start.elapsed().as_secs_f64();
    println!(
        "load_obj: {load_s:.2} s = {:.2}x tobj (peak so far {} MiB)",
        load_s / tobj_s,
        peak_mib()
    );
    let start = Instant::now();
    model.meshes.iter_mut().for_each(compute_seed);
    let seed_s = start.elapsed().as_secs_f64();
    let bytes: usize = model
        .meshes
        .iter()
        .map(|m| {
            size_of_val(m.positions.as_slice())
                + size_of_val(m.normals.as_slice())
                + size_of_val(m.uvs.as_slice())
                + size_of_val(m.tangents.as_slice())
                + size_of_val(m.tangent_flags.as_slice())
                + size_of_val(m.indices.as_slice())
        })
        .sum();
    let triangles: usize = model.meshes.iter().map(|m| m.triangle_count()).sum();
    println!(
        "seed tangents: {seed_s:.2} s; {triangles} triangles, mesh in memory {} MiB; peak {} MiB",
        bytes >> 20,
        peak_mib()
    );
    Ok(())
}
