//! Tests of the bench charts: what each chart plans to draw (axes, series,
//! fronts), and PNGs that decode at [`CHART_SIZE`] with the series drawn.

use std::path::PathBuf;

use super::plan::{ZERO_FLOOR_FACTOR, log_ticks, ordered};
use super::*;
use crate::bench::record::BenchRecord;
use crate::bench::record::tests::{sample_record, sample_report as report};

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

const SWEEP_LIGHTS: [u32; 6] = [1, 16, 64, 256, 1024, 4096];
const CULLINGS: [&str; 2] = ["naive", "tiled"];
const PRECISIONS: [&str; 3] = ["f32", "f16", "compact"];
const ENCODINGS: [&str; 3] = ["octahedral", "spheremap", "reconstruct-z"];

fn record(lights: u32, culling: &str, precision: &str, encoding: &str) -> BenchRecord {
    sample_record(lights, [culling, precision, encoding], 1.0, 1e-3)
}

/// The full DESIGN.md §6 sweep with made-up but plausible numbers: naive
/// culling linear in the light count, tiled with a higher base cost and a
/// shallower slope; the error set by the g-buffer precision and the
/// normal encoding, growing slowly with the light count; f32/octahedral
/// at one light exactly equal to the reference.
fn plausible_report() -> BenchReport {
    let mut records = Vec::new();
    for (l, &lights) in SWEEP_LIGHTS.iter().enumerate() {
        for &culling in &CULLINGS {
            for (p, &precision) in PRECISIONS.iter().enumerate() {
                for (e, &encoding) in ENCODINGS.iter().enumerate() {
                    let n = f64::from(lights);
                    let base = match culling {
                        "naive" => 0.8 + 0.012 * n,
                        _ => 1.4 + 0.0016 * n,
                    };
                    let bandwidth = [1.0, 0.86, 0.78][p] * [1.0, 0.99, 0.97][e];
                    // A deterministic wobble so the points do not line up.
                    let wobble = 1.0 + 0.03 * (((l * 7 + p * 3 + e) % 5) as f64 - 2.0);
                    let ms_median = base * bandwidth * wobble;
                    let precision_error = [2e-7, 9e-4, 3.5e-3][p];
                    let encoding_error = [0.0, 4e-6, 2.5e-4][e];
                    let growth = 1.0 + n.log2() / 12.0;
                    let exact = lights == 1 && p == 0 && e == 0;
                    let rmse = if exact {
                        0.0
                    } else {
                        (precision_error + encoding_error) * growth
                    };
                    records.push(BenchRecord {
                        ms_median,
                        ms_min: ms_median * 0.93,
                        ms_max: ms_median * 1.15,
                        rmse,
                        max_abs: rmse * 14.0,
                        flip_mean: rmse * 3.0,
                        lighting: crate::bench::record::LIGHTING_POINT.into(),
                        spp: None,
                        ..record(lights, culling, precision, encoding)
                    });
                }
            }
        }
    }
    report(records)
}

/// Decodes the PNG at `path` and checks its size, that it is not one flat
/// colour, and that it holds pixels of exactly `color` (a series drawn).
fn check_chart(path: &Path, color: RGBColor) -> TestResult {
    let image = image::open(path)?.to_rgb8();
    assert_eq!(image.dimensions(), CHART_SIZE, "{}", path.display());
    let first = image.get_pixel(0, 0);
    assert!(
        image.pixels().any(|p| p != first),
        "{} is one flat colour",
        path.display()
    );
    let RGBColor(r, g, b) = color;
    assert!(
        image.pixels().any(|p| p.0 == [r, g, b]),
        "{} has no pixel of the series colour {color:?}",
        path.display()
    );
    Ok(())
}

#[test]
fn both_charts_decode_at_their_size_with_the_series_drawn() -> TestResult {
    let temp = tempfile::tempdir()?;
    let dir = temp.path();
    let report = report(vec![
        sample_record(16, ["naive", "f32", "octahedral"], 1.0, 0.0),
        sample_record(256, ["naive", "f32", "octahedral"], 3.0, 2e-4),
        sample_record(16, ["tiled", "f16", "octahedral"], 1.8, 1e-3),
        sample_record(256, ["tiled", "f32", "octahedral"], 1.9, 1e-3),
    ]);
    let speed = dir.join("speed-vs-accuracy.png");
    let scaling = dir.join("lights-scaling.png");
    write_speed_vs_accuracy(&report, &speed)?;
    write_lights_scaling(&report, &scaling)?;
    // f32 is the first precision (speed chart), naive the first culling
    // (scaling chart): both use the first series colour.
    check_chart(&speed, SERIES_COLORS[0])?;
    check_chart(&scaling, SERIES_COLORS[0])?;
    Ok(())
}

