//! Autosave and crash recovery. While the scene has unsaved changes, the
//! editor writes it every [`AUTOSAVE_INTERVAL_S`] seconds (egui's input
//! clock) to a recovery file, `recovery.ron` in [`recovery_dir`]. Saving,
//! confirming Discard in the unsaved-changes prompt, or a clean exit
//! removes it. When the editor starts and finds one, a modal offers to
//! recover it (Recover / Discard, with the scene's name and the autosave's
//! time); Recover loads it on the loader thread as the working scene,
//! marked unsaved.
//!
//! # What the file holds
//! A [`RecoveryFile`]: the working scene as a [`SceneFile`] (the form a
//! saved scene has: OBJ meshes by path and mesh index, primitives and
//! built-in textures by name, image textures by path, every material
//! parameter), the `.ron` file it belongs to, and when it was written. Paths
//! are relative to the recovery folder or absolute, as
//! [`SceneFile::from_scene`] writes them. The per-mesh tangent method is
//! editor state a scene file does not hold; a recovered scene has the
//! seed's tangents, like a reopened one.
//!
//! A scene that cannot be written as a scene file (a mesh without a
//! recorded source, a sheared transform) is not autosaved. The editor says
//! so once, in a toast, and stays quiet until an autosave succeeds again.
//!
//! # Cost
//! Serializing happens on the UI thread: a scene file holds paths and
//! parameters, no mesh data (0.04–0.11 ms for the built-in scenes and the
//! bunny, docs/reliability-files.md). The atomic write and its fsync
//! (6–8 ms measured on ext4) run on a short-lived thread, so a slow disk
//! never stalls a frame.
//!
//! # Where
//! `$UBERSHADE_RECOVERY_DIR` when set (tests and CI). Otherwise, on Linux
//! and the BSDs, the XDG state folder: `$XDG_STATE_HOME/ubershade`, by
//! default `~/.local/state/ubershade`; elsewhere eframe's storage folder
//! for the app (macOS `~/Library/Application Support/ubershade`, Windows
//! `%APPDATA%\ubershade\data`). There is one recovery file per user: with
//! two editors open at once, the later autosave wins.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use eframe::egui;
use serde::{Deserialize, Serialize};
use ubershade_renderer::scene::Scene;
use ubershade_renderer::scene_file::{SceneFile, write_atomic};

use crate::editor::document::state::EditorState;
use crate::editor::files::user_dirs::{BaseDir, user_dir};
use crate::scene_paths::absolutize_mesh_sources;

/// Seconds between autosaves while there are unsaved changes.
pub const AUTOSAVE_INTERVAL_S: f64 = 30.0;

/// Overrides [`recovery_dir`].
pub const RECOVERY_DIR_ENV: &str = "UBERSHADE_RECOVERY_DIR";

/// The recovery file's name inside [`recovery_dir`].
pub const RECOVERY_FILE_NAME: &str = "recovery.ron";

/// The per-user folder of the recovery file (see the module docs), or
/// `None` when the platform names none (no home folder).
pub fn recovery_dir() -> Option<PathBuf> {
    user_dir(RECOVERY_DIR_ENV, BaseDir::State, "")
}

/// The recovery file on disk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecoveryFile {
    /// When the autosave was written, seconds since the Unix epoch.
    pub saved_at_unix_s: u64,
    /// The `.ron` file the working scene was loaded from or saved to.
    pub scene_path: Option<PathBuf>,
    /// The working scene; paths relative to the recovery folder or absolute.
    pub scene: SceneFile,
}

impl RecoveryFile {
    /// Reads and parses `path`; errors name the file and the cause.
    pub fn read(path: &Path) -> Result<RecoveryFile, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the recovery file: {e}", path.display()))?;
        ron::from_str(&text).map_err(|e| format!("{}: not a recovery file: {e}", path.display()))
    }

    /// Pretty RON text.
    pub fn to_text(&self) -> Result<String, String> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .map_err(|e| format!("cannot serialize the recovery file: {e}"))
    }

    /// When it was written, as the local time and how long ago, e.g.
    /// `2026-03-01 14:03:22 CET (12 min ago)`.
    pub fn saved_at_text(&self, now: SystemTime) -> String {
        let saved = UNIX_EPOCH + Duration::from_secs(self.saved_at_unix_s);
        let ago = now.duration_since(saved).unwrap_or_default();
        let local = i64::try_from(self.saved_at_unix_s)
            .ok()
            .and_then(|s| jiff::Timestamp::from_second(s).ok())
            .map(|t| {
                t.to_zoned_datetime(jiff::tz::TimeZone::system())
                    .strftime("%Y-%m-%d %H:%M:%S %Z")
                    .to_string()
            })
            .unwrap_or_else(|| format!("{} s after the Unix epoch", self.saved_at_unix_s));
        format!("{local} ({})", ago_text(ago))
    }
}

