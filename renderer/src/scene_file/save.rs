//! The save side of the scene format: a runtime [`Scene`] back to a
//! [`SceneFile`] ([`SceneFile::from_scene`]) and to RON on disk
//! ([`save_scene`]), written atomically ([`write_atomic`]).
//!
//! # Nothing lost
//! [`write_atomic`] (in `save/atomic.rs`) writes a temporary file beside
//! the target, syncs it and renames it over the target, so the target is
//! always either the old or the new content, never a mix. [`save_scene`]
//! also keeps one backup: the file it replaces becomes `<name>.bak`
//! (`scene.ron.bak`), written the same way, after the new content is safely
//! in its temporary file and before that file is renamed. At every moment
//! of a save `<name>` exists with the previous or the new content; a
//! failure leaves it as it was.
//!
//! # Paths
//! Texture and OBJ references are written relative to the scene file's
//! folder when the two share at least one folder below the root (`..` steps
//! included), and absolute otherwise ([`relative_path`]). Paths are compared
//! lexically after [`std::path::absolute`]; symlinks are not resolved.
//!
//! A relative [`TextureSource::File`] is taken as relative to the current
//! directory (that is how the loaders record them). A relative OBJ path in
//! [`Scene::mesh_sources`] is ambiguous: [`crate::scene_file::load_scene`]
//! keeps it relative to the scene it came from, [`crate::builtin::place_obj`]
//! relative to the current directory. It is kept as written when the file
//! exists relative to the new scene's folder, else resolved against the
//! current directory when it exists there, else kept as written.

use std::path::{Component, Path, PathBuf};

use glam::EulerRot;

use super::{MaterialFile, ObjectFile, SceneFile};
use crate::error::{RendererError, Result};
use crate::material_models::Param;

mod atomic;
use crate::scene::{Material, MeshSource, Scene, TextureId, TextureSource};
pub use atomic::write_atomic;
use atomic::{output_error, replace_keeping_backup};

/// Largest element difference allowed between an object's transform and its
/// translation / rotation / scale decomposition (shear cannot be written).
const DECOMPOSITION_TOLERANCE: f32 = 1e-3;

impl SceneFile {
    /// The file form of `scene`; paths are made relative to `base_dir`
    /// (the folder the scene file will live in) where possible.
    ///
    /// Fails when the scene cannot be written faithfully: a mesh without a
    /// recorded source, a texture id out of range, or a transform with shear.
    pub fn from_scene(scene: &Scene, base_dir: &Path) -> Result<SceneFile> {
        scene_file_of(scene, base_dir).map_err(|reason| {
            RendererError::InvalidParameter(format!(
                "scene {:?} cannot be saved: {reason}",
                scene.name
            ))
        })
    }
}

/// Writes `scene` as pretty RON to `path`, atomically. When `path` already
/// holds something else, that previous version becomes `<name>.bak`
/// (replacing an older backup); see the module docs for the order of steps.
pub fn save_scene(scene: &Scene, path: &Path) -> Result<()> {
    let base = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let file =
        scene_file_of(scene, base).map_err(|r| output_error(path, format!("cannot save: {r}")))?;
    let text = ron::ser::to_string_pretty(&file, ron::ser::PrettyConfig::default())
        .map_err(|e| output_error(path, format!("cannot serialize the scene: {e}")))?;
    replace_keeping_backup(path, text.as_bytes())
}

/// `path` relative to the folder `base` when they share a folder below the
/// root, else `path` made absolute. Both are made absolute against the
/// current directory first and compared lexically (`.` and `..` folded).
pub fn relative_path(path: &Path, base: &Path) -> PathBuf {
    let (Ok(path), Ok(base)) = (std::path::absolute(path), std::path::absolute(base)) else {
        return path.to_path_buf();
    };
    let (path, base) = (normalize(&path), normalize(&base));
    let path_parts: Vec<Component> = path.components().collect();
    let base_parts: Vec<Component> = base.components().collect();
    let common = path_parts
        .iter()
        .zip(&base_parts)
        .take_while(|(a, b)| a == b)
        .count();
    let shares_folder = path_parts[..common]
        .iter()
        .any(|c| matches!(c, Component::Normal(_)));
    if !shares_folder {
        return path;
    }
    let mut relative = PathBuf::new();
    for _ in common..base_parts.len() {
        relative.push("..");
    }
    for part in &path_parts[common..] {
        relative.push(part);
    }
    relative
}

/// Folds `.` and `..` lexically (`..` above the root stays at the root).
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// A path as a scene file writes it (forward slashes are not forced).
fn path_text(path: &Path) -> String {
    path.to_string_lossy().into_owned()
}

