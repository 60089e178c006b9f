//! The BRDF lobe plot of the inspector (issue 3, item 8): f(l, v) · cos θo of
//! the selected material in the plane of incidence, drawn as a polar lobe
//! the way BRDF Explorer draws it, with a θi slider. Anisotropic Ward gets a
//! second curve in the plane rotated 90° about the normal.
//!
//! The values come from the CPU f64 reference
//! ([`ubershade_renderer::reference::brdf_eval`]) on
//! [`BrdfParams::from_material`], in the shading frame n = +z, t = +x,
//! b = +y, and are recomputed every frame, so the plot follows the sliders.
//! [`lobe_curve`] and [`lobe_samples`] are the pure part the tests check.

use eframe::egui;
use egui_plot::{Corner, Legend, Line, LineStyle, Plot};
use glam::DVec3;
use ubershade_renderer::brdf_params::BrdfParams;
use ubershade_renderer::reference::brdf_eval;
use ubershade_renderer::scene::{Material, MaterialModel};

/// Rec. 709 luminance weights of linear RGB.
pub const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// Samples of θo over [−90°, 90°] (0.25° apart: a Blinn-Phong lobe of
/// exponent 1e4 is about 1.6° wide, so it still shows several samples).
pub const LOBE_SAMPLES: usize = 721;

/// The largest θi the slider offers, degrees (at 90° no light arrives).
pub const MAX_THETA_I_DEGREES: f32 = 89.0;

/// Height of the plot in points.
const PLOT_HEIGHT: f32 = 240.0;

/// The plot's settings, kept by the caller between frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobePlotState {
    /// Polar angle of the light from the normal, degrees in [0, 89].
    pub theta_i_degrees: f32,
    /// Azimuth of the first plane of incidence from the tangent, degrees
    /// (0: the t–n plane). Only anisotropic models depend on it.
    pub plane_phi_degrees: f32,
    /// Anisotropic models: also plot the plane at `plane_phi_degrees + 90°`
    /// (the b–n plane by default).
    pub show_second_plane: bool,
}

impl Default for LobePlotState {
    fn default() -> Self {
        LobePlotState {
            theta_i_degrees: 30.0,
            plane_phi_degrees: 0.0,
            show_second_plane: true,
        }
    }
}

/// The unit direction at signed polar angle `theta` in the plane of
/// incidence of azimuth `plane_phi` (radians): positive `theta` leans
/// towards (cos φ, sin φ, 0), negative away from it.
pub fn plane_direction(plane_phi: f64, theta: f64) -> DVec3 {
    let along = DVec3::new(plane_phi.cos(), plane_phi.sin(), 0.0);
    along * theta.sin() + DVec3::Z * theta.cos()
}

/// Luminance of a linear RGB value.
pub fn luminance(rgb: DVec3) -> f64 {
    rgb.dot(DVec3::from_array(LUMINANCE))
}

/// `(θo, luminance of f(l, v) · cos θo)` for `samples` values of θo evenly
/// spread over [−π/2, π/2] (at least 2), with l at −θi and v at θo in the
/// plane of incidence of azimuth `plane_phi` (all angles in radians). The
/// mirror direction of l is θo = +θi.
pub fn lobe_samples(
    params: &BrdfParams,
    theta_i: f64,
    plane_phi: f64,
    samples: usize,
) -> Vec<(f64, f64)> {
    let samples = samples.max(2);
    let (n, t, b) = (DVec3::Z, DVec3::X, DVec3::Y);
    let l = plane_direction(plane_phi, -theta_i);
    let half_pi = std::f64::consts::FRAC_PI_2;
    (0..samples)
        .map(|i| {
            let theta_o = -half_pi + std::f64::consts::PI * i as f64 / (samples - 1) as f64;
            let v = plane_direction(plane_phi, theta_o);
            let f = brdf_eval(params, n, t, b, l, v);
            (theta_o, luminance(f) * theta_o.cos().max(0.0))
        })
        .collect()
}

/// The polar lobe of [`lobe_samples`]: `[value · sin θo, value · cos θo]`,
/// so the distance from the origin is f · cos θo in the direction of v.
pub fn lobe_curve(
    params: &BrdfParams,
    theta_i: f64,
    plane_phi: f64,
    samples: usize,
) -> Vec<[f64; 2]> {
    lobe_samples(params, theta_i, plane_phi, samples)
        .into_iter()
        .map(|(theta, value)| [value * theta.sin(), value * theta.cos()])
        .collect()
}

