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
#[path = "tests/ui_report.rs"]
mod tests;
