//! What each chart draws, worked out from the records before any drawing:
//! the axes (linear, or log with a floor for zeros), the series in legend
//! order, the Pareto front of each light count, and the lines of the
//! light scaling. Pure data, so the tests can check it without pixels.

use std::collections::BTreeSet;
use std::ops::Range;

use anyhow::{Context, Result, bail, ensure};

use crate::bench::record::{BenchRecord, pareto_front};

/// The error axis is logarithmic when the errors span more than this many
/// decades (the g-buffer precisions differ by orders of magnitude).
const LOG_ERROR_MIN_DECADES: f64 = 2.0;
/// The time axis is logarithmic from a smaller span: the light sweep
/// stretches frame times, and a linear axis would crush the cheap
/// configurations against its left edge.
const LOG_TIME_MIN_DECADES: f64 = 1.0;
/// A log axis over at most this many decades gets ticks at 1, 2 and 5
/// times each power of ten; a longer one at the powers only.
const DENSE_TICKS_MAX_DECADES: f64 = 3.0;
/// On a log error axis a zero error is drawn this factor below the
/// smallest positive one (the axis floor).
pub(super) const ZERO_FLOOR_FACTOR: f64 = 0.1;
/// The floor when no error is positive at all.
const FALLBACK_ERROR_FLOOR: f64 = 1e-9;
/// Room left around the data: a factor on log axes, a fraction of the
/// span on linear ones.
const LOG_PADDING_FACTOR: f64 = 1.6;
const LINEAR_PADDING_FRACTION: f64 = 0.08;

/// The precision and encoding the lights-scaling chart prefers.
const SCALING_PRECISION: &str = "f32";
const SCALING_ENCODING: &str = "octahedral";

/// Known values first, in this order, then any others sorted.
const CULLING_ORDER: [&str; 3] = ["naive", "tiled", "auto"];
const PRECISION_ORDER: [&str; 3] = ["f32", "f16", "compact"];

/// One axis: its range and whether it is logarithmic.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Axis {
    pub(super) range: Range<f64>,
    pub(super) log: bool,
    /// The lowest value drawn as itself; lower ones (zeros) are drawn
    /// here. Zero on a linear axis.
    pub(super) floor: f64,
}

impl Axis {
    /// The axis over `values` (finite, non-negative): logarithmic when the
    /// positive ones span more than `min_decades`, with `floor` as the
    /// lowest value it can show; else linear from zero.
    pub(super) fn over(values: &[f64], min_decades: f64, floor: f64) -> Axis {
        let max = values.iter().copied().fold(0.0, f64::max);
        let min_positive = values
            .iter()
            .copied()
            .filter(|&v| v > 0.0)
            .fold(f64::INFINITY, f64::min);
        let has_zero = values.iter().any(|&v| v <= 0.0);
        let spans_decades = min_positive.is_finite() && (max / min_positive).log10() > min_decades;
        if spans_decades {
            let low = if has_zero { floor } else { min_positive };
            Axis {
                range: low / LOG_PADDING_FACTOR..max * LOG_PADDING_FACTOR,
                log: true,
                floor: low,
            }
        } else {
            // A flat (or all-zero) data set still needs a non-empty range.
            let top = if max > 0.0 { max } else { 1.0 };
            Axis {
                range: 0.0..top * (1.0 + LINEAR_PADDING_FRACTION),
                log: false,
                floor: 0.0,
            }
        }
    }

    /// `value` as drawn: raised to the floor of a log axis (zeros).
    pub(super) fn place(&self, value: f64) -> f64 {
        value.max(self.floor)
    }

    pub(super) fn describe(&self) -> &'static str {
        if self.log { "log" } else { "linear" }
    }
}

/// The ticks of a log axis over `range` (positive): the labelled ones
/// (1, 2, 5 × 10^k, or only 10^k over more than
/// [`DENSE_TICKS_MAX_DECADES`]) and the light grid lines between them
/// (the other integer multiples of each power).
pub(super) fn log_ticks(range: &Range<f64>) -> (Vec<f64>, Vec<f64>) {
    let dense = (range.end / range.start).log10() <= DENSE_TICKS_MAX_DECADES;
    let labelled: &[u32] = if dense { &[1, 2, 5] } else { &[1] };
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    for exponent in first..=last {
        // Dividing by 10^-k keeps 0.6 as 0.6, where 6 × 0.1 is not.
        let power = 10f64.powi(exponent.abs());
        for multiple in 1..10u32 {
            let value = if exponent < 0 {
                f64::from(multiple) / power
            } else {
                f64::from(multiple) * power
            };
            if !range.contains(&value) {
                continue;
            }
            if labelled.contains(&multiple) {
                bold.push(value);
            } else {
                light.push(value);
            }
        }
    }
    (bold, light)
}