/// A duration as a person says it: `just now`, `40 s ago`, `12 min ago`,
/// `3 h ago`, `2 days ago`.
fn ago_text(ago: Duration) -> String {
    const MINUTE: u64 = 60;
    const HOUR: u64 = 60 * MINUTE;
    const DAY: u64 = 24 * HOUR;
    match ago.as_secs() {
        0..5 => "just now".into(),
        s @ 5..MINUTE => format!("{s} s ago"),
        s @ MINUTE..HOUR => format!("{} min ago", s / MINUTE),
        s @ HOUR..DAY => format!("{} h ago", s / HOUR),
        s => format!("{} days ago", s / DAY),
    }
}

/// Builds the scene of the recovery file at `path`, with OBJ paths made
/// absolute (as every loaded scene has them). Runs on the loader thread.
pub fn load(path: &Path) -> Result<(Scene, Option<PathBuf>), String> {
    let file = RecoveryFile::read(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut scene = file.scene.build(dir, path).map_err(|e| e.to_string())?;
    absolutize_mesh_sources(&mut scene, dir);
    Ok((scene, file.scene_path))
}

/// What the user answered in the recovery prompt.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Answer {
    Recover,
    Discard,
}

/// A recovery file found at startup, awaiting the user's answer.
struct Offer {
    /// The parsed file, or why it cannot be read.
    found: Result<RecoveryFile, String>,
    /// Why the last Recover failed, if it did.
    failure: Option<String>,
    /// Recover was clicked; the loader is building the scene.
    loading: bool,
}

impl Offer {
    fn of(file: &Path, failure: Option<String>) -> Offer {
        Offer {
            found: RecoveryFile::read(file),
            failure,
            loading: false,
        }
    }

    /// What the prompt says about the file.
    fn describe(&self, ui: &mut egui::Ui, file: &Path) {
        match &self.found {
            Ok(found) => {
                ui.label("ubershade did not exit cleanly last time. It autosaved:");
                ui.label(format!("Scene: {}", found.scene.name));
                if let Some(path) = &found.scene_path {
                    ui.label(format!("File: {}", path.display()));
                }
                ui.label(format!(
                    "Autosaved: {}",
                    found.saved_at_text(SystemTime::now())
                ));
            }
            Err(e) => {
                ui.colored_label(egui::Color32::LIGHT_RED, e);
            }
        }
        if let Some(failure) = &self.failure {
            ui.colored_label(
                egui::Color32::LIGHT_RED,
                format!("Recovery failed: {failure}"),
            );
        }
        ui.label(format!("Recovery file: {}", file.display()));
    }
}

/// The autosaver of one editor session and the recovery prompt.
pub struct Recovery {
    dir: PathBuf,
    file: PathBuf,
    /// When the next autosave is due (egui time); `None` while clean.
    next_due: Option<f64>,
    /// What the last autosave wrote, so an unchanged scene is not rewritten.
    last_written: Option<(SceneFile, Option<PathBuf>)>,
    /// The write in flight.
    writer: Option<JoinHandle<Result<(), String>>>,
    /// A failure was reported; quiet until an autosave succeeds.
    failure_reported: bool,
    /// The file on disk is this session's (it wrote or recovered it), so
    /// this session may remove it.
    owns_file: bool,
    offer: Option<Offer>,
}

impl Recovery {
    /// The autosaver for [`recovery_dir`], or `None` (logged) when there is
    /// no such folder.
    pub fn from_environment() -> Option<Recovery> {
        let dir = recovery_dir();
        if dir.is_none() {
            log::warn!("no per-user state folder: autosave is off (set {RECOVERY_DIR_ENV})");
        }
        dir.map(|dir| Recovery::in_dir(&dir))
    }

    /// The autosaver writing to `dir`; a recovery file already there is
    /// offered for recovery.
    pub fn in_dir(dir: &Path) -> Recovery {
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let file = dir.join(RECOVERY_FILE_NAME);
        let offer = file.exists().then(|| Offer::of(&file, None));
        Recovery {
            dir,
            file,
            next_due: None,
            last_written: None,
            writer: None,
            failure_reported: false,
            owns_file: false,
            offer,
        }
    }

    /// The recovery file's path.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// Whether the prompt is up or a recovery is loading.
    pub fn is_offering(&self) -> bool {
        self.offer.is_some()
    }

    /// Once a frame: collects a finished write, autosaves when one is due,
    /// and removes this session's file once the scene is clean (saved or
    /// discarded). Does nothing while a found file awaits an answer.
    pub fn tick(&mut self, state: &mut EditorState, now: f64) {
        if self.writer.as_ref().is_some_and(JoinHandle::is_finished) {
            self.finish_write(state, now);
        }
        if self.offer.is_some() {
            return;
        }
        if !state.dirty {
            self.next_due = None;
            if self.owns_file {
                self.remove(state, now);
            }
            return;
        }
        let due = *self.next_due.get_or_insert(now + AUTOSAVE_INTERVAL_S);
        if now >= due {
            self.next_due = Some(now + AUTOSAVE_INTERVAL_S);
            self.autosave(state, now);
        }
    }

    /// Seconds until the next autosave, while one is scheduled. egui paints
    /// only on input, so the editor asks for a frame then.
    pub fn due_in(&self, now: f64) -> Option<f64> {
        self.next_due
            .filter(|_| self.offer.is_none())
            .map(|due| (due - now).max(0.0))
    }

