//! The frame's floor (issue 15): the floor microbenchmark's passes move
//! exactly the g-buffer's bytes (the write pass fills every geometry slot
//! with its pixel's value, the read pass changes nothing), the bench records
//! carry per-pass medians and the floor on both backends, `bench --floor`
//! writes them to bench.json and summary.md, and the view pass builds one
//! pipeline per view mode, once.

use anyhow::{Context, Result, ensure};
use ubershade::bench::measure::{self, Configurations, Sweep};
use ubershade::bench::record::BenchReport;
use ubershade_renderer::gbuffer::{GbufferSlot, texel_bytes};
use ubershade_renderer::passes::floor::FloorKind;
use ubershade_renderer::readback::GbufferReadback;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision, ViewMode, ViewSettings};
use ubershade_tests::{for_each_backend, for_each_backend_on, render, run_ubershade};

const WIDTH: u32 = 64;
const HEIGHT: u32 = 48;

#[test]
fn the_floor_passes_write_every_geometry_slot_and_read_without_writing() -> Result<()> {
    for_each_backend_on("material-test", |backend, context, scene| {
        for precision in Precision::ALL {
            let view = ViewSettings {
                precision,
                ..scene.view
            };
            let mut renderer = render(context, scene, view, WIDTH, HEIGHT)?;
            let layout = renderer.layout();

            // The read pass leaves the final slot as the frame wrote it.
            let before = renderer.readback().gbuffer(GbufferSlot::Final)?;
            renderer.render_floor(FloorKind::Read)?;
            renderer.timing_mut().finish_frame_gpu_ms()?;
            ensure!(
                renderer.readback().gbuffer(GbufferSlot::Final)?.bytes == before.bytes,
                "{backend} {precision:?}: the read floor wrote the final slot"
            );

            // The write pass leaves (x + ½, y + ½, ½, 1) in every slot it writes.
            renderer.render_floor(FloorKind::Write)?;
            renderer.timing_mut().finish_frame_gpu_ms()?;
            for slot in [GbufferSlot::Diffuse, GbufferSlot::Material1] {
                let texels =
                    GbufferReadback::texels(&layout, slot, &renderer.readback().gbuffer(slot)?)?;
                for (i, texel) in texels.iter().enumerate() {
                    let (x, y) = ((i as u32 % WIDTH) as f32, (i as u32 / WIDTH) as f32);
                    let want = [x + 0.5, y + 0.5, 0.5, 1.0];
                    ensure!(
                        texel
                            .iter()
                            .zip(want)
                            .all(|(got, want)| (got - want).abs() <= 0.02),
                        "{backend} {precision:?}: the write floor left {texel:?} at pixel {i} of {}, not {want:?}",
                        slot.name()
                    );
                }
            }

            // The bytes each pass moves are the layout's own.
            let depth = texel_bytes(ubershade_renderer::gbuffer::DEPTH_FORMAT);
            ensure!(
                FloorKind::Write.bytes_per_pixel(&layout)
                    == layout.geometry_attachment_bytes_per_sample() + depth,
                "{precision:?}: write bytes"
            );
            let read: u32 = ubershade_renderer::passes::gbuffer_read::INPUTS
                .iter()
                .filter(|s| layout.allocates(**s))
                .map(|s| texel_bytes(layout.format(*s)))
                .sum();
            ensure!(
                FloorKind::Read.bytes_per_pixel(&layout) == read + depth,
                "{precision:?}: read bytes"
            );
        }
        Ok(())
    })
}

