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
mod tests {
    use super::*;
    use crate::builtin::{builtin_names, builtin_scene, obj_scene};
    use crate::scene_file::load_scene;

    type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

    /// A fresh folder under the system temp dir, removed on drop.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(tag: &str) -> std::io::Result<TempDir> {
            let dir =
                std::env::temp_dir().join(format!("ubershade-save-{tag}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir)?;
            Ok(TempDir(dir))
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// Everything a round trip must keep, compared field by field.
    fn assert_same_scene(a: &Scene, b: &Scene) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.materials, b.materials, "{}: materials", a.name);
        assert_eq!(a.lights, b.lights, "{}: lights", a.name);
        assert_eq!(a.light_cloud, b.light_cloud, "{}: light cloud", a.name);
        assert_eq!(a.camera, b.camera, "{}: camera", a.name);
        assert_eq!((a.ambient, a.background), (b.ambient, b.background));
        assert_eq!(a.view, b.view, "{}: view", a.name);
        assert_eq!(a.environment, b.environment, "{}: environment", a.name);
        assert_eq!(a.mesh_sources.len(), b.mesh_sources.len());
        let counts = |s: &Scene| {
            s.meshes
                .iter()
                .map(|m| m.vertex_count())
                .collect::<Vec<_>>()
        };
        assert_eq!(counts(a), counts(b), "{}: mesh vertex counts", a.name);
        assert_eq!(a.objects.len(), b.objects.len());
        for (x, y) in a.objects.iter().zip(&b.objects) {
            assert_eq!((&x.name, x.mesh, x.material), (&y.name, y.mesh, y.material));
            assert!(
                x.transform.abs_diff_eq(y.transform, 1e-5),
                "{}: object {:?} transform {:?} became {:?}",
                a.name,
                x.name,
                x.transform,
                y.transform
            );
        }
        let images = |s: &Scene| {
            s.textures
                .iter()
                .map(|t| t.rgba8.clone())
                .collect::<Vec<_>>()
        };
        assert!(images(a) == images(b), "{}: texture pixels", a.name);
    }

    #[test]
    fn every_builtin_scene_round_trips_through_ron() -> TestResult {
        for name in builtin_names() {
            let scene = builtin_scene(name)?;
            let file = SceneFile::from_scene(&scene, Path::new("."))?;
            let text = ron::ser::to_string_pretty(&file, ron::ser::PrettyConfig::default())?;
            let origin = Path::new(name);
            let parsed = SceneFile::parse(&text, origin)?;
            assert_eq!(
                parsed, file,
                "{name}: RON text parses back to the same file"
            );
            let rebuilt = parsed.build(Path::new("."), origin)?;
            assert_same_scene(&scene, &rebuilt);
        }
        Ok(())
    }

    /// An environment file next to the scene is saved relative to it and
    /// loads from the scene's folder whatever the working directory; a
    /// missing one fails the load naming that file.
    #[test]
    fn an_environment_file_round_trips_relative_to_the_scene() -> TestResult {
        use crate::environment::{Environment, EnvironmentSource};
        let dir = TempDir::new("environment")?;
        let hdr = dir.0.join("studio.hdr");
        let pixels = vec![image::Rgb([0.5f32, 1.0, 2.0]); 8];
        image::codecs::hdr::HdrEncoder::new(std::fs::File::create(&hdr)?).encode(&pixels, 4, 2)?;
        let mut scene = builtin_scene("default")?;
        scene.environment = Some(Environment {
            source: EnvironmentSource::File(hdr.clone()),
            intensity: 2.5,
            rotation_deg: 30.0,
            background: false,
            // Saved and loaded like the other settings.
            path: crate::environment::IblPath::Prefiltered,
        });
        let path = dir.0.join("lit.ron");
        save_scene(&scene, &path)?;
        let text = std::fs::read_to_string(&path)?;
        assert!(
            text.contains("File(\"studio.hdr\")"),
            "saved relative to the scene: {text}"
        );
        let loaded = load_scene(&path)?;
        assert_same_scene(&scene, &loaded);

        std::fs::remove_file(&hdr)?;
        let error = match load_scene(&path) {
            Ok(_) => return Err("a scene whose environment file is missing loaded".into()),
            Err(e) => e.to_string(),
        };
        assert!(
            error.contains("studio.hdr"),
            "the error names the file: {error}"
        );
        Ok(())
    }