/// The points of one culling and precision on the speed chart.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SpeedSeries {
    pub(super) culling: String,
    pub(super) precision: String,
    /// The colour slot of the precision.
    pub(super) color: usize,
    pub(super) points: Vec<(f64, f64)>,
}

/// What the speed chart draws, worked out before any drawing.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SpeedPlot {
    pub(super) x_axis: Axis,
    pub(super) y_axis: Axis,
    /// One series per (culling, precision), in legend order.
    pub(super) series: Vec<SpeedSeries>,
    /// Per light count (ascending): the count and its front's points,
    /// fastest first.
    pub(super) fronts: Vec<(u32, Vec<(f64, f64)>)>,
    /// The floor zero errors are drawn at, when the error axis is log and
    /// some error is zero.
    pub(super) zero_floor: Option<f64>,
    /// Records not drawn: NaN or infinite time or error.
    pub(super) skipped: usize,
}

impl SpeedPlot {
    pub(super) fn new(records: &[BenchRecord]) -> Result<SpeedPlot> {
        let drawn: Vec<&BenchRecord> = records
            .iter()
            .filter(|r| r.ms_median.is_finite() && r.rmse.is_finite())
            .filter(|r| r.ms_median >= 0.0 && r.rmse >= 0.0)
            .collect();
        if drawn.is_empty() {
            bail!(
                "none of the {} records has a finite frame time and error",
                records.len()
            );
        }
        let times: Vec<f64> = drawn.iter().map(|r| r.ms_median).collect();
        let errors: Vec<f64> = drawn.iter().map(|r| r.rmse).collect();
        let min_positive_error = errors
            .iter()
            .copied()
            .filter(|&e| e > 0.0)
            .fold(f64::INFINITY, f64::min);
        let floor = if min_positive_error.is_finite() {
            min_positive_error * ZERO_FLOOR_FACTOR
        } else {
            FALLBACK_ERROR_FLOOR
        };
        let min_positive_time = times
            .iter()
            .copied()
            .filter(|&t| t > 0.0)
            .fold(f64::INFINITY, f64::min);
        let x_axis = Axis::over(
            &times,
            LOG_TIME_MIN_DECADES,
            min_positive_time * ZERO_FLOOR_FACTOR,
        );
        let y_axis = Axis::over(&errors, LOG_ERROR_MIN_DECADES, floor);
        let place = |r: &BenchRecord| (x_axis.place(r.ms_median), y_axis.place(r.rmse));

        let series = speed_series(&drawn, &place);
        let fronts = pareto_fronts(&drawn, &place);
        let zero_floor = (y_axis.log && errors.contains(&0.0)).then(|| y_axis.place(0.0));
        Ok(SpeedPlot {
            x_axis,
            y_axis,
            series,
            fronts,
            zero_floor,
            skipped: records.len() - drawn.len(),
        })
    }
}

/// One series per (culling, precision) with points, cullings and
/// precisions in their chart order, each point placed by `place`.
fn speed_series(
    drawn: &[&BenchRecord],
    place: &impl Fn(&BenchRecord) -> (f64, f64),
) -> Vec<SpeedSeries> {
    let cullings = ordered(drawn.iter().map(|r| r.method()), &CULLING_ORDER);
    let precisions = ordered(drawn.iter().map(|r| r.precision.as_str()), &PRECISION_ORDER);
    let mut series = Vec::new();
    for (culling, _) in &cullings {
        for (precision, color) in &precisions {
            let points: Vec<(f64, f64)> = drawn
                .iter()
                .filter(|r| r.method() == culling && &r.precision == precision)
                .map(|r| place(r))
                .collect();
            if !points.is_empty() {
                series.push(SpeedSeries {
                    culling: culling.clone(),
                    precision: precision.clone(),
                    color: *color,
                    points,
                });
            }
        }
    }

    series
}

