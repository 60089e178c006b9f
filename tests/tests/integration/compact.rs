//! The `compact` g-buffer (DESIGN.md §3.2): no position texture, position
//! rebuilt from the reversed-Z Depth32Float buffer, normals as 16-bit
//! unorms.
//!
//! material-test is rendered in f32, f16 and compact with the same camera
//! and the same rasterization, so every surface pixel has the same
//! interpolated f32 position and normal before the store. The f32 g-buffer
//! stores them exactly (f32 bits), which makes it the reference:
//!
//! - positions: f16 stores each component as a half (round toward zero on
//!   llvmpipe: < 2^-10 relative); compact rebuilds them from depth
//!   (`reconstruct_position`, decoded here by the CPU mirror from the
//!   read-back depth). The test prints the table of docs/accuracy-encodings.md
//!   and asserts compact's max relative error is ≤ 1e-5 and below a tenth
//!   of f16's;
//! - normals: compact's unorm16 octahedral normals against the f32 ones
//!   stay within the design's 0.004° (measured, CPU mirror: 0.0037°) plus
//!   f32 decode noise;
//! - the GPU's own reconstruction (the position view, and the ubershader,
//!   whose output the encodings test checks against the CPU) agrees with
//!   the mirror: the ubershader is compared in `encodings.rs`.

use anyhow::{Result, ensure};
use glam::DVec3;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::readback::GbufferReadback;
use ubershade_renderer::reference::encoding::angle_between;
use ubershade_renderer::scene::{BACKGROUND_ID, Precision, ViewSettings};
use ubershade_tests::{for_each_backend, for_each_backend_on, render};

const WIDTH: u32 = 480;
const HEIGHT: u32 = 270;
/// Compact's position error bound (relative to |p|): D32F reversed-Z
/// holds 1/z to about 6e-8 relative, and the rebuild's f32 arithmetic adds
/// a few ulps; 1e-5 leaves room for both and is still 20× below f16.
const COMPACT_POSITION_RELATIVE_MAX: f64 = 1e-5;
/// DESIGN.md §3.2: octahedral in 16-bit unorm, max error.
const OCTAHEDRAL_UNORM16_MAX_DEG: f64 = 0.004;
/// f32 decode noise on top of the storage error (an f32 normalize and the
/// fold are good to ~1e-5°).
const NORMAL_DECODE_NOISE_DEG: f64 = 1e-4;

/// Mean and max of a relative error.
#[derive(Default)]
struct Stats {
    sum: f64,
    max: f64,
    count: usize,
}

impl Stats {
    fn add(&mut self, v: f64) {
        self.sum += v;
        self.max = self.max.max(v);
        self.count += 1;
    }

    fn mean(&self) -> f64 {
        self.sum / self.count.max(1) as f64
    }
}

fn read(
    context: &ubershade_renderer::gpu::GpuContext,
    precision: Precision,
) -> Result<GbufferReadback> {
    let scene = builtin_scene("material-test")?;
    let view = ViewSettings {
        precision,
        ..scene.view
    };
    let renderer = render(context, &scene, view, WIDTH, HEIGHT)?;
    ensure!(renderer.layout().precision == precision);
    Ok(renderer.readback().gbuffer_all()?)
}

