//! The bench's summary (`summary.md` beside bench.json): the table of every
//! record, and issue 5's targets as ratios computed from the same run, each
//! marked met or not ("not in this run" where the sweep lacks the
//! configurations a target compares).

use std::fmt::Write as _;

use crate::bench::ibl::IBL_SCENE;
use crate::bench::measure::FORWARD_CULLING;
use crate::bench::record::{
    BenchRecord, BenchReport, LIGHTING_FILTERED, LIGHTING_POINT, LIGHTING_PREFILTERED,
    LIGHTING_REFERENCE,
};
use ubershade_renderer::environment::DEFAULT_FILTERED_SAMPLES;

/// One target: what it compares, the measured ratio, the bound, and the
/// direction of the bound.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetCheck {
    pub name: String,
    pub measured: Option<f64>,
    pub bound: f64,
    /// true: measured ≥ bound passes; false: measured ≤ bound passes.
    pub at_least: bool,
}

impl TargetCheck {
    pub fn met(&self) -> Option<bool> {
        self.measured.map(|m| {
            if self.at_least {
                m >= self.bound
            } else {
                m <= self.bound
            }
        })
    }
}

fn find<'a>(
    records: &'a [BenchRecord],
    scene: &str,
    lights: u32,
    culling: &str,
    precision: &str,
) -> Option<&'a BenchRecord> {
    records.iter().find(|r| {
        r.scene == scene
            && r.lights == lights
            && r.culling == culling
            && r.precision == precision
            && (r.encoding == "octahedral" || r.culling == FORWARD_CULLING)
    })
}

/// The tiled culling modes (`--culling` names) the speed-up targets take
/// the best of.
const TILED_CULLINGS: [&str; 2] = ["tiled", "tiled-2.5d"];

/// Issue 5's and issue 15's targets, from `report`.
pub fn targets(report: &BenchReport) -> Vec<TargetCheck> {
    let r = &report.records;
    let mut out = culling_targets(r);
    out.extend(precision_targets(r));
    out.extend(frame_targets(r));
    out.extend(ibl_targets(r));
    out
}

/// The fastest of `cullings` at a configuration, ms.
fn fastest(
    r: &[BenchRecord],
    (scene, lights): (&str, u32),
    cullings: &[&str],
    precision: &str,
) -> Option<f64> {
    cullings
        .iter()
        .filter_map(|culling| find(r, scene, lights, culling, precision))
        .map(|x| x.ms_median)
        .reduce(f64::min)
}

/// Tiled culling against naive at 1024 and 256 lights, and auto against
/// the fastest mode.
fn culling_targets(r: &[BenchRecord]) -> Vec<TargetCheck> {
    let best_culled_speedup = |lights: u32| {
        let naive = find(r, "many-lights", lights, "naive", "f32")?;
        Some(naive.ms_median / fastest(r, ("many-lights", lights), &TILED_CULLINGS, "f32")?)
    };
    let mut out = vec![
        TargetCheck {
            name: "best tiled culling vs naive, many-lights, 1024 lights, f32 (speed-up)".into(),
            measured: best_culled_speedup(1024),
            bound: 50.0,
            at_least: true,
        },
        TargetCheck {
            name: "best tiled culling vs naive, many-lights, 256 lights, f32 (speed-up)".into(),
            measured: best_culled_speedup(256),
            bound: 20.0,
            at_least: true,
        },
    ];
    // auto against the fastest mode measured, at every light count.
    let mut worst_auto: Option<f64> = None;
    for auto in r.iter().filter(|x| x.culling == "auto") {
        let mut modes = vec!["naive"];
        modes.extend(TILED_CULLINGS);
        if let Some(best) = fastest(r, (&auto.scene, auto.lights), &modes, &auto.precision) {
            let ratio = auto.ms_median / best;
            worst_auto = Some(worst_auto.map_or(ratio, |w: f64| w.max(ratio)));
        }
    }
    out.push(TargetCheck {
        name: "auto vs the fastest culling mode, worst light count (time ratio)".into(),
        measured: worst_auto,
        bound: 1.10,
        at_least: false,
    });
    out
}

