//! G-buffer unit-vector encodings and precisions (DESIGN.md §3.2).
//!
//! CPU: the angular error tables of every encoding × storage, from the f64
//! mirrors and quantizers of `ubershade_renderer::reference::encoding`,
//! over the full sphere and over the eye-space normals visible in a 60°
//! field of view (the tables of `docs/accuracy-encodings.md`), and the
//! documented failure of `reconstruct-z`.
//!
//! GPU: every supported (precision, encoding) renders material-test on both
//! backends, the CPU decodes the read-back g-buffer with the matching
//! mirror and shades it, and the result equals the ubershader's own final
//! buffer; f16 positions are compared with f32 ones.

use anyhow::{Context, Result, ensure};
use glam::DVec3;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gbuffer::GbufferSlot;
use ubershade_renderer::reference::encoding::{
    ErrorStats, Storage, angle_between, fibonacci_sphere, lowest_visible_z, measure, quantize_f16,
    quantize_f16_toward_zero, round_trip,
};
use ubershade_renderer::scene::{NormalEncoding, Precision, ViewMode, ViewSettings};
use ubershade_tests::{
    check_against_cpu_shading, for_each_backend, for_each_backend_on, render, run_ubershade, texels,
};

/// Points of the Fibonacci sphere the tables use.
const SPHERE_POINTS: usize = 1_000_000;
/// Half-angle of the 60° field of view's cone of view rays.
const HALF_FOV_DEG: f64 = 30.0;

/// DESIGN.md §3.2: measured octahedral max error in 16-bit unorm.
const OCTAHEDRAL_UNORM16_MAX_DEG: f64 = 0.004;
/// DESIGN.md §3.2: measured octahedral max error in f16.
const OCTAHEDRAL_F16_MAX_DEG: f64 = 0.06;

/// One row of a table: the stats of `encoding` × `storage` over the full
/// sphere and over the visible normals.
fn table_row(encoding: NormalEncoding, storage: Storage) -> (ErrorStats, ErrorStats) {
    let full = measure(encoding, storage, SPHERE_POINTS, -2.0);
    let visible = measure(
        encoding,
        storage,
        SPHERE_POINTS,
        lowest_visible_z(HALF_FOV_DEG.to_radians()),
    );
    (full, visible)
}

#[test]
fn encoding_error_table_meets_the_design_bounds() -> Result<()> {
    eprintln!(
        "| encoding | storage | full sphere mean° | full sphere max° | visible 60° mean° | visible 60° max° |"
    );
    eprintln!("|---|---|---|---|---|---|");
    for encoding in NormalEncoding::ALL {
        for storage in Storage::ALL {
            let (full, visible) = table_row(encoding, storage);
            eprintln!(
                "| {} | {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} |",
                encoding.cli_name(),
                storage.name(),
                full.mean_deg,
                full.max_deg,
                visible.mean_deg,
                visible.max_deg
            );
            ensure!(full.count == SPHERE_POINTS, "every point measured");
            ensure!(
                full.max_deg.is_finite() && visible.max_deg.is_finite(),
                "{encoding:?} {storage:?}: non-finite error"
            );
            if encoding == NormalEncoding::Octahedral {
                let bound = match storage {
                    Storage::Unorm16 => Some(OCTAHEDRAL_UNORM16_MAX_DEG),
                    Storage::F16 => Some(OCTAHEDRAL_F16_MAX_DEG),
                    Storage::F32 | Storage::F16TowardZero | Storage::Unorm8 => None,
                };
                if let Some(bound) = bound {
                    ensure!(
                        full.max_deg <= bound,
                        "octahedral {storage:?}: max {}° > {bound}° at {}",
                        full.max_deg,
                        full.worst
                    );
                }
            }
            // Octahedral covers the whole sphere evenly, spheremap only the
            // visible normals (its pole n = −z is singular: 11.5° measured in
            // unorm8 there). Even in 8-bit unorm the error stays near 1°
            // (DESIGN: 0.95°); 5° catches a broken fold or a wrong pole.
            let checked = match encoding {
                NormalEncoding::Octahedral => Some(full),
                NormalEncoding::Spheremap => Some(visible),
                NormalEncoding::ReconstructZ => None,
            };
            if let Some(stats) = checked {
                ensure!(
                    stats.max_deg < 5.0,
                    "{encoding:?} {storage:?}: max {}° at {}",
                    stats.max_deg,
                    stats.worst
                );
            }
        }
    }
    Ok(())
}

