//! Tests of `shell/ui_report.rs`.

use super::*;
use ubershade_renderer::scene::ViewMode;

#[test]
fn the_label_names_the_view_and_the_wireframe() {
    let mut view = ViewSettings {
        mode: ViewMode::Normals,
        ..ViewSettings::default()
    };
    assert_eq!(view_label(&view), "7 Normals");
    view.wireframe = true;
    assert_eq!(view_label(&view), "7 Normals + wireframe");
}

#[test]
fn a_line_is_written_per_change_in_physical_pixels() -> Result<(), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("report.txt");
    let mut report = UiReport {
        path: Some(path.clone()),
        last: String::new(),
    };
    let rect = egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(100.5, 50.0));
    report.record(Some(rect), 2.0, "Final image");
    report.record(Some(rect), 2.0, "Final image");
    report.record(None, 2.0, "7 Normals");
    report.record(Some(rect), 2.0, "7 Normals");
    let text = std::fs::read_to_string(&path)?;
    assert_eq!(
        text,
        "viewport 20 40 201 100 | view Final image\nviewport 20 40 201 100 | view 7 Normals\n"
    );
    Ok(())
}
