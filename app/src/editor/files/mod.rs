//! The editor's files: opening and saving scenes (dialogs, drops, recent
//! files: `actions.rs`), loading OBJ/MTL, textures and environments off the
//! UI thread (`loading.rs`), screenshot export (`screenshot.rs`) and the
//! per-user folders (`user_dirs.rs`).

pub mod actions;
pub mod loading;
pub mod screenshot;
pub mod user_dirs;