/// Per light count (ascending), its Pareto front's points placed by
/// `place`, fastest first.
fn pareto_fronts(
    drawn: &[&BenchRecord],
    place: &impl Fn(&BenchRecord) -> (f64, f64),
) -> Vec<(u32, Vec<(f64, f64)>)> {
    let light_counts: BTreeSet<u32> = drawn.iter().map(|r| r.lights).collect();
    light_counts
        .into_iter()
        .map(|lights| {
            let group: Vec<BenchRecord> = drawn
                .iter()
                .filter(|r| r.lights == lights)
                .map(|r| (*r).clone())
                .collect();
            let front = pareto_front(&group)
                .into_iter()
                .map(|i| place(&group[i]))
                .collect();
            (lights, front)
        })
        .collect()
}

/// One line of the scaling chart.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ScalingLine {
    pub(super) culling: String,
    /// The colour slot of the culling.
    pub(super) color: usize,
    /// (lights, median ms), by light count.
    pub(super) points: Vec<(f64, f64)>,
}

/// What the scaling chart draws, worked out before any drawing.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ScalingPlot {
    pub(super) scene: String,
    pub(super) precision: String,
    pub(super) encoding: String,
    pub(super) x_axis: Range<f64>,
    pub(super) y_axis: Range<f64>,
    /// The light counts measured: the x ticks.
    pub(super) light_counts: Vec<f64>,
    pub(super) lines: Vec<ScalingLine>,
}

impl ScalingPlot {
    pub(super) fn new(records: &[BenchRecord]) -> Result<ScalingPlot> {
        let chosen = records
            .iter()
            .find(|r| r.precision == SCALING_PRECISION && r.encoding == SCALING_ENCODING)
            .or_else(|| records.first())
            .context("the report has no records")?;
        let selected: Vec<&BenchRecord> = records
            .iter()
            .filter(|r| {
                r.scene == chosen.scene
                    && r.precision == chosen.precision
                    && r.encoding == chosen.encoding
            })
            // A log axis cannot show 0 lights or a non-positive time.
            .filter(|r| r.lights > 0 && r.ms_median.is_finite() && r.ms_median > 0.0)
            .collect();
        ensure!(
            !selected.is_empty(),
            "no {}/{} record of {} has lights > 0 and a positive frame time",
            chosen.precision,
            chosen.encoding,
            chosen.scene
        );
        let lines: Vec<ScalingLine> =
            ordered(selected.iter().map(|r| r.culling.as_str()), &CULLING_ORDER)
                .into_iter()
                .map(|(culling, color)| {
                    let mut points: Vec<(f64, f64)> = selected
                        .iter()
                        .filter(|r| r.culling == culling)
                        .map(|r| (f64::from(r.lights), r.ms_median))
                        .collect();
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    ScalingLine {
                        culling,
                        color,
                        points,
                    }
                })
                .collect();
        let light_counts: Vec<f64> = selected
            .iter()
            .map(|r| r.lights)
            .collect::<BTreeSet<u32>>()
            .into_iter()
            .map(f64::from)
            .collect();
        let range = |values: &mut dyn Iterator<Item = f64>| {
            let (min, max) = values.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            min / LOG_PADDING_FACTOR..max * LOG_PADDING_FACTOR
        };
        Ok(ScalingPlot {
            scene: chosen.scene.clone(),
            precision: chosen.precision.clone(),
            encoding: chosen.encoding.clone(),
            x_axis: range(&mut light_counts.iter().copied()),
            y_axis: range(&mut selected.iter().map(|r| r.ms_median)),
            light_counts,
            lines,
        })
    }
}

/// The distinct `values`, those in `known` first in its order, then the
/// others sorted, each with its colour slot: its place in `known`, or
/// after all of `known` for the others, so a value keeps its colour
/// whichever others a report has.
pub(super) fn ordered<'v>(
    values: impl Iterator<Item = &'v str>,
    known: &[&str],
) -> Vec<(String, usize)> {
    let distinct: BTreeSet<&str> = values.collect();
    let known_present = known
        .iter()
        .enumerate()
        .filter(|(_, k)| distinct.contains(*k))
        .map(|(slot, k)| ((*k).to_string(), slot));
    let others = distinct
        .iter()
        .copied()
        .filter(|v| !known.contains(v))
        .enumerate()
        .map(|(i, v)| (v.to_string(), known.len() + i));
    known_present.chain(others).collect()
}
