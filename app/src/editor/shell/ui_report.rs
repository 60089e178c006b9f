//! What the editor shows, written for the window test
//! (`tests/tests/integration/window.rs`): with `UBERSHADE_UI_REPORT=FILE`,
//! the editor appends one line to FILE each time the viewport's rectangle
//! (in physical pixels inside the window) or the status bar's view label
//! changes:
//!
//! ```text
//! viewport 220 24 850 812 | view 7 Normals + wireframe
//! ```
//!
//! The test crops its screenshots to that rectangle (so a changing status
//! bar cannot pass for a changed view) and checks the label the status bar
//! shows for each key. Without the variable nothing is written.

use std::io::Write as _;
use std::path::PathBuf;

use eframe::egui;
use ubershade_renderer::scene::ViewSettings;

/// The environment variable naming the report file.
pub const UI_REPORT_ENV: &str = "UBERSHADE_UI_REPORT";

/// The status bar's view label: the view's name, and the wireframe overlay
/// when it is on.
pub fn view_label(view: &ViewSettings) -> String {
    if view.wireframe {
        format!("{} + wireframe", view.mode.display_name())
    } else {
        view.mode.display_name().to_owned()
    }
}

/// The report file and the last line written to it.
#[derive(Default)]
pub struct UiReport {
    path: Option<PathBuf>,
    last: String,
}

impl UiReport {
    /// A report to the file `UBERSHADE_UI_REPORT` names, or none.
    pub fn from_environment() -> Self {
        UiReport {
            path: std::env::var_os(UI_REPORT_ENV).map(PathBuf::from),
            last: String::new(),
        }
    }

    /// Appends a line when `viewport` (in points) or `label` changed. A
    /// write error is logged once per line and never stops the editor.
    pub fn record(&mut self, viewport: Option<egui::Rect>, pixels_per_point: f32, label: &str) {
        let Some(path) = &self.path else {
            return;
        };
        let Some(rect) = viewport else {
            return;
        };
        let px = |v: f32| (v * pixels_per_point).round().max(0.0) as u32;
        let line = format!(
            "viewport {} {} {} {} | view {label}",
            px(rect.min.x),
            px(rect.min.y),
            px(rect.width()),
            px(rect.height())
        );
        if line == self.last {
            return;
        }
        let written = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .and_then(|mut file| writeln!(file, "{line}"));
        if let Err(e) = written {
            log::warn!("{}: cannot write the UI report: {e}", path.display());
        }
        self.last = line;
    }
}

#[cfg(test)]
mod tests {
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
}
