//! The Timings window (View → Timings…) and the status bar's frame-time
//! label: the whole frame's GPU time, each pass's GPU time from
//! [`FrameTiming::pass_timings`] (a bar per pass, to scale), the last
//! environment prefilter, and the CPU time of the render call. Where the
//! adapter has no GPU timestamps (llvmpipe's GL) it says so and shows the
//! CPU time only.

use crate::editor::windows;
use eframe::egui;
use ubershade_renderer::Renderer;
use ubershade_renderer::pass_timing::PassTiming;

/// How often the open window asks for a new frame, seconds: the timings
/// are read back a few frames late, so an idle editor would show stale ones.
const REFRESH_SECONDS: f32 = 0.25;

/// What the window says where there are no timestamps.
pub const NO_TIMESTAMPS: &str = "no GPU timestamps on this adapter";

/// The Timings window's state.
#[derive(Default)]
pub struct TimingsWindow {
    pub open: bool,
}

impl TimingsWindow {
    /// Shows the window (when open) for `renderer`, whose last render call
    /// took `cpu_ms` of CPU time.
    pub fn window(&mut self, ctx: &egui::Context, renderer: Option<&Renderer>, cpu_ms: f32) {
        if !self.open {
            return;
        }
        ctx.request_repaint_after_secs(REFRESH_SECONDS);
        windows::window(ctx, "Timings")
            .open(&mut self.open)
            .resizable(false)
            .show(ctx, |ui| timings_ui(ui, renderer, cpu_ms));
    }
}

fn timings_ui(ui: &mut egui::Ui, renderer: Option<&Renderer>, cpu_ms: f32) {
    let Some(renderer) = renderer else {
        ui.label("no renderer");
        return;
    };
    let Some(passes) = renderer.timing().pass_timings() else {
        ui.label(NO_TIMESTAMPS);
        ui.label(format!(
            "CPU (render call, submit included): {cpu_ms:.2} ms"
        ));
        return;
    };
    if let Some(gpu) = renderer.timing().gpu_frame_ms() {
        ui.label(format!("GPU frame: {gpu:.2} ms"));
    }
    ui.label(format!("CPU (render call): {cpu_ms:.2} ms"));
    ui.separator();
    if passes.is_empty() {
        ui.label("waiting for the first read-back…");
    }
    let largest = passes.iter().map(|t| t.ms).fold(0.0_f32, f32::max);
    egui::Grid::new("pass timings")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            for timing in passes {
                ui.label(timing.pass.display_name());
                ui.label(format!("{:.3} ms", timing.ms));
                bar(ui, timing.ms, largest);
                ui.end_row();
            }
            if !passes.is_empty() {
                let sum: f32 = passes.iter().map(|t| t.ms).sum();
                ui.strong("Sum of passes");
                ui.strong(format!("{sum:.3} ms"));
                ui.end_row();
            }
        });
    if let Some(prefilter) = renderer.timing().last_prefilter_timing() {
        ui.separator();
        ui.label(format!(
            "{} (last build): {:.3} ms",
            prefilter.pass.display_name(),
            prefilter.ms
        ));
    }
    ui.weak("GPU timestamps, read back a few frames late");
}

/// A bar `ms / largest` of a fixed width.
fn bar(ui: &mut egui::Ui, ms: f32, largest: f32) {
    const WIDTH: f32 = 160.0;
    let (rect, _) = ui.allocate_exact_size(egui::vec2(WIDTH, 10.0), egui::Sense::hover());
    let fraction = if largest > 0.0 { ms / largest } else { 0.0 };
    let filled = egui::Rect::from_min_size(
        rect.min,
        egui::vec2(WIDTH * fraction.clamp(0.0, 1.0), rect.height()),
    );
    ui.painter()
        .rect_filled(filled, 2.0, ui.visuals().selection.bg_fill);
}

/// The status bar's frame time: the GPU frame and its costliest pass where
/// timestamps exist (every pass on hover; a click opens the window), else
/// the CPU time. Returns whether it was clicked.
pub fn status_label(ui: &mut egui::Ui, renderer: Option<&Renderer>, cpu_ms: f32) -> bool {
    let gpu = renderer.and_then(|r| r.timing().gpu_frame_ms());
    let passes = renderer.and_then(|r| r.timing().pass_timings());
    let text = match (gpu, passes) {
        (Some(gpu), passes) => {
            let costliest = passes
                .and_then(|p| p.iter().max_by(|a, b| a.ms.total_cmp(&b.ms)))
                .map(|t| format!(" ({} {:.1})", t.pass.key(), t.ms))
                .unwrap_or_default();
            format!("{gpu:.1} ms GPU{costliest} · {cpu_ms:.1} ms CPU")
        }
        (None, _) => format!("{cpu_ms:.1} ms CPU (no GPU timestamps)"),
    };
    let response = ui.add(egui::Label::new(text).sense(egui::Sense::click()));
    let response = match passes {
        Some(passes) if !passes.is_empty() => response.on_hover_text(hover_text(passes)),
        _ => response,
    };
    response.clicked()
}

/// One line per pass.
fn hover_text(passes: &[PassTiming]) -> String {
    passes
        .iter()
        .map(|t| format!("{}: {:.3} ms", t.pass.display_name(), t.ms))
        .collect::<Vec<_>>()
        .join("\n")
}
