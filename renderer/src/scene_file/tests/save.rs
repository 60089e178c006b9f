//! Tests of `scene_file::save`: round trips, relative paths, refusals
//! and the atomic replacement with its backup.

use super::*;
use crate::builtin::{builtin_names, builtin_scene, obj_scene};
use crate::scene_file::load_scene;
use crate::testdata::file_names_in;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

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
    let dir = tempfile::tempdir()?;
    let hdr = dir.path().join("studio.hdr");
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
        ..Environment::default()
    });
    let path = dir.path().join("lit.ron");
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

/// A scene file's environment is checked as `--environment` is: a NaN,
/// infinite or negative uniform radiance, or a file source that is not
/// `.hdr` / `.exr`, fails the load naming the file and the field (they
/// loaded silently before issue 26 and rendered NaN or negative light).
#[test]
fn a_bad_environment_in_a_scene_file_names_the_file_and_the_field() -> TestResult {
    let dir = tempfile::tempdir()?;
    for (source, field) in [
        ("Uniform((NaN, 1.0, 1.0))", "Uniform([NaN, 1.0, 1.0])"),
        ("Uniform((1.0, inf, 1.0))", "Uniform([1.0, inf, 1.0])"),
        ("Uniform((1.0, 1.0, -0.5))", "Uniform([1.0, 1.0, -0.5])"),
        ("File(\"studio.png\")", "File(\"studio.png\")"),
    ] {
        let path = dir.path().join("lit.ron");
        std::fs::write(
            &path,
            format!("(name: \"lit\", environment: Some((source: {source})))"),
        )?;
        let error = match load_scene(&path) {
            Ok(_) => return Err(format!("a scene with environment source {source} loaded").into()),
            Err(e) => e.to_string(),
        };
        assert!(
            error.contains("lit.ron") && error.contains(&format!("environment source {field}")),
            "{source}: the error names the file and the field: {error}"
        );
    }
    Ok(())
}

/// A scene's environment file is decoded once, by the load: the map
/// travels with the environment for the renderer's upload, which then
/// reads no file (its warnings are not printed a second time).
#[test]
fn a_loaded_environment_file_carries_its_decoded_map() -> TestResult {
    use crate::environment::{EnvironmentMap, EnvironmentSource};
    let dir = tempfile::tempdir()?;
    let hdr = dir.path().join("studio.hdr");
    let pixels = vec![image::Rgb([0.5f32, 1.0, 2.0]); 8];
    image::codecs::hdr::HdrEncoder::new(std::fs::File::create(&hdr)?).encode(&pixels, 4, 2)?;
    let path = dir.path().join("lit.ron");
    std::fs::write(
        &path,
        "(name: \"lit\", environment: Some((source: File(\"studio.hdr\"))))",
    )?;
    let loaded = load_scene(&path)?;
    let environment = loaded.environment.ok_or("the environment was lost")?;
    let decoded = environment
        .decoded
        .map_for(&environment.source)
        .ok_or("the load kept no decoded map")?;
    let direct = EnvironmentMap::load(
        &hdr,
        &crate::loading::TextureLimits::default(),
        &mut Vec::new(),
    )?;
    assert_eq!(decoded, &direct, "the decoded map is the file's");
    // Another source never sees it.
    assert!(
        environment
            .decoded
            .map_for(&EnvironmentSource::File(dir.path().join("other.hdr")))
            .is_none()
    );
    Ok(())
}

