//! The directional-albedo plot of the inspector (issue 4, item 5): the
//! luminance of `A(θi) = ∫ f(l, v) cos θv dω_v` of the selected material for
//! θi from 0° to [`MAX_THETA_I_DEGREES`], with a horizontal line at 1, the
//! energy-conserving limit, and a caption when the curve goes above it.
//!
//! The values come from the CPU f64 reference
//! ([`ubershade_renderer::reference::energy::directional_albedo`]) on
//! [`BrdfParams::from_material`] (uniform values; textures are not sampled).
//! The curve costs [`THETA_SAMPLES`] albedos of `2·QUADRATURE²` BRDF
//! evaluations each, so it is cached in [`AlbedoPlotState`] and recomputed
//! only when the material's [`BrdfParams`] change (e.g. while a slider is
//! dragged). Measured in a debug build on the 2-core dev machine: see
//! [`QUADRATURE`].
//!
//! A model with the multiple-scattering compensation (GGX,
//! `brdf_multiscatter.rs`) is plotted twice, single scattering and
//! compensated, whichever the material uses drawn bold. The compensation is
//! a factor of the view alone, so its curve is the albedo seen from θ (the
//! white furnace's value, `factor(cos θ) · A(θ)` by reciprocity of the
//! single-scattering lobe): both curves come from one quadrature.

use eframe::egui;
use egui_plot::{HLine, Line, LineStyle, Plot};
use glam::DVec3;
use ubershade_renderer::brdf_multiscatter::compensation;
use ubershade_renderer::brdf_params::BrdfParams;
use ubershade_renderer::reference::brdf::brdf_clamp_params;
use ubershade_renderer::reference::energy::directional_albedo;
use ubershade_renderer::scene::{Material, MaterialModel, WardVariant};

use crate::editor::inspector::lobe_plot::luminance;

/// The largest θi of the curve, degrees (issue 4: "0° to 89.5°"; at 90° no
/// light arrives).
pub const MAX_THETA_I_DEGREES: f64 = 89.5;

/// θi samples of the plotted curve, evenly spaced over [0°, 89.5°].
pub const THETA_SAMPLES: usize = 32;

/// Polar nodes of each albedo quadrature (`2·QUADRATURE²` BRDF evaluations).
///
/// Chosen for responsiveness: the whole curve (32 θi × 2·40² = 102 400 BRDF
/// evaluations) measured 8–11 ms per model in the workspace's dev profile
/// (`opt-level = 1`, what `cargo run` builds) on the 2-core dev machine
/// (test `curve_cost_fits_a_slider_drag`, `--nocapture`), under the ~20 ms
/// budget of a slider drag; at `opt-level = 0` it is 44–52 ms. 24 nodes cost
/// 5–6.5 ms (16–22 ms at `opt-level = 0`) but were off by up to 3.5 % on
/// the sharpest lobes (bounded Ward α = 0.005 plotted at 1.035), enough to
/// report a false violation. At 40 nodes every albedo is within
/// [`ACCURACY`] of the 256-node reference, the sharpest lobes included.
pub const QUADRATURE: usize = 40;

/// How far above 1 the plotted albedo must go before the caption reports a
/// violation: the quadrature's error bound, so that a model proven ≤ 1
/// (bounded Ward, kd = 0, ks = 1: worst plotted 1.00014, test
/// `bounded_ward_curve_stays_at_most_one`) is never reported.
pub const EXCEED_TOLERANCE: f64 = ACCURACY;

/// Bound on the relative error (against max(A, 1)) of one albedo at
/// [`QUADRATURE`] nodes versus the 256-node reference: the worst measured
/// over the sharpest lobes the clamps allow and θi ∈ [0°, 89.5°] is 2.1e-3
/// (bounded Ward at 89.5°, test
/// `coarse_quadrature_error_on_the_sharpest_lobes`), times ~2.5.
pub const ACCURACY: f64 = 5e-3;

/// The compensated curve's extra tolerance: its E table's bilinear error,
/// measured ≤ 0.2 % for n·v ≥ 0.1 (`brdf_multiscatter.rs`) and 0.5 % at
/// the plot's θ = 86.6° (n·v 0.06: F0 = 1, α = 1 plotted at 1.005), so a
/// compensated lobe that conserves energy is not reported as exceeding it.
pub const COMPENSATION_TOLERANCE: f64 = 0.01;

/// Height of the plot in points.
const PLOT_HEIGHT: f32 = 200.0;

