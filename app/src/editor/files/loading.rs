//! File handling of the editor: loading models, scenes and textures off the
//! UI thread ([`Loader`]), choosing what a dropped or command-line path
//! opens ([`request_for_path`]), native file dialogs ([`pick_model`] and
//! friends, through rfd), and the path field offered when no dialog exists
//! ([`path_field`]).
//!
//! # When is there no native dialog?
//! rfd's Linux backend asks the XDG desktop portal over D-Bus and falls back
//! to `zenity`; when both fail it returns `None`, exactly as if the user had
//! cancelled. The dialog functions therefore report
//! [`DialogResult::Unavailable`]:
//! - without trying, when `UBERSHADE_NO_DIALOG=1` is set, or (Linux/BSD)
//!   when there is neither a D-Bus session (`DBUS_SESSION_BUS_ADDRESS`
//!   unset and no `$XDG_RUNTIME_DIR/bus`) nor a `zenity` on `PATH` with a
//!   display (`DISPLAY` / `WAYLAND_DISPLAY`);
//! - after trying, when rfd answers `None` within [`INSTANT_ANSWER`]: no
//!   person cancels a dialog that fast, so the dialog never appeared.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::time::{Duration, Instant};

use eframe::egui;
use ubershade_renderer::loading::{LoadProgress, TextureLimits};
use ubershade_renderer::scene::{Scene, TextureImage};

use crate::editor::inspector::TextureSlotRef;
use crate::editor::windows::text_field::labelled_text_field;
use crate::scene_paths::absolutize_mesh_sources;
use ubershade_renderer::loading::lowercase_extension;

/// What to load.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadRequest {
    /// An OBJ, opened into a studio scene ([`ubershade_renderer::builtin::obj_scene`]).
    Model(PathBuf),
    /// A `.ron` scene file.
    Scene(PathBuf),
    /// The autosave in a recovery file ([`super::recovery`]).
    Recovery(PathBuf),
    /// An image for one texture slot of material `material`.
    Texture {
        path: PathBuf,
        material: usize,
        slot: TextureSlotRef,
    },
}

impl LoadRequest {
    /// The file the request reads.
    pub fn path(&self) -> &Path {
        match self {
            LoadRequest::Model(path) | LoadRequest::Scene(path) | LoadRequest::Recovery(path) => {
                path
            }
            LoadRequest::Texture { path, .. } => path,
        }
    }

    /// What the status bar says while it loads.
    pub fn label(&self) -> String {
        let name = file_label(self.path());
        match self {
            LoadRequest::Model(_) => format!("Loading model {name}"),
            LoadRequest::Scene(_) => format!("Loading scene {name}"),
            LoadRequest::Recovery(_) => format!("Recovering from {name}"),
            LoadRequest::Texture { .. } => format!("Loading texture {name}"),
        }
    }
}

/// How a load ended.
// A scene is large, but an outcome is made once per load and moved once.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum LoadOutcome {
    /// A model or scene file became a scene. OBJ paths in
    /// `scene.mesh_sources` are absolute, so the scene can be saved anywhere.
    Scene {
        scene: Scene,
        path: PathBuf,
        /// Non-fatal problems (missing textures, …), each naming its file.
        warnings: Vec<String>,
    },
    /// The scene of a recovery file (`path`), with its OBJ paths absolute;
    /// `scene_path` is the `.ron` file it belongs to.
    Recovered {
        scene: Scene,
        scene_path: Option<PathBuf>,
        path: PathBuf,
    },
    /// A decoded texture for `slot` of material `material`.
    Texture {
        image: TextureImage,
        material: usize,
        slot: TextureSlotRef,
        path: PathBuf,
        /// Non-fatal problems (downscaled, truncated), each naming the file.
        warnings: Vec<String>,
    },
    /// The load failed; `error` names the file and the cause.
    Failed { path: PathBuf, error: String },
    /// [`Loader::cancel`] stopped the load.
    Cancelled,
}

/// The job in flight.
struct Job {
    label: String,
    path: PathBuf,
    receiver: Receiver<LoadOutcome>,
    /// Set on cancel or replace; the thread then drops its result.
    cancelled: Arc<AtomicBool>,
    /// What the load reports; cancelling it stops the load's thread at its
    /// next cancel point (also in the middle of an OBJ's parse).
    progress: Arc<LoadProgress>,
    started: Instant,
}