/// Compact against f32 classic: its speed-up and its error against f16.
fn precision_targets(r: &[BenchRecord]) -> Vec<TargetCheck> {
    let mut out = Vec::new();
    // compact against f32 classic (naive: the shading cost is the same, the
    // g-buffer traffic differs), at the largest light count measured.
    let compact_speedup = r
        .iter()
        .filter(|x| x.scene == "many-lights" && x.precision == "compact" && x.culling == "naive")
        .max_by_key(|x| x.lights)
        .and_then(|c| {
            find(r, &c.scene, c.lights, "naive", "f32").map(|f| f.ms_median / c.ms_median)
        });
    out.push(TargetCheck {
        name: "compact vs f32 classic, naive, most lights measured (speed-up)".into(),
        measured: compact_speedup,
        bound: 1.3,
        at_least: true,
    });
    let worst_error_ratio = r
        .iter()
        .filter(|x| x.precision == "compact" && x.culling != FORWARD_CULLING)
        .filter_map(|c| {
            let f16 = find(r, &c.scene, c.lights, &c.culling, "f16")?;
            Some(c.rmse / f16.rmse.max(1e-30))
        })
        .fold(None, |acc: Option<f64>, v| {
            Some(acc.map_or(v, |a| a.max(v)))
        });
    out.push(TargetCheck {
        name: "compact RMSE / f16 classic RMSE, worst configuration".into(),
        measured: worst_error_ratio,
        bound: 1.0,
        at_least: false,
    });
    out
}

/// The deferred frame against the forward reference: with depth
/// complexity, and at one light (issue 15's floor).
fn frame_targets(r: &[BenchRecord]) -> Vec<TargetCheck> {
    let speedup = |scene: &str, lights: u32, slow: &str, fast: &str, precision: &str| {
        let slow = find(r, scene, lights, slow, precision)?;
        let fast = find(r, scene, lights, fast, precision)?;
        Some(slow.ms_median / fast.ms_median)
    };
    let mut out = Vec::new();
    out.push(TargetCheck {
        name: "deferred (naive, f32) vs forward, stacked-panels (depth complexity 6), 256 lights (speed-up)".into(),
        measured: speedup("stacked-panels", 256, FORWARD_CULLING, "naive", "f32"),
        bound: 2.0,
        at_least: true,
    });
    // Issue 15: the floor of a frame, deferred against forward at 1 light.
    let one_light_deferred = fastest(r, ("many-lights", 1), &["naive", "tiled"], "f32");
    out.push(TargetCheck {
        name:
            "1-light deferred (faster of naive and tiled, f32) vs forward, many-lights (time ratio)"
                .into(),
        measured: one_light_deferred
            .zip(find(r, "many-lights", 1, FORWARD_CULLING, "f32"))
            .map(|(deferred, forward)| deferred / forward.ms_median),
        bound: 1.3,
        at_least: false,
    });
    out
}

/// The environment paths against one point light.
fn ibl_targets(r: &[BenchRecord]) -> Vec<TargetCheck> {
    let mut out = Vec::new();
    // Issue 13: the environment paths against one point light: the
    // baseline timed beside the record where it was (issue 26), else the
    // baseline's own record (older reports).
    let baseline = ibl_record(r, LIGHTING_POINT, None);
    let ratio = |lighting: &str, spp: Option<u32>| {
        ibl_record(r, lighting, spp)?.baseline_ratio(baseline.map(|b| b.ms_median))
    };
    out.push(TargetCheck {
        name: "IBL prefiltered vs one point light, material-test (time ratio)".into(),
        measured: ratio(LIGHTING_PREFILTERED, None),
        bound: 1.3,
        at_least: false,
    });
    out.push(TargetCheck {
        name: "IBL reference at 1 spp vs one point light, material-test (time ratio)".into(),
        measured: ratio(LIGHTING_REFERENCE, Some(1)),
        bound: 3.0,
        at_least: false,
    });
    // Issue 26: the filtered path at its default sample count.
    out.push(TargetCheck {
        name: format!(
            "IBL filtered ({DEFAULT_FILTERED_SAMPLES} samples) vs one point light, material-test (time ratio)"
        ),
        measured: ratio(LIGHTING_FILTERED, Some(DEFAULT_FILTERED_SAMPLES)),
        bound: 2.0,
        at_least: false,
    });
    out
}

