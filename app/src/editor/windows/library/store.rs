//! The library folder on disk: one RON file per material, in the scene
//! file's material form ([`MaterialFile`]), with the material's file
//! textures copied beside it as `<stem>.<slot>.<ext>` so the entry outlives
//! the scene it came from; procedural textures stay `"builtin:NAME"`.
//! Loading ([`load_dir`], [`load_entry`]), saving ([`save_material`]),
//! renaming and deleting. Every write is atomic ([`write_atomic`]); the RON
//! file is written last, so a failed save never leaves a file that names a
//! missing texture.

use std::path::{Path, PathBuf};

use ubershade_renderer::loading::{TextureLimits, read_limited};
use ubershade_renderer::material_models::Param;
use ubershade_renderer::scene::{Material, TextureImage, TextureSource};
use ubershade_renderer::scene_file::{MaterialFile, SceneFile, write_atomic};

/// Largest library file read, in bytes (a material is a few KiB).
pub const MAX_LIBRARY_FILE_BYTES: u64 = 1024 * 1024;

/// A material with the textures it names: its texture ids index
/// `textures`, not a scene's.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredMaterial {
    pub material: Material,
    pub textures: Vec<TextureImage>,
}

/// The file name stem for a library material called `name`: lower-case
/// letters and digits, every other run of characters one `-`
/// (`"Rough Gold #2"` → `rough-gold-2`); `material` when nothing is left.
pub fn file_stem(name: &str) -> String {
    let mut stem = String::new();
    for c in name.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_alphanumeric() {
            stem.push(c);
        } else if !stem.ends_with('-') {
            stem.push('-');
        }
    }
    let stem = stem.trim_matches('-');
    if stem.is_empty() {
        "material".to_owned()
    } else {
        stem.to_owned()
    }
}

/// The RON file of the library material called `name` in `dir`.
pub fn entry_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!("{}.ron", file_stem(name)))
}

/// A one-line error naming `path`.
fn error_at(path: &Path, reason: impl std::fmt::Display) -> String {
    ubershade_renderer::RendererError::load(path, reason).to_string()
}

/// Builds `file` into a material and its decoded textures, references
/// resolved against `base`; errors name `origin` and the texture. The
/// scene loader does the work (a scene of this one material), so a library
/// file resolves exactly as a scene's material does.
pub fn resolve(
    file: &MaterialFile,
    base: &Path,
    origin: &Path,
    limits: &TextureLimits,
) -> Result<StoredMaterial, String> {
    let scene_file = SceneFile {
        materials: vec![file.clone()],
        ..SceneFile::default()
    };
    let (mut scene, _warnings) = scene_file
        .build_with(base, origin, limits)
        .map_err(|e| e.to_string())?;
    let material = scene
        .materials
        .pop()
        .ok_or_else(|| error_at(origin, "the material did not build"))?;
    Ok(StoredMaterial {
        material,
        textures: scene.textures,
    })
}

/// Parses RON text as a library material; `origin` names it in errors.
pub fn parse(text: &str, origin: &Path) -> Result<MaterialFile, String> {
    ron::from_str(text).map_err(|e| error_at(origin, format!("not a library material: {e}")))
}

/// Reads one library file and its textures (next to it).
pub fn load_entry(path: &Path, limits: &TextureLimits) -> Result<StoredMaterial, String> {
    let bytes = read_limited(path, MAX_LIBRARY_FILE_BYTES).map_err(|e| error_at(path, e))?;
    let text = String::from_utf8(bytes).map_err(|e| error_at(path, format!("not UTF-8: {e}")))?;
    let file = parse(&text, path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    resolve(&file, base, path, limits)
}

/// Every `*.ron` file of `dir`, in file-name order: the good ones with
/// their paths, and one line per bad one. A folder that does not exist is
/// an empty library.
pub fn load_dir(
    dir: &Path,
    limits: &TextureLimits,
) -> (Vec<(PathBuf, StoredMaterial)>, Vec<String>) {
    let mut entries = Vec::new();
    let mut errors = Vec::new();
    let listing = match std::fs::read_dir(dir) {
        Ok(listing) => listing,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return (entries, errors),
        Err(e) => {
            errors.push(error_at(dir, format!("cannot list the library: {e}")));
            return (entries, errors);
        }
    };
    let mut paths: Vec<PathBuf> = listing
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    paths.sort();
    for path in paths {
        match load_entry(&path, limits) {
            Ok(stored) => entries.push((path, stored)),
            Err(e) => errors.push(e),
        }
    }
    (entries, errors)
}

/// The file form of `material` named `name`; texture ids index `textures`.
/// Each slot's reference comes from `reference(slot, image)`.
pub fn material_file(
    material: &Material,
    name: &str,
    textures: &[TextureImage],
    mut reference: impl FnMut(Param, &TextureImage) -> Result<String, String>,
) -> Result<MaterialFile, String> {
    MaterialFile::of_material(material, name, |slot, id| {
        let Some(id) = id else {
            return Ok(None);
        };
        let image = textures.get(id).ok_or_else(|| {
            format!(
                "material {name:?} names texture {id}, but there are {}",
                textures.len()
            )
        })?;
        reference(slot, image).map(Some)
    })
}

/// Pretty RON text of `file`.
pub fn to_text(file: &MaterialFile) -> Result<String, String> {
    ron::ser::to_string_pretty(file, ron::ser::PrettyConfig::default())
        .map_err(|e| format!("cannot serialize the material: {e}"))
}

/// Writes `image` (from a file that is gone) as PNG to `path`, atomically.
fn write_image_png(image: &TextureImage, path: &Path) -> Result<(), String> {
    let rgba = image::RgbaImage::from_raw(image.width, image.height, image.rgba8.clone())
        .ok_or_else(|| error_at(path, "the texture's pixels do not match its size"))?;
    let mut png = std::io::Cursor::new(Vec::new());
    rgba.write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| error_at(path, format!("cannot encode: {e}")))?;
    write_atomic(path, png.get_ref()).map_err(|e| e.to_string())
}

