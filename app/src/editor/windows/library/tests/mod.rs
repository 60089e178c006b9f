//! The library's file format without a GPU: a saved material reads back
//! equal, its file texture is copied so it outlives the source, a bad file
//! is one line naming it while the good ones still load, a missing texture
//! names the texture, rename and delete, and every preset builds.

use std::path::Path;

use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::material_models::Param;
use ubershade_renderer::scene::{Material, MaterialModel, TextureImage, TextureSource};

use crate::editor::windows::library::store::{self, StoredMaterial};
use crate::editor::windows::library::{Library, Origin, presets};

type TestResult = anyhow::Result<()>;

fn copper() -> Material {
    let mut material = Material::new("My Copper #1", MaterialModel::CookTorrance);
    material.m = 0.17;
    material.n = 2.2;
    material.specular = [0.9, 0.5, 0.35];
    material.set_scale(Param::M, 0.5);
    material
}

/// A 4×2 PNG file at `path` (a red-green gradient) and its decoded image.
fn png_texture(path: &Path) -> anyhow::Result<TextureImage> {
    let image = image::RgbaImage::from_fn(4, 2, |x, y| {
        image::Rgba([x as u8 * 60, y as u8 * 90, 7, 255])
    });
    image.save(path)?;
    let mut warnings = Vec::new();
    Ok(ubershade_renderer::loading::load_texture(
        path,
        &TextureLimits::default(),
        &mut warnings,
    )?)
}

#[test]
fn a_saved_material_reloads_with_equal_fields() -> TestResult {
    let dir = tempfile::tempdir()?;
    let material = copper();
    let path = store::save_material(dir.path(), &material.name, &material, &[])
        .map_err(anyhow::Error::msg)?;
    assert_eq!(path, dir.path().join("my-copper-1.ron"));
    let text = std::fs::read_to_string(&path)?;
    assert!(
        text.contains("model: CookTorrance"),
        "reads like a scene material:\n{text}"
    );
    let loaded = store::load_entry(&path, &TextureLimits::default()).map_err(anyhow::Error::msg)?;
    assert_eq!(
        loaded.material, material,
        "every field survives the round trip"
    );
    assert!(loaded.textures.is_empty());
    Ok(())
}

#[test]
fn a_library_texture_survives_deleting_its_source() -> TestResult {
    let dir = tempfile::tempdir()?;
    let source_dir = tempfile::tempdir()?;
    let source = source_dir.path().join("rust.png");
    let image = png_texture(&source)?;
    let mut material = copper();
    material.set_texture(Param::Diffuse, Some(1));
    material.set_texture(Param::Specular, Some(0));
    let builtin = ubershade_renderer::procedural::builtin_texture("checker")
        .ok_or_else(|| anyhow::anyhow!("no checker"))?;
    let textures = vec![builtin, image.clone()];
    let path = store::save_material(dir.path(), "rusty", &material, &textures)
        .map_err(anyhow::Error::msg)?;
    drop(source_dir);
    assert!(!source.exists(), "the source texture is gone");
    let text = std::fs::read_to_string(&path)?;
    assert!(text.contains("\"rusty.diffuse.png\""), "{text}");
    assert!(
        text.contains("\"builtin:checker\""),
        "builtin stored by name: {text}"
    );
    let loaded = store::load_entry(&path, &TextureLimits::default()).map_err(anyhow::Error::msg)?;
    let diffuse = loaded
        .material
        .texture(Param::Diffuse)
        .and_then(|id| loaded.textures.get(id))
        .ok_or_else(|| anyhow::anyhow!("the diffuse texture loaded"))?;
    assert_eq!(
        diffuse.rgba8, image.rgba8,
        "the copied texture has the source's pixels"
    );
    assert_eq!(
        diffuse.source,
        TextureSource::File(dir.path().join("rusty.diffuse.png"))
    );
    let specular = loaded
        .material
        .texture(Param::Specular)
        .and_then(|id| loaded.textures.get(id))
        .ok_or_else(|| anyhow::anyhow!("the specular texture loaded"))?;
    assert_eq!(specular.source, TextureSource::Builtin("checker".into()));
    Ok(())
}