/// The visible set is the cap n.z > −sin(half-angle): sampling view rays d
/// in the cone and normals facing −d (as a renderer sees them) never leaves
/// the cap and reaches its edge.
#[test]
fn visible_normals_of_a_60_degree_cone_are_the_cap_above_minus_half() -> Result<()> {
    let half = HALF_FOV_DEG.to_radians();
    let cap = lowest_visible_z(half);
    let mut lowest = f64::INFINITY;
    let (rays, normals) = (400, 4000);
    for i in 0..rays {
        // d: a Fibonacci point of the +z cap of half-angle `half`, flipped to −z.
        let u = fibonacci_sphere(i, rays);
        let z = 1.0 - (1.0 - u.z) * 0.5 * (1.0 - half.cos());
        let r = (1.0 - z * z).max(0.0).sqrt();
        let azimuth = u.y.atan2(u.x);
        let d = -DVec3::new(r * azimuth.cos(), r * azimuth.sin(), z);
        for j in 0..normals {
            let n = fibonacci_sphere(j, normals);
            if n.dot(-d) > 0.0 {
                // 1e-12: f64 rounding of the construction.
                ensure!(
                    n.z > cap - 1e-12,
                    "n {n} facing −d {d} is below the cap {cap}"
                );
                lowest = lowest.min(n.z);
            }
        }
    }
    // 0.02: the spacing of 400 rays × 4000 normals near the cap's edge.
    ensure!(
        lowest < cap + 0.02,
        "lowest visible n.z {lowest}, cap {cap}"
    );
    Ok(())
}

/// `reconstruct-z` rebuilds z ≥ 0, so a visible back-facing eye-space
/// normal (the corners of a 16:9, 60° frame reach n.z ≈ −0.76) decodes more
/// than 90° away from the truth. The failure is kept and shown, not hidden.
#[test]
fn reconstruct_z_fails_for_back_facing_visible_normals() -> Result<()> {
    let z: f64 = -0.75;
    let r = (1.0 - z * z).sqrt();
    for k in 0..16 {
        let azimuth = f64::from(k) * std::f64::consts::TAU / 16.0;
        let n = DVec3::new(r * azimuth.cos(), r * azimuth.sin(), z);
        for storage in Storage::ALL {
            let error =
                angle_between(n, round_trip(NormalEncoding::ReconstructZ, storage, n)).to_degrees();
            // Exact: cos(error) = (1 − z²) − z² = −0.125, so error = 97.18°.
            ensure!(
                error > 90.0,
                "reconstruct-z {storage:?} at {n}: error {error}° (expected > 90°)"
            );
            let other = [NormalEncoding::Octahedral, NormalEncoding::Spheremap];
            for encoding in other {
                let e = angle_between(n, round_trip(encoding, storage, n)).to_degrees();
                // The other encodings stay within their 8-bit error (< 2°).
                ensure!(e < 2.0, "{encoding:?} {storage:?} at {n}: {e}°");
            }
        }
    }
    Ok(())
}

/// Every (precision, encoding) pair.
fn supported_configs() -> Vec<(Precision, NormalEncoding)> {
    let mut out = Vec::new();
    for precision in Precision::ALL {
        for encoding in NormalEncoding::ALL {
            out.push((precision, encoding));
        }
    }
    out
}

/// Bound of the GPU final against the CPU shading of the same read-back
/// g-buffer. f32: 1e-3 (see gpu_vs_cpu.rs: f32 shading error ≲ 1e-4, ×10
/// margin). f16: both sides read the *same* halves, so the only extra
/// error is the final buffer's own f16 store: < 2^-10 ≈ 9.8e-4 relative
/// (Vulkan lets a store round toward zero, and llvmpipe does: 9.74e-4
/// measured); 1e-3 + 2^-10 rounded up to 2e-3.
fn relative_bound(precision: Precision) -> f64 {
    match precision {
        // Both store the final buffer as f16 (see docs/accuracy-encodings.md).
        Precision::F16 | Precision::Compact => 2e-3,
        Precision::F32 => 1e-3,
    }
}

#[test]
fn every_supported_encoding_and_precision_matches_its_cpu_decode() -> Result<()> {
    let scene = builtin_scene("material-test")?;
    let (width, height) = (480, 270);
    for_each_backend(|_, context| {
        for (precision, encoding) in supported_configs() {
            let view = ViewSettings {
                precision,
                encoding,
                ..scene.view
            };
            let mut renderer = render(context, &scene, view, width, height)?;
            let layout = renderer.layout();
            ensure!(
                (layout.precision, layout.encoding) == (precision, encoding),
                "renderer built {layout:?}"
            );
            let what = format!("{}/{}", precision.cli_name(), encoding.cli_name());
            check_against_cpu_shading(
                &renderer,
                &scene.camera,
                (&what, relative_bound(precision)),
            )?;
            // Every view mode renders in every layout.
            for mode in ViewMode::ALL {
                let view = ViewSettings { mode, ..view };
                renderer.render(&scene.camera, &view)?;
            }
            renderer.gpu().wait_idle()?;
        }
        Ok(())
    })
}

