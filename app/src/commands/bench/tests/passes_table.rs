//! Tests of `commands/bench/passes_table.rs`.

use super::*;
use std::collections::BTreeMap;

fn report() -> BenchReport {
    let passes: BTreeMap<String, f64> = [
        ("geometry", 4.0),
        ("lighting", 30.0),
        ("view", 2.0),
        ("wireframe", 1.0),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    BenchReport {
        adapter: "test".into(),
        backend: "Vulkan".into(),
        size: [1000, 1000],
        timing: "gpu-timestamps".into(),
        records: vec![BenchRecord {
            scene: "many-lights".into(),
            lights: 16,
            culling: "tiled".into(),
            precision: "f32".into(),
            encoding: "octahedral".into(),
            frames: 5,
            ms_median: 40.0,
            ms_min: 39.0,
            ms_max: 41.0,
            rmse: 0.0,
            max_abs: 0.0,
            flip_mean: 0.0,
            lighting: crate::bench::record::LIGHTING_POINT.into(),
            spp: None,
            passes: Some(passes),
            baseline_ms: None,
        }],
        floor: vec![FloorRecord {
            precision: "f32".into(),
            frames: 5,
            write_bytes_per_pixel: 68,
            write_ms: 2.0,
            read_bytes_per_pixel: 68,
            read_ms: 10.0,
        }],
    }
}

#[test]
fn passes_are_stated_against_their_precision_s_floor() {
    let text = markdown(&report());
    // 68 B/px × 1e6 px in 2 ms: 34 GB/s.
    assert!(
        text.contains("| f32 | 68 | 2.00 | 34.0 | 68 | 10.00 | 6.8 |"),
        "{text}"
    );
    // geometry 4 ms on a 2 ms write floor, lighting 30 on a 10 ms read
    // floor; no culling pass; the wireframe is "other".
    assert!(
        text.contains("| many-lights | 16 | tiled | f32 | octahedral | 4.0 (2.0×) | — | 30.0 (3.0×) | 2.0 | 1.0 | 37.0 | 40.0 |"),
        "{text}"
    );
}

#[test]
fn a_record_without_a_floor_shows_plain_times_and_no_report_shows_nothing() {
    let mut report = report();
    report.floor.clear();
    let text = markdown(&report);
    assert!(!text.contains("The floor"), "{text}");
    assert!(text.contains("| 4.0 | — | 30.0 | 2.0 |"), "{text}");
    report.records[0].passes = None;
    assert_eq!(markdown(&report), "");
}