/// The IBL sweep's record of `lighting` (and `spp`).
fn ibl_record<'a>(
    records: &'a [BenchRecord],
    lighting: &str,
    spp: Option<u32>,
) -> Option<&'a BenchRecord> {
    records
        .iter()
        .find(|r| r.scene == IBL_SCENE && r.lighting == lighting && r.spp == spp)
}

/// The fewest samples per pixel at which the reference path's error (by
/// `error`: RMSE or mean FLIP) is below the prefiltered path's, if the
/// report has both.
pub fn reference_beats_prefiltered_at(
    report: &BenchReport,
    error: impl Fn(&BenchRecord) -> f64,
) -> Option<u32> {
    let prefiltered = error(ibl_record(&report.records, LIGHTING_PREFILTERED, None)?);
    report
        .records
        .iter()
        .filter(|r| r.lighting == LIGHTING_REFERENCE && error(r) < prefiltered)
        .filter_map(|r| r.spp)
        .min()
}

/// The summary as Markdown.
pub fn markdown(report: &BenchReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Adapter: {} ({}), {}×{}, timing: {}.\n",
        report.adapter, report.backend, report.size[0], report.size[1], report.timing
    );
    out += "| target | measured | bound | met |\n|---|---:|---:|---|\n";
    for t in targets(report) {
        let (measured, met) = match (t.measured, t.met()) {
            (Some(m), Some(met)) => (format!("{m:.2}"), if met { "yes" } else { "**no**" }),
            _ => ("—".into(), "not in this run"),
        };
        let bound = format!("{} {}", if t.at_least { "≥" } else { "≤" }, t.bound);
        let _ = writeln!(out, "| {} | {measured} | {bound} | {met} |", t.name);
    }
    if let Some(prefiltered) = ibl_record(&report.records, LIGHTING_PREFILTERED, None) {
        let beats =
            |error: fn(&BenchRecord) -> f64| match reference_beats_prefiltered_at(report, error) {
                Some(spp) => format!("the reference path beats it from {spp} spp"),
                None => "the reference path does not beat it at any spp measured".into(),
            };
        let _ = writeln!(
            out,
            "\nAgainst the converged reference, the prefiltered path's RMSE is {:.3e} ({}) and its mean FLIP {:.4} ({}).",
            prefiltered.rmse,
            beats(|r| r.rmse),
            prefiltered.flip_mean,
            beats(|r| r.flip_mean),
        );
    }
    out += "\n| scene | lights | lighting | spp | culling | precision | encoding | frames | median ms | min | max | RMSE | max abs | mean FLIP |\n";
    out += "|---|---:|---|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for r in &report.records {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.2e} | {:.2e} | {:.4} |",
            r.scene,
            r.lights,
            r.lighting,
            r.spp.map_or_else(|| "—".to_string(), |s| s.to_string()),
            r.culling,
            r.precision,
            r.encoding,
            r.frames,
            r.ms_median,
            r.ms_min,
            r.ms_max,
            r.rmse,
            r.max_abs,
            r.flip_mean
        );
    }
    out += &super::passes_table::markdown(report);
    out
}

#[cfg(test)]
#[path = "tests/summary.rs"]
mod tests;
