//! Tests of `viewport/probe.rs`.

use super::*;
use crate::editor::tests::Clicks as _;
use egui_kittest::kittest::Queryable as _;
use ubershade_renderer::reference::deferred::unpack;

/// A probe of an anisotropic Ward pixel with mirrored UVs (id −6), as
/// the renderer's decoder builds it.
fn aniso_probe() -> PixelProbe {
    let surface = unpack(
        [0.5, 0.25, 0.125, 0.0],
        [0.0, 0.0, -3.0, 0.0],
        [-6.0, 0.1, 0.2, 0.3],
        [1.0, 0.0, 0.1, 0.3],
    );
    PixelProbe {
        x: 10,
        y: 20,
        material_id: -6,
        model: Some(MaterialModel::WardAniso),
        diffuse: [0.5, 0.25, 0.125],
        position: [0.0, 0.0, -3.0],
        normal: [0.0, 0.0, 1.0],
        tangent: Some([1.0, 0.0, 0.0]),
        bitangent_sign: -1.0,
        params: Some(ubershade_renderer::reference::deferred::surface_brdf_params(&surface)),
        final_radiance: [0.75, 0.5, 0.25],
        surface,
    }
}

fn value<'a>(rows: &'a [ProbeRow], label: &str) -> Option<&'a str> {
    rows.iter()
        .find(|r| r.label == label)
        .map(|r| r.value.as_str())
}

#[test]
fn every_field_of_an_aniso_probe_is_labelled() {
    let rows = probe_rows(&aniso_probe());
    for (label, want) in [
        ("pixel", "(10, 20)"),
        ("material id", "-6"),
        ("model", "Anisotropic Ward (ward-aniso)"),
        ("diffuse kd", "[0.5000, 0.2500, 0.1250]"),
        ("position (eye)", "[0.0000, 0.0000, -3.0000]"),
        ("bitangent sign s", "−1 (mirrored UVs)"),
        ("bitangent s·(n×t)", "[0.0000, -1.0000, 0.0000]"),
        ("specular ks", "[0.1000, 0.2000, 0.3000]"),
        ("alpha_x (t)", "0.1000"),
        ("alpha_y (b)", "0.3000"),
        ("Ward variant", "Ward 1992"),
        ("final radiance", "[0.7500, 0.5000, 0.2500]"),
    ] {
        assert_eq!(value(&rows, label), Some(want), "the {label} row");
    }
    assert!(value(&rows, "normal (eye)").is_some_and(|v| v.contains("|n| = 1.00000")));
    assert!(value(&rows, "tangent (eye)").is_some_and(|v| v.starts_with("[1.0000, 0.0000")));
    assert!(rows.iter().filter(|r| r.swatch.is_some()).count() == 3);
    let text = probe_text(&aniso_probe());
    assert_eq!(text.lines().count(), rows.len());
}

#[test]
fn a_background_probe_says_so() {
    let surface = unpack([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]);
    let probe = PixelProbe {
        material_id: 0,
        model: None,
        tangent: None,
        bitangent_sign: 0.0,
        params: None,
        surface,
        ..aniso_probe()
    };
    let rows = probe_rows(&probe);
    assert_eq!(value(&rows, "model"), Some("background (nothing drawn)"));
    assert_eq!(
        value(&rows, "tangent (eye)"),
        Some("— (this model stores none)")
    );
    assert_eq!(value(&rows, "bitangent sign s"), Some("—"));
    assert_eq!(value(&rows, "parameters"), Some("— (background)"));
    assert_eq!(value(&rows, "specular ks"), None);
}

#[test]
fn the_window_shows_the_probe_and_closing_it_clears_it() {
    let mut harness = egui_kittest::Harness::new_ui_state(
        |ui, probe: &mut Option<PixelProbe>| probe_window(ui.ctx(), probe),
        Some(aniso_probe()),
    );
    harness.run();
    for row in probe_rows(&aniso_probe()) {
        harness.get_by_label(row.label);
    }
    assert!(harness.state().is_some(), "an open window keeps its probe");
    harness.click_label("Close window");
    assert!(
        harness.state().is_none(),
        "closing the window clears the probe"
    );
    assert!(harness.query_by_label("material id").is_none());
}