/// Legend name of the line at albedo 1.
pub const LIMIT_LABEL: &str = "energy conserving limit";
/// Legend names of a compensated model's two curves.
pub const SINGLE_SCATTERING_LABEL: &str = "single scattering";
pub const COMPENSATED_LABEL: &str = "with multiple-scattering compensation";

/// The cached curve and the parameters it was computed for; kept by the
/// caller between frames (one per inspector).
#[derive(Clone, Debug, Default)]
pub struct AlbedoPlotState {
    /// The parameters of `curve`; `None` before the first computation.
    params: Option<BrdfParams>,
    /// `(θi degrees, luminance of A(θi))` for `params`.
    curve: Vec<[f64; 2]>,
    /// For a model with the compensation: the curve with it toggled.
    counterpart: Option<Vec<[f64; 2]>>,
    /// How many times the curve was computed (for tests and diagnostics).
    recomputations: u64,
}

impl AlbedoPlotState {
    /// The curve of `params`, recomputed only when `params` differs from the
    /// parameters of the cached curve.
    pub fn curve_for(&mut self, params: &BrdfParams) -> &[[f64; 2]] {
        self.refresh(params);
        &self.curve
    }

    /// For a model with the multiple-scattering compensation, the curve of
    /// `params` with the compensation toggled (from the same quadrature).
    pub fn counterpart_for(&mut self, params: &BrdfParams) -> Option<&[[f64; 2]]> {
        self.refresh(params);
        self.counterpart.as_deref()
    }

    fn refresh(&mut self, params: &BrdfParams) {
        if self.params.as_ref() != Some(params) {
            let single = single_scattering_rgb(params, THETA_SAMPLES, QUADRATURE);
            self.curve = luminance_curve(&single, params, params.multiscatter);
            self.counterpart = params
                .model
                .spec()
                .multiscatter
                .then(|| luminance_curve(&single, params, !params.multiscatter));
            self.params = Some(*params);
            self.recomputations += 1;
        }
    }

    /// How many times the curve has been computed since `default()`.
    pub fn recomputations(&self) -> u64 {
        self.recomputations
    }
}

/// `(θi in degrees, luminance of the directional albedo at θi)` for
/// `samples_theta` values of θi evenly spaced over
/// [0°, [`MAX_THETA_I_DEGREES`]] (at least 2), each a
/// [`directional_albedo`] of `quadrature` polar nodes.
/// With `params.multiscatter` set (and a model it applies to), the
/// compensated albedo seen from θ.
pub fn albedo_curve(params: &BrdfParams, samples_theta: usize, quadrature: usize) -> Vec<[f64; 2]> {
    let single = single_scattering_rgb(params, samples_theta, quadrature);
    luminance_curve(&single, params, params.multiscatter)
}

/// `(θ degrees, RGB albedo)` of `params` without the compensation.
fn single_scattering_rgb(
    params: &BrdfParams,
    samples_theta: usize,
    quadrature: usize,
) -> Vec<(f64, DVec3)> {
    let single = BrdfParams {
        multiscatter: false,
        ..*params
    };
    let samples_theta = samples_theta.max(2);
    (0..samples_theta)
        .map(|i| {
            let degrees = MAX_THETA_I_DEGREES * i as f64 / (samples_theta - 1) as f64;
            let rgb = directional_albedo(&single, degrees.to_radians(), quadrature);
            (degrees, DVec3::from_array(rgb))
        })
        .collect()
}

/// The luminance curve of `single`, compensated when `compensated` and the
/// model has the compensation.
fn luminance_curve(
    single: &[(f64, DVec3)],
    params: &BrdfParams,
    compensated: bool,
) -> Vec<[f64; 2]> {
    let compensated = compensated && params.model.spec().multiscatter;
    let clamped = brdf_clamp_params(params);
    let kd = DVec3::from_array(clamped.diffuse);
    let ks = DVec3::from_array(clamped.specular);
    single
        .iter()
        .map(|&(degrees, rgb)| {
            let mut albedo = rgb;
            if compensated {
                // The diffuse term's albedo is kd; the lobe's is the rest.
                let nv = degrees.to_radians().cos();
                let factor = compensation(ks, nv, clamped.alpha_x, clamped.alpha_y);
                albedo = kd + (rgb - kd) * factor;
            }
            [degrees, luminance(albedo)]
        })
        .collect()
}

