//! The data model of `ubershade bench`: one [`BenchRecord`] per measured
//! configuration, gathered in a [`BenchReport`] that is `bench.json` (the
//! schema of DESIGN.md §4), its atomic save and its load, and the Pareto
//! front of speed against accuracy ([`pareto_front`]) that the charts mark.
//!
//! A time or an error that could not be measured is `NaN` in memory and
//! `null` in the JSON (JSON has no NaN), and comes back as `NaN`.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use ubershade_renderer::scene_file::write_atomic;

/// `bench.json`: where the sweep ran and what each configuration measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// The adapter's name, as wgpu reports it.
    pub adapter: String,
    /// The wgpu backend (`vulkan`, `gl`, ...).
    pub backend: String,
    /// The render size `[width, height]` in pixels.
    pub size: [u32; 2],
    /// How frames were timed: `gpu-timestamps` or `cpu-submit-poll`.
    /// Not in the DESIGN.md schema, hence optional on load.
    #[serde(default)]
    pub timing: String,
    /// One entry per configuration of the sweep.
    pub records: Vec<BenchRecord>,
    /// The floor microbenchmark (`bench --floor`), one entry per precision
    /// measured. Not in the DESIGN.md schema, hence optional on load.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub floor: Vec<FloorRecord>,
}

/// The floor of one g-buffer precision (`crate::bench::floor`): the GPU
/// time of a fullscreen pass that only writes the bytes the geometry pass
/// writes, and of one that only reads the bytes the lighting pass reads,
/// at the report's size and on the bench scene's layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FloorRecord {
    /// G-buffer precision: `f32`, `f16` or `compact`.
    pub precision: String,
    /// Frames timed per pass (after warm-up).
    pub frames: u32,
    /// Bytes per pixel the write pass writes (colour slots and depth).
    pub write_bytes_per_pixel: u32,
    /// Median GPU time of the write pass, milliseconds.
    #[serde(with = "nan_as_null")]
    pub write_ms: f64,
    /// Bytes per pixel the read pass reads (slots 1–4 and depth).
    pub read_bytes_per_pixel: u32,
    /// Median GPU time of the read pass, milliseconds.
    #[serde(with = "nan_as_null")]
    pub read_ms: f64,
}

/// One configuration of the sweep and what it measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRecord {
    /// The scene rendered (built-in name or file).
    pub scene: String,
    /// The number of lights in the scene.
    pub lights: u32,
    /// Light culling: `naive`, `tiled` or `auto`.
    pub culling: String,
    /// G-buffer precision: `f32`, `f16` or `compact`.
    pub precision: String,
    /// Normal encoding: `octahedral`, `spheremap` or `reconstruct-z`.
    pub encoding: String,
    /// Frames timed (after warm-up).
    pub frames: u32,
    /// Median frame time, milliseconds.
    #[serde(with = "nan_as_null")]
    pub ms_median: f64,
    /// Fastest frame, milliseconds.
    #[serde(with = "nan_as_null")]
    pub ms_min: f64,
    /// Slowest frame, milliseconds.
    #[serde(with = "nan_as_null")]
    pub ms_max: f64,
    /// RMSE of the final linear image against the forward f32 reference.
    #[serde(with = "nan_as_null")]
    pub rmse: f64,
    /// Largest absolute difference against the same reference.
    #[serde(with = "nan_as_null")]
    pub max_abs: f64,
    /// Mean FLIP against the same reference.
    #[serde(with = "nan_as_null")]
    pub flip_mean: f64,
    /// What lit the frame (DESIGN.md §6): [`LIGHTING_POINT`] (the point
    /// lights: the default sweep), or environment light by the
    /// [`LIGHTING_REFERENCE`] or [`LIGHTING_PREFILTERED`] path
    /// (`--lighting ibl`, whose errors are against a converged reference
    /// path, not the forward f32 one). Absent in older reports: point.
    #[serde(default = "point_lighting")]
    pub lighting: String,
    /// Samples per pixel of a reference-path record.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spp: Option<u32>,
    /// Median GPU time of each pass, milliseconds, by its DESIGN.md §6 key
    /// (`geometry`, `culling`, `lighting`, `view`, ...), from frames timed
    /// pass by pass after the frame-timed ones; absent where the adapter
    /// has no timestamps between passes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub passes: Option<BTreeMap<String, f64>>,
    /// Median frame time of the IBL sweep's baseline (one point light),
    /// milliseconds, from frames timed alternately with this record's:
    /// the denominator of its ratio, measured in the same seconds as its
    /// numerator (`--lighting ibl`; absent elsewhere and in older reports,
    /// which divide by the baseline's own record).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline_ms: Option<f64>,
}

