//! The editor's legends of the stability and quantization-error views
//! (issue 4, item 6). The colours and thresholds are the renderer's
//! constants ([`STABILITY_CATEGORIES`], [`QUANTIZATION_ERROR_MAX_DEG`]), the
//! same ones injected into `shaders/view.wgsl`, so the legend cannot drift
//! from the image. The view writes these colours to the output as is, and
//! egui shows the output's bytes as sRGB, so a swatch uses the same bytes.

use eframe::egui;
use ubershade_renderer::shaders::{QUANTIZATION_ERROR_MAX_DEG, STABILITY_CATEGORIES};

/// Steps of the quantization-error ramp's swatch row.
const RAMP_STEPS: usize = 12;

/// The bytes the view writes for a colour.
fn colour32(rgb: [f32; 3]) -> egui::Color32 {
    let [r, g, b] = rgb.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
    egui::Color32::from_rgb(r, g, b)
}

fn swatch(ui: &mut egui::Ui, rgb: [f32; 3]) {
    let side = ui.spacing().interact_size.y * 0.8;
    let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
    ui.painter().rect_filled(rect, 2.0, colour32(rgb));
}

/// The stability view's legend: one swatch and label per category, in the
/// view's priority order (a pixel shows the first that applies).
pub fn stability_legend(ui: &mut egui::Ui) {
    ui.label("Stability view (first match wins):");
    for category in STABILITY_CATEGORIES {
        ui.horizontal(|ui| {
            swatch(ui, category.colour);
            ui.label(category.label);
        });
    }
    ui.label("grey: no guard engaged (brighter = larger n·v); black: background");
}

/// view.wgsl's heat ramp (black → red → yellow → white) between two labels.
fn heat_ramp(ui: &mut egui::Ui, low: &str, high: &str) {
    ui.horizontal(|ui| {
        ui.label(low);
        ui.spacing_mut().item_spacing.x = 0.0;
        for step in 0..RAMP_STEPS {
            let t = (step as f32 + 0.5) / RAMP_STEPS as f32;
            let x = 3.0 * t;
            swatch(ui, [x, x - 1.0, x - 2.0]);
        }
        ui.spacing_mut().item_spacing.x = 4.0;
        ui.label(high);
    });
}

/// The quantization-error view's legend: the ramp from 0° (black) to
/// [`QUANTIZATION_ERROR_MAX_DEG`] and above (white).
pub fn quantization_error_legend(ui: &mut egui::Ui) {
    ui.label("Angle of the decoded g-buffer normal to the forward f32 normal:");
    heat_ramp(ui, "0°", &format!(" ≥ {QUANTIZATION_ERROR_MAX_DEG}°"));
    ui.label("checker: not covered by both passes");
}

/// The IBL-error view's legend: the ramp of |prefiltered − reference| over
/// the reference (luminance), and how far the reference has converged.
pub fn ibl_error_legend(ui: &mut egui::Ui, samples: u32, has_environment: bool) {
    use ubershade_renderer::shaders::IBL_ERROR_MAX_RELATIVE;
    if !has_environment {
        ui.label("No environment: add one (View → Environment…) to compare its two paths.");
        return;
    }
    ui.label("|prefiltered − reference| / reference, luminance of environment light:");
    heat_ramp(
        ui,
        "0 %",
        &format!(" ≥ {:.0} %", 100.0 * IBL_ERROR_MAX_RELATIVE),
    );
    ui.label(format!(
        "reference: {samples} spp so far; until it converges (≈1000 spp) its noise shows as error"
    ));
}
