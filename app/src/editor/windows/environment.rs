//! The Environment window (View → Environment…): the scene's environment
//! light (DESIGN.md §3.8). Source None / Uniform / Sky / File (a dialog
//! through rfd, or a typed path where no dialog exists), intensity,
//! rotation, background; the white furnace in one click (uniform radiance
//! 1, no background, and the view's `environment_only`: point lights and
//! ambient off in the frame, the document keeps them); the path
//! (reference or prefiltered, a setting of the environment, saved with the
//! scene), the reference's target and accumulated sample count with Reset
//! (restart the accumulation), or the prefiltered path's build times.
//!
//! A dropped .hdr / .exr file becomes the environment's source
//! ([`drop_environment`]).
//!
//! A new source is loaded here first (`EnvironmentMap::from_source`): a bad
//! file is a toast naming it, and the document and the renderer keep the
//! environment they had. Source changes go to the renderer as
//! `Edit::Environment` (with the loaded map), setting changes as
//! `Edit::EnvironmentSettings` (no upload).

use crate::editor::windows;
use std::path::PathBuf;

use eframe::egui;
use ubershade_renderer::Edit;
use ubershade_renderer::environment::{
    Environment, EnvironmentMap, EnvironmentSource, IblPath, MAX_ENVIRONMENT_INTENSITY,
    MAX_FILTERED_SAMPLES,
};
use ubershade_renderer::passes::ibl_prefilter::PrefilterTimes;
use ubershade_renderer::renderer::ReferenceEstimate;
use ubershade_renderer::scene::ViewMode;

use crate::editor::document::state::EditorState;
use crate::editor::files::loading::{DialogResult, pick_environment};
use crate::editor::windows::text_field::labelled_text_field;

/// What the renderer reports for the window.
#[derive(Clone, Copy, Debug, Default)]
pub struct EnvironmentStatus {
    /// Reference samples per pixel accumulated.
    pub samples: u32,
    /// The reference path's estimate of its error, once it refined.
    pub estimate: Option<ReferenceEstimate>,
    /// Whether the reference path is still refining.
    pub refining: bool,
    /// The prefiltered path's build times, once built.
    pub prefilter: Option<PrefilterTimes>,
}

/// What the window's reference controls change.
#[derive(Clone, Copy, Debug, Default)]
pub struct ReferenceControls {
    /// Reset was clicked: restart the accumulation.
    pub restart: bool,
    /// The relative error the reference path stops at (0: at the sample
    /// target only).
    pub error_target: f32,
}

/// The status text of the reference path's estimate: "±0.8 %", and
/// whether it still refines or stopped under `target`.
pub fn estimate_label(estimate: &ReferenceEstimate, refining: bool, target: f32) -> String {
    let error = format!("±{:.1} %", estimate.mean_error * 100.0);
    if refining {
        format!(
            "{error}, refining ({} px sampling)",
            estimate.sampling_pixels
        )
    } else if estimate.converged(target) {
        format!("{error}, converged")
    } else {
        format!("{error}, stopped at the sample target")
    }
}

/// The window's state between frames.
#[derive(Default)]
pub struct EnvironmentPanel {
    pub open: bool,
    /// The typed path of the File source (used where no dialog exists).
    path_text: String,
}

/// Which kind of source the radio buttons show.
#[derive(Clone, Copy, PartialEq, Eq)]
enum SourceKind {
    None,
    Uniform,
    Sky,
    File,
}

fn kind_of(environment: Option<&Environment>) -> SourceKind {
    match environment.map(|e| &e.source) {
        None => SourceKind::None,
        Some(EnvironmentSource::Uniform(_)) => SourceKind::Uniform,
        Some(EnvironmentSource::Sky) => SourceKind::Sky,
        Some(EnvironmentSource::File(_)) => SourceKind::File,
    }
}

/// A dropped .hdr / .exr: the environment's source becomes that file (its
/// other settings kept), or a toast names why it could not.
pub fn drop_environment(state: &mut EditorState, path: PathBuf, now: f64) {
    let environment = Environment {
        source: EnvironmentSource::File(path),
        ..state
            .scene
            .environment
            .clone()
            .unwrap_or_else(new_environment)
    };
    replace_environment(state, Some(environment), now);
}

/// What an environment chosen where there was none starts from: the
/// filtered path, which is interactive and within 3 % of the converged
/// reference for every model (docs/environment.md). The command line's
/// default stays the reference path.
fn new_environment() -> Environment {
    Environment {
        path: IblPath::Filtered,
        ..Environment::default()
    }
}

