//! The material library: built-in presets ([`presets`]) and the user's
//! materials, one RON file each in the library folder ([`store`], see
//! `docs/library.md`), shown with preview spheres ([`preview`]) in the
//! Library window ([`panel`], View → Library…); and Ctrl+C / Ctrl+V of the
//! selected object's material ([`clipboard`]). Every change to the document
//! goes through [`EditorState`]: the material through
//! [`EditorState::set_material`] (one `Edit::Material`), a texture it
//! brings through [`EditorState::add_texture`].
//!
//! # Where
//! `$UBERSHADE_LIBRARY_DIR` when set. Otherwise, on Linux and the BSDs,
//! the XDG data folder: `$XDG_DATA_HOME/ubershade/library`, by default
//! `~/.local/share/ubershade/library`; elsewhere `library` in eframe's
//! storage folder for the app (as the recovery file's folder is found).

pub mod clipboard;
pub mod panel;
pub mod presets;
pub mod preview;
pub mod store;
#[cfg(test)]
mod tests;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::material_models::Param;
use ubershade_renderer::scene::TextureImage;

pub use panel::LibraryPanel;
use store::StoredMaterial;

use crate::editor::document::state::EditorState;
use crate::editor::files::user_dirs::{BaseDir, user_dir};

/// Overrides [`library_dir`].
pub const LIBRARY_DIR_ENV: &str = "UBERSHADE_LIBRARY_DIR";

/// The per-user library folder (see the module docs), or `None` when the
/// platform names none (no home folder).
pub fn library_dir() -> Option<PathBuf> {
    user_dir(LIBRARY_DIR_ENV, BaseDir::Data, "library")
}

/// Where an entry comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// Built into the binary: read-only.
    Preset,
    /// A file of the library folder.
    User(PathBuf),
}

/// One material of the library.
#[derive(Clone, Debug)]
pub struct Entry {
    pub origin: Origin,
    pub stored: StoredMaterial,
}

impl Entry {
    pub fn name(&self) -> &str {
        &self.stored.material.name
    }
}

/// The presets and the library folder's materials, with one line per file
/// that did not load.
#[derive(Debug, Default)]
pub struct Library {
    pub entries: Vec<Entry>,
    pub errors: Vec<String>,
}

impl Library {
    /// The presets, then `dir`'s materials (none without a folder).
    pub fn load(dir: Option<&Path>, limits: &TextureLimits) -> Library {
        let (presets, mut errors) = presets::presets(limits);
        let mut entries: Vec<Entry> = presets
            .into_iter()
            .map(|stored| Entry {
                origin: Origin::Preset,
                stored,
            })
            .collect();
        if let Some(dir) = dir {
            let (user, user_errors) = store::load_dir(dir, limits);
            errors.extend(user_errors);
            entries.extend(user.into_iter().map(|(path, stored)| Entry {
                origin: Origin::User(path),
                stored,
            }));
        }
        Library { entries, errors }
    }
}

/// Material `index` of the document with only the textures it names
/// (renumbered from 0).
pub fn stored_from_scene(state: &EditorState, index: usize) -> Option<StoredMaterial> {
    let mut material = state.scene.materials.get(index)?.clone();
    let mut textures: Vec<TextureImage> = Vec::new();
    let mut mapped: HashMap<usize, usize> = HashMap::new();
    for slot in Param::texture_slots() {
        let Some(id) = material.texture(slot) else {
            continue;
        };
        let local = match mapped.get(&id) {
            Some(local) => Some(*local),
            None => state.scene.textures.get(id).map(|image| {
                textures.push(image.clone());
                mapped.insert(id, textures.len() - 1);
                textures.len() - 1
            }),
        };
        material.set_texture(slot, local);
    }
    Some(StoredMaterial { material, textures })
}

/// Writes `stored` over document material `target` through
/// [`EditorState::set_material`]; each texture it names is the document's
/// equal one, or added ([`EditorState::add_texture`]) first.
pub fn apply_stored(state: &mut EditorState, target: usize, stored: &StoredMaterial) {
    let mut material = stored.material.clone();
    let mut mapped: HashMap<usize, usize> = HashMap::new();
    for slot in Param::texture_slots() {
        let Some(id) = material.texture(slot) else {
            continue;
        };
        let scene_id = match (mapped.get(&id), stored.textures.get(id)) {
            (Some(scene_id), _) => Some(*scene_id),
            (None, Some(image)) => {
                let existing = state.scene.textures.iter().position(|t| t == image);
                let scene_id = existing.unwrap_or_else(|| state.add_texture(image.clone()));
                mapped.insert(id, scene_id);
                Some(scene_id)
            }
            (None, None) => None,
        };
        material.set_texture(slot, scene_id);
    }
    state.set_material(target, material);
}
