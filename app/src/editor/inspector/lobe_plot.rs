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
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn params(model: MaterialModel) -> BrdfParams {
        BrdfParams::from_material(&Material::new("test", model))
    }

    #[test]
    fn lambertian_lobe_is_kd_over_pi_cos_theta_a_circle() {
        let p = params(MaterialModel::Lambertian);
        let kd = luminance(DVec3::from_array(p.diffuse));
        let theta_i = 40f64.to_radians();
        let samples = lobe_samples(&p, theta_i, 0.0, 181);
        assert_eq!(samples.len(), 181);
        assert!((samples[0].0 + FRAC_PI_2).abs() < 1e-12);
        assert!((samples[180].0 - FRAC_PI_2).abs() < 1e-12);
        for &(theta, value) in &samples {
            let want = kd / PI * theta.cos();
            assert!(
                (value - want).abs() < 1e-12,
                "θo {theta}: {value} vs {want}"
            );
        }
        // In polar form: a circle of diameter kd/π through the origin,
        // centred on the normal.
        let radius = kd / PI / 2.0;
        for [x, y] in lobe_curve(&p, theta_i, 0.0, 181) {
            let distance = (x * x + (y - radius) * (y - radius)).sqrt();
            assert!(
                (distance - radius).abs() < 1e-12,
                "({x}, {y}) is off the circle"
            );
        }
    }

    #[test]
    fn sharp_blinn_phong_peaks_in_the_mirror_direction() {
        let mut p = params(MaterialModel::BlinnPhong);
        p.exponent = 2000.0;
        p.specular = [1.0; 3];
        for degrees in [0.0f64, 20.0, 45.0, 70.0] {
            // 181 samples: 1° apart, so θo = θi is a sample.
            let samples = lobe_samples(&p, degrees.to_radians(), 0.0, 181);
            let (theta, value) = lobe_peak(&samples).unwrap_or((f64::NAN, 0.0));
            assert!(
                (theta.to_degrees() - degrees).abs() < 1e-9,
                "θi {degrees}°: peak at {}°",
                theta.to_degrees()
            );
            let diffuse_only = luminance(DVec3::from_array(p.diffuse)) / PI;
            assert!(
                value > 100.0 * diffuse_only,
                "the peak {value} is not specular"
            );
        }
    }

    #[test]
    fn aniso_ward_planes_differ_unless_alphas_are_equal() {
        let mut p = params(MaterialModel::WardAniso);
        p.specular = [0.5; 3];
        let theta_i = 30f64.to_radians();
        let tn = |p: &BrdfParams| lobe_curve(p, theta_i, 0.0, 181);
        let bn = |p: &BrdfParams| lobe_curve(p, theta_i, FRAC_PI_2, 181);
        let max_difference = |a: &[[f64; 2]], b: &[[f64; 2]]| {
            a.iter()
                .zip(b)
                .map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
                .fold(0.0f64, f64::max)
        };

        p.alpha_x = 0.1;
        p.alpha_y = 0.4;
        let (a, b) = (tn(&p), bn(&p));
        assert!(
            max_difference(&a, &b) > 0.1,
            "the t–n and b–n lobes must differ"
        );
        // Both peak in the mirror direction (h = n) with the same value, but
        // the smaller roughness along t makes the t–n lobe the narrower one.
        let value = |c: &[[f64; 2]], i: usize| c[i][0].hypot(c[i][1]);
        let mirror = 90 + 30;
        assert!((value(&a, mirror) - value(&b, mirror)).abs() < 1e-9 * value(&a, mirror));
        assert!(value(&a, mirror + 15) < 0.5 * value(&b, mirror + 15));
        assert!(value(&a, mirror - 15) < 0.5 * value(&b, mirror - 15));

        p.alpha_y = 0.1;
        let (a, b) = (tn(&p), bn(&p));
        assert!(
            max_difference(&a, &b) < 1e-9,
            "equal alphas must give equal lobes"
        );
    }

    #[test]
    fn every_model_gives_finite_non_negative_lobes() {
        for model in MaterialModel::ALL {
            for variant in [
                ubershade_renderer::scene::WardVariant::Ward1992,
                ubershade_renderer::scene::WardVariant::Bounded,
            ] {
                let mut p = params(model);
                p.variant = variant;
                for degrees in [0.0f64, 45.0, f64::from(MAX_THETA_I_DEGREES)] {
                    for (theta, value) in lobe_samples(&p, degrees.to_radians(), 0.3, 91) {
                        assert!(
                            value.is_finite() && value >= 0.0,
                            "{model:?} θi {degrees}° θo {theta}: {value}"
                        );
                    }
                }
            }
        }
        let unshaded = lobe_samples(&params(MaterialModel::Unshaded), 0.5, 0.0, 11);
        assert!(unshaded.iter().all(|&(_, v)| v == 0.0));
        assert_eq!(
            lobe_samples(&params(MaterialModel::Lambertian), 0.5, 0.0, 0).len(),
            2
        );
    }

    #[test]
    fn the_plot_draws_every_model() {
        use egui_kittest::kittest::Queryable as _;
        for model in MaterialModel::ALL {
            let mut harness = egui_kittest::Harness::new_ui_state(
                |ui, (material, state): &mut (Material, LobePlotState)| {
                    lobe_plot(ui, material, state);
                },
                (Material::new("m", model), LobePlotState::default()),
            );
            harness.run();
            if model == MaterialModel::Unshaded {
                assert_eq!(harness.query_all_by_label_contains("θi").count(), 0);
                continue;
            }
            assert!(harness.query_all_by_label_contains("θi (light)").count() > 0);
            harness.get_by_label_contains("peak f·cos θo");
            let aniso = harness.query_all_by_label_contains("plane azimuth").count() > 0;
            assert_eq!(aniso, model.needs_tangent(), "{model:?}");
        }
    }

    #[test]
    fn plane_names_name_the_tangent_planes() {
        assert_eq!(plane_name(0.0, true), "φ = 0° (t–n plane)");
        assert_eq!(plane_name(90.0, true), "φ = 90° (b–n plane)");
        assert_eq!(plane_name(45.0, true), "φ = 45°");
        assert_eq!(plane_name(30.0, false), "");
    }
}