/// GGX's compensation survives a save and a load, and a material without
/// it writes no `multiscatter` field (files of before it read the same).
#[test]
fn the_multiscatter_flag_round_trips_and_is_written_only_when_set() -> TestResult {
    let mut scene = builtin_scene("default")?;
    let mut ggx = Material::new("rough gold", crate::scene::MaterialModel::Ggx);
    ggx.multiscatter = true;
    scene.materials.push(ggx);
    let file = SceneFile::from_scene(&scene, Path::new("."))?;
    let text = ron::ser::to_string_pretty(&file, ron::ser::PrettyConfig::default())?;
    assert_eq!(
        text.matches("multiscatter: true").count(),
        1,
        "one material has the compensation:\n{text}"
    );
    assert!(
        !text.contains("multiscatter: false"),
        "an unset flag was written"
    );
    let rebuilt =
        SceneFile::parse(&text, Path::new("test"))?.build(Path::new("."), Path::new("test"))?;
    assert_same_scene(&scene, &rebuilt);
    assert!(rebuilt.materials.last().is_some_and(|m| m.multiscatter));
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
    let dir = tempfile::tempdir()?;
    let models = dir.path().join("models");
    let scenes = dir.path().join("scenes");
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
    let leftovers: Vec<_> = std::fs::read_dir(&scenes)?.collect::<std::result::Result<_, _>>()?;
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

/// The default scene with its first material renamed to `name`, so each
/// version saves to different text.
fn version(name: &str) -> std::result::Result<Scene, Box<dyn std::error::Error>> {
    let mut scene = builtin_scene("default")?;
    scene.materials[0].name = name.into();
    Ok(scene)
}

#[test]
fn saving_over_a_scene_keeps_the_previous_version_as_bak() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("scene.ron");
    let bak = dir.path().join("scene.ron.bak");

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
    assert_eq!(file_names_in(dir.path())?, ["scene.ron", "scene.ron.bak"]);
    // The backup is itself a scene file.
    assert_eq!(load_scene(&bak)?.materials[0].name, "second");
    Ok(())
}

#[test]
fn a_failed_save_leaves_the_file_and_its_backup_as_they_were() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("scene.ron");
    let bak = dir.path().join("scene.ron.bak");
    save_scene(&version("first")?, &path)?;
    save_scene(&version("second")?, &path)?;
    let (current, backup) = (std::fs::read(&path)?, std::fs::read(&bak)?);

    // The temporary file cannot be created: a folder holds its name.
    let temp = dir
        .path()
        .join(format!("scene.ron.tmp-{}", std::process::id()));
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
    assert_eq!(file_names_in(dir.path())?, ["scene.ron", "scene.ron.bak"]);
    std::fs::remove_dir(&bak)?;

    // A scene that cannot be written changes nothing either.
    let mut unsaveable = version("third")?;
    unsaveable.mesh_sources.pop();
    assert!(save_scene(&unsaveable, &path).is_err());
    assert_eq!(std::fs::read(&path)?, current);
    assert_eq!(file_names_in(dir.path())?, ["scene.ron"]);
    Ok(())
}

/// The scene's RON text and the scene built back from it (no file).
fn through_ron(scene: &Scene) -> std::result::Result<Scene, Box<dyn std::error::Error>> {
    let file = SceneFile::from_scene(scene, Path::new("."))?;
    let text = ron::ser::to_string_pretty(&file, ron::ser::PrettyConfig::default())?;
    let origin = Path::new(&scene.name);
    Ok(SceneFile::parse(&text, origin)?.build(Path::new("."), origin)?)
}

/// Every field the one list of scene fields says the scene file keeps
/// (`SCENE_FIELDS`, `Saved::Yes`) keeps a change through the RON text: the
/// changed scene built back differs, in that field, from the unchanged
/// one built back (both pass the same rounding). A field the file drops
/// fails naming it.
#[test]
fn every_saved_scene_field_keeps_a_change_through_the_file() -> TestResult {
    use crate::scene::{SCENE_FIELDS, Saved};
    let base = builtin_scene("material-test")?;
    let base_back = through_ron(&base)?;
    let mut checked = 0;
    for field in SCENE_FIELDS.iter().filter(|f| f.saved == Saved::Yes) {
        let mut changed = base.clone();
        (field.change)(&mut changed);
        assert_ne!(
            (field.text)(&changed),
            (field.text)(&base),
            "changing {} changes nothing in material-test",
            field.name
        );
        let back = through_ron(&changed)?;
        assert_ne!(
            (field.text)(&back),
            (field.text)(&base_back),
            "the scene file loses {}: changed, saved and loaded, it is as it was",
            field.name
        );
        checked += 1;
    }
    assert!(checked >= 9, "only {checked} saved fields");
    Ok(())
}