/// Runs one load at a time on a background thread.
///
/// A cancelled or replaced job's thread stops at the load's next cancel
/// point ([`LoadProgress::check`]) and its result is dropped.
#[derive(Default)]
pub struct Loader {
    /// What textures are decoded within: the editor sets the GPU's limits
    /// once its renderer exists (see [`TextureLimits::for_device`]).
    pub limits: TextureLimits,
    job: Option<Job>,
    /// An outcome to hand out on the next [`Loader::poll`] (cancel, spawn failure).
    pending: Option<LoadOutcome>,
    /// When the job of the last outcome [`Loader::poll`] gave started.
    last_started: Option<Instant>,
}

impl Loader {
    /// An idle loader.
    pub fn new() -> Self {
        Loader::default()
    }

    /// Starts `request`. A job already running is cancelled and gives no outcome.
    pub fn start(&mut self, request: LoadRequest) {
        let label = request.label();
        let path = request.path().to_path_buf();
        let limits = self.limits;
        let progress = Arc::new(LoadProgress::new());
        let reported = progress.clone();
        self.start_job(label, path, progress, move || {
            run_request_progress(request, &limits, &reported)
        });
    }

    /// Starts `work` on a thread; a panic in it becomes [`LoadOutcome::Failed`].
    fn start_job<F>(&mut self, label: String, path: PathBuf, progress: Arc<LoadProgress>, work: F)
    where
        F: FnOnce() -> LoadOutcome + Send + 'static,
    {
        self.drop_job();
        self.pending = None;
        let (sender, receiver) = mpsc::channel();
        let cancelled = Arc::new(AtomicBool::new(false));
        let flag = cancelled.clone();
        let thread_path = path.clone();
        let spawned = std::thread::Builder::new()
            .name("ubershade loader".into())
            .spawn(move || {
                let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
                let outcome = result.unwrap_or_else(|payload| LoadOutcome::Failed {
                    error: format!(
                        "{}: the loader failed unexpectedly ({})",
                        thread_path.display(),
                        panic_message(payload.as_ref())
                    ),
                    path: thread_path,
                });
                if !flag.load(Ordering::Acquire) {
                    // The receiver is gone when the job was replaced.
                    let _ = sender.send(outcome);
                }
            });
        match spawned {
            Ok(_) => {
                self.job = Some(Job {
                    label,
                    path,
                    receiver,
                    cancelled,
                    progress,
                    started: Instant::now(),
                })
            }
            Err(e) => {
                self.pending = Some(LoadOutcome::Failed {
                    error: format!("{}: cannot start a loading thread: {e}", path.display()),
                    path,
                })
            }
        }
    }

    /// The finished outcome, if any; never blocks.
    pub fn poll(&mut self) -> Option<LoadOutcome> {
        if let Some(outcome) = self.pending.take() {
            return Some(outcome);
        }
        let job = self.job.as_ref()?;
        let outcome = match job.receiver.try_recv() {
            Ok(outcome) => outcome,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => LoadOutcome::Failed {
                error: format!(
                    "{}: the loading thread ended without a result",
                    job.path.display()
                ),
                path: job.path.clone(),
            },
        };
        self.last_started = self.job.take().map(|job| job.started);
        Some(outcome)
    }

    /// When the load whose outcome [`Loader::poll`] gave last started (the
    /// editor reports the time from there to the first frame).
    pub fn last_started(&self) -> Option<Instant> {
        self.last_started
    }

    /// Cancels the running job: the next [`Loader::poll`] gives
    /// [`LoadOutcome::Cancelled`] and the job's result, if it still comes,
    /// is dropped. Does nothing when idle.
    pub fn cancel(&mut self) {
        if self.drop_job() {
            self.pending = Some(LoadOutcome::Cancelled);
        }
    }

    /// What is loading (with the stage it is in) and its progress, a
    /// fraction in `0..=1`.
    pub fn busy(&self) -> Option<(String, f32)> {
        self.job.as_ref().map(|job| {
            let stage = job.progress.stage();
            let label = if stage.is_empty() {
                job.label.clone()
            } else {
                format!("{}: {stage}", job.label)
            };
            (label, job.progress.fraction())
        })
    }

    /// Drops the running job, telling its thread; whether there was one.
    fn drop_job(&mut self) -> bool {
        match self.job.take() {
            Some(job) => {
                job.cancelled.store(true, Ordering::Release);
                job.progress.cancel();
                true
            }
            None => false,
        }
    }
}