    #[test]
    fn rotated_and_scaled_objects_round_trip() -> TestResult {
        let mut scene = builtin_scene("default")?;
        let rotation = glam::Quat::from_euler(EulerRot::YXZ, 0.7, -0.4, 2.9);
        for object in &mut scene.objects {
            object.transform = glam::Mat4::from_scale_rotation_translation(
                glam::Vec3::new(0.5, 2.0, 1.25),
                rotation,
                glam::Vec3::new(1.0, -2.0, 3.0),
            );
        }
        let file = SceneFile::from_scene(&scene, Path::new("."))?;
        let rebuilt = file.build(Path::new("."), Path::new("test"))?;
        assert_same_scene(&scene, &rebuilt);
        Ok(())
    }

    #[test]
    fn an_obj_scene_saved_elsewhere_keeps_its_model_and_textures() -> TestResult {
        let dir = TempDir::new("obj")?;
        let models = dir.0.join("models");
        let scenes = dir.0.join("scenes");
        std::fs::create_dir_all(&models)?;
        std::fs::create_dir_all(&scenes)?;
        let texture = image::RgbaImage::from_fn(4, 2, |x, y| {
            image::Rgba([x as u8 * 60, y as u8 * 90, 7, 255])
        });
        texture.save(models.join("tex.png"))?;
        std::fs::write(
            models.join("quad.mtl"),
            "newmtl paint\nKd 1 1 1\nmap_Kd tex.png\n",
        )?;
        std::fs::write(
            models.join("quad.obj"),
            "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
             vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl paint\nf 1/1 2/2 3/3 4/4\n",
        )?;
        let (scene, warnings) = obj_scene(&models.join("quad.obj"))?;
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(scene.textures.len(), 1);
        let path = scenes.join("quad.ron");
        save_scene(&scene, &path)?;
        let text = std::fs::read_to_string(&path)?;
        assert!(
            text.contains("../models/quad.obj"),
            "OBJ path is relative: {text}"
        );
        assert!(
            text.contains("../models/tex.png"),
            "texture path is relative: {text}"
        );
        let loaded = load_scene(&path)?;
        assert_same_scene(&scene, &loaded);
        let leftovers: Vec<_> =
            std::fs::read_dir(&scenes)?.collect::<std::result::Result<_, _>>()?;
        assert_eq!(
            leftovers.len(),
            1,
            "no temporary file is left: {leftovers:?}"
        );
        Ok(())
    }

    #[test]
    fn relative_paths_share_a_folder_or_stay_absolute() {
        let cases = [
            ("/a/b/c.obj", "/a/d", "../b/c.obj"),
            ("/a/b/c.obj", "/a/b", "c.obj"),
            ("/a/b/./x/../c.obj", "/a/b/", "c.obj"),
            ("/x/y.png", "/a/b", "/x/y.png"),
        ];
        for (path, base, want) in cases {
            assert_eq!(
                relative_path(Path::new(path), Path::new(base)),
                PathBuf::from(want),
                "{path} from {base}"
            );
        }
    }

    #[test]
    fn unsaveable_scenes_are_refused_with_a_reason() -> TestResult {
        let mut scene = builtin_scene("default")?;
        scene.mesh_sources.pop();
        let error = SceneFile::from_scene(&scene, Path::new("."))
            .err()
            .ok_or("must fail")?;
        assert!(error.to_string().contains("mesh sources"), "{error}");

        let mut scene = builtin_scene("default")?;
        scene.objects[0].transform = glam::Mat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.8, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        let error = SceneFile::from_scene(&scene, Path::new("."))
            .err()
            .ok_or("must fail")?;
        assert!(error.to_string().contains("shear"), "{error}");

        let mut scene = builtin_scene("default")?;
        scene.textures.clear();
        let error = SceneFile::from_scene(&scene, Path::new("."))
            .err()
            .ok_or("must fail")?;
        assert!(error.to_string().contains("names texture"), "{error}");
        Ok(())
    }