    /// Serializes the working scene and starts its atomic write.
    fn autosave(&mut self, state: &mut EditorState, now: f64) {
        let scene = match SceneFile::from_scene(&state.scene, &self.dir) {
            Ok(scene) => scene,
            Err(e) => return self.report(state, now, format!("Autosave is off: {e}")),
        };
        let written = (scene, state.scene_path.clone());
        if self.owns_file && self.last_written.as_ref() == Some(&written) {
            return;
        }
        let file = RecoveryFile {
            saved_at_unix_s: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
            scene_path: written.1.clone(),
            scene: written.0.clone(),
        };
        let text = match file.to_text() {
            Ok(text) => text,
            Err(e) => return self.report(state, now, format!("Autosave is off: {e}")),
        };
        self.finish_write(state, now);
        // Before the write: a failed write clears `last_written` again.
        self.owns_file = true;
        self.last_written = Some(written);
        let (dir, path) = (self.dir.clone(), self.file.clone());
        let text: std::sync::Arc<str> = text.into();
        let fallback = text.clone();
        match std::thread::Builder::new()
            .name("ubershade autosave".into())
            .spawn(move || write_file(&dir, &path, &text))
        {
            Ok(writer) => self.writer = Some(writer),
            Err(e) => {
                log::warn!("cannot start the autosave thread ({e}); writing on the UI thread");
                let result = write_file(&self.dir, &self.file, &fallback);
                self.written(state, now, result);
            }
        }
    }

    /// Waits for the write in flight, if any, and takes its result.
    fn finish_write(&mut self, state: &mut EditorState, now: f64) {
        if let Some(writer) = self.writer.take() {
            let result = writer
                .join()
                .unwrap_or_else(|_| Err("the autosave thread failed unexpectedly".into()));
            self.written(state, now, result);
        }
    }

    fn written(&mut self, state: &mut EditorState, now: f64, result: Result<(), String>) {
        match result {
            Ok(()) => self.failure_reported = false,
            Err(e) => {
                // Written again at the next tick, even if unchanged.
                self.last_written = None;
                self.report(state, now, format!("Autosave failed: {e}"));
            }
        }
    }

    /// Shows `message` unless a failure was already reported.
    fn report(&mut self, state: &mut EditorState, now: f64, message: String) {
        if !self.failure_reported {
            log::warn!("{message}");
            state.toast(now, message, true);
            self.failure_reported = true;
        }
    }

    /// Removes this session's recovery file (after the write in flight).
    /// A found file the user has not answered is left alone.
    pub fn remove(&mut self, state: &mut EditorState, now: f64) {
        self.finish_write(state, now);
        if self.owns_file {
            self.delete_file(state, now);
        }
        self.owns_file = false;
        self.last_written = None;
    }

    fn delete_file(&mut self, state: &mut EditorState, now: f64) {
        match std::fs::remove_file(&self.file) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => state.toast(
                now,
                format!(
                    "{}: cannot remove the recovery file: {e}",
                    self.file.display()
                ),
                true,
            ),
        }
    }

    /// The prompt, while a found file awaits an answer; the answer when
    /// one of its buttons was clicked this frame.
    pub fn prompt(&mut self, ctx: &egui::Context) -> Option<Answer> {
        let offer = self.offer.as_ref()?;
        let mut answer = None;
        egui::Modal::new(egui::Id::unique("ubershade recovery")).show(ctx, |ui| {
            ui.heading("Recover unsaved work?");
            offer.describe(ui, &self.file);
            ui.horizontal(|ui| {
                if offer.loading {
                    ui.spinner();
                    ui.label("Recovering…");
                    return;
                }
                if ui
                    .add_enabled(offer.found.is_ok(), egui::Button::new("Recover"))
                    .clicked()
                {
                    answer = Some(Answer::Recover);
                }
                if ui.button("Discard").clicked() {
                    answer = Some(Answer::Discard);
                }
            });
        });
        answer
    }

    /// Recover was clicked and its load started.
    pub fn recovering(&mut self) {
        if let Some(offer) = &mut self.offer {
            offer.loading = true;
        }
    }

    /// The recovered scene is the working scene: the file is now this
    /// session's, rewritten at the next autosave and removed on a clean exit.
    pub fn recovered(&mut self) {
        self.offer = None;
        self.owns_file = true;
        self.last_written = None;
    }

    /// The recovery load failed: the prompt comes back with the reason.
    pub fn recovery_failed(&mut self, reason: String) {
        self.offer = Some(Offer::of(&self.file, Some(reason)));
    }

    /// Discard was clicked: the found file is removed.
    pub fn discard_found(&mut self, state: &mut EditorState, now: f64) {
        self.offer = None;
        self.delete_file(state, now);
    }
}

/// Creates `dir` if needed and writes `text` to `path` atomically.
fn write_file(dir: &Path, path: &Path, text: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?;
    write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
}

#[cfg(test)]
#[path = "tests/recovery.rs"]
mod tests;