#[test]
fn the_plausible_sweep_charts_decode() -> TestResult {
    let temp = tempfile::tempdir()?;
    let dir = temp.path();
    let report = plausible_report();
    write_speed_vs_accuracy(&report, &dir.join("speed-vs-accuracy.png"))?;
    write_lights_scaling(&report, &dir.join("lights-scaling.png"))?;
    check_chart(&dir.join("speed-vs-accuracy.png"), SERIES_COLORS[2])?;
    check_chart(&dir.join("lights-scaling.png"), SERIES_COLORS[1])?;
    Ok(())
}

/// Writes the charts of [`plausible_report`] for a person to look at, into
/// `$UBERSHADE_CHART_SAMPLES` or the temporary folder.
#[test]
#[ignore = "writes sample charts to look at; run with --ignored"]
fn write_sample_charts() -> TestResult {
    let dir = std::env::var_os("UBERSHADE_CHART_SAMPLES")
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    std::fs::create_dir_all(&dir)?;
    let report = plausible_report();
    report.write(&dir.join("bench.json"))?;
    write_speed_vs_accuracy(&report, &dir.join("speed-vs-accuracy.png"))?;
    write_lights_scaling(&report, &dir.join("lights-scaling.png"))?;
    println!("sample charts in {}", dir.display());
    Ok(())
}

#[test]
fn an_empty_report_is_an_error_naming_the_file() -> TestResult {
    let temp = tempfile::tempdir()?;
    let dir = temp.path();
    let empty = report(Vec::new());
    for (path, result) in [
        (
            dir.join("speed.png"),
            write_speed_vs_accuracy(&empty, &dir.join("speed.png")),
        ),
        (
            dir.join("scaling.png"),
            write_lights_scaling(&empty, &dir.join("scaling.png")),
        ),
    ] {
        let message = result.err().map(|e| format!("{e:#}")).unwrap_or_default();
        assert!(message.contains(&path.display().to_string()), "{message:?}");
        assert!(
            !path.exists(),
            "{} written for an empty report",
            path.display()
        );
    }
    Ok(())
}

#[test]
fn errors_spanning_decades_get_a_log_axis_with_zeros_on_a_floor() -> TestResult {
    let records = [
        sample_record(1, ["naive", "f32", "octahedral"], 1.0, 0.0),
        sample_record(1, ["naive", "f32", "spheremap"], 2.0, 1e-6),
        sample_record(1, ["naive", "f16", "octahedral"], 3.0, 1e-2),
    ];
    let plot = SpeedPlot::new(&records)?;
    assert!(plot.y_axis.log);
    // Times span 3x: linear, from zero.
    assert!(!plot.x_axis.log);
    assert_eq!(plot.x_axis.range.start, 0.0);
    let floor = 1e-6 * ZERO_FLOOR_FACTOR;
    assert_eq!(plot.zero_floor, Some(floor));
    assert!(plot.y_axis.range.start < floor && plot.y_axis.range.end > 1e-2);
    // The exact record is drawn on the floor.
    let f32_series = plot
        .series
        .iter()
        .find(|s| s.culling == "naive" && s.precision == "f32")
        .ok_or("no naive/f32 series")?;
    assert!(f32_series.points.contains(&(1.0, floor)));
    Ok(())
}

#[test]
fn errors_within_two_decades_get_a_linear_axis_from_zero() -> TestResult {
    let records = [
        sample_record(1, ["naive", "f32", "octahedral"], 1.0, 0.0),
        sample_record(1, ["naive", "f16", "octahedral"], 1.0, 1e-3),
        sample_record(1, ["naive", "compact", "octahedral"], 1.0, 5e-2),
    ];
    let plot = SpeedPlot::new(&records)?;
    // Zero does not count towards the span: 1e-3..5e-2 is 1.7 decades.
    assert!(!plot.y_axis.log);
    assert_eq!(plot.zero_floor, None);
    assert_eq!(plot.y_axis.range.start, 0.0);
    assert!(plot.y_axis.range.end > 5e-2);
    Ok(())
}

#[test]
fn nan_records_are_skipped_and_fronts_are_per_light_count() -> TestResult {
    let records = [
        // 16 lights: a fast and an accurate one, and one dominated.
        sample_record(16, ["naive", "compact", "octahedral"], 1.0, 1e-2),
        sample_record(16, ["naive", "f32", "octahedral"], 2.0, 1e-4),
        sample_record(16, ["tiled", "f16", "octahedral"], 2.5, 1e-3),
        // 256 lights: slower than everything at 16 lights, yet on its own
        // front.
        sample_record(256, ["tiled", "f16", "octahedral"], 9.0, 1e-2),
        sample_record(256, ["tiled", "f32", "octahedral"], 1.0, f64::NAN),
    ];
    let plot = SpeedPlot::new(&records)?;
    assert_eq!(plot.skipped, 1);
    assert_eq!(
        plot.fronts,
        [
            (16, vec![(1.0, 1e-2), (2.0, 1e-4)]),
            (256, vec![(9.0, 1e-2)])
        ]
    );
    let legend: Vec<(&str, &str, usize)> = plot
        .series
        .iter()
        .map(|s| (s.culling.as_str(), s.precision.as_str(), s.color))
        .collect();
    // Colours follow the precision, whichever precisions are present.
    assert_eq!(
        legend,
        [
            ("naive", "f32", 0),
            ("naive", "compact", 2),
            ("tiled", "f16", 1)
        ]
    );
    Ok(())
}

