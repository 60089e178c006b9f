//! The built-in scenes of DESIGN.md §3.7 (`default`, `many-lights`,
//! `material-test`) and the bench's overdraw scene (`stacked-panels`, depth
//! complexity 6), embedded as RON in the binary, and the studio scene an
//! OBJ opens into.

use std::path::Path;

use glam::Mat4;

use crate::error::{RendererError, Result};
use crate::loading;
use crate::scene::{Light, MeshSource, Scene, SceneObject};
use crate::scene_file::SceneFile;
use crate::tangents;

/// `(name, RON source)` of every built-in scene.
pub const BUILTIN_SCENES: [(&str, &str); 4] = [
    ("default", include_str!("../../assets/scenes/default.ron")),
    (
        "many-lights",
        include_str!("../../assets/scenes/many-lights.ron"),
    ),
    (
        "material-test",
        include_str!("../../assets/scenes/material-test.ron"),
    ),
    (
        "stacked-panels",
        include_str!("../../assets/scenes/stacked-panels.ron"),
    ),
];

/// Names of the built-in scenes.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN_SCENES.iter().map(|(name, _)| *name).collect()
}

/// Builds a built-in scene by name.
pub fn builtin_scene(name: &str) -> Result<Scene> {
    let Some((_, source)) = BUILTIN_SCENES.iter().find(|(n, _)| *n == name) else {
        return Err(RendererError::InvalidParameter(format!(
            "unknown scene {name:?} (built-in scenes: {})",
            builtin_names().join(", ")
        )));
    };
    let origin = Path::new(name);
    SceneFile::parse(source, origin)?.build(Path::new("."), origin)
}

/// A neutral studio: a key, a fill and a rim light around the origin.
fn studio_lights() -> Vec<Light> {
    vec![
        Light {
            position: glam::Vec3::new(3.0, 4.0, 4.0),
            color: [1.0, 0.95, 0.9],
            intensity: 40.0,
            range: 60.0,
        },
        Light {
            position: glam::Vec3::new(-4.0, 2.0, 2.0),
            color: [0.6, 0.7, 1.0],
            intensity: 12.0,
            range: 60.0,
        },
        Light {
            position: glam::Vec3::new(0.0, 3.0, -5.0),
            color: [1.0, 1.0, 1.0],
            intensity: 18.0,
            range: 60.0,
        },
    ]
}

/// Replaces the scene's objects with the OBJ's, keeps its lights (or adds
/// the studio lights if it has none), and frames the camera on the model.
/// The model is scaled to a radius of 1.5 and centred, so lights fit any OBJ.
pub fn place_obj(scene: &mut Scene, path: &Path) -> Result<Vec<String>> {
    place_obj_with(scene, path, &loading::TextureLimits::default())
}

/// [`place_obj`] with textures decoded within `limits` (the GPU's).
pub fn place_obj_with(
    scene: &mut Scene,
    path: &Path,
    limits: &loading::TextureLimits,
) -> Result<Vec<String>> {
    place_obj_progress(scene, path, limits, &loading::LoadProgress::new())
}

/// [`place_obj_with`], reporting to `progress` (the OBJ's load, then the
/// tangent frames) and stopping when it is cancelled.
pub fn place_obj_progress(
    scene: &mut Scene,
    path: &Path,
    limits: &loading::TextureLimits,
    progress: &loading::LoadProgress,
) -> Result<Vec<String>> {
    let model = loading::load_obj_progress(path, limits, progress)?;
    let mut meshes = model.meshes;
    let total: u64 = meshes.iter().map(|m| m.triangle_count() as u64).sum();
    let mut done = 0u64;
    for mesh in &mut meshes {
        tangents::compute_seed(mesh);
        done += mesh.triangle_count() as u64;
        progress.report(loading::LoadStage::TANGENTS, done, total);
        progress.check()?;
    }
    let mut bounds: Option<(glam::Vec3, glam::Vec3)> = None;
    for (lo, hi) in meshes.iter().filter_map(|m| m.bounds()) {
        bounds = Some(match bounds {
            None => (lo, hi),
            Some((a, b)) => (a.min(lo), b.max(hi)),
        });
    }
    let (lo, hi) = bounds.ok_or_else(|| RendererError::load(path, "no vertices"))?;
    let radius = ((hi - lo).length() * 0.5).max(1e-6);
    let fit = Mat4::from_scale(glam::Vec3::splat(1.5 / radius))
        * Mat4::from_translation(-(lo + hi) * 0.5);
    scene.objects = meshes
        .iter()
        .enumerate()
        .map(|(i, mesh)| SceneObject {
            name: mesh.name.clone(),
            mesh: i,
            material: model.mesh_materials.get(i).copied().unwrap_or(0),
            transform: fit,
        })
        .collect();
    scene.mesh_sources = (0..meshes.len())
        .map(|index| MeshSource::Obj {
            path: path.to_string_lossy().into_owned(),
            index,
        })
        .collect();
    scene.meshes = meshes;
    scene.materials = model.materials;
    scene.textures = model.textures;
    if scene.lights.is_empty() && scene.light_cloud.is_none() {
        scene.lights = studio_lights();
    }
    if let Some((lo, hi)) = scene.bounds() {
        scene.camera.frame_bounds(lo, hi);
    }
    scene.name = path
        .file_name()
        .map_or_else(|| "model".into(), |n| n.to_string_lossy().into_owned());
    Ok(model.warnings)
}

/// A studio scene holding one OBJ.
pub fn obj_scene(path: &Path) -> Result<(Scene, Vec<String>)> {
    obj_scene_with(path, &loading::TextureLimits::default())
}

/// [`obj_scene`] with textures decoded within `limits` (the GPU's).
pub fn obj_scene_with(
    path: &Path,
    limits: &loading::TextureLimits,
) -> Result<(Scene, Vec<String>)> {
    obj_scene_progress(path, limits, &loading::LoadProgress::new())
}

/// [`obj_scene_with`], reporting to `progress` and stopping when it is cancelled.
pub fn obj_scene_progress(
    path: &Path,
    limits: &loading::TextureLimits,
    progress: &loading::LoadProgress,
) -> Result<(Scene, Vec<String>)> {
    let mut scene = Scene {
        name: "studio".into(),
        ambient: [0.03, 0.03, 0.035],
        background: [0.045, 0.05, 0.065],
        ..Scene::default()
    };
    let warnings = place_obj_progress(&mut scene, path, limits, progress)?;
    Ok((scene, warnings))
}

#[cfg(test)]
#[path = "tests/builtin.rs"]
mod tests;