/// Sets the document's environment to `environment` (a new source: its map
/// is loaded first; on failure a toast names the cause and nothing changes).
pub fn replace_environment(state: &mut EditorState, environment: Option<Environment>, now: f64) {
    let loaded = match environment {
        None => None,
        Some(environment) => match state.load_environment_map(&environment, now) {
            Some(map) => Some(Box::new((environment, map))),
            None => return,
        },
    };
    state.scene.environment = loaded.as_ref().map(|l| l.0.clone());
    state.pending_edits.push(Edit::Environment(loaded));
    state.dirty = true;
}

/// Sets the white furnace: uniform radiance 1, no background, and the
/// environment alone in the frame.
pub fn white_furnace(state: &mut EditorState, now: f64) {
    replace_environment(state, Some(Environment::white_furnace()), now);
    state.scene.view.environment_only = true;
}

impl EnvironmentPanel {
    pub fn window(
        &mut self,
        ctx: &egui::Context,
        state: &mut EditorState,
        status: EnvironmentStatus,
        controls: &mut ReferenceControls,
        now: f64,
    ) {
        let mut open = self.open;
        windows::window(ctx, "Environment")
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| self.contents(ui, state, status, controls, now));
        self.open = open;
    }

    fn contents(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        status: EnvironmentStatus,
        controls: &mut ReferenceControls,
        now: f64,
    ) {
        let current = state.scene.environment.clone();
        let base = current.clone().unwrap_or_else(new_environment);
        self.source_rows(ui, state, (current.as_ref(), &base), now);
        if ui
            .button("White furnace")
            .on_hover_text("Uniform radiance 1, no background, point lights and ambient off in the frame: each pixel shows its material's directional albedo")
            .clicked()
        {
            white_furnace(state, now);
        }
        ui.checkbox(
            &mut state.scene.view.environment_only,
            "Environment only (no point lights, no ambient)",
        );
        ui.separator();
        if let Some(environment) = current {
            self.settings(ui, state, environment);
        } else {
            ui.label("No environment: nothing of it is allocated or compiled.");
        }
        let Some(environment) = &state.scene.environment else {
            return;
        };
        ui.separator();
        // The ibl-error view runs both paths.
        let comparing = state.scene.view.mode == ViewMode::IblError;
        if environment.path == IblPath::Reference || comparing {
            reference_rows(ui, &mut state.scene.view.spp, status, controls);
        }
        if environment.path == IblPath::Prefiltered || comparing {
            ui.label(prefilter_label(status.prefilter));
        }
    }

    /// The source (None, Uniform, Sky, File…) and the file's path field.
    fn source_rows(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        (current, base): (Option<&Environment>, &Environment),
        now: f64,
    ) {
        let kind = kind_of(current);
        ui.horizontal(|ui| {
            ui.label("Source");
            if ui.radio(kind == SourceKind::None, "None").clicked() && kind != SourceKind::None {
                replace_environment(state, None, now);
            }
            for (wanted, label, source) in [
                (
                    SourceKind::Uniform,
                    "Uniform",
                    EnvironmentSource::Uniform([1.0; 3]),
                ),
                (SourceKind::Sky, "Sky", EnvironmentSource::Sky),
            ] {
                if ui.radio(kind == wanted, label).clicked() && kind != wanted {
                    let environment = Environment {
                        source,
                        ..base.clone()
                    };
                    replace_environment(state, Some(environment), now);
                }
            }
            if ui.radio(kind == SourceKind::File, "File…").clicked() {
                match pick_environment() {
                    DialogResult::Picked(path) => self.load_file(state, base, path, now),
                    DialogResult::Cancelled => {}
                    DialogResult::Unavailable(reason) => {
                        state.toast(now, format!("{reason}; type the file's path below"), false);
                    }
                }
            }
        });
        ui.horizontal(|ui| {
            let path_text = &mut self.path_text;
            labelled_text_field(ui, "Environment file", path_text, (".hdr or .exr", 200.0));
            if ui.button("Load").clicked() && !self.path_text.trim().is_empty() {
                let path = PathBuf::from(self.path_text.trim());
                self.load_file(state, base, path, now);
            }
        });
    }

    /// Intensity, rotation and background of the current environment.
    fn settings(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        mut environment: Environment,
    ) {
        let before = environment.clone();
        if let EnvironmentSource::Uniform(rgb) = &mut environment.source {
            ui.horizontal(|ui| {
                ui.label("Radiance");
                for (name, channel) in ["R", "G", "B"].into_iter().zip(rgb.iter_mut()) {
                    let label = ui.label(name);
                    ui.add(
                        egui::DragValue::new(channel)
                            .range(0.0..=1000.0)
                            .speed(0.01),
                    )
                    .labelled_by(label.id);
                }
            });
        }
        ui.add(
            egui::Slider::new(&mut environment.intensity, 0.0..=MAX_ENVIRONMENT_INTENSITY)
                .logarithmic(true)
                .text("Intensity"),
        );
        ui.add(
            egui::Slider::new(&mut environment.rotation_deg, -180.0..=180.0)
                .suffix("°")
                .text("Rotation"),
        );
        ui.checkbox(&mut environment.background, "Show as background");
        lighting_path_rows(ui, &mut environment);
        if environment == before {
            return;
        }
        state.scene.environment = Some(environment.clone());
        state.dirty = true;
        if environment.source == before.source {
            state
                .pending_edits
                .push(Edit::EnvironmentSettings(Box::new(environment)));
        } else {
            // A uniform radiance edit is a new (one-texel) map.
            let map = match &environment.source {
                EnvironmentSource::Uniform(rgb) => EnvironmentMap::uniform(*rgb),
                _ => return,
            };
            state
                .pending_edits
                .push(Edit::Environment(Some(Box::new((environment, map)))));
        }
    }

    fn load_file(&mut self, state: &mut EditorState, base: &Environment, path: PathBuf, now: f64) {
        self.path_text = path.display().to_string();
        let environment = Environment {
            source: EnvironmentSource::File(path),
            ..base.clone()
        };
        replace_environment(state, Some(environment), now);
    }
}