/// Copies the texture of `slot` into the library as `<stem>.<slot>.<ext>`
/// and returns that file name: the source file's bytes where it can still
/// be read, else the decoded image as PNG.
fn copy_texture(
    dir: &Path,
    stem: &str,
    slot: Param,
    image: &TextureImage,
) -> Result<String, String> {
    let TextureSource::File(source) = &image.source else {
        return Ok(image.source.to_string());
    };
    let extension = source
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .filter(|e| !e.is_empty() && e.chars().all(|c| c.is_ascii_alphanumeric()))
        .unwrap_or_else(|| "png".to_owned());
    if let Ok(bytes) = std::fs::read(source) {
        let name = format!("{stem}.{}.{extension}", slot.name());
        write_atomic(&dir.join(&name), &bytes).map_err(|e| e.to_string())?;
        return Ok(name);
    }
    let name = format!("{stem}.{}.png", slot.name());
    write_image_png(image, &dir.join(&name))?;
    Ok(name)
}

/// Saves `material` (texture ids into `textures`) to `dir` as `name`:
/// textures first, then `<stem>.ron`, all atomically; replaces an entry of
/// the same stem. Returns the RON file's path.
pub fn save_material(
    dir: &Path,
    name: &str,
    material: &Material,
    textures: &[TextureImage],
) -> Result<PathBuf, String> {
    if name.trim().is_empty() {
        return Err("a library material needs a name".to_owned());
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| error_at(dir, format!("cannot create the library folder: {e}")))?;
    let stem = file_stem(name);
    let path = entry_path(dir, name);
    let file = material_file(material, name.trim(), textures, |slot, image| {
        copy_texture(dir, &stem, slot, image)
    })
    .map_err(|e| error_at(&path, e))?;
    let text = to_text(&file).map_err(|e| error_at(&path, e))?;
    write_atomic(&path, text.as_bytes()).map_err(|e| e.to_string())?;
    Ok(path)
}

/// The texture files a library file owns: its plain-name references that
/// start with its stem (a hand-written reference to a shared file is not
/// removed with it).
fn owned_textures(path: &Path) -> Vec<PathBuf> {
    let (Some(dir), Some(stem)) = (path.parent(), path.file_stem()) else {
        return Vec::new();
    };
    let prefix = format!("{}.", stem.to_string_lossy());
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let Ok(file) = parse(&text, path) else {
        return Vec::new();
    };
    Param::texture_slots()
        .filter_map(|slot| file.textures.get(slot).cloned())
        .filter(|r| r.starts_with(&prefix) && !r.contains(['/', '\\']))
        .map(|r| dir.join(r))
        .collect()
}

/// Deletes the library file `path` and the textures it owns (the RON file
/// first: a failure part-way leaves no entry naming a missing texture).
pub fn delete_entry(path: &Path) -> Result<(), String> {
    let textures = owned_textures(path);
    std::fs::remove_file(path).map_err(|e| error_at(path, format!("cannot delete: {e}")))?;
    for texture in textures {
        let _ = std::fs::remove_file(texture);
    }
    Ok(())
}

/// Renames the library entry at `path` (holding `stored`) to `new_name`:
/// saved under the new name (textures copied), then the old files deleted.
/// Refuses a name whose file another entry has. Returns the new path.
pub fn rename_entry(
    path: &Path,
    stored: &StoredMaterial,
    new_name: &str,
) -> Result<PathBuf, String> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let new_path = entry_path(dir, new_name);
    if new_path != path && new_path.exists() {
        return Err(error_at(
            &new_path,
            format!("a library material named {new_name:?} exists already"),
        ));
    }
    let saved = save_material(dir, new_name, &stored.material, &stored.textures)?;
    if saved != path {
        delete_entry(path)?;
    }
    Ok(saved)
}