/// The OBJ reference of a mesh source, see the module docs.
fn obj_reference(path: &str, base: &Path) -> String {
    let written = Path::new(path);
    if written.is_absolute() {
        return path_text(&relative_path(written, base));
    }
    if base.join(written).is_file() {
        return path.to_owned();
    }
    if written.is_file() {
        return path_text(&relative_path(written, base));
    }
    path.to_owned()
}

/// The texture reference of texture `id`.
fn texture_reference(
    scene: &Scene,
    base: &Path,
    material: &Material,
    id: Option<TextureId>,
) -> std::result::Result<Option<String>, String> {
    let Some(id) = id else {
        return Ok(None);
    };
    let image = scene.textures.get(id).ok_or_else(|| {
        format!(
            "material {:?} names texture {id}, but the scene has {} textures",
            material.name,
            scene.textures.len()
        )
    })?;
    Ok(Some(match &image.source {
        TextureSource::Builtin(name) => format!("builtin:{name}"),
        TextureSource::File(path) => path_text(&relative_path(path, base)),
    }))
}

fn material_file(
    scene: &Scene,
    base: &Path,
    material: &Material,
) -> std::result::Result<MaterialFile, String> {
    MaterialFile::of_material(material, &material.name, |_, id| {
        texture_reference(scene, base, material, id)
    })
}

impl MaterialFile {
    /// The file form of `material` under `name`: model, variant, every value
    /// and the non-default slot scales; each texture slot's reference comes
    /// from `reference(slot, its texture id)` (the caller decides the paths:
    /// a scene file's relative ones, a library's copies).
    pub fn of_material(
        material: &Material,
        name: &str,
        mut reference: impl FnMut(
            Param,
            Option<crate::scene::TextureId>,
        ) -> std::result::Result<Option<String>, String>,
    ) -> std::result::Result<MaterialFile, String> {
        let mut file = MaterialFile {
            name: name.to_owned(),
            model: material.model,
            variant: material.variant,
            multiscatter: material.multiscatter,
            ..MaterialFile::default()
        };
        for param in Param::ALL {
            file.set(param, material.get(param));
        }
        for slot in Param::texture_slots() {
            let path = reference(slot, material.texture(slot))?;
            file.textures.set(slot, path);
            if material.scale(slot) != slot.spec().default_scale {
                file.scales
                    .insert(slot.name().to_owned(), material.scale(slot));
            }
        }
        Ok(file)
    }
}

fn object_file(object: &crate::scene::SceneObject) -> std::result::Result<ObjectFile, String> {
    let (scale, rotation, translation) = object.transform.to_scale_rotation_translation();
    let (y, x, z) = rotation.to_euler(EulerRot::YXZ);
    let file = ObjectFile {
        name: object.name.clone(),
        mesh: object.mesh,
        material: object.material,
        translation: translation.to_array(),
        rotation_degrees: [x, y, z].map(f32::to_degrees),
        scale: scale.to_array(),
    };
    let rebuilt = file.transform();
    let extent = object
        .transform
        .abs()
        .to_cols_array()
        .into_iter()
        .fold(1.0f32, f32::max);
    let worst = (rebuilt - object.transform)
        .abs()
        .to_cols_array()
        .into_iter()
        .fold(0.0f32, f32::max);
    if !(worst <= DECOMPOSITION_TOLERANCE * extent) {
        return Err(format!(
            "object {:?} has a transform that is not translation · rotation · scale \
             (shear, a zero scale or non-finite values), which a scene file cannot hold",
            object.name
        ));
    }
    Ok(file)
}

fn scene_file_of(scene: &Scene, base: &Path) -> std::result::Result<SceneFile, String> {
    if scene.mesh_sources.len() != scene.meshes.len() {
        return Err(format!(
            "it has {} meshes but {} recorded mesh sources",
            scene.meshes.len(),
            scene.mesh_sources.len()
        ));
    }
    let meshes = scene
        .mesh_sources
        .iter()
        .map(|source| match source {
            MeshSource::Obj { path, index } => MeshSource::Obj {
                path: obj_reference(path, base),
                index: *index,
            },
            other => other.clone(),
        })
        .collect();
    let materials = scene
        .materials
        .iter()
        .map(|m| material_file(scene, base, m))
        .collect::<std::result::Result<_, _>>()?;
    let objects = scene
        .objects
        .iter()
        .map(object_file)
        .collect::<std::result::Result<_, _>>()?;
    Ok(SceneFile {
        name: scene.name.clone(),
        meshes,
        materials,
        objects,
        lights: scene.lights.clone(),
        light_cloud: scene.light_cloud,
        camera: scene.camera,
        ambient: scene.ambient,
        background: scene.background,
        environment: scene.environment.clone().map(|mut environment| {
            if let crate::environment::EnvironmentSource::File(path) = &mut environment.source {
                *path = relative_path(path, base);
            }
            environment
        }),
        view: scene.view,
    })
}

#[cfg(test)]
#[path = "tests/save.rs"]
mod tests;