/// The reference path's samples (of the target, with Reset), its error
/// target and its estimate.
fn reference_rows(
    ui: &mut egui::Ui,
    spp: &mut u32,
    status: EnvironmentStatus,
    controls: &mut ReferenceControls,
) {
    ui.horizontal(|ui| {
        ui.label(format!("Samples {} of", status.samples));
        let label = ui.label("target");
        ui.add(
            egui::DragValue::new(&mut *spp)
                .range(1..=65_536)
                .suffix(" spp"),
        )
        .labelled_by(label.id);
        if ui.button("Reset").clicked() {
            controls.restart = true;
        }
    });
    ui.horizontal(|ui| {
        let label = ui.label("Stop at estimated error");
        let mut percent = controls.error_target * 100.0;
        let changed = ui
            .add(
                egui::DragValue::new(&mut percent)
                    .range(0.0..=10.0)
                    .speed(0.05)
                    .max_decimals(2)
                    .prefix("±")
                    .suffix(" %"),
            )
            .labelled_by(label.id)
            .on_hover_text(
                "Each pixel stops sampling once its estimated error as the view shows it (the \
                 standard error of its mean through exposure, tone map and sRGB, as a share of \
                 the display's range) is under this, and the image once the mean is: 0 samples \
                 to the target",
            )
            .changed();
        if changed {
            controls.error_target = (percent / 100.0).clamp(0.0, 0.1);
        }
    });
    ui.label(match &status.estimate {
        Some(estimate) => format!(
            "Estimated error {}",
            estimate_label(estimate, status.refining, controls.error_target)
        ),
        None => "Estimated error: after the first refinement".to_owned(),
    });
}

/// What the prefiltered path's build took, once it was built.
fn prefilter_label(prefilter: Option<PrefilterTimes>) -> String {
    match prefilter {
        Some(times) => format!(
            "Prefiltered in {:.1} ms on the GPU (chain) + {:.1} ms on the CPU (irradiance, source mips){}",
            times.gpu_ms,
            times.cpu_ms,
            if times.table_ms > 0.5 {
                format!(", albedo tables {:.0} ms", times.table_ms)
            } else {
                String::new()
            }
        ),
        None => "Prefiltering at the next frame".to_owned(),
    }
}

/// The lighting path (reference, prefiltered, filtered) and the filtered
/// path's samples.
fn lighting_path_rows(ui: &mut egui::Ui, environment: &mut Environment) {
    ui.horizontal(|ui| {
        ui.label("Lighting path");
        for (path, label, hover) in [
            (
                IblPath::Reference,
                "Reference (Monte Carlo)",
                "Progressive per-pixel Monte Carlo with MIS: exact in the limit",
            ),
            (
                IblPath::Prefiltered,
                "Prefiltered (split sum)",
                "Irradiance map + prefiltered radiance × directional-albedo tables: fast, approximate (View → IBL error shows where)",
            ),
            (
                IblPath::Filtered,
                "Filtered (per-model lobe)",
                "Irradiance map + filtered importance sampling of each material's own lobe (anisotropic ones included), the sun as point lights: deterministic, no noise, within 3 % of the reference for every model (docs/environment.md); the editor's default for a new environment",
            ),
        ] {
            ui.radio_value(&mut environment.path, path, label)
                .on_hover_text(hover);
        }
    });
    if environment.path == IblPath::Filtered {
        ui.add(
            egui::Slider::new(&mut environment.filtered_samples, 1..=MAX_FILTERED_SAMPLES)
                .logarithmic(true)
                .text("Specular samples per pixel"),
        )
        .on_hover_text("Samples of each pixel's lobe; a lobe narrow both ways takes half");
    }
}
