//! The two charts of `ubershade bench` (DESIGN.md §6), drawn from a
//! [`BenchReport`] with plotters into PNG files:
//! - [`write_speed_vs_accuracy`]: frame time against error, one point per
//!   record, with the Pareto front of each light count marked;
//! - [`write_lights_scaling`]: frame time against the light count, log-log,
//!   one line per culling strategy.
//!
//! What to draw (axes, series, fronts) is worked out first, as plain data,
//! in `plan`; this module only draws it.
//!
//! Text is rasterized by ab_glyph from egui's Ubuntu Light (the
//! `epaint_default_fonts` bytes already in the binary), registered once,
//! so no system font is needed. The RGB buffer plotters draws into is
//! encoded with the `image` crate and written atomically.

mod marker;
mod plan;

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, Result, ensure};
use image::ImageEncoder;
use image::codecs::png::PngEncoder;
use plotters::coord::Shift;
use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use plotters_backend::text_anchor::{HPos, Pos, VPos};
use ubershade_renderer::scene_file::write_atomic;

use crate::bench::record::BenchReport;
use marker::{MARKER_PX, Marker, MarkerElement};
use plan::{ScalingPlot, SpeedPlot, log_ticks};

/// Width and height of both charts, in pixels.
pub const CHART_SIZE: (u32, u32) = (1280, 800);

/// The family every text style of the charts names; the embedded font is
/// registered under it.
const FONT_FAMILY: &str = "sans-serif";
const TITLE_FONT_PX: f64 = 30.0;
const CAPTION_FONT_PX: f64 = 20.0;
const AXIS_DESC_FONT_PX: f64 = 22.0;
const TICK_FONT_PX: f64 = 18.0;
const LEGEND_FONT_PX: f64 = 18.0;
const NOTE_FONT_PX: f64 = 16.0;
/// Above the title: plotters' ab_glyph text sits higher than its layout
/// box says, and the title's ascenders would be cut at the top edge.
const TITLE_TOP_PX: u32 = 12;
const MARGIN_PX: u32 = 20;
const X_LABEL_AREA_PX: u32 = 60;
const Y_LABEL_AREA_PX: u32 = 90;
/// The speed chart's legend panel, right of the plot (its series would
/// hide points anywhere inside it).
const LEGEND_PANEL_PX: u32 = 300;
const LEGEND_ROW_PX: i32 = 30;
/// Radius of the ring around a point on a Pareto front.
const FRONT_RING_PX: i32 = 11;
const LINE_WIDTH_PX: u32 = 2;

/// One colour per precision (speed chart) or culling (scaling chart), by
/// the colour slot `plan` gives each; slots beyond them cycle through.
const SERIES_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];
const FRONT_COLOR: RGBColor = RGBColor(0, 0, 0);
/// The step line of a front: the front colour, see-through enough that
/// the points under it stay visible.
const FRONT_LINE_OPACITY: f64 = 0.6;

/// The root area every chart draws on.
type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

/// Writes `speed-vs-accuracy.png`: median frame time (x) against RMSE
/// against the forward f32 reference (y), one point per record, coloured
/// by precision and shaped by culling. Records are only comparable at the
/// same light count, so each light count gets its own Pareto front, ringed
/// and joined by a step line. The error axis is logarithmic when the
/// errors span more than two decades (zero errors then sit on a floor
/// below the smallest positive one), the time axis when the times span
/// more than one. Records with a NaN time or error are counted in the
/// caption, not drawn.
pub fn write_speed_vs_accuracy(report: &BenchReport, path: &Path) -> Result<()> {
    let plot = SpeedPlot::new(&report.records)
        .with_context(|| format!("{}: cannot chart speed against accuracy", path.display()))?;
    let title = format!("Speed vs accuracy: {}", report_identity(report));
    render_png(path, &title, |area| {
        let (plot_area, legend_area) = area.split_horizontally(CHART_SIZE.0 - LEGEND_PANEL_PX);
        let (x, y) = (&plot.x_axis, &plot.y_axis);
        match (x.log, y.log) {
            (false, false) => {
                draw_speed(&plot_area, x.range.clone(), y.range.clone(), &plot, report)
            }
            (false, true) => draw_speed(
                &plot_area,
                x.range.clone(),
                log_spec(&y.range),
                &plot,
                report,
            ),
            (true, false) => draw_speed(
                &plot_area,
                log_spec(&x.range),
                y.range.clone(),
                &plot,
                report,
            ),
            (true, true) => draw_speed(
                &plot_area,
                log_spec(&x.range),
                log_spec(&y.range),
                &plot,
                report,
            ),
        }?;
        draw_speed_legend(&legend_area, &plot)
    })
}

