//! Tests of `bench/record.rs`.

use super::*;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// A record of `culling`/f32/octahedral at 64 lights with the given
/// median time and RMSE.
fn record(culling: &str, ms_median: f64, rmse: f64) -> BenchRecord {
    sample_record(64, [culling, "f32", "octahedral"], ms_median, rmse)
}

/// A many-lights record of `lights` lights and `[culling, precision,
/// encoding]` with the given median time and RMSE; the other measurements
/// derive from them (also the bench charts' tests' records).
pub(crate) fn sample_record(
    lights: u32,
    [culling, precision, encoding]: [&str; 3],
    ms_median: f64,
    rmse: f64,
) -> BenchRecord {
    BenchRecord {
        scene: "many-lights".into(),
        lights,
        culling: culling.into(),
        precision: precision.into(),
        encoding: encoding.into(),
        frames: 20,
        ms_median,
        ms_min: ms_median * 0.9,
        ms_max: ms_median * 1.2,
        rmse,
        max_abs: rmse * 10.0,
        flip_mean: rmse * 2.0,
        lighting: LIGHTING_POINT.into(),
        spp: None,
        passes: None,
        baseline_ms: None,
    }
}

/// A report of `records` as the bench writes it on this machine's llvmpipe.
pub(crate) fn sample_report(records: Vec<BenchRecord>) -> BenchReport {
    BenchReport {
        adapter: "llvmpipe (LLVM 19.1.7, 256 bits)".into(),
        backend: "vulkan".into(),
        size: [1280, 720],
        timing: "cpu-submit-poll".into(),
        floor: Vec::new(),
        records,
    }
}

fn temp_path(tag: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!(
        "ubershade-bench-record-{tag}-{}.json",
        std::process::id()
    ))
}

#[test]
fn json_round_trip_keeps_every_value_and_nan() -> TestResult {
    let mut unmeasured = record("tiled", 2.5, 1e-3);
    unmeasured.flip_mean = f64::NAN;
    let original = sample_report(vec![record("naive", 1.25, 0.0), unmeasured]);
    let path = temp_path("round-trip");
    original.write(&path)?;
    let loaded = BenchReport::read(&path)?;
    std::fs::remove_file(&path)?;

    // NaN != NaN, so compare the NaN field on its own and the rest
    // with it replaced.
    assert!(loaded.records[1].flip_mean.is_nan());
    let mut loaded_cmp = loaded.clone();
    let mut original_cmp = original.clone();
    loaded_cmp.records[1].flip_mean = 0.0;
    original_cmp.records[1].flip_mean = 0.0;
    assert_eq!(loaded_cmp, original_cmp);
    Ok(())
}

#[test]
fn serialized_keys_are_the_design_schema() -> TestResult {
    let json = serde_json::to_value(sample_report(vec![record("naive", 1.0, 0.5)]))?;
    let keys = |value: &serde_json::Value| -> Vec<String> {
        let mut keys: Vec<String> = value
            .as_object()
            .map(|object| object.keys().cloned().collect())
            .unwrap_or_default();
        keys.sort();
        keys
    };
    // DESIGN.md §4 plus `timing`, which the loader treats as optional.
    assert_eq!(
        keys(&json),
        ["adapter", "backend", "records", "size", "timing"]
    );
    assert_eq!(json["size"], serde_json::json!([1280, 720]));
    let mut expected = [
        "scene",
        "lights",
        "culling",
        "precision",
        "encoding",
        "frames",
        "ms_median",
        "ms_min",
        "ms_max",
        "rmse",
        "max_abs",
        "flip_mean",
        // DESIGN §6's `--lighting ibl` field (`spp` only on reference records).
        "lighting",
    ];
    expected.sort();
    assert_eq!(keys(&json["records"][0]), expected);
    Ok(())
}

#[test]
fn a_report_without_timing_loads() -> TestResult {
    let json = r#"{"adapter": "a", "backend": "gl", "size": [64, 32], "records": [
        {"scene": "many-lights", "lights": 1, "culling": "naive", "precision": "f16",
         "encoding": "spheremap", "frames": 20, "ms_median": 1.0, "ms_min": 0.5,
         "ms_max": 2.0, "rmse": null, "max_abs": 0.0, "flip_mean": 0.0}]}"#;
    let report: BenchReport = serde_json::from_str(json)?;
    assert_eq!(report.timing, "");
    assert_eq!(
        report.records[0].lighting, LIGHTING_POINT,
        "older reports are point lights"
    );
    assert_eq!(report.records[0].spp, None);
    assert_eq!(report.size, [64, 32]);
    assert!(report.records[0].rmse.is_nan());
    Ok(())
}

#[test]
fn read_errors_name_the_file() {
    let missing = temp_path("missing");
    let error = BenchReport::read(&missing).err().map(|e| format!("{e:#}"));
    let message = error.unwrap_or_default();
    assert!(
        message.contains(&missing.display().to_string()),
        "{message}"
    );

    let garbage = temp_path("garbage");
    let written = std::fs::write(&garbage, "{\"adapter\": 3}");
    assert!(written.is_ok());
    let error = BenchReport::read(&garbage).err().map(|e| format!("{e:#}"));
    let _ = std::fs::remove_file(&garbage);
    let message = error.unwrap_or_default();
    assert!(
        message.contains(&garbage.display().to_string()),
        "{message}"
    );
    assert!(message.contains("not a bench report"), "{message}");
}

#[test]
fn config_label_names_the_configuration() {
    let mut one = record("tiled", 1.0, 0.0);
    one.precision = "compact".into();
    one.lights = 256;
    assert_eq!(one.config_label(), "tiled/compact/octahedral, 256 lights");
    one.lights = 1;
    assert_eq!(one.config_label(), "tiled/compact/octahedral, 1 light");
}

#[test]
fn pareto_front_keeps_trade_offs_and_ties_and_drops_the_rest() {
    let records = [
        record("a", 1.0, 0.30),          // 0: fastest: front
        record("b", 2.0, 0.10),          // 1: front
        record("c", 2.0, 0.10),          // 2: ties with 1 exactly: front too
        record("d", 2.0, 0.20),          // 3: same time as 1, worse error: dominated
        record("e", 3.0, 0.10),          // 4: same error as 1, slower: dominated
        record("f", 4.0, 0.01),          // 5: most accurate: front
        record("g", 5.0, 0.50),          // 6: dominated by everything
        record("h", 0.5, f64::NAN),      // 7: fastest but NaN error: never on front
        record("i", f64::NAN, 0.0),      // 8: NaN time: never on front
        record("j", 0.9, f64::INFINITY), // 9: infinite error: never on front
    ];
    assert_eq!(pareto_front(&records), [0, 1, 2, 5]);
}

#[test]
fn pareto_front_sorts_by_time_and_handles_the_trivial_cases() {
    assert!(pareto_front(&[]).is_empty());
    assert!(pareto_front(&[record("a", f64::NAN, f64::NAN)]).is_empty());
    let records = [record("slow", 3.0, 0.0), record("fast", 1.0, 1.0)];
    assert_eq!(pareto_front(&records), [1, 0]);
}