#[test]
fn bench_records_carry_pass_medians_and_the_floor_on_every_backend() -> Result<()> {
    for_each_backend(|backend, context| {
        let sweep = Sweep {
            scenes: vec!["many-lights".into()],
            lights: vec![16],
            configurations: Configurations {
                cullings: vec![Culling::Naive, Culling::Tiled],
                precisions: vec![Precision::F32, Precision::Compact],
                encodings: vec![NormalEncoding::Octahedral],
                time_forward: false,
                frames: 2,
                warmup: 1,
            },
            width: WIDTH,
            height: HEIGHT,
            floor: true,
        };
        let report = measure::run(context, &sweep, |_| {})?;
        ensure!(
            report.records.len() == 4,
            "{} records",
            report.records.len()
        );
        for record in &report.records {
            let passes = record
                .passes
                .as_ref()
                .with_context(|| format!("{backend}: {} has no passes", record.config_label()))?;
            let mut expected = vec!["geometry", "lighting", "view"];
            if record.culling == "tiled" {
                expected.push("culling");
            }
            expected.sort_unstable();
            let keys: Vec<&str> = passes.keys().map(String::as_str).collect();
            ensure!(
                keys == expected,
                "{backend} {}: passes {keys:?}, expected {expected:?}",
                record.config_label()
            );
            ensure!(
                passes.values().all(|ms| ms.is_finite() && *ms >= 0.0),
                "{backend}: pass times {passes:?}"
            );
        }
        let precisions: Vec<&str> = report.floor.iter().map(|f| f.precision.as_str()).collect();
        ensure!(
            precisions == ["f32", "compact"],
            "{backend}: floor of {precisions:?}"
        );
        for floor in &report.floor {
            ensure!(
                floor.write_ms.is_finite()
                    && floor.write_ms > 0.0
                    && floor.read_ms.is_finite()
                    && floor.read_ms > 0.0,
                "{backend}: floor {floor:?}"
            );
        }
        Ok(())
    })
}

#[test]
fn bench_floor_writes_the_floor_and_the_per_pass_table() -> Result<()> {
    let temp = tempfile::tempdir()?;
    let out = temp.path();
    run_ubershade(&[
        "bench",
        "--floor",
        "--size",
        "64x48",
        "--lights",
        "1",
        "--culling",
        "forward,naive",
        "--precision",
        "f16",
        "--encoding",
        "octahedral",
        "--frames",
        "2",
        "--out",
        out.to_str().context("path")?,
    ])?;
    let report = BenchReport::read(&out.join("bench.json"))?;
    ensure!(
        report.floor.len() == 1 && report.floor[0].precision == "f16",
        "bench.json's floor: {:?}",
        report.floor
    );
    let summary = std::fs::read_to_string(out.join("summary.md"))?;
    ensure!(
        summary.contains("| f16 | ") && summary.contains("Per pass"),
        "summary.md lacks the floor or the per-pass table:\n{summary}"
    );
    Ok(())
}

#[test]
fn each_view_mode_builds_its_view_pipeline_once() -> Result<()> {
    for_each_backend_on("default", |backend, context, scene| {
        let mut renderer = render(context, scene, scene.view, WIDTH, HEIGHT)?;
        let final_image = renderer.readback().gbuffer(GbufferSlot::Final)?.bytes;
        let output = |renderer: &ubershade_renderer::Renderer| -> Result<Vec<u8>> {
            Ok(renderer.readback().output()?.bytes)
        };
        let first_output = output(&renderer)?;
        let after_first = renderer.stats().pipeline_creations;
        let mut normals = scene.view;
        normals.mode = ViewMode::Normals;
        renderer.render(&scene.camera, &normals)?;
        ensure!(
            renderer.stats().pipeline_creations == after_first + 1,
            "{backend}: the normals view's first frame built {} pipelines",
            renderer.stats().pipeline_creations - after_first
        );
        let normals_output = output(&renderer)?;
        ensure!(
            normals_output != first_output,
            "{backend}: the view did not change"
        );
        for view in [scene.view, normals, scene.view] {
            renderer.render(&scene.camera, &view)?;
        }
        ensure!(
            renderer.stats().pipeline_creations == after_first + 1,
            "{backend}: switching back and forth built pipelines"
        );
        ensure!(
            output(&renderer)? == first_output
                && renderer.readback().gbuffer(GbufferSlot::Final)?.bytes == final_image,
            "{backend}: the final view changed after a round trip"
        );
        Ok(())
    })
}
