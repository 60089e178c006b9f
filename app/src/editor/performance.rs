//! The Performance panel (issue 5, item 3): runs `ubershade bench`'s
//! measurement ([`crate::bench::measure::measure_scene`]) on the
//! scene being edited, on the editor's own GPU device, off the UI thread,
//! and charts frame time against error with egui_plot: one point per
//! culling × precision, the forward f32 reference as the error-free
//! baseline, the Pareto front joined by a line.
//!
//! Error is drawn as log10(RMSE) (egui_plot has no log axis), floored at
//! [`ERROR_FLOOR`] so the reference's exact 0 stays on the chart.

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

/// A measurement running on its own thread.
struct Job {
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

    /// Starts measuring `scene` at `size` on `renderer`'s device.
    pub fn start(&mut self, renderer: &Renderer, scene: &Scene, size: (u32, u32)) {
        if self.running() {
            return;
        }
        // The viewport's device, sharing its fault watch.
        let gpu = renderer.render_device();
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
        egui::Window::new("Performance")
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
        if self.records.is_empty() {
            return;
        }
        ui.label(format!("Measured on {}", self.measured));
        chart(ui, &self.records);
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
                for r in &self.records {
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
}

/// (ms, log10 RMSE) of a record, or `None` where either is not finite.
pub fn chart_point(record: &BenchRecord) -> Option<[f64; 2]> {
    let y = record.rmse.max(ERROR_FLOOR).log10();
    (record.ms_median.is_finite() && y.is_finite()).then_some([record.ms_median, y])
}

fn chart(ui: &mut egui::Ui, records: &[BenchRecord]) {
    let front: Vec<[f64; 2]> = pareto_front(records)
        .into_iter()
        .filter_map(|i| records.get(i).and_then(chart_point))
        .collect();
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
    Plot::new("performance_chart")
        .height(220.0)
        .x_axis_label("median frame time (ms)")
        .y_axis_label("log10 RMSE vs forward f32")
        .legend(Legend::default())
        .show(ui, |plot| {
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
