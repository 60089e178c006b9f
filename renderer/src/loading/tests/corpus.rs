//! Corpus test (DESIGN.md §5): every OBJ under `meshes/` and every file under
//! `images/` of the shared test corpus either loads or fails with an error
//! naming the file, without a panic and within [`TIME_LIMIT`].
//!
//! The corpus folder is `$UBERSHADE_CORPUS`, or `../shared/testdata` beside
//! the workspace. When the variable is set and the folder is missing the test
//! fails; without the variable a missing default folder is reported and skipped.

use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use super::{TextureLimits, load_obj, load_texture};
use crate::testdata::{corpus_dir_or_skip, files_under};

/// Longest time one file may take to load or fail.
const TIME_LIMIT: Duration = Duration::from_secs(10);

/// What happened to one file.
enum Outcome {
    /// Loaded; a one-line summary.
    Loaded(String),
    /// The loader returned this error.
    Failed(String),
    /// Loaded, but the result breaks a rule (e.g. a warning naming no file).
    Invalid(String),
}

/// Runs `load` on its own thread; a panic or a timeout is a test failure.
fn run_one(path: &Path, load: fn(&Path) -> Outcome) -> Result<Outcome, String> {
    let (tx, rx) = mpsc::channel();
    let owned = path.to_path_buf();
    let start = Instant::now();
    std::thread::spawn(move || {
        let result = std::panic::catch_unwind(|| load(&owned));
        let _ = tx.send(result);
    });
    match rx.recv_timeout(TIME_LIMIT) {
        Ok(Ok(outcome)) => {
            let elapsed = start.elapsed();
            let (tag, text) = match &outcome {
                Outcome::Loaded(s) => ("ok ", s),
                Outcome::Failed(s) => ("err", s),
                Outcome::Invalid(s) => ("BAD", s),
            };
            println!(
                "{tag} {:>7.1} ms  {}  {text}",
                elapsed.as_secs_f64() * 1e3,
                path.display()
            );
            Ok(outcome)
        }
        Ok(Err(_)) => Err(format!("{}: PANICKED", path.display())),
        Err(_) => Err(format!(
            "{}: took longer than {TIME_LIMIT:?}",
            path.display()
        )),
    }
}

fn obj_outcome(path: &Path) -> Outcome {
    let file = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    match load_obj(path) {
        Ok(model) => {
            // A warning must name a file: the OBJ itself or a material library.
            if let Some(w) = model
                .warnings
                .iter()
                .find(|w| !w.contains(&file) && !w.contains(".mtl"))
            {
                return Outcome::Invalid(format!("warning names no file: {w}"));
            }
            let tris: usize = model.meshes.iter().map(|m| m.triangle_count()).sum();
            Outcome::Loaded(format!(
                "{} meshes, {tris} tris, {} materials, {} textures, {} warnings",
                model.meshes.len(),
                model.materials.len(),
                model.textures.len(),
                model.warnings.len()
            ))
        }
        Err(e) => Outcome::Failed(e.to_string()),
    }
}

fn texture_outcome(path: &Path) -> Outcome {
    let mut warnings = Vec::new();
    match load_texture(path, &TextureLimits::default(), &mut warnings) {
        Ok(t) => Outcome::Loaded(format!("{}×{} {warnings:?}", t.width, t.height)),
        Err(e) => Outcome::Failed(e.to_string()),
    }
}

#[test]
fn corpus_loads_or_fails_cleanly() {
    let Some(dir) = corpus_dir_or_skip("corpus_loads_or_fails_cleanly") else {
        return;
    };
    let objs = files_under(&dir.join("meshes"), &|p| {
        p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj"))
    });
    let images = files_under(&dir.join("images"), &|_| true);
    assert!(!objs.is_empty(), "no OBJ files under {}", dir.display());
    assert!(!images.is_empty(), "no image files under {}", dir.display());

    let mut failures = Vec::new();
    let cases = objs
        .iter()
        .map(|p| (p, obj_outcome as fn(&Path) -> Outcome))
        .chain(
            images
                .iter()
                .map(|p| (p, texture_outcome as fn(&Path) -> Outcome)),
        );
    for (path, load) in cases {
        let file = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let relative = path
            .strip_prefix(&dir)
            .unwrap_or(path)
            .to_string_lossy()
            .replace('\\', "/");
        let must_load =
            relative.starts_with("meshes/real/") || relative.starts_with("meshes/tangent-stress/");
        match run_one(path, load) {
            Err(failure) => failures.push(failure),
            Ok(Outcome::Invalid(message)) => failures.push(format!("{relative}: {message}")),
            Ok(Outcome::Failed(message)) if must_load => {
                failures.push(format!("{relative} must load: {message}"))
            }
            Ok(Outcome::Failed(message)) if !message.contains(&file) => failures.push(format!(
                "{relative}: error does not name the file: {message}"
            )),
            Ok(_) => {}
        }
    }
    assert!(
        failures.is_empty(),
        "corpus failures:\n{}",
        failures.join("\n")
    );
}
