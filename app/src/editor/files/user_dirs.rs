//! The editor's per-user folders: an environment variable that overrides
//! the folder, else on Linux and the BSDs the XDG base directory (an
//! absolute `$XDG_<KIND>_HOME`, by default `~/.local/<kind>`) with
//! `ubershade/` under it, else eframe's storage folder for the app. Used by
//! the recovery file (state) and the material library (data).

use std::path::PathBuf;

/// The folder name under the XDG base directory (and eframe's app id).
pub const APP_FOLDER: &str = "ubershade";

/// An XDG base directory kind.
#[derive(Clone, Copy, Debug)]
pub enum BaseDir {
    /// `$XDG_STATE_HOME`, `~/.local/state`.
    State,
    /// `$XDG_DATA_HOME`, `~/.local/share`.
    Data,
}

/// The folder `sub` (empty for the app folder itself) under the app's
/// `base` folder, unless `override_env` names one; `None` when the
/// platform names none (no home folder).
pub fn user_dir(override_env: &str, base: BaseDir, sub: &str) -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os(override_env).filter(|d| !d.is_empty()) {
        return Some(PathBuf::from(dir));
    }
    let within = |dir: PathBuf| {
        if sub.is_empty() { dir } else { dir.join(sub) }
    };
    if cfg!(all(unix, not(target_os = "macos"), not(target_os = "ios"))) {
        let (variable, default) = match base {
            BaseDir::State => ("XDG_STATE_HOME", "state"),
            BaseDir::Data => ("XDG_DATA_HOME", "share"),
        };
        return std::env::var_os(variable)
            .map(PathBuf::from)
            .filter(|p| p.is_absolute())
            .or_else(|| std::env::home_dir().map(|home| home.join(".local").join(default)))
            .map(|dir| within(dir.join(APP_FOLDER)));
    }
    eframe::storage_dir(APP_FOLDER).map(within)
}
