//! The Performance panel (issue 5, item 3): runs `ubershade bench`'s
//! measurement ([`crate::bench::measure::measure_scene`]) on the
//! scene being edited, on the editor's own GPU device, off the UI thread,
//! and charts frame time against error with egui_plot: one point per
//! culling × precision, the forward f32 reference as the error-free
//! baseline, the Pareto front joined by a line.
//!
//! Error is drawn as log10(RMSE) (egui_plot has no log axis), floored at
//! [`ERROR_FLOOR`] so the reference's exact 0 stays on the chart.
//!
//! The IBL rows (issue 13): `bench --lighting ibl`'s measurement
//! ([`crate::bench::ibl::measure_ibl`]) at [`IBL_PANEL_SIZE`], charted and
//! tabled on their own, since their error is against a converged
//! reference path, not the forward f32 one.

use crate::editor::windows;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use eframe::egui;
use egui_plot::{Legend, Line, MarkerShape, Plot, Points};
use ubershade_renderer::Renderer;
use ubershade_renderer::scene::{Culling, Precision, Scene};

use crate::bench::measure::{Configurations, Timing, measure_scene};
use crate::bench::record::{BenchRecord, pareto_front};

/// RMSE drawn for an exact 0.
pub const ERROR_FLOOR: f64 = 1e-12;
/// Timed frames per configuration (after [`WARMUP_FRAMES`]).
pub const FRAMES: usize = 5;
pub const WARMUP_FRAMES: usize = 2;

/// Size of the IBL rows' frames: small, so the converged reference
/// ([`crate::bench::ibl::IBL_CONVERGED_SPP`]) takes about a minute on a
/// software adapter.
pub const IBL_PANEL_SIZE: (u32, u32) = (320, 180);

/// Which measurement a job runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum JobKind {
    Scene,
    Ibl,
}

/// A measurement running on its own thread.
struct Job {
    kind: JobKind,
    handle: JoinHandle<anyhow::Result<Vec<BenchRecord>>>,
    progress: Arc<Mutex<Vec<String>>>,
    cancel: Arc<AtomicBool>,
}

/// The panel's state: open or not, the running job, the last results.
#[derive(Default)]
pub struct PerformancePanel {
    pub open: bool,
    job: Option<Job>,
    records: Vec<BenchRecord>,
    /// The last IBL rows.
    ibl_records: Vec<BenchRecord>,
    /// Converged reference samples of the IBL rows (tests lower it).
    pub ibl_converged_spp: Option<u32>,
    error: Option<String>,
    /// What the results were measured on (scene name, lights, size).
    measured: String,
}

/// The configurations the panel measures: every culling and precision in
/// the view's encoding.
pub fn configurations(scene: &Scene) -> Configurations {
    Configurations {
        cullings: Culling::ALL.to_vec(),
        precisions: Precision::ALL.to_vec(),
        encodings: vec![scene.view.encoding],
        time_forward: true,
        frames: FRAMES,
        warmup: WARMUP_FRAMES,
    }
}

impl PerformancePanel {
    /// Whether a measurement is running.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// What the last results were measured on.
    pub fn measured(&self) -> &str {
        &self.measured
    }

    /// The last results (empty before the first measurement).
    pub fn records(&self) -> &[BenchRecord] {
        &self.records
    }

    /// The last IBL rows (empty before the first).
    pub fn ibl_records(&self) -> &[BenchRecord] {
        &self.ibl_records
    }

    /// Starts the IBL rows on `renderer`'s device.
    pub fn start_ibl(&mut self, renderer: &Renderer) {
        use crate::bench::ibl::{IBL_CONVERGED_SPP, IblSweep, measure_ibl};
        if self.running() {
            return;
        }
        let gpu = renderer.gpu().clone();
        let progress = Arc::new(Mutex::new(Vec::new()));
        let cancel = Arc::new(AtomicBool::new(false));
        let (thread_progress, thread_cancel) = (progress.clone(), cancel.clone());
        let sweep = IblSweep {
            width: IBL_PANEL_SIZE.0,
            height: IBL_PANEL_SIZE.1,
            frames: FRAMES,
            warmup: WARMUP_FRAMES,
            converged_spp: self.ibl_converged_spp.unwrap_or(IBL_CONVERGED_SPP),
        };
        self.error = None;
        let handle = std::thread::spawn(move || {
            let mut timing = Timing::default();
            let mut report = |line: &str| {
                if let Ok(mut lines) = thread_progress.lock() {
                    lines.push(line.to_string());
                }
            };
            measure_ibl(&gpu, &sweep, &mut timing, &mut report, &|| {
                thread_cancel.load(Ordering::Relaxed)
            })
        });
        self.job = Some(Job {
            kind: JobKind::Ibl,
            handle,
            progress,
            cancel,
        });
    }