#[test]
fn a_report_with_only_nan_errors_cannot_be_charted() {
    let records = [sample_record(
        1,
        ["naive", "f32", "octahedral"],
        1.0,
        f64::NAN,
    )];
    assert!(SpeedPlot::new(&records).is_err());
}

#[test]
fn the_scaling_chart_prefers_f32_octahedral_and_orders_the_cullings() -> TestResult {
    let mut records = Vec::new();
    for &lights in &[1024, 1, 64] {
        for culling in ["auto", "tiled", "naive"] {
            for (precision, encoding) in [("f16", "spheremap"), ("f32", "octahedral")] {
                records.push(BenchRecord {
                    ms_median: f64::from(lights) * if precision == "f32" { 1.0 } else { 0.5 },
                    ..record(lights, culling, precision, encoding)
                });
            }
        }
    }
    let plot = ScalingPlot::new(&records)?;
    assert_eq!(
        (plot.precision.as_str(), plot.encoding.as_str()),
        ("f32", "octahedral")
    );
    assert_eq!(plot.light_counts, [1.0, 64.0, 1024.0]);
    let cullings: Vec<(&str, usize)> = plot
        .lines
        .iter()
        .map(|l| (l.culling.as_str(), l.color))
        .collect();
    assert_eq!(cullings, [("naive", 0), ("tiled", 1), ("auto", 2)]);
    for line in &plot.lines {
        assert_eq!(line.points, [(1.0, 1.0), (64.0, 64.0), (1024.0, 1024.0)]);
    }
    assert!(plot.x_axis.start < 1.0 && plot.x_axis.end > 1024.0);
    Ok(())
}

#[test]
fn the_scaling_chart_falls_back_to_the_first_configuration() -> TestResult {
    let records = [
        BenchRecord {
            ms_median: 2.0,
            ..record(16, "naive", "compact", "spheremap")
        },
        BenchRecord {
            ms_median: 3.0,
            ..record(16, "naive", "f16", "octahedral")
        },
        // A non-positive time cannot go on a log axis: left out.
        BenchRecord {
            ms_median: 0.0,
            ..record(64, "naive", "compact", "spheremap")
        },
    ];
    let plot = ScalingPlot::new(&records)?;
    assert_eq!(
        (plot.precision.as_str(), plot.encoding.as_str()),
        ("compact", "spheremap")
    );
    assert_eq!(plot.lines.len(), 1);
    assert_eq!(plot.lines[0].points, [(16.0, 2.0)]);
    Ok(())
}

#[test]
fn tick_labels_are_short() {
    assert_eq!(format_tick(0.0), "0");
    assert_eq!(format_tick(1.0), "1");
    assert_eq!(format_tick(12.5), "12.5");
    assert_eq!(format_tick(0.25), "0.25");
    assert_eq!(format_tick(4096.0), "4096");
    assert_eq!(format_tick(0.001), "0.001");
    assert_eq!(format_tick(1e-5), "1e-5");
    assert_eq!(format_tick(2e4), "2e4");
}

#[test]
fn known_values_keep_their_colour_slot_and_others_follow() {
    let values = ["zeta", "compact", "f32", "alpha", "f32"];
    assert_eq!(
        ordered(values.into_iter(), &["f32", "f16", "compact"]),
        [
            ("f32".to_string(), 0),
            ("compact".to_string(), 2),
            ("alpha".to_string(), 3),
            ("zeta".to_string(), 4)
        ]
    );
}

#[test]
fn log_ticks_are_dense_over_few_decades_and_powers_over_many() {
    let (labelled, light) = log_ticks(&(0.4..60.0));
    assert_eq!(labelled, [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0]);
    assert!(light.contains(&3.0) && light.contains(&0.6) && !light.contains(&70.0));
    let (labelled, _) = log_ticks(&(2e-8..2e-2));
    let exponents: Vec<i32> = labelled.iter().map(|v| v.log10().round() as i32).collect();
    assert_eq!(exponents, [-7, -6, -5, -4, -3, -2]);
}

#[test]
fn every_culling_mode_and_the_forward_reference_have_their_own_marker() {
    use ubershade_renderer::scene::Culling;
    let mut names: Vec<&str> = Culling::ALL.iter().map(|c| c.cli_name()).collect();
    names.push(crate::bench::measure::FORWARD_CULLING);
    for (i, a) in names.iter().enumerate() {
        for b in &names[i + 1..] {
            assert_ne!(
                Marker::of_culling(a),
                Marker::of_culling(b),
                "{a} and {b} share a marker"
            );
        }
    }
}