/// The point of largest albedo `[θi degrees, A]`, or `None` for an empty or
/// non-finite curve.
pub fn curve_peak(curve: &[[f64; 2]]) -> Option<[f64; 2]> {
    curve
        .iter()
        .copied()
        .filter(|p| p[1].is_finite())
        .max_by(|a, b| a[1].total_cmp(&b[1]))
}

/// Why `params` is known to exceed 1 (DESIGN.md §3.4 and
/// `docs/accuracy-brdf.md`): the model's own cause, plus kd + ks above 1.
fn violation_reason(params: &BrdfParams) -> String {
    let reflectance = (0..3)
        .map(|c| params.diffuse[c] + params.specular[c])
        .fold(0.0f64, f64::max);
    let model = model_violation(params);
    match (model, reflectance > 1.0) {
        (Some(model), true) => format!("{model}; kd + ks is above 1"),
        (Some(model), false) => model.to_owned(),
        (None, true) => "kd + ks is above 1".to_owned(),
        (None, false) => "not a known violation of this model".to_owned(),
    }
}

/// The known cause of `params`'s model exceeding 1, if it has one: its
/// albedo rule in the material-model table.
fn model_violation(params: &BrdfParams) -> Option<&'static str> {
    let bounded = params.variant == WardVariant::Bounded;
    params.model.spec().albedo_rule.explanation(bounded)
}

/// The caption of a curve: its peak and, above `1 + EXCEED_TOLERANCE`, the
/// violation and its known cause.
pub fn caption(params: &BrdfParams, curve: &[[f64; 2]]) -> String {
    let tolerance = if params.uses_multiscatter() {
        EXCEED_TOLERANCE + COMPENSATION_TOLERANCE
    } else {
        EXCEED_TOLERANCE
    };
    match curve_peak(curve) {
        None => "no albedo".to_owned(),
        Some([deg, a]) if a > 1.0 + tolerance => format!(
            "exceeds the energy conserving limit: A = {a:.3} at θi = {deg:.1}° ({})",
            violation_reason(params)
        ),
        Some([deg, a]) => format!("max A = {a:.3} at θi = {deg:.1}° (≤ 1: conserves energy)"),
    }
}

/// Draws the albedo-versus-θi plot of `material`'s uniform values, from the
/// curve cached in `state`.
pub fn albedo_plot(ui: &mut egui::Ui, material: &Material, state: &mut AlbedoPlotState) {
    if material.model == MaterialModel::Unshaded {
        ui.label("Unshaded emits its colour: it has no albedo to plot.");
        return;
    }
    let params = BrdfParams::from_material(material);
    let curve = state.curve_for(&params).to_vec();
    let counterpart = state.counterpart_for(&params).map(<[_]>::to_vec);
    ui.label(format!("directional albedo: {}", caption(&params, &curve)));
    ui.weak(format!(
        "luminance of ∫ f cos θo dω, {THETA_SAMPLES} θi × {QUADRATURE}-node quadrature (±{:.1}%)",
        ACCURACY * 100.0
    ));
    let top = curve_peak(&curve).map_or(1.0, |p| p[1]).max(1.0) * 1.1;
    Plot::new("brdf_albedo_plot")
        .height(PLOT_HEIGHT)
        .allow_scroll(false)
        .allow_zoom(false)
        .allow_drag(false)
        .include_x(0.0)
        .include_x(90.0)
        .include_y(0.0)
        .include_y(top)
        .x_axis_label("θi (°)")
        .y_axis_label("albedo")
        .legend(egui_plot::Legend::default().position(egui_plot::Corner::LeftBottom))
        .show(ui, |plot| {
            plot.hline(
                HLine::new(LIMIT_LABEL, 1.0)
                    .color(egui::Color32::GRAY)
                    .style(LineStyle::dashed_dense())
                    .width(1.0),
            );
            let (name, other_name) = if params.multiscatter {
                (COMPENSATED_LABEL, SINGLE_SCATTERING_LABEL)
            } else {
                (SINGLE_SCATTERING_LABEL, COMPENSATED_LABEL)
            };
            if let Some(other) = counterpart {
                plot.line(
                    Line::new(other_name, other)
                        .color(egui::Color32::from_rgb(90, 150, 220))
                        .style(LineStyle::dashed_loose())
                        .width(1.5),
                );
            }
            let name = if params.model.spec().multiscatter {
                name
            } else {
                "A(θi)"
            };
            plot.line(
                Line::new(name, curve)
                    .color(egui::Color32::from_rgb(230, 140, 40))
                    .width(2.0),
            );
        });
}

#[cfg(test)]
#[path = "tests/albedo_plot.rs"]
mod tests;