#[test]
fn a_bad_file_is_one_line_naming_it_and_the_good_ones_still_list() -> TestResult {
    let dir = tempfile::tempdir()?;
    let material = copper();
    store::save_material(dir.path(), "good", &material, &[]).map_err(anyhow::Error::msg)?;
    let bad = dir.path().join("broken.ron");
    std::fs::write(&bad, "(name: \"broken\", model: NoSuchModel)")?;
    let missing = dir.path().join("lost.ron");
    std::fs::write(
        &missing,
        "(name: \"lost\", textures: (diffuse: Some(\"lost.diffuse.png\")))",
    )?;
    let library = Library::load(Some(dir.path()), &TextureLimits::default());
    let users: Vec<&str> = library
        .entries
        .iter()
        .filter(|e| matches!(e.origin, Origin::User(_)))
        .map(|e| e.name())
        .collect();
    assert_eq!(users, ["good"], "the good file lists");
    assert_eq!(library.errors.len(), 2, "{:?}", library.errors);
    for error in &library.errors {
        assert!(!error.contains('\n'), "one line: {error:?}");
    }
    let broken = &library.errors[0];
    assert!(
        broken.contains(&bad.display().to_string()),
        "names the file: {broken}"
    );
    assert!(broken.contains("NoSuchModel"), "names the cause: {broken}");
    let lost = &library.errors[1];
    assert!(
        lost.contains(&missing.display().to_string()) && lost.contains("lost.diffuse.png"),
        "names the file and the texture: {lost}"
    );
    Ok(())
}

#[test]
fn rename_moves_the_files_and_delete_removes_them() -> TestResult {
    let dir = tempfile::tempdir()?;
    let source = dir.path().join("src.png");
    let image = png_texture(&source)?;
    let mut material = copper();
    material.set_texture(Param::Diffuse, Some(0));
    let path =
        store::save_material(dir.path(), "old", &material, &[image]).map_err(anyhow::Error::msg)?;
    let stored: StoredMaterial =
        store::load_entry(&path, &TextureLimits::default()).map_err(anyhow::Error::msg)?;
    let renamed = store::rename_entry(&path, &stored, "New Name").map_err(anyhow::Error::msg)?;
    assert_eq!(renamed, dir.path().join("new-name.ron"));
    assert!(
        !path.exists() && !dir.path().join("old.diffuse.png").exists(),
        "the old files are gone"
    );
    let reloaded =
        store::load_entry(&renamed, &TextureLimits::default()).map_err(anyhow::Error::msg)?;
    assert_eq!(reloaded.material.name, "New Name");
    assert_eq!(reloaded.textures.len(), 1);
    store::delete_entry(&renamed).map_err(anyhow::Error::msg)?;
    assert!(!renamed.exists() && !dir.path().join("new-name.diffuse.png").exists());
    assert!(source.exists(), "a file the entry does not own is kept");
    Ok(())
}

#[test]
fn every_preset_builds_and_covers_the_seed_scenes_and_each_model() -> TestResult {
    let (presets, errors) = presets::presets(&TextureLimits::default());
    assert!(errors.is_empty(), "{errors:?}");
    let names: Vec<&str> = presets.iter().map(|p| p.material.name.as_str()).collect();
    for name in [
        "red plastic",
        "gold",
        "brushed steel",
        "white",
        "marble",
        "ggx brushed",
        "brushed aluminium",
        "rough gold (GGX)",
    ] {
        assert!(names.contains(&name), "{name} is a preset: {names:?}");
    }
    for model in MaterialModel::ALL {
        assert!(
            presets.iter().any(|p| p.material.model == model),
            "a preset shows {model:?}"
        );
    }
    Ok(())
}

#[test]
fn file_stems_are_plain() {
    assert_eq!(store::file_stem("Rough Gold (GGX)"), "rough-gold-ggx");
    assert_eq!(store::file_stem("../../etc"), "etc");
    assert_eq!(store::file_stem("  "), "material");
}