#[test]
fn compact_positions_from_depth_beat_stored_f16_positions() -> Result<()> {
    for_each_backend(|backend, context| {
        let reference = read(context, Precision::F32)?;
        let f16 = read(context, Precision::F16)?;
        let compact = read(context, Precision::Compact)?;
        ensure!(
            compact.depth.len() == compact.len(),
            "compact reads depth back"
        );
        let (mut f16_error, mut compact_error) = (Stats::default(), Stats::default());
        let mut normal_error = Stats::default();
        for i in 0..reference.len() {
            let want = reference.surface(i);
            let (half, packed) = (f16.surface(i), compact.surface(i));
            if want.material_id == BACKGROUND_ID
                || half.material_id != want.material_id
                || packed.material_id != want.material_id
            {
                continue;
            }
            let p: DVec3 = want.position;
            f16_error.add((half.position - p).length() / p.length());
            compact_error.add((packed.position - p).length() / p.length());
            normal_error.add(angle_between(want.normal, packed.normal).to_degrees());
        }
        eprintln!(
            "{backend}: eye-space position error against f32 over {} pixels",
            compact_error.count
        );
        eprintln!("| precision | mean relative | max relative |");
        eprintln!("|---|---|---|");
        eprintln!(
            "| f16 (stored) | {:.3e} | {:.3e} |",
            f16_error.mean(),
            f16_error.max
        );
        eprintln!(
            "| compact (reversed-Z D32F) | {:.3e} | {:.3e} |",
            compact_error.mean(),
            compact_error.max
        );
        eprintln!(
            "{backend}: compact unorm16 normals against f32: mean {:.3e}°, max {:.3e}°",
            normal_error.mean(),
            normal_error.max
        );
        ensure!(
            compact_error.count > 50_000,
            "too few pixels: {}",
            compact_error.count
        );
        ensure!(
            compact_error.max <= COMPACT_POSITION_RELATIVE_MAX,
            "{backend}: compact position max relative error {:e} > {COMPACT_POSITION_RELATIVE_MAX:e}",
            compact_error.max
        );
        ensure!(
            compact_error.max * 10.0 < f16_error.max,
            "{backend}: compact ({:e}) is not 10× better than f16 ({:e})",
            compact_error.max,
            f16_error.max
        );
        ensure!(
            normal_error.max <= OCTAHEDRAL_UNORM16_MAX_DEG + NORMAL_DECODE_NOISE_DEG,
            "{backend}: compact normal error {}° above the unorm16 bound",
            normal_error.max
        );
        Ok(())
    })
}

/// Switching to the compact layout (or resizing) reallocates the output
/// texture and bumps `output_generation`, so the editor re-registers its
/// egui texture; a plain frame does not. The pixel probe decodes a compact
/// pixel to the f32 layout's position and normal.
#[test]
fn a_layout_switch_is_announced_and_the_probe_reads_compact_pixels() -> Result<()> {
    for_each_backend_on("material-test", |backend, context, scene| {
        let mut renderer = render(context, scene, scene.view, WIDTH, HEIGHT)?;
        let generation = renderer.stats().output_generation;
        renderer.render(&scene.camera, &scene.view)?;
        ensure!(
            renderer.stats().output_generation == generation,
            "a frame keeps the output"
        );
        let f32_probe = ubershade_renderer::probe::probe_pixel(&renderer, WIDTH / 2, HEIGHT / 2)?;
        let compact = ViewSettings {
            precision: Precision::Compact,
            ..scene.view
        };
        renderer.render(&scene.camera, &compact)?;
        ensure!(
            renderer.stats().output_generation != generation,
            "{backend}: the layout switch reallocated the output without saying so"
        );
        let compact_probe =
            ubershade_renderer::probe::probe_pixel(&renderer, WIDTH / 2, HEIGHT / 2)?;
        ensure!(
            !compact_probe.is_background(),
            "the centre pixel is covered"
        );
        ensure!(compact_probe.material_id == f32_probe.material_id);
        let distance = glam::Vec3::from_array(compact_probe.position)
            .distance(glam::Vec3::from_array(f32_probe.position));
        let length = glam::Vec3::from_array(f32_probe.position).length();
        ensure!(
            distance <= COMPACT_POSITION_RELATIVE_MAX as f32 * length,
            "{backend}: probe position {:?} vs f32 {:?}",
            compact_probe.position,
            f32_probe.position
        );
        let before = renderer.stats().output_generation;
        renderer.resize(WIDTH / 2, HEIGHT / 2);
        ensure!(
            renderer.stats().output_generation != before,
            "a resize is announced"
        );
        Ok(())
    })
}