/// The work of one request: what the loader thread runs (the corpus test
/// calls it directly, so the editor path is the one tested).
pub fn run_request(request: LoadRequest, limits: &TextureLimits) -> LoadOutcome {
    run_request_progress(request, limits, &LoadProgress::new())
}

/// [`run_request`], reporting to `progress` (models and scenes) and
/// stopping when it is cancelled.
pub fn run_request_progress(
    request: LoadRequest,
    limits: &TextureLimits,
    progress: &LoadProgress,
) -> LoadOutcome {
    let failed = |path: PathBuf, error: ubershade_renderer::RendererError| LoadOutcome::Failed {
        path,
        error: error.to_string(),
    };
    match request {
        LoadRequest::Model(path) => {
            match ubershade_renderer::builtin::obj_scene_progress(&path, limits, progress) {
                Ok((mut scene, warnings)) => {
                    absolutize_mesh_sources(&mut scene, Path::new("."));
                    LoadOutcome::Scene {
                        scene,
                        path,
                        warnings,
                    }
                }
                Err(e) => failed(path, e),
            }
        }
        LoadRequest::Scene(path) => {
            match ubershade_renderer::scene_file::load_scene_progress(&path, limits, progress) {
                Ok((mut scene, warnings)) => {
                    let base = path.parent().unwrap_or(Path::new("."));
                    absolutize_mesh_sources(&mut scene, base);
                    LoadOutcome::Scene {
                        scene,
                        path,
                        warnings,
                    }
                }
                Err(e) => failed(path, e),
            }
        }
        LoadRequest::Recovery(path) => match crate::editor::document::recovery::load(&path) {
            Ok((scene, scene_path)) => LoadOutcome::Recovered {
                scene,
                scene_path,
                path,
            },
            Err(error) => LoadOutcome::Failed { path, error },
        },
        LoadRequest::Texture {
            path,
            material,
            slot,
        } => {
            let mut warnings = Vec::new();
            match ubershade_renderer::loading::load_texture(&path, limits, &mut warnings) {
                Ok(image) => LoadOutcome::Texture {
                    image,
                    material,
                    slot,
                    path,
                    warnings,
                },
                Err(e) => failed(path, e),
            }
        }
    }
}

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown cause".into())
}

/// The file name of `path`, or the whole path when it has none.
fn file_label(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Image extensions a texture slot accepts (lower case).
pub const IMAGE_EXTENSIONS: [&str; 6] = ["png", "jpg", "jpeg", "hdr", "bmp", "tga"];

/// Whether `path` has one of [`IMAGE_EXTENSIONS`] (any case).
pub fn is_image_path(path: &Path) -> bool {
    lowercase_extension(path).is_some_and(|e| IMAGE_EXTENSIONS.contains(&e.as_str()))
}

/// What a dropped or command-line path opens: `.obj` a model, `.ron` a
/// scene (any case). Images and anything else give `None`; the caller maps
/// images ([`is_image_path`]) onto the selected material.
pub fn request_for_path(path: &Path) -> Option<LoadRequest> {
    match lowercase_extension(path)?.as_str() {
        "obj" => Some(LoadRequest::Model(path.to_path_buf())),
        "ron" => Some(LoadRequest::Scene(path.to_path_buf())),
        _ => None,
    }
}

/// What a file dialog gave.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DialogResult {
    Picked(PathBuf),
    Cancelled,
    /// No native dialog could be shown; the reason says why. Offer [`path_field`].
    Unavailable(String),
}

/// A `None` from rfd faster than this means no dialog was shown.
pub const INSTANT_ANSWER: Duration = Duration::from_millis(50);

/// Why no native dialog can be shown, when that is known without trying.
pub fn dialog_unavailable_reason() -> Option<String> {
    if std::env::var("UBERSHADE_NO_DIALOG").is_ok_and(|v| v == "1") {
        return Some("file dialogs are turned off (UBERSHADE_NO_DIALOG=1)".into());
    }
    if cfg!(all(unix, not(target_os = "macos"), not(target_os = "ios"))) {
        let bus = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some()
            || std::env::var_os("XDG_RUNTIME_DIR")
                .is_some_and(|dir| Path::new(&dir).join("bus").exists());
        let display =
            std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
        let zenity = display && on_path("zenity");
        if !(bus || zenity) {
            return Some(
                "no file dialog: there is no D-Bus session for the desktop portal and no zenity"
                    .into(),
            );
        }
    }
    None
}

/// Whether an executable `name` is in a folder of `PATH`.
fn on_path(name: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(name).is_file()))
}