/// Writes `lights-scaling.png`: median frame time against the light count,
/// log-log, one line per culling strategy, for one g-buffer precision and
/// normal encoding (f32/octahedral when the report has it, else those of
/// the first record) and the scene of the first such record.
pub fn write_lights_scaling(report: &BenchReport, path: &Path) -> Result<()> {
    let plot = ScalingPlot::new(&report.records)
        .with_context(|| format!("{}: cannot chart the light scaling", path.display()))?;
    let title = format!("Frame time vs lights: {}", report_identity(report));
    render_png(path, &title, |area| {
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!(
                    "scene {}, {} g-buffer, {} normals{}",
                    plot.scene,
                    plot.precision,
                    plot.encoding,
                    timing_note(report)
                ),
                text_style(CAPTION_FONT_PX),
            )
            .margin(MARGIN_PX)
            .x_label_area_size(X_LABEL_AREA_PX)
            .y_label_area_size(Y_LABEL_AREA_PX)
            .build_cartesian_2d(
                plot.x_axis
                    .clone()
                    .log_scale()
                    .with_key_points(plot.light_counts.clone()),
                log_spec(&plot.y_axis),
            )?;
        chart
            .configure_mesh()
            .x_desc("lights (log)")
            .y_desc("median frame time, ms (log)")
            .x_label_formatter(&|v| format_tick(*v))
            .y_label_formatter(&|v| format_tick(*v))
            .label_style(text_style(TICK_FONT_PX))
            .axis_desc_style(text_style(AXIS_DESC_FONT_PX))
            .draw()?;
        for line in &plot.lines {
            let color = series_color(line.color);
            let shape = Marker::of_culling(&line.culling);
            chart
                .draw_series(LineSeries::new(
                    line.points.iter().copied(),
                    color.stroke_width(LINE_WIDTH_PX),
                ))?
                .label(line.culling.as_str())
                .legend(move |(x, y)| {
                    // plotters centres the legend glyph on the box's inner
                    // edge; shift it right so the line stays inside.
                    EmptyElement::at((x + 2 * MARKER_PX, y))
                        + PathElement::new(
                            [(-2 * MARKER_PX, 0), (2 * MARKER_PX, 0)],
                            color.stroke_width(LINE_WIDTH_PX),
                        )
                        + MarkerElement::new((0, 0), shape, color.filled())
                });
            chart.draw_series(
                line.points
                    .iter()
                    .map(|&at| MarkerElement::new(at, shape, color.filled())),
            )?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(text_style(LEGEND_FONT_PX))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}

/// Whether the report measures environment light (`--lighting ibl`).
fn is_ibl(report: &BenchReport) -> bool {
    report
        .records
        .iter()
        .any(|r| r.lighting != crate::bench::record::LIGHTING_POINT)
}

/// What the report's errors are measured against.
fn error_reference(report: &BenchReport) -> String {
    if is_ibl(report) {
        format!(
            "converged reference path ({} spp)",
            crate::bench::ibl::IBL_CONVERGED_SPP
        )
    } else {
        "forward f32 reference".into()
    }
}

/// A log axis over `range` with the ticks of [`log_ticks`].
fn log_spec(range: &Range<f64>) -> WithKeyPoints<LogCoord<f64>> {
    let (labelled, light) = log_ticks(range);
    range
        .clone()
        .log_scale()
        .with_key_points(labelled)
        .with_light_points(light)
}

/// Draws the speed chart on `area` with the given axis specs (linear or
/// log each).
fn draw_speed<X, Y>(
    area: &Area<'_>,
    x_spec: X,
    y_spec: Y,
    plot: &SpeedPlot,
    report: &BenchReport,
) -> Result<()>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let skipped = match plot.skipped {
        0 => String::new(),
        1 => "; 1 record without a time or error not shown".to_string(),
        n => format!("; {n} records without a time or error not shown"),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("lower left is better{}{skipped}", timing_note(report)),
            text_style(CAPTION_FONT_PX),
        )
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABEL_AREA_PX)
        .y_label_area_size(Y_LABEL_AREA_PX)
        .build_cartesian_2d(x_spec, y_spec)?;
    chart
        .configure_mesh()
        .x_desc(format!(
            "{}, ms ({})",
            if is_ibl(report) {
                "median time to the image (reference path: from a restart to its spp)"
            } else {
                "median frame time"
            },
            plot.x_axis.describe()
        ))
        .y_desc(format!(
            "RMSE vs {} ({})",
            error_reference(report),
            plot.y_axis.describe()
        ))
        .x_label_formatter(&|v| format_tick(*v))
        .y_label_formatter(&|v| format_tick(*v))
        .label_style(text_style(TICK_FONT_PX))
        .axis_desc_style(text_style(AXIS_DESC_FONT_PX))
        .draw()?;

    if let Some(floor) = plot.zero_floor {
        draw_zero_floor(&mut chart, &plot.x_axis.range, floor)?;
    }

    // The fronts first, so the points draw over their step lines.
    let front_line = FRONT_COLOR
        .mix(FRONT_LINE_OPACITY)
        .stroke_width(LINE_WIDTH_PX);
    draw_fronts(&mut chart, &plot.fronts, front_line)?;
    if plot.fronts.len() > 1 {
        label_fronts(&chart, &plot.fronts)?;
    }

    for series in &plot.series {
        let color = series_color(series.color);
        let shape = Marker::of_culling(&series.culling);
        chart.draw_series(
            series
                .points
                .iter()
                .map(|&at| MarkerElement::new(at, shape, color.filled())),
        )?;
    }
    Ok(())
}