/// Read-back texels of one g-buffer slot.
type Texels = Vec<[f32; 4]>;

/// f16 eye-space positions against f32 ones, pixel by pixel (same camera,
/// same rasterization). A binary16 store is off by less than 2^-10 ≈ 9.8e-4
/// relative per component, hence per vector, when it rounds toward zero
/// (llvmpipe does; round to nearest would halve it).
#[test]
fn f16_positions_are_within_half_rounding_of_f32() -> Result<()> {
    for_each_backend_on("material-test", |_, context, scene| {
        let positions = |precision| -> Result<(Texels, Texels)> {
            let view = ViewSettings {
                precision,
                ..scene.view
            };
            let renderer = render(context, scene, view, 480, 270)?;
            let layout = renderer.layout();
            Ok((
                texels(
                    &layout,
                    GbufferSlot::Position,
                    &renderer.readback().gbuffer(GbufferSlot::Position)?,
                )?,
                texels(
                    &layout,
                    GbufferSlot::Material1,
                    &renderer.readback().gbuffer(GbufferSlot::Material1)?,
                )?,
            ))
        };
        let (p32, m32) = positions(Precision::F32)?;
        let (p16, m16) = positions(Precision::F16)?;
        let (mut worst, mut sum, mut count) = (0.0f64, 0.0f64, 0usize);
        let (mut nearest, mut toward_zero, mut either) = (0usize, 0usize, 0usize);
        for i in 0..p32.len() {
            if m32[i][0] == 0.0 || m16[i][0] != m32[i][0] {
                continue;
            }
            let a = DVec3::new(p32[i][0].into(), p32[i][1].into(), p32[i][2].into());
            let b = DVec3::new(p16[i][0].into(), p16[i][1].into(), p16[i][2].into());
            for c in 0..3 {
                let (v32, v16) = (f64::from(p32[i][c]), f64::from(p16[i][c]));
                let (rn, rtz) = (
                    quantize_f16(v32) == v16,
                    quantize_f16_toward_zero(v32) == v16,
                );
                nearest += usize::from(rn);
                toward_zero += usize::from(rtz);
                either += usize::from(rn || rtz);
            }
            let relative = (a - b).length() / a.length();
            worst = worst.max(relative);
            sum += relative;
            count += 1;
        }
        let mean = sum / count.max(1) as f64;
        eprintln!("f16 position relative error over {count} pixels: mean {mean:e}, max {worst:e}");
        eprintln!(
            "f16 components equal to round-to-nearest(f32): {nearest}, to round-toward-zero(f32): {toward_zero}, of {}",
            3 * count
        );
        ensure!(count > 50_000, "too few surface pixels: {count}");
        // Same pipeline, same f32 before the store: each half is the f32
        // value rounded one of the two ways Vulkan allows.
        ensure!(
            either == 3 * count,
            "{} f16 components are neither rounding of the f32 value",
            3 * count - either
        );
        ensure!(
            worst < 2f64.powi(-10),
            "f16 position relative error {worst:e} ≥ 2^-10"
        );
        Ok(())
    })
}

/// `ubershade render --precision … --encoding …` writes a PNG for every
/// supported pair, with the normals view as well as the lit image.
#[test]
fn render_cli_accepts_every_supported_encoding_and_precision() -> Result<()> {
    for (precision, encoding) in supported_configs() {
        for mode in [ViewMode::Final, ViewMode::Normals] {
            let out = std::env::temp_dir().join(format!(
                "ubershade-encodings-{}-{}-{}-{}.png",
                std::process::id(),
                precision.cli_name(),
                encoding.cli_name(),
                mode.cli_name()
            ));
            let out_arg = out.to_str().context("path")?;
            run_ubershade(&[
                "render",
                "--scene",
                "material-test",
                "--size",
                "160x90",
                "--precision",
                precision.cli_name(),
                "--encoding",
                encoding.cli_name(),
                "--view",
                mode.cli_name(),
                "--out",
                out_arg,
            ])?;
            let image = image::open(&out)?;
            ensure!(
                (image.width(), image.height()) == (160, 90),
                "{} has size {}x{}",
                out.display(),
                image.width(),
                image.height()
            );
            std::fs::remove_file(&out)?;
        }
    }
    Ok(())
}