/// Runs a dialog and classifies its answer (see the module docs).
fn run_dialog(show: impl FnOnce() -> Option<PathBuf>) -> DialogResult {
    if let Some(reason) = dialog_unavailable_reason() {
        return DialogResult::Unavailable(reason);
    }
    let started = Instant::now();
    classify(show(), started.elapsed())
}

/// A dialog's answer after `elapsed`.
fn classify(answer: Option<PathBuf>, elapsed: Duration) -> DialogResult {
    match answer {
        Some(path) => DialogResult::Picked(path),
        None if elapsed < INSTANT_ANSWER => DialogResult::Unavailable(
            "no file dialog appeared: neither the desktop portal nor zenity answered".into(),
        ),
        None => DialogResult::Cancelled,
    }
}

/// A dialog starting in the current directory.
fn dialog(title: &str) -> rfd::FileDialog {
    let dialog = rfd::FileDialog::new().set_title(title);
    match std::env::current_dir() {
        Ok(dir) => dialog.set_directory(dir),
        Err(_) => dialog,
    }
}

/// Adds `.extension` to a saved path that has no extension.
fn with_extension(result: DialogResult, extension: &str) -> DialogResult {
    match result {
        DialogResult::Picked(path) if path.extension().is_none() => {
            DialogResult::Picked(path.with_extension(extension))
        }
        other => other,
    }
}

/// Open model…: an OBJ file.
pub fn pick_model() -> DialogResult {
    run_dialog(|| {
        dialog("Open model")
            .add_filter("Wavefront OBJ", &["obj", "OBJ"])
            .pick_file()
    })
}

/// Open scene…: a `.ron` scene file.
pub fn pick_scene() -> DialogResult {
    run_dialog(|| {
        dialog("Open scene")
            .add_filter("ubershade scene", &["ron"])
            .pick_file()
    })
}

/// Load… on a texture slot: an image file.
pub fn pick_texture() -> DialogResult {
    run_dialog(|| {
        dialog("Load texture")
            .add_filter("Image", &IMAGE_EXTENSIONS)
            .pick_file()
    })
}

/// Environment → File…: an equirectangular `.hdr` or `.exr` file.
pub fn pick_environment() -> DialogResult {
    run_dialog(|| {
        dialog("Open environment")
            .add_filter("HDR environment", &["hdr", "HDR", "exr", "EXR"])
            .pick_file()
    })
}

/// Save scene as…: a `.ron` path (the extension is added when missing).
pub fn pick_save_scene(default_name: &str) -> DialogResult {
    let result = run_dialog(|| {
        dialog("Save scene")
            .add_filter("ubershade scene", &["ron"])
            .set_file_name(default_name)
            .save_file()
    });
    with_extension(result, "ron")
}

/// Export screenshot…: a `.png` (as shown) or `.exr` (linear radiance)
/// path; `.png` is added when the extension is missing.
pub fn pick_save_screenshot() -> DialogResult {
    let result = run_dialog(|| {
        dialog("Export screenshot")
            .add_filter("PNG image (as shown)", &["png"])
            .add_filter("OpenEXR (linear radiance, 32-bit float)", &["exr"])
            .set_file_name("screenshot.png")
            .save_file()
    });
    with_extension(result, "png")
}

/// The path typed in a path field: trimmed, `~/` expanded; `None` if empty.
pub fn parse_path_text(text: &str) -> Option<PathBuf> {
    let text = text.trim();
    if text.is_empty() {
        return None;
    }
    if let Some(rest) = text.strip_prefix("~/")
        && let Some(home) = std::env::var_os("HOME")
    {
        return Some(Path::new(&home).join(rest));
    }
    Some(PathBuf::from(text))
}

/// The fallback for [`DialogResult::Unavailable`]: `label`, a text field and
/// an Open button. Gives the path when Open is clicked or Enter is pressed
/// in a non-empty field. `take_focus` gives the field the keyboard (on the
/// prompt's first frame, so the user can type at once).
pub fn path_field(
    ui: &mut egui::Ui,
    label: &str,
    text: &mut String,
    take_focus: bool,
) -> Option<PathBuf> {
    ui.horizontal(|ui| {
        let field = labelled_text_field(ui, label, text, ("path to a file", 280.0));
        if take_focus {
            field.request_focus();
        }
        let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        let clicked = ui.button("Open").clicked();
        if entered || clicked {
            parse_path_text(text)
        } else {
            None
        }
    })
    .inner
}

#[cfg(test)]
#[path = "tests/loading.rs"]
mod tests;
