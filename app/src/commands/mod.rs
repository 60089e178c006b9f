//! Dispatch of the subcommands, and the scene resolution they share.

pub mod bench;
mod brdf;
mod info;
mod load_bar;
mod render;
mod tangents;

use std::path::Path;

use anyhow::{Result, bail};
use ubershade_renderer::builtin;
use ubershade_renderer::loading::{LoadProgress, TextureLimits};

use ubershade_renderer::scene::Scene;
use ubershade_renderer::scene_file::load_scene_progress;

use crate::cli::{Cli, Command};

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Brdf(args)) => brdf::run(&args),
        Some(Command::Tangents(args)) => tangents::run(&args),
        Some(Command::Info) => info::run(),
        Some(Command::Bench(args)) => bench::run(&args),
        None => {
            let scene = match (&cli.file, &cli.scene) {
                (Some(file), _) => open_file(file)?,
                (None, scene) => builtin::builtin_scene(scene.as_deref().unwrap_or("default"))?,
            };
            crate::editor::run(scene)
        }
    }
}

/// Opens an OBJ (into the studio scene) or a RON scene, by extension.
pub fn open_file(path: &Path) -> Result<Scene> {
    let extension = ubershade_renderer::loading::lowercase_extension(path);
    match extension.as_deref() {
        Some("obj") => {
            let (scene, warnings) = builtin::obj_scene(path)?;
            print_warnings(&warnings);
            Ok(scene)
        }
        Some("ron") => {
            let (mut scene, warnings) =
                load_scene_progress(path, &TextureLimits::default(), &LoadProgress::new())?;
            print_warnings(&warnings);
            // OBJ paths relative to the scene's folder become absolute, so
            // the editor can save and autosave the scene anywhere.
            let base = path.parent().unwrap_or(Path::new("."));
            crate::scene_paths::absolutize_mesh_sources(&mut scene, base);
            Ok(scene)
        }
        _ => bail!("{}: not an .obj model or a .ron scene", path.display()),
    }
}

/// Loads a `.ron` scene, printing its warnings to stderr.
/// Prints load warnings, one line each.
pub fn print_warnings(warnings: &[String]) {
    for warning in warnings {
        eprintln!("ubershade: warning: {warning}");
    }
}

/// `--scene NAME|FILE.ron`: a built-in name, or a scene file, whose load
/// reports to `progress`; the load's warnings are returned, not printed.
pub fn resolve_scene_progress(
    scene: Option<&str>,
    progress: &LoadProgress,
) -> Result<(Scene, Vec<String>)> {
    match scene {
        None => Ok((builtin::builtin_scene("default")?, Vec::new())),
        // The load's errors name the file already (once: no context here).
        Some(name) if name.ends_with(".ron") || Path::new(name).is_file() => Ok(
            load_scene_progress(Path::new(name), &TextureLimits::default(), progress)?,
        ),
        Some(name) => Ok((builtin::builtin_scene(name)?, Vec::new())),
    }
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(text: &str) -> Result<(u32, u32)> {
    let parse = || -> Option<(u32, u32)> {
        let (w, h) = text.split_once(['x', 'X'])?;
        Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
    };
    match parse() {
        Some((w, h)) if w > 0 && h > 0 => Ok((w, h)),
        _ => bail!("--size {text:?}: expected WIDTHxHEIGHT with positive sides"),
    }
}
