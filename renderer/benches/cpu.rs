//! CPU benches of the loading path on a generated 1M-triangle mesh
//! (docs/performance-cpu.md has the numbers and the targets):
//! - `obj_load`: `tobj::load_obj` alone with the renderer's own options,
//!   against [`load_obj`] (tobj plus the renderer's checks, degenerate
//!   filtering, vertex compaction and normal fix-up, up to a GPU-ready
//!   [`MeshData`] without tangents), and [`load_obj`] followed by
//!   [`compute_seed`], which is what the scene loaders do.
//! - `tangents`: [`compute_seed`] and [`compute_mikktspace`] on the loaded mesh,
//!   in wall time, and `tangents_cpu`: the same in the bench thread's on-CPU
//!   time (Linux only), which other processes sharing the cores inflate far
//!   less. Both functions run on the calling thread alone.
//!
//! `cargo bench -p ubershade-renderer --bench cpu`
//!
//! The OBJ is a wavy height field with `v`, `vt`, `vn` and `f v/vt/vn` lines,
//! written once to a temporary file (about 100 MB).

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkGroup, Criterion, SamplingMode, Throughput, measurement::WallTime};
use ubershade_renderer::loading::{OBJ_LOAD_OPTIONS, load_obj};
use ubershade_renderer::scene::MeshData;
use ubershade_renderer::tangents::{compute_mikktspace, compute_seed};

/// Quads along x and along y of the generated grid; two triangles each,
/// so `2 · 1000 · 500` = 1,000,000 triangles on 1001 · 501 vertices.
const GRID_COLUMNS: usize = 1000;
const GRID_ROWS: usize = 500;
const TRIANGLES: u64 = (2 * GRID_COLUMNS * GRID_ROWS) as u64;

/// Height of the grid's waves (the grid spans 2 × 1 units).
const WAVE_AMPLITUDE: f32 = 0.05;
/// Angular frequency of the waves along x and y, in radians per unit.
const WAVE_FREQUENCY: f32 = 12.0;

/// Criterion's smallest sample count; every iteration here takes 0.1–2 s,
/// so flat sampling with ten samples keeps the whole run to a few minutes.
const SAMPLES: usize = 10;
const WARM_UP: Duration = Duration::from_secs(1);
const MEASUREMENT: Duration = Duration::from_secs(8);

/// On-CPU time of the calling thread so far: the first field of Linux's
/// `/proc/thread-self/schedstat`, in ns. `None` where that file is missing.
fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// Runs `f` `iters` times and returns the thread's on-CPU time for them.
fn cpu_time_of(iters: u64, mut f: impl FnMut()) -> Duration {
    let start = thread_cpu_time().unwrap_or_default();
    for _ in 0..iters {
        f();
    }
    thread_cpu_time().unwrap_or_default().saturating_sub(start)
}

/// The height field `z(x, y)` and its analytic unit normal.
fn height_and_normal(x: f32, y: f32) -> (f32, [f32; 3]) {
    let (sx, cx) = (WAVE_FREQUENCY * x).sin_cos();
    let (sy, cy) = (WAVE_FREQUENCY * y).sin_cos();
    let z = WAVE_AMPLITUDE * sx * cy;
    let dzdx = WAVE_AMPLITUDE * WAVE_FREQUENCY * cx * cy;
    let dzdy = -WAVE_AMPLITUDE * WAVE_FREQUENCY * sx * sy;
    let len = (dzdx * dzdx + dzdy * dzdy + 1.0).sqrt();
    (z, [-dzdx / len, -dzdy / len, 1.0 / len])
}

