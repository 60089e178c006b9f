//! The Compare window (View → Compare A/B…): Hold A / Release A, the
//! compare view (swipe, side by side, difference), the difference metric
//! with its legend, what differs between A and B, and the difference's
//! numbers (RMSE, max abs, mean FLIP). The state is `compare.rs`.

use crate::editor::windows;
use eframe::egui;
use ubershade_renderer::scene::{Scene, ViewSettings};

use crate::editor::compare::difference::{DifferenceMetric, heat_ramp};
use crate::editor::compare::{APath, Compare, CompareView, HeldA};

/// Swatches in a legend ramp.
const LEGEND_STEPS: usize = 16;

/// The render settings in which A and B differ ("precision f32 → f16").
pub fn settings_differences(a: &ViewSettings, b: &ViewSettings) -> Vec<String> {
    let mut differences = Vec::new();
    let mut check = |name: &str, describe: &dyn Fn(&ViewSettings) -> String| {
        let (in_a, in_b) = (describe(a), describe(b));
        if in_a != in_b {
            differences.push(format!("{name}: A {in_a}, B {in_b}"));
        }
    };
    check("precision", &|v| v.precision.cli_name().into());
    check("encoding", &|v| v.encoding.cli_name().into());
    check("culling", &|v| v.culling.cli_name().into());
    check("tone map", &|v| v.tonemap.cli_name().into());
    check("exposure", &|v| format!("{:+.2} EV", v.exposure));
    check("samples", &|v| v.spp.to_string());
    check("environment only", &|v| v.environment_only.to_string());
    differences
}

fn ramp(ui: &mut egui::Ui, low: &str, high: &str, colour: impl Fn(f32) -> [u8; 3]) {
    ui.horizontal(|ui| {
        ui.label(low);
        ui.spacing_mut().item_spacing.x = 0.0;
        let side = ui.spacing().interact_size.y * 0.8;
        for step in 0..LEGEND_STEPS {
            let [r, g, b] = colour((step as f32 + 0.5) / LEGEND_STEPS as f32);
            let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
            ui.painter()
                .rect_filled(rect, 0.0, egui::Color32::from_rgb(r, g, b));
        }
        ui.spacing_mut().item_spacing.x = 4.0;
        ui.label(high);
    });
}

/// The Compare window.
pub fn compare_window(ctx: &egui::Context, compare: &mut Compare, scene: &Scene) {
    let mut open = compare.open;
    let mut hold = false;
    let mut release = false;
    windows::window(ctx, "Compare A/B")
        .open(&mut open)
        .default_width(300.0)
        .show(ctx, |ui| {
            let Some(held) = compare.held() else {
                ui.label("Hold A keeps the scene and its render settings as they are now. Then edit (B) and compare.");
                hold = ui.button("Hold A").clicked();
                return;
            };
            ui.horizontal(|ui| {
                hold = ui.button("Hold A again").on_hover_text("A becomes the scene as it is now").clicked();
                release = ui.button("Release A").clicked();
            });
            if let Some(error) = &held.error {
                ui.colored_label(egui::Color32::LIGHT_RED, error);
            }
            let differences = a_b_differences(held, scene);
            if differences.is_empty() {
                ui.label("A and B are the same.");
            }
            for line in differences {
                ui.label(format!("• {line}"));
            }
            view_controls(ui, compare);
            if compare.view != CompareView::Difference {
                ui.label("(the numbers are computed in the Difference view)");
                return;
            }
            difference_numbers(ui, compare);
            if let Some(error) = &compare.difference_error {
                ui.colored_label(egui::Color32::LIGHT_RED, error);
            }
        });
    compare.open = open;
    if hold {
        compare.hold(scene);
        compare.open = true;
    }
    if release {
        compare.release();
    }
}

/// What differs between the held A and the scene `scene` (B): the
/// document, the render settings, the environment's light path.
fn a_b_differences(held: &HeldA, scene: &Scene) -> Vec<String> {
    let changes = !held.document.matches(scene, &[]);
    let mut differences = settings_differences(&held.scene.view, &scene.view);
    let path = |s: &Scene| s.environment.as_ref().map(|e| format!("{:?}", e.path));
    if path(&held.scene) != path(scene) {
        differences.push(format!(
            "environment light path: A {}, B {}",
            path(&held.scene).unwrap_or_else(|| "none".into()),
            path(scene).unwrap_or_else(|| "none".into())
        ));
    }
    if changes {
        differences.insert(0, "the document (materials, lights, …) was edited".into());
    }
    differences
}

/// How A renders, how the two are shown and the difference's metric.
fn view_controls(ui: &mut egui::Ui, compare: &mut Compare) {
    ui.horizontal(|ui| {
        ui.label("A renders with");
        for path in APath::ALL {
            ui.radio_value(&mut compare.a_path, path, path.display_name());
        }
    });
    ui.separator();
    ui.horizontal(|ui| {
        for view in CompareView::ALL {
            ui.radio_value(&mut compare.view, view, view.display_name());
        }
    });
    if compare.view == CompareView::Swipe {
        ui.add(
            egui::Slider::new(&mut compare.split, 0.0..=1.0)
                .text("split (drag it in the viewport)"),
        );
    }
    ui.horizontal(|ui| {
        ui.label("Difference:");
        for metric in DifferenceMetric::ALL {
            ui.radio_value(&mut compare.metric, metric, metric.display_name());
        }
    });
    if compare.metric == DifferenceMetric::Absolute {
        ui.horizontal(|ui| {
            let mut auto = compare.abs_top <= 0.0;
            ui.checkbox(&mut auto, "ramp to the max abs");
            if !auto {
                let mut top = if compare.abs_top > 0.0 {
                    compare.abs_top
                } else {
                    0.01
                };
                ui.add(
                    egui::DragValue::new(&mut top)
                        .range(1e-5..=1e3)
                        .speed(0.001)
                        .prefix("top "),
                );
                compare.abs_top = top;
            } else {
                compare.abs_top = 0.0;
            }
        });
    }
}

/// The difference's numbers and ramp, once computed (a spinner before).
fn difference_numbers(ui: &mut egui::Ui, compare: &Compare) {
    match compare.difference() {
        Some(difference) => {
            let error = difference.error;
            egui::Grid::new("difference numbers").show(ui, |ui| {
                ui.label("RMSE");
                ui.label(format!("{:.3e}", error.rmse));
                ui.end_row();
                ui.label("max abs");
                ui.label(format!("{:.3e}", error.max_abs));
                ui.end_row();
                ui.label("mean FLIP");
                ui.label(format!("{:.4}", error.flip_mean));
                ui.end_row();
            });
            match difference.metric {
                DifferenceMetric::Flip => {
                    let lut = nv_flip::magma_lut().to_vec();
                    let entries = (lut.len() / 3).max(1);
                    ramp(ui, "0", "1", |t| {
                        let i = ((t * entries as f32) as usize).min(entries - 1) * 3;
                        [lut[i], lut[i + 1], lut[i + 2]]
                    });
                }
                DifferenceMetric::Absolute => {
                    ramp(ui, "0", &format!("{:.3e}", difference.abs_top), |t| {
                        heat_ramp(t).map(|c| (c * 255.0).round() as u8)
                    });
                    ui.label("largest channel's |A − B| of the linear radiance");
                }
            }
            ui.label("RMSE and max abs: linear radiance of pixels A covers; FLIP: the sRGB images");
        }
        None => {
            ui.spinner();
        }
    }
}
