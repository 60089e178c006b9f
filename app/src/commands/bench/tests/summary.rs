//! Tests of `commands/bench/summary.rs`.

use super::*;

fn record(
    scene: &str,
    lights: u32,
    culling: &str,
    precision: &str,
    ms: f64,
    rmse: f64,
) -> BenchRecord {
    BenchRecord {
        scene: scene.into(),
        lights,
        culling: culling.into(),
        precision: precision.into(),
        encoding: if culling == FORWARD_CULLING {
            "none"
        } else {
            "octahedral"
        }
        .into(),
        frames: 20,
        ms_median: ms,
        ms_min: ms,
        ms_max: ms,
        rmse,
        max_abs: rmse,
        flip_mean: 0.0,
        lighting: crate::bench::record::LIGHTING_POINT.into(),
        spp: None,
        passes: None,
        baseline_ms: None,
    }
}

#[test]
fn ibl_targets_divide_by_the_point_light_baseline() {
    use crate::bench::record::{LIGHTING_PREFILTERED, LIGHTING_REFERENCE};
    let ibl = |lighting: &str, spp: Option<u32>, ms: f64, rmse: f64| BenchRecord {
        scene: IBL_SCENE.into(),
        lighting: lighting.into(),
        spp,
        ms_median: ms,
        rmse,
        flip_mean: rmse,
        ..record("many-lights", 1, "naive", "f32", ms, rmse)
    };
    let report = BenchReport {
        adapter: "test".into(),
        backend: "test".into(),
        size: [1, 1],
        timing: String::new(),
        floor: Vec::new(),
        records: vec![
            ibl(LIGHTING_POINT, None, 10.0, f64::NAN),
            ibl(LIGHTING_REFERENCE, Some(1), 25.0, 0.5),
            ibl(LIGHTING_REFERENCE, Some(4), 60.0, 0.2),
            ibl(LIGHTING_REFERENCE, Some(16), 200.0, 0.05),
            ibl(LIGHTING_PREFILTERED, None, 12.0, 0.1),
            // Timed beside its own baseline frames: divided by them.
            BenchRecord {
                baseline_ms: Some(8.0),
                ..ibl(
                    LIGHTING_FILTERED,
                    Some(DEFAULT_FILTERED_SAMPLES),
                    14.0,
                    0.01,
                )
            },
        ],
    };
    let checks = targets(&report);
    let get = |name: &str| {
        checks
            .iter()
            .find(|t| t.name.starts_with(name))
            .and_then(|t| t.measured)
    };
    assert_eq!(get("IBL prefiltered vs one point light"), Some(1.2));
    assert_eq!(get("IBL reference at 1 spp"), Some(2.5));
    assert_eq!(
        get("IBL filtered"),
        Some(1.75),
        "the filtered record divides by the baseline timed beside it (8 ms), not the baseline's record (10 ms)"
    );
    assert_eq!(
        reference_beats_prefiltered_at(&report, |r| r.rmse),
        Some(16)
    );
    assert!(markdown(&report).contains("the reference path beats it from 16 spp"));
}

#[test]
fn targets_are_ratios_of_the_run_s_own_records() {
    let report = BenchReport {
        adapter: "test".into(),
        backend: "Vulkan".into(),
        size: [1280, 720],
        timing: "gpu-timestamps".into(),
        floor: Vec::new(),
        records: vec![
            record("many-lights", 1024, "naive", "f32", 1000.0, 1e-7),
            record("many-lights", 1024, "tiled", "f32", 20.0, 1e-7),
            record("many-lights", 1024, "tiled-2.5d", "f32", 10.0, 1e-7),
            record("many-lights", 1024, "auto", "f32", 10.5, 1e-7),
            record("many-lights", 256, "auto", "f32", 12.0, 1e-7),
            record("many-lights", 1024, "naive", "compact", 500.0, 1e-4),
            record("many-lights", 1024, "naive", "f16", 600.0, 1e-3),
            record("many-lights", 256, "naive", "f32", 100.0, 1e-7),
            record("many-lights", 256, "tiled", "f32", 10.0, 1e-7),
            record("many-lights", 1, FORWARD_CULLING, "f32", 4.0, 0.0),
            record("many-lights", 1, "naive", "f32", 6.0, 1e-7),
            record("many-lights", 1, "tiled", "f32", 5.0, 1e-7),
        ],
    };
    let checks = targets(&report);
    let by = |prefix: &str| checks.iter().find(|c| c.name.starts_with(prefix)).cloned();
    // The best of tiled (20 ms) and tiled-2.5d (10 ms).
    let t1024 = by("best tiled culling vs naive, many-lights, 1024")
        .unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!((t1024.measured, t1024.met()), (Some(100.0), Some(true)));
    let t256 =
        by("best tiled culling vs naive, many-lights, 256").unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!((t256.measured, t256.met()), (Some(10.0), Some(false)));
    // The worst light count: 256, where auto takes 12 ms against tiled's 10.
    let auto = by("auto").unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!((auto.measured, auto.met()), (Some(1.2), Some(false)));
    let compact = by("compact vs f32").unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!(compact.measured, Some(2.0));
    let error = by("compact RMSE").unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!(error.met(), Some(true));
    let forward = by("deferred").unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!(forward.met(), None, "no stacked-panels records");
    let floor = by("1-light deferred").unwrap_or_else(|| panic!("{checks:?}"));
    assert_eq!((floor.measured, floor.met()), (Some(1.25), Some(true)));
    let text = markdown(&report);
    assert!(text.contains(
        "| many-lights | 1024 | point | — | tiled-2.5d | f32 | octahedral | 20 | 10.0 |"
    ));
    assert!(text.contains("not in this run"));
}