/// The OBJ text of the grid: one `v`, `vt` and `vn` per grid point, and two
/// counter-clockwise `f v/vt/vn` triangles per quad.
fn grid_obj() -> String {
    let stride = GRID_COLUMNS + 1;
    let mut text = String::with_capacity(100 << 20);
    let mut points = Vec::with_capacity(stride * (GRID_ROWS + 1));
    for row in 0..=GRID_ROWS {
        for column in 0..=GRID_COLUMNS {
            let u = column as f32 / GRID_COLUMNS as f32;
            let v = row as f32 / GRID_ROWS as f32;
            points.push((u, v, 2.0 * u, v));
        }
    }
    // Writing into a String cannot fail; the results are ignored on purpose.
    for &(_, _, x, y) in &points {
        let (z, _) = height_and_normal(x, y);
        let _ = writeln!(text, "v {x} {y} {z}");
    }
    for &(u, v, _, _) in &points {
        let _ = writeln!(text, "vt {u} {v}");
    }
    for &(_, _, x, y) in &points {
        let (_, [nx, ny, nz]) = height_and_normal(x, y);
        let _ = writeln!(text, "vn {nx} {ny} {nz}");
    }
    for row in 0..GRID_ROWS {
        for column in 0..GRID_COLUMNS {
            // OBJ indices are 1-based.
            let a = row * stride + column + 1;
            let (b, c, d) = (a + 1, a + stride + 1, a + stride);
            let _ = writeln!(text, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
            let _ = writeln!(text, "f {a}/{a}/{a} {c}/{c}/{c} {d}/{d}/{d}");
        }
    }
    text
}

/// A group with the shared sampling settings and a per-triangle throughput.
fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(SAMPLES)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(WARM_UP)
        .measurement_time(MEASUREMENT)
        .throughput(Throughput::Elements(TRIANGLES));
    group
}

/// The single mesh of the generated OBJ, checked to be the whole grid.
fn load_mesh(path: &Path) -> MeshData {
    let model = match load_obj(path) {
        Ok(model) => model,
        Err(e) => panic!("the generated OBJ does not load: {e}"),
    };
    assert!(
        model.warnings.is_empty(),
        "generated OBJ warnings: {:?}",
        model.warnings
    );
    let [mesh] = <[MeshData; 1]>::try_from(model.meshes)
        .unwrap_or_else(|meshes| panic!("{} meshes instead of one", meshes.len()));
    assert_eq!(mesh.triangle_count() as u64, TRIANGLES);
    assert_eq!(mesh.vertex_count(), (GRID_COLUMNS + 1) * (GRID_ROWS + 1));
    mesh
}

fn benches(c: &mut Criterion) {
    let file = match tempfile::Builder::new()
        .prefix("ubershade-bench-grid-")
        .suffix(".obj")
        .tempfile()
    {
        Ok(file) => file,
        Err(e) => panic!("cannot create a temporary OBJ: {e}"),
    };
    let text = grid_obj();
    if let Err(e) = std::fs::write(file.path(), &text) {
        panic!("cannot write {}: {e}", file.path().display());
    }
    let path = file.path();
    let mesh = load_mesh(path);
    println!(
        "generated grid OBJ: {} bytes, {TRIANGLES} triangles, {} vertices",
        text.len(),
        mesh.vertex_count()
    );
    drop(text);

    let mut load = group(c, "obj_load");
    load.bench_function("tobj_alone", |b| {
        b.iter(|| black_box(tobj::load_obj(path, &OBJ_LOAD_OPTIONS)))
    });
    load.bench_function("load_obj", |b| b.iter(|| black_box(load_obj(path))));
    load.bench_function("load_obj_then_seed_tangents", |b| {
        b.iter(|| {
            let mut model = load_obj(path);
            if let Ok(model) = &mut model {
                model.meshes.iter_mut().for_each(compute_seed);
            }
            black_box(model)
        })
    });
    load.finish();

    // Both methods overwrite the mesh's tangents, so one mesh serves every iteration.
    let mut tangents = group(c, "tangents");
    let mut seed_mesh = mesh.clone();
    tangents.bench_function("seed", |b| {
        b.iter(|| compute_seed(black_box(&mut seed_mesh)))
    });
    let mut mikk_mesh = mesh;
    // Checked once, so the timed calls below cannot be timing an error path.
    if let Err(e) = compute_mikktspace(&mut mikk_mesh) {
        panic!("MikkTSpace fails on the generated mesh: {e}");
    }
    tangents.bench_function("mikktspace", |b| {
        b.iter(|| black_box(compute_mikktspace(black_box(&mut mikk_mesh))))
    });
    tangents.finish();

    if thread_cpu_time().is_none() {
        println!("tangents_cpu skipped: no /proc/thread-self/schedstat");
        return;
    }
    let mut cpu = group(c, "tangents_cpu");
    cpu.bench_function("seed", |b| {
        b.iter_custom(|iters| cpu_time_of(iters, || compute_seed(black_box(&mut seed_mesh))))
    });
    cpu.bench_function("mikktspace", |b| {
        b.iter_custom(|iters| {
            cpu_time_of(iters, || {
                let _ = black_box(compute_mikktspace(black_box(&mut mikk_mesh)));
            })
        })
    });
    cpu.finish();
}

criterion::criterion_group!(cpu, benches);
criterion::criterion_main!(cpu);