/// The dashed line errors of 0 are drawn at (`floor`, over the x range
/// `x`), and its note.
fn draw_zero_floor<X, Y>(
    chart: &mut ChartContext<'_, BitMapBackend<'_>, Cartesian2d<X, Y>>,
    x: &std::ops::Range<f64>,
    floor: f64,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart.draw_series(DashedLineSeries::new(
        [(x.start, floor), (x.end, floor)],
        6,
        4,
        BLACK.mix(0.4).stroke_width(1),
    ))?;
    // Right-aligned above the line, clear of the fast points on the left.
    chart.draw_series(std::iter::once(
        EmptyElement::at((x.end, floor))
            + Text::new(
                format!("error 0, drawn at {}", format_tick(floor)),
                (-(MARGIN_PX as i32), -4),
                text_style(NOTE_FONT_PX).pos(Pos::new(HPos::Right, VPos::Bottom)),
            ),
    ))?;
    Ok(())
}

/// Each Pareto front's step line (`front_line`) and rings.
fn draw_fronts<X, Y>(
    chart: &mut ChartContext<'_, BitMapBackend<'_>, Cartesian2d<X, Y>>,
    fronts: &[(u32, Vec<(f64, f64)>)],
    front_line: ShapeStyle,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (_, front) in fronts {
        let steps = front.windows(2).flat_map(|pair| {
            let ((x0, y0), (x1, _)) = (pair[0], pair[1]);
            [(x0, y0), (x1, y0)]
        });
        let path: Vec<(f64, f64)> = steps.chain(front.last().copied()).collect();
        chart.draw_series(LineSeries::new(path, front_line))?;
        chart.draw_series(
            front
                .iter()
                .map(|&at| Circle::new(at, FRONT_RING_PX, FRONT_COLOR.stroke_width(2))),
        )?;
    }
    Ok(())
}

/// Names the light count of each front beside its most accurate point:
/// below it, else above, right or left, whichever first clears the labels
/// already placed.
fn label_fronts<X, Y>(
    chart: &ChartContext<'_, BitMapBackend<'_>, Cartesian2d<X, Y>>,
    fronts: &[(u32, Vec<(f64, f64)>)],
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let plotting = chart.plotting_area();
    let (base_x, base_y) = plotting.get_base_pixel();
    let canvas = plotting.strip_coord_spec();
    let (canvas_w, canvas_h) = canvas.dim_in_pixel();
    let style = text_style(NOTE_FONT_PX).pos(Pos::new(HPos::Left, VPos::Top));
    let mut placed: Vec<[i32; 4]> = Vec::new();
    for (lights, front) in fronts {
        let Some(most_accurate) = front.last() else {
            continue;
        };
        let noun = if *lights == 1 { "light" } else { "lights" };
        let text = format!("{lights} {noun}");
        let (w, h) = canvas.estimate_text_size(&text, &style)?;
        let (w, h) = (w as i32, h as i32);
        let (x, y) = chart.backend_coord(most_accurate);
        let (x, y) = (x - base_x, y - base_y);
        let gap = FRONT_RING_PX + 3;
        let candidates = [
            (x - w / 2, y + gap),
            (x - w / 2, y - gap - h),
            (x + gap, y - h / 2),
            (x - gap - w, y - h / 2),
        ];
        let fits = |&(left, top): &(i32, i32)| {
            let inside =
                left >= 0 && top >= 0 && left + w <= canvas_w as i32 && top + h <= canvas_h as i32;
            let clear = placed
                .iter()
                .all(|&[l, t, r, b]| left >= r || left + w <= l || top >= b || top + h <= t);
            inside && clear
        };
        let (left, top) = candidates
            .iter()
            .copied()
            .find(fits)
            .unwrap_or(candidates[0]);
        placed.push([left, top, left + w, top + h]);
        canvas.draw(&Text::new(text, (left, top), style.clone()))?;
    }
    Ok(())
}