/// The sample of largest value: `(θo, value)`, or `None` when there is none.
pub fn lobe_peak(samples: &[(f64, f64)]) -> Option<(f64, f64)> {
    samples
        .iter()
        .copied()
        .filter(|(_, value)| value.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Whether `model` depends on the azimuth of the plane of incidence.
fn is_anisotropic(model: MaterialModel) -> bool {
    model.needs_tangent()
}

/// Draws the θi slider and the lobe plot of `material`'s current values.
pub fn lobe_plot(ui: &mut egui::Ui, material: &Material, state: &mut LobePlotState) {
    if material.model == MaterialModel::Unshaded {
        ui.label("Unshaded emits its colour: it has no BRDF to plot.");
        return;
    }
    let anisotropic = is_anisotropic(material.model);
    ui.add(
        egui::Slider::new(&mut state.theta_i_degrees, 0.0..=MAX_THETA_I_DEGREES)
            .text("θi (light)")
            .suffix("°"),
    );
    if anisotropic {
        ui.add(
            egui::Slider::new(&mut state.plane_phi_degrees, 0.0..=180.0)
                .text("plane azimuth φ from t")
                .suffix("°"),
        );
        ui.checkbox(
            &mut state.show_second_plane,
            "also plot the plane at φ + 90°",
        );
    }
    let has_textures = material.has_textures();
    if has_textures {
        ui.weak("Uniform values only: textures vary per pixel (Ctrl+click probes one).");
    }

    let params = BrdfParams::from_material(material);
    let theta_i = f64::from(state.theta_i_degrees).to_radians();
    let phi = f64::from(state.plane_phi_degrees).to_radians();
    let mut planes = vec![(phi, plane_name(state.plane_phi_degrees, anisotropic))];
    if anisotropic && state.show_second_plane {
        let second = state.plane_phi_degrees + 90.0;
        planes.push((phi + std::f64::consts::FRAC_PI_2, plane_name(second, true)));
    }
    let curves: Vec<(String, Vec<(f64, f64)>)> = planes
        .into_iter()
        .map(|(phi, name)| (name, lobe_samples(&params, theta_i, phi, LOBE_SAMPLES)))
        .collect();
    let peak = curves
        .iter()
        .filter_map(|(_, samples)| lobe_peak(samples))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    match peak {
        Some((theta, value)) => ui.label(format!(
            "peak f·cos θo = {value:.4} at θo = {:.1}°",
            theta.to_degrees()
        )),
        None => ui.label("no lobe"),
    };
    ui.weak("dashed: light l · dotted: its mirror · grey: the surface");
    // Guide lines reach as far as the lobe does, so they stay in view.
    let reach = peak.map_or(1.0, |(_, v)| v).max(1e-6);
    draw_lobes(ui, &curves, theta_i, reach);
}

/// The lobe `curves` (name, (θo, f·cos θo) samples) in polar form, with
/// guides out to `reach`: the surface, the light at `theta_i` and its
/// mirror.
fn draw_lobes(ui: &mut egui::Ui, curves: &[(String, Vec<(f64, f64)>)], theta_i: f64, reach: f64) {
    let colours = [
        egui::Color32::from_rgb(230, 140, 40),
        egui::Color32::from_rgb(70, 150, 230),
    ];
    Plot::new("brdf_lobe_plot")
        .height(PLOT_HEIGHT)
        .data_aspect(1.0)
        .allow_scroll(false)
        .allow_zoom(false)
        .show_axes(false)
        .legend(Legend::default().position(Corner::LeftTop))
        .show(ui, |plot| {
            // Unnamed: the guides stay out of the legend (the caption names them).
            let guide = |points: Vec<[f64; 2]>| {
                Line::new("", points)
                    .color(egui::Color32::GRAY)
                    .style(LineStyle::dashed_dense())
                    .width(1.0)
            };
            plot.line(guide(vec![[-reach, 0.0], [reach, 0.0]]));
            let (s, c) = theta_i.sin_cos();
            plot.line(guide(vec![[0.0, 0.0], [-s * reach, c * reach]]));
            plot.line(
                guide(vec![[0.0, 0.0], [s * reach, c * reach]]).style(LineStyle::dotted_dense()),
            );
            for ((name, samples), colour) in curves.iter().zip(colours) {
                let points: Vec<[f64; 2]> = samples
                    .iter()
                    .map(|&(theta, value)| [value * theta.sin(), value * theta.cos()])
                    .collect();
                plot.line(Line::new(name.clone(), points).color(colour).width(2.0));
            }
        });
}

/// The legend name of the plane at azimuth `phi_degrees` (empty, so no
/// legend, for an isotropic model).
fn plane_name(phi_degrees: f32, anisotropic: bool) -> String {
    if !anisotropic {
        // One curve needs no legend; an empty name keeps it out of one.
        return String::new();
    }
    let phi = phi_degrees.rem_euclid(360.0);
    let which = if phi.abs() < 1e-3 || (phi - 180.0).abs() < 1e-3 {
        " (t–n plane)"
    } else if (phi - 90.0).abs() < 1e-3 || (phi - 270.0).abs() < 1e-3 {
        " (b–n plane)"
    } else {
        ""
    };
    format!("φ = {phi:.0}°{which}")
}

#[cfg(test)]
#[path = "tests/lobe_plot.rs"]
mod tests;