    /// Starts measuring `scene` at `size` on `renderer`'s device.
    pub fn start(&mut self, renderer: &Renderer, scene: &Scene, size: (u32, u32)) {
        if self.running() {
            return;
        }
        // The viewport's device, sharing its fault watch.
        let gpu = renderer.gpu().clone();
        let scene = scene.clone();
        let progress = Arc::new(Mutex::new(Vec::new()));
        let cancel = Arc::new(AtomicBool::new(false));
        let (thread_progress, thread_cancel) = (progress.clone(), cancel.clone());
        self.measured = format!(
            "{}, {} lights, {}×{}",
            scene.name,
            scene.all_lights().len(),
            size.0,
            size.1
        );
        self.error = None;
        let handle = std::thread::spawn(move || {
            let mut records = Vec::new();
            let mut timing = Timing::default();
            let mut report = |line: &str| {
                if let Ok(mut lines) = thread_progress.lock() {
                    lines.push(line.to_string());
                }
            };
            measure_scene(
                &gpu,
                (&scene.name, &scene),
                size,
                &configurations(&scene),
                &mut timing,
                &mut records,
                &mut report,
                &|| thread_cancel.load(Ordering::Relaxed),
            )?;
            Ok(records)
        });
        self.job = Some(Job {
            kind: JobKind::Scene,
            handle,
            progress,
            cancel,
        });
    }

    /// Collects a finished job's results (or its error).
    pub fn poll(&mut self) {
        if !self.job.as_ref().is_some_and(|j| j.handle.is_finished()) {
            return;
        }
        let Some(job) = self.job.take() else {
            return;
        };
        match job.handle.join() {
            Ok(Ok(records)) if job.kind == JobKind::Ibl => self.ibl_records = records,
            Ok(Ok(records)) => self.records = records,
            Ok(Err(e)) => self.error = Some(format!("{e:#}")),
            Err(_) => self.error = Some("the measurement panicked".into()),
        }
    }

    /// Waits for a running job (tests).
    pub fn wait(&mut self) {
        while self.running() {
            std::thread::sleep(std::time::Duration::from_millis(20));
            self.poll();
        }
    }

    /// The panel's window.
    pub fn window(&mut self, ctx: &egui::Context, renderer: Option<&Renderer>, scene: &Scene) {
        self.poll();
        let mut open = self.open;
        windows::window(ctx, "Performance")
            .open(&mut open)
            .default_size([560.0, 420.0])
            .show(ctx, |ui| self.ui(ui, renderer, scene));
        self.open = open;
        if self.running() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, renderer: Option<&Renderer>, scene: &Scene) {
        ui.label(format!(
            "Times the scene as it is with every culling × precision ({} encoding), {FRAMES} frames each, against the forward f32 reference.",
            scene.view.encoding.cli_name()
        ));
        ui.horizontal(|ui| {
            let start = ui.add_enabled(
                !self.running() && renderer.is_some(),
                egui::Button::new("Measure this scene"),
            );
            if start.clicked()
                && let Some(renderer) = renderer
            {
                self.start(renderer, scene, renderer.size());
            }
            let ibl = ui
                .add_enabled(
                    !self.running() && renderer.is_some(),
                    egui::Button::new("Measure IBL paths"),
                )
                .on_hover_text(format!(
                    "material-test under the sky at {}×{}: reference at 1–256 spp, prefiltered and filtered at 8–64 samples against a converged reference, and one point light as the baseline, timed again beside every row (about a minute on a software GPU)",
                    IBL_PANEL_SIZE.0, IBL_PANEL_SIZE.1
                ));
            if ibl.clicked()
                && let Some(renderer) = renderer
            {
                self.start_ibl(renderer);
            }
            if let Some(job) = &self.job {
                ui.spinner();
                if ui.button("Cancel").clicked() {
                    job.cancel.store(true, Ordering::Relaxed);
                }
                let last = job
                    .progress
                    .lock()
                    .ok()
                    .and_then(|lines| lines.last().cloned())
                    .unwrap_or_default();
                ui.label(last);
            }
        });
        if let Some(error) = &self.error {
            ui.colored_label(egui::Color32::LIGHT_RED, error);
        }
        if !self.ibl_records.is_empty() {
            ibl_rows(ui, &self.ibl_records);
        }
        if self.records.is_empty() {
            return;
        }
        ui.label(format!("Measured on {}", self.measured));
        chart(ui, &self.records);
        records_table(ui, &self.records);
    }
}

/// The records as a table: culling, precision, times, RMSE, FLIP.
fn records_table(ui: &mut egui::Ui, records: &[BenchRecord]) {
    egui::Grid::new("performance_table")
        .striped(true)
        .show(ui, |ui| {
            for heading in [
                "culling",
                "precision",
                "median ms",
                "min",
                "max",
                "RMSE",
                "FLIP",
            ] {
                ui.strong(heading);
            }
            ui.end_row();
            for r in records {
                ui.label(&r.culling);
                ui.label(&r.precision);
                ui.label(format!("{:.1}", r.ms_median));
                ui.label(format!("{:.1}", r.ms_min));
                ui.label(format!("{:.1}", r.ms_max));
                ui.label(format!("{:.2e}", r.rmse));
                ui.label(format!("{:.4}", r.flip_mean));
                ui.end_row();
            }
        });
}