/// The speed chart's legend, in its own panel: one row per series, then
/// the Pareto front.
fn draw_speed_legend(area: &Area<'_>, plot: &SpeedPlot) -> Result<()> {
    let rows = plot.series.len() as i32 + 1;
    // Level with the top of the plot, below its caption.
    let top = MARGIN_PX as i32 + 2 * CAPTION_FONT_PX as i32;
    let (left, glyph_x, text_x) = (0, 2 * FRONT_RING_PX, 4 * FRONT_RING_PX);
    let right = LEGEND_PANEL_PX as i32 - MARGIN_PX as i32;
    let bottom = top + rows * LEGEND_ROW_PX + LEGEND_ROW_PX / 2;
    area.draw(&Rectangle::new(
        [(left, top), (right, bottom)],
        BLACK.stroke_width(1),
    ))?;
    let label_style = text_style(LEGEND_FONT_PX).pos(Pos::new(HPos::Left, VPos::Center));
    let row_y = |row: i32| top + LEGEND_ROW_PX * (row + 1);
    for (row, series) in plot.series.iter().enumerate() {
        let y = row_y(row as i32);
        area.draw(&MarkerElement::new(
            (glyph_x, y),
            Marker::of_culling(&series.culling),
            series_color(series.color).filled(),
        ))?;
        area.draw(&Text::new(
            format!("{}, {}", series.culling, series.precision),
            (text_x, y),
            label_style.clone(),
        ))?;
    }
    let y = row_y(rows - 1);
    area.draw(&PathElement::new(
        [
            (glyph_x - FRONT_RING_PX - 4, y),
            (glyph_x + FRONT_RING_PX + 4, y),
        ],
        FRONT_COLOR
            .mix(FRONT_LINE_OPACITY)
            .stroke_width(LINE_WIDTH_PX),
    ))?;
    area.draw(&Circle::new(
        (glyph_x, y),
        FRONT_RING_PX,
        FRONT_COLOR.stroke_width(2),
    ))?;
    let front_label = if plot.fronts.len() > 1 {
        "Pareto front, per light count"
    } else {
        "Pareto front"
    };
    area.draw(&Text::new(front_label, (text_x, y), label_style))?;
    Ok(())
}

fn series_color(index: usize) -> RGBColor {
    SERIES_COLORS[index % SERIES_COLORS.len()]
}

/// "adapter on backend, W×H": what every title names.
fn report_identity(report: &BenchReport) -> String {
    let [width, height] = report.size;
    format!("{} on {}, {width}×{height}", report.adapter, report.backend)
}

/// "; timing: X" when the report says how it timed, else nothing.
fn timing_note(report: &BenchReport) -> String {
    if report.timing.is_empty() {
        String::new()
    } else {
        format!("; timing: {}", report.timing)
    }
}

/// A tick label: plain decimals from 0.001 to 9999, exponent form outside.
fn format_tick(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 {
        "0".to_string()
    } else if !(1e-3..1e4).contains(&magnitude) {
        format!("{value:.0e}")
    } else {
        // Four significant digits, trailing zeros dropped.
        let decimals = (3 - magnitude.log10().floor() as i32).max(0) as usize;
        let text = format!("{value:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    }
}

fn text_style(px: f64) -> TextStyle<'static> {
    (FONT_FAMILY, px).into_font().color(&BLACK)
}

/// Registers the embedded font under [`FONT_FAMILY`], once per process.
fn register_chart_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| {
        register_font(
            FONT_FAMILY,
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        )
        .is_ok()
    });
    ensure!(
        registered,
        "the embedded chart font (Ubuntu Light) does not parse"
    );
    Ok(())
}

/// Draws a [`CHART_SIZE`] chart on a white background, `title` at the top
/// and `draw` below it, and writes it to `path` as a PNG, atomically.
fn render_png(path: &Path, title: &str, draw: impl FnOnce(&Area<'_>) -> Result<()>) -> Result<()> {
    register_chart_font()?;
    let (width, height) = CHART_SIZE;
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, CHART_SIZE).into_drawing_area();
        root.fill(&WHITE)
            .map_err(anyhow::Error::from)
            .and_then(|()| {
                let below_title = root
                    .margin(TITLE_TOP_PX, 0, 0, 0)
                    .titled(title, text_style(TITLE_FONT_PX))?;
                draw(&below_title)
            })
            .and_then(|()| root.present().map_err(anyhow::Error::from))
            .with_context(|| format!("{}: cannot draw the chart", path.display()))?;
    }
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(&pixels, width, height, image::ExtendedColorType::Rgb8)
        .with_context(|| format!("{}: cannot encode the chart", path.display()))?;
    write_atomic(path, &png)?;
    Ok(())
}

#[cfg(test)]
#[path = "tests/charts.rs"]
mod tests;
