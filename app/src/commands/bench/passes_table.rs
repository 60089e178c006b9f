//! The summary's view of the frame's floor (issue 15): the floor
//! microbenchmark's table (`bench --floor`: the bytes each g-buffer
//! precision moves and how fast this adapter moves them) and the per-pass
//! table (each record's `"passes"` medians), where the geometry pass is
//! stated as a ratio to the write floor of its precision and the lighting
//! pass as a ratio to the read floor.

use std::fmt::Write as _;

use crate::bench::record::{BenchRecord, BenchReport, FloorRecord};

/// The passes shown in their own columns, by bench.json key, with their
/// headings; any other pass is summed under "other".
const PASS_COLUMNS: [(&str, &str); 4] = [
    ("geometry", "geometry"),
    ("culling", "culling"),
    ("lighting", "lighting"),
    ("view", "view"),
];

/// Gigabytes per second of `bytes_per_pixel` over `size` in `ms`.
fn gigabytes_per_second(bytes_per_pixel: u32, size: [u32; 2], ms: f64) -> f64 {
    f64::from(bytes_per_pixel) * f64::from(size[0]) * f64::from(size[1]) / (ms * 1e6)
}

fn floor_of<'a>(report: &'a BenchReport, record: &BenchRecord) -> Option<&'a FloorRecord> {
    report
        .floor
        .iter()
        .find(|f| f.precision == record.precision)
}

/// `ms` and, where the floor is known, its ratio to it: `12.3 (4.1×)`.
fn with_ratio(ms: Option<f64>, floor_ms: Option<f64>) -> String {
    match (ms, floor_ms) {
        (Some(ms), Some(floor)) if floor > 0.0 => format!("{ms:.1} ({:.1}×)", ms / floor),
        (Some(ms), _) => format!("{ms:.1}"),
        (None, _) => "—".into(),
    }
}

/// The floor and per-pass tables as Markdown (empty where the report has
/// neither).
pub fn markdown(report: &BenchReport) -> String {
    let mut out = String::new();
    if !report.floor.is_empty() {
        out += "\nThe floor (`bench --floor`): one fullscreen pass that only writes the bytes the geometry pass writes (its colour slots and depth), one that only reads the bytes the lighting pass reads (slots 1–4 and depth), at this size.\n\n";
        out += "| precision | write B/px | write ms | write GB/s | read B/px | read ms | read GB/s |\n";
        out += "|---|---:|---:|---:|---:|---:|---:|\n";
        for f in &report.floor {
            let _ = writeln!(
                out,
                "| {} | {} | {:.2} | {:.1} | {} | {:.2} | {:.1} |",
                f.precision,
                f.write_bytes_per_pixel,
                f.write_ms,
                gigabytes_per_second(f.write_bytes_per_pixel, report.size, f.write_ms),
                f.read_bytes_per_pixel,
                f.read_ms,
                gigabytes_per_second(f.read_bytes_per_pixel, report.size, f.read_ms),
            );
        }
    }
    let timed: Vec<&BenchRecord> = report
        .records
        .iter()
        .filter(|r| r.passes.is_some())
        .collect();
    if timed.is_empty() {
        return out;
    }
    out += "\nPer pass (GPU timestamp medians, ms; in brackets: geometry ÷ the write floor, lighting ÷ the read floor, of the record's precision):\n\n";
    out += "| scene | lights | culling | precision | encoding |";
    for (_, heading) in PASS_COLUMNS {
        let _ = write!(out, " {heading} |");
    }
    out += " other | sum of passes | frame median |\n|---|---:|---|---|---|";
    out += &"---:|".repeat(PASS_COLUMNS.len() + 3);
    out += "\n";
    for r in timed {
        let Some(passes) = &r.passes else { continue };
        let floor = floor_of(report, r);
        let _ = write!(
            out,
            "| {} | {} | {} | {} | {} |",
            r.scene, r.lights, r.culling, r.precision, r.encoding
        );
        for (key, _) in PASS_COLUMNS {
            let floor_ms = match key {
                "geometry" => floor.map(|f| f.write_ms),
                "lighting" => floor.map(|f| f.read_ms),
                _ => None,
            };
            let _ = write!(out, " {} |", with_ratio(passes.get(key).copied(), floor_ms));
        }
        let other: f64 = passes
            .iter()
            .filter(|(key, _)| !PASS_COLUMNS.iter().any(|(k, _)| k == key))
            .fold(0.0, |total, (_, ms)| total + ms);
        let sum = passes.values().fold(0.0, |total, ms| total + ms);
        let _ = writeln!(out, " {other:.1} | {sum:.1} | {:.1} |", r.ms_median);
    }
    out
}

#[cfg(test)]
#[path = "tests/passes_table.rs"]
mod tests;