/// (ms, log10 RMSE) of a record, or `None` where either is not finite.
pub fn chart_point(record: &BenchRecord) -> Option<[f64; 2]> {
    let y = record.rmse.max(ERROR_FLOOR).log10();
    (record.ms_median.is_finite() && y.is_finite()).then_some([record.ms_median, y])
}

/// The chart points of `records`' Pareto front, in drawing order.
fn front_points(records: &[BenchRecord]) -> Vec<[f64; 2]> {
    pareto_front(records)
        .into_iter()
        .filter_map(|i| records.get(i).and_then(chart_point))
        .collect()
}

fn chart(ui: &mut egui::Ui, records: &[BenchRecord]) {
    let front = front_points(records);
    let mut groups: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
    for record in records {
        let Some(point) = chart_point(record) else {
            continue;
        };
        let name = format!("{} {}", record.culling, record.precision);
        match groups.iter_mut().find(|(n, _)| *n == name) {
            Some((_, points)) => points.push(point),
            None => groups.push((name, vec![point])),
        }
    }
    let axes = ("median frame time (ms)", "log10 RMSE vs forward f32");
    speed_accuracy_plot("performance_chart", 220.0, axes).show(ui, |plot| {
        let shapes = [
            MarkerShape::Circle,
            MarkerShape::Diamond,
            MarkerShape::Square,
            MarkerShape::Up,
            MarkerShape::Cross,
        ];
        for (i, (name, points)) in groups.into_iter().enumerate() {
            plot.points(
                Points::new(name, points)
                    .radius(5.0)
                    .shape(shapes[i % shapes.len()]),
            );
        }
        if front.len() > 1 {
            plot.line(Line::new("Pareto front", front));
        }
    });
}

/// A speed-against-accuracy plot `id` of `height` points with its axes'
/// labels (x, y) and a legend.
fn speed_accuracy_plot(id: &str, height: f32, (x, y): (&str, &str)) -> Plot<'static> {
    Plot::new(id)
        .height(height)
        .x_axis_label(x.to_owned())
        .y_axis_label(y.to_owned())
        .legend(Legend::default())
}

/// The IBL rows: their chart (log10 RMSE against the converged reference)
/// and table.
fn ibl_rows(ui: &mut egui::Ui, records: &[BenchRecord]) {
    use crate::bench::record::LIGHTING_POINT;
    ui.label(format!(
        "IBL rows: material-test under the sky, {}×{}, against a converged reference path",
        IBL_PANEL_SIZE.0, IBL_PANEL_SIZE.1
    ));
    let points = |lighting: &str| -> Vec<[f64; 2]> {
        records
            .iter()
            .filter(|r| r.lighting == lighting)
            .filter_map(chart_point)
            .collect()
    };
    let front = front_points(records);
    let axes = ("median time to the image (ms)", "log10 RMSE vs converged");
    speed_accuracy_plot("performance_ibl_chart", 180.0, axes).show(ui, |plot| {
        plot.points(
            Points::new("reference (1–256 spp)", points("reference"))
                .radius(5.0)
                .shape(MarkerShape::Cross),
        );
        plot.points(
            Points::new("prefiltered", points("prefiltered"))
                .radius(5.0)
                .shape(MarkerShape::Square),
        );
        plot.points(
            Points::new("filtered (8–64 samples)", points("filtered"))
                .radius(5.0)
                .shape(MarkerShape::Diamond),
        );
        if front.len() > 1 {
            plot.line(Line::new("Pareto front", front));
        }
    });
    egui::Grid::new("performance_ibl_table")
        .striped(true)
        .show(ui, |ui| {
            for heading in ["IBL row", "median ms", "RMSE", "FLIP", "× one point light"] {
                ui.strong(heading);
            }
            ui.end_row();
            let baseline = records
                .iter()
                .find(|r| r.lighting == LIGHTING_POINT)
                .map(|r| r.ms_median);
            for r in records {
                ui.label(if r.lighting == LIGHTING_POINT {
                    "one point light (baseline)".to_owned()
                } else {
                    r.config_label()
                });
                ui.label(format!("{:.1}", r.ms_median));
                ui.label(format!("{:.2e}", r.rmse));
                ui.label(format!("{:.4}", r.flip_mean));
                // The baseline timed beside the row where it was.
                let ratio = r.baseline_ratio(baseline);
                ui.label(ratio.map_or("—".into(), |ratio| format!("{ratio:.2}")));
                ui.end_row();
            }
        });
}