    /// The names in `dir`, sorted.
    fn names_in(dir: &Path) -> std::io::Result<Vec<String>> {
        let mut names = std::fs::read_dir(dir)?
            .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect::<std::io::Result<Vec<_>>>()?;
        names.sort();
        Ok(names)
    }

    /// The default scene with its first material renamed to `name`, so each
    /// version saves to different text.
    fn version(name: &str) -> std::result::Result<Scene, Box<dyn std::error::Error>> {
        let mut scene = builtin_scene("default")?;
        scene.materials[0].name = name.into();
        Ok(scene)
    }

    #[test]
    fn saving_over_a_scene_keeps_the_previous_version_as_bak() -> TestResult {
        let dir = TempDir::new("bak")?;
        let path = dir.0.join("scene.ron");
        let bak = dir.0.join("scene.ron.bak");

        save_scene(&version("first")?, &path)?;
        assert!(!bak.exists(), "a first save has nothing to back up");
        let first = std::fs::read_to_string(&path)?;

        save_scene(&version("second")?, &path)?;
        let second = std::fs::read_to_string(&path)?;
        assert!(second.contains("\"second\""), "{second}");
        assert_eq!(
            std::fs::read_to_string(&bak)?,
            first,
            "the bak is the first save"
        );

        save_scene(&version("third")?, &path)?;
        assert!(std::fs::read_to_string(&path)?.contains("\"third\""));
        assert_eq!(std::fs::read_to_string(&bak)?, second, "the bak rotated");

        // Saving unchanged content keeps the backup of the version before.
        save_scene(&version("third")?, &path)?;
        assert_eq!(std::fs::read_to_string(&bak)?, second);
        assert_eq!(names_in(&dir.0)?, ["scene.ron", "scene.ron.bak"]);
        // The backup is itself a scene file.
        assert_eq!(load_scene(&bak)?.materials[0].name, "second");
        Ok(())
    }

    #[test]
    fn a_failed_save_leaves_the_file_and_its_backup_as_they_were() -> TestResult {
        let dir = TempDir::new("failed-save")?;
        let path = dir.0.join("scene.ron");
        let bak = dir.0.join("scene.ron.bak");
        save_scene(&version("first")?, &path)?;
        save_scene(&version("second")?, &path)?;
        let (current, backup) = (std::fs::read(&path)?, std::fs::read(&bak)?);

        // The temporary file cannot be created: a folder holds its name.
        let temp = dir.0.join(format!("scene.ron.tmp-{}", std::process::id()));
        std::fs::create_dir(&temp)?;
        let error = save_scene(&version("third")?, &path)
            .err()
            .ok_or("a save whose temporary file cannot be written must fail")?;
        assert!(error.to_string().contains("scene.ron"), "{error}");
        assert_eq!(std::fs::read(&path)?, current, "the scene is untouched");
        assert_eq!(std::fs::read(&bak)?, backup, "the backup is untouched");
        std::fs::remove_dir(&temp)?;

        // The backup cannot be written: a folder holds its name. The new
        // content is already in its temporary file; it must not replace
        // the scene without a backup, and must not be left behind.
        std::fs::remove_file(&bak)?;
        std::fs::create_dir(&bak)?;
        let error = save_scene(&version("third")?, &path)
            .err()
            .ok_or("a save whose backup cannot be written must fail")?;
        assert!(error.to_string().contains("backup"), "{error}");
        assert_eq!(std::fs::read(&path)?, current, "the scene is untouched");
        assert_eq!(names_in(&dir.0)?, ["scene.ron", "scene.ron.bak"]);
        std::fs::remove_dir(&bak)?;

        // A scene that cannot be written changes nothing either.
        let mut unsaveable = version("third")?;
        unsaveable.mesh_sources.pop();
        assert!(save_scene(&unsaveable, &path).is_err());
        assert_eq!(std::fs::read(&path)?, current);
        assert_eq!(names_in(&dir.0)?, ["scene.ron"]);
        Ok(())
    }
}