/// [`BenchRecord::lighting`] values.
pub const LIGHTING_POINT: &str = "point";
pub const LIGHTING_REFERENCE: &str = "reference";
pub const LIGHTING_PREFILTERED: &str = "prefiltered";
/// The filtered path; the record's `spp` is its specular samples per pixel.
pub const LIGHTING_FILTERED: &str = "filtered";

fn point_lighting() -> String {
    LIGHTING_POINT.into()
}

impl BenchRecord {
    /// Its time over its interleaved baseline's ([`BenchRecord::baseline_ms`]),
    /// else over `fallback_ms` (the baseline's own record: older reports).
    pub fn baseline_ratio(&self, fallback_ms: Option<f64>) -> Option<f64> {
        self.baseline_ms
            .or(fallback_ms)
            .map(|baseline| self.ms_median / baseline)
    }

    /// The configuration in a few words, as a chart or a table shows it:
    /// `tiled/compact/octahedral, 256 lights`.
    pub fn config_label(&self) -> String {
        match (self.lighting.as_str(), self.spp) {
            (LIGHTING_REFERENCE, Some(spp)) => return format!("IBL reference, {spp} spp"),
            (LIGHTING_PREFILTERED, _) => return "IBL prefiltered".into(),
            (LIGHTING_FILTERED, Some(samples)) => {
                return format!("IBL filtered, {samples} samples");
            }
            _ => {}
        }
        let noun = if self.lights == 1 { "light" } else { "lights" };
        format!(
            "{}/{}/{}, {} {noun}",
            self.culling, self.precision, self.encoding, self.lights
        )
    }

    /// What a chart series groups it by: the culling strategy of a
    /// point-light record, the environment path of an IBL one.
    pub fn method(&self) -> &str {
        if self.lighting == LIGHTING_POINT {
            &self.culling
        } else {
            &self.lighting
        }
    }

    /// Whether this record is at least as fast and as accurate as `other`
    /// and strictly better in one of the two. False when either has a
    /// NaN time or error.
    fn dominates(&self, other: &BenchRecord) -> bool {
        self.ms_median <= other.ms_median
            && self.rmse <= other.rmse
            && (self.ms_median < other.ms_median || self.rmse < other.rmse)
    }

    /// Whether the time and the error are both finite numbers, so the
    /// record can take part in a speed/accuracy comparison.
    fn is_comparable(&self) -> bool {
        self.ms_median.is_finite() && self.rmse.is_finite()
    }
}

impl BenchReport {
    /// Writes the report as pretty JSON to `path`, atomically (a temporary
    /// file beside it, then a rename), so a reader never sees half a file.
    pub fn write(&self, path: &Path) -> Result<()> {
        let json = serde_json::to_vec_pretty(self)
            .with_context(|| format!("{}: cannot serialize the bench report", path.display()))?;
        write_atomic(path, &json)?;
        Ok(())
    }

    /// Reads a report written by [`BenchReport::write`].
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("{}: cannot read the bench report", path.display()))?;
        serde_json::from_str(&text)
            .with_context(|| format!("{}: not a bench report", path.display()))
    }
}

/// The indices of the records on the Pareto front of (median frame time,
/// RMSE), lower being better for both: those that no other record beats
/// on one and matches or beats on the other. Records that tie exactly are
/// all on the front. A record with a NaN or infinite time or error is
/// never on it and beats nothing. The indices come sorted by time, then
/// error, then index, the order a step line through them is drawn in.
pub fn pareto_front(records: &[BenchRecord]) -> Vec<usize> {
    let mut front: Vec<usize> = records
        .iter()
        .enumerate()
        .filter(|(_, record)| record.is_comparable())
        .filter(|(_, record)| {
            !records
                .iter()
                .any(|other| other.is_comparable() && other.dominates(record))
        })
        .map(|(index, _)| index)
        .collect();
    front.sort_by(|&a, &b| {
        let (a_record, b_record) = (&records[a], &records[b]);
        a_record
            .ms_median
            .total_cmp(&b_record.ms_median)
            .then(a_record.rmse.total_cmp(&b_record.rmse))
            .then(a.cmp(&b))
    });
    front
}

/// (De)serializes an `f64` with NaN and the infinities as JSON `null`
/// (serde_json writes them so) and `null` back as NaN, so a report with
/// an unmeasured value still loads.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(value: &f64, serializer: S) -> Result<S::Ok, S::Error> {
        value.is_finite().then_some(*value).serialize(serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::NAN))
    }
}

#[cfg(test)]
#[path = "tests/record.rs"]
pub(crate) mod tests;
