//! The library's built-in presets, shipped in the binary: the materials of
//! the three seed scenes (`default`, `many-lights`, `material-test`, first
//! of each name kept), then a few that show each model at its best. They
//! use procedural textures only, so they need no file.

use std::path::Path;

use ubershade_renderer::builtin::BUILTIN_SCENES;
use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::scene_file::SceneFile;

use crate::editor::windows::library::store::{self, StoredMaterial};

/// The seed scenes whose materials are presets (DESIGN.md §3.7).
const SEED_SCENES: [&str; 3] = ["default", "many-lights", "material-test"];

/// Presets beyond the seed scenes', one RON material each.
const EXTRA_PRESETS: &[&str] = &[
    r#"(name: "brushed aluminium", model: WardAniso, diffuse: (0.05, 0.05, 0.055),
        specular: (0.82, 0.83, 0.85), alpha_x: 0.04, alpha_y: 0.32,
        textures: (specular: Some("builtin:brushed")))"#,
    r#"(name: "rough gold (GGX)", model: Ggx, diffuse: (0.02, 0.012, 0.004),
        specular: (1.0, 0.77, 0.33), alpha_x: 0.3, alpha_y: 0.3)"#,
    r#"(name: "white plastic", model: BlinnPhong, diffuse: (0.75, 0.75, 0.72),
        specular: (0.35, 0.35, 0.35), exponent: 140.0)"#,
    r#"(name: "polished copper", model: CookTorrance, diffuse: (0.03, 0.012, 0.008),
        specular: (0.96, 0.56, 0.4), m: 0.12, n: 2.4)"#,
    r#"(name: "matte clay", model: Lambertian, diffuse: (0.62, 0.36, 0.24))"#,
];

/// Every preset, in menu order, and one line per preset that failed to
/// build (none should; a test checks).
pub fn presets(limits: &TextureLimits) -> (Vec<StoredMaterial>, Vec<String>) {
    let mut files = Vec::new();
    let mut errors = Vec::new();
    for (name, source) in BUILTIN_SCENES
        .iter()
        .filter(|(name, _)| SEED_SCENES.contains(name))
    {
        match SceneFile::parse(source, Path::new(name)) {
            Ok(scene) => files.extend(scene.materials),
            Err(e) => errors.push(e.to_string()),
        }
    }
    for (i, source) in EXTRA_PRESETS.iter().enumerate() {
        match store::parse(source, Path::new(&format!("preset {i}"))) {
            Ok(file) => files.push(file),
            Err(e) => errors.push(e),
        }
    }
    let mut seen = std::collections::HashSet::new();
    files.retain(|f| seen.insert(f.name.clone()));
    let mut presets = Vec::new();
    for file in files {
        let origin = format!("preset {:?}", file.name);
        match store::resolve(&file, Path::new("."), Path::new(&origin), limits) {
            Ok(stored) => presets.push(stored),
            Err(e) => errors.push(e),
        }
    }
    (presets, errors)
}
