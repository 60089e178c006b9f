//! Paths inside a loaded scene: the rewrite of its relative OBJ paths as
//! absolute ones, shared by the command line (`commands::open_file`), the
//! editor's loader and its recovery files.

use std::path::Path;

use ubershade_renderer::scene::{MeshSource, Scene};

/// Rewrites relative OBJ paths (relative to `base`) as absolute ones, so
/// the scene can be saved (or autosaved) anywhere. The file was just read,
/// so its canonical path (no `..`) is used; where that fails, the plain
/// absolute one.
pub fn absolutize_mesh_sources(scene: &mut Scene, base: &Path) {
    for source in &mut scene.mesh_sources {
        let MeshSource::Obj { path, .. } = source else {
            continue;
        };
        let joined = base.join(&*path);
        if let Ok(full) = std::fs::canonicalize(&joined).or_else(|_| std::path::absolute(&joined)) {
            *path = full.to_string_lossy().into_owned();
        }
    }
}
