//! The View menu: view modes, wireframe, g-buffer storage and light
//! culling, the Performance, Timings, Environment, Compare A/B and Library
//! windows, adaptive resolution, the white furnace, camera resets, exposure
//! and tone mapping.

use eframe::egui;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision, ViewMode};

use crate::editor::windows::environment;
use crate::editor::{EditorApp, viewport};

/// The View menu's contents.
pub(in crate::editor) fn view_menu(app: &mut EditorApp, ui: &mut egui::Ui, now: f64) {
    for mode in ViewMode::ALL {
        ui.radio_value(&mut app.state.scene.view.mode, mode, mode.display_name());
    }
    ui.separator();
    ui.checkbox(&mut app.state.scene.view.wireframe, "Wireframe (w)");
    ui.separator();
    // One row per choice: the menu stays shorter than a
    // 768-pixel screen.
    ui.label("G-buffer");
    let view = &mut app.state.scene.view;
    ui.horizontal(|ui| {
        for encoding in NormalEncoding::ALL {
            ui.radio_value(&mut view.encoding, encoding, encoding.cli_name());
        }
    });
    ui.horizontal(|ui| {
        for precision in Precision::ALL {
            ui.radio_value(&mut view.precision, precision, precision.cli_name());
        }
    });
    ui.label("Light culling");
    ui.horizontal(|ui| {
        for culling in Culling::ALL {
            ui.radio_value(&mut view.culling, culling, culling.cli_name());
        }
    });
    ui.separator();
    // Windows and actions a few to a row: the menu must fit a 768-pixel
    // screen (and the 760-point test window).
    ui.horizontal(|ui| {
        if ui.button("Performance…").clicked() {
            app.performance.open = true;
        }
        if ui.button("Timings…").clicked() {
            app.timings.open = true;
        }
        if ui.button("Environment…").clicked() {
            app.environment.open = true;
        }
    });
    ui.horizontal(|ui| {
        if ui.button("Compare A/B…").clicked() {
            app.viewport.compare.open = true;
        }
        if ui.button("Library…").clicked() {
            app.library.open = true;
        }
        if ui.button("White furnace").clicked() {
            environment::white_furnace(&mut app.state, now);
        }
    });
    ui.checkbox(
        &mut app.viewport.adaptive.enabled,
        "Adaptive resolution while dragging",
    )
    .on_hover_text("Render at 1/2 or 1/4 size while a drag is slow");
    ui.horizontal(|ui| {
        if ui.button("Reset camera").clicked() {
            app.state.scene.camera = app.state.home_camera;
        }
        if ui.button("Frame selection").clicked() {
            viewport::frame_selection(&mut app.state);
        }
    });
    exposure_controls(ui, &mut app.state.scene.view);
}

/// The final view's exposure, as an EV slider (the view keeps the linear
/// scale 2^EV), and its tone-mapping operator.
fn exposure_controls(ui: &mut egui::Ui, view: &mut ubershade_renderer::scene::ViewSettings) {
    use ubershade_renderer::tonemap::{MAX_EXPOSURE_EV, ToneMap, exposure_scale};
    let mut ev = if view.exposure > 0.0 {
        view.exposure.log2()
    } else {
        0.0
    };
    let slider = egui::Slider::new(&mut ev, -MAX_EXPOSURE_EV..=MAX_EXPOSURE_EV)
        .step_by(0.1)
        .suffix(" EV")
        .text("Exposure");
    if ui.add(slider).changed() {
        view.exposure = exposure_scale(ev);
    }
    ui.label("Tone mapping");
    for op in ToneMap::ALL {
        ui.radio_value(&mut view.tonemap, op, op.display_name());
    }
}
