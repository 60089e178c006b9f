//! What a scene file refers to, resolved: its textures (built-in or
//! files relative to the scene's folder, each decoded once:
//! [`TextureTable`]) and its environment's file.

use std::collections::HashMap;
use std::path::Path;

use crate::error::{RendererError, Result};
use crate::loading::{self, TextureLimits};
use crate::procedural;
use crate::scene::{TextureId, TextureImage};

/// Resolves texture references to decoded images, each decoded once.
pub(super) struct TextureTable<'a> {
    pub(super) base: &'a Path,
    pub(super) images: Vec<TextureImage>,
    pub(super) by_reference: HashMap<String, TextureId>,
    pub(super) limits: TextureLimits,
    pub(super) warnings: Vec<String>,
}

impl TextureTable<'_> {
    pub(super) fn resolve(&mut self, reference: &Option<String>) -> Result<Option<TextureId>> {
        let Some(reference) = reference else {
            return Ok(None);
        };
        if let Some(id) = self.by_reference.get(reference) {
            return Ok(Some(*id));
        }
        let image = match reference.strip_prefix("builtin:") {
            Some(name) => {
                procedural::builtin_texture(name).ok_or_else(|| RendererError::Texture {
                    path: reference.clone(),
                    reason: format!(
                        "no built-in texture named {name:?} (known: {})",
                        procedural::BUILTIN_TEXTURES.join(", ")
                    ),
                })?
            }
            None => {
                loading::load_texture(&self.base.join(reference), &self.limits, &mut self.warnings)?
            }
        };
        let id = self.images.len();
        self.images.push(image);
        self.by_reference.insert(reference.clone(), id);
        Ok(Some(id))
    }
}

/// A texture error of scene file `origin`: names the scene file and the
/// reference as written (`{:?}`, so control characters are escaped).
pub(super) fn texture_in_scene(
    origin: &Path,
    reference: &Option<String>,
    e: RendererError,
) -> RendererError {
    let reference = reference.as_deref().unwrap_or_default();
    RendererError::load(origin, format!("texture {reference:?}: {e}"))
}

/// A scene file's environment, checked: its settings in range, a file
/// source's relative path resolved against the scene's folder `base` (as
/// textures and meshes are), and the file decoded once, so a bad one fails
/// the scene's load naming that file; the map travels in
/// `Environment::decoded`, so the renderer's upload does not decode it again.
pub(super) fn resolve_environment(
    mut environment: crate::environment::Environment,
    base: &Path,
    origin: &Path,
    limits: &TextureLimits,
    warnings: &mut Vec<String>,
) -> Result<crate::environment::Environment> {
    environment
        .validate()
        .map_err(|e| RendererError::load(origin, e))?;
    if let crate::environment::EnvironmentSource::File(path) = &mut environment.source {
        if path.is_relative() {
            *path = base.join(&*path);
        }
        let map = crate::environment::EnvironmentMap::load(path, limits, warnings)?;
        environment.decoded = crate::environment::DecodedMap::new(path.clone(), map);
    }
    Ok(environment)
}
