//! Where the tests find the external, read-only test corpus (the folder
//! `testdata` of real and adversarial OBJ/MTL and image files that sits
//! beside a developer's checkout and CI's, never inside the repository).
//!
//! One rule for every test that reads it, in every crate of the workspace:
//! - `UBERSHADE_CORPUS` names the folder; it must then be a folder.
//! - Without it, the default is `../shared/testdata` beside the workspace.
//! - A missing corpus is a skip with one line naming the folder and
//!   `UBERSHADE_CORPUS` (a bare `git clone` has none), unless
//!   `UBERSHADE_REQUIRE_CORPUS=1`: then it is a failure (`.ci/run` sets it
//!   for its corpus run).
//!
//! Tests whose subject is not the corpus never call this: they generate
//! their input (see [`crate::primitives`]).
//!
//! It also holds the two folder listings the workspace's tests share:
//! [`files_under`] (a corpus walk) and [`file_names_in`].

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The variable that names the corpus folder.
pub const CORPUS_ENV: &str = "UBERSHADE_CORPUS";
/// Set to `1`, a missing corpus fails the tests that need it.
pub const REQUIRE_CORPUS_ENV: &str = "UBERSHADE_REQUIRE_CORPUS";

/// The default corpus folder: `../shared/testdata` beside the workspace.
pub fn default_corpus_dir() -> PathBuf {
    let renderer = Path::new(env!("CARGO_MANIFEST_DIR"));
    let workspace = renderer.parent().unwrap_or(renderer);
    workspace.join("../shared/testdata")
}

/// Whether `UBERSHADE_REQUIRE_CORPUS=1`.
pub fn corpus_required() -> bool {
    std::env::var_os(REQUIRE_CORPUS_ENV).is_some_and(|v| v == "1")
}

/// The corpus folder when there is one (`UBERSHADE_CORPUS`, else the
/// default), for a test that only prefers corpus input and has its own
/// otherwise (the soak's model): no note, never a failure.
pub fn corpus_dir_if_present() -> Option<PathBuf> {
    std::env::var_os(CORPUS_ENV)
        .map(PathBuf::from)
        .or_else(|| Some(default_corpus_dir()))
        .filter(|dir| dir.is_dir())
}

/// The corpus folder for the test `test`: `Ok(Some(dir))` to run,
/// `Ok(None)` to skip (the note is printed here, naming the folder and
/// the variable), `Err` when `UBERSHADE_CORPUS` names no folder or the
/// corpus is required and missing.
pub fn corpus_dir_for(test: &str) -> Result<Option<PathBuf>, String> {
    if let Some(dir) = std::env::var_os(CORPUS_ENV) {
        let dir = PathBuf::from(dir);
        return if dir.is_dir() {
            Ok(Some(dir))
        } else {
            Err(format!("{CORPUS_ENV}={} is not a folder", dir.display()))
        };
    }
    let default = default_corpus_dir();
    if default.is_dir() {
        return Ok(Some(default));
    }
    if corpus_required() {
        return Err(format!(
            "{test}: no corpus at {} and {CORPUS_ENV} is unset, while {REQUIRE_CORPUS_ENV}=1",
            default.display()
        ));
    }
    // Straight to stderr, past libtest's capture of `eprintln!`: the note
    // shows in the run's output although the test passes.
    let _ = writeln!(
        std::io::stderr(),
        "note: {test}: skipped: no corpus at {} (set {CORPUS_ENV} to the testdata folder)",
        default.display()
    );
    Ok(None)
}

/// [`corpus_dir_for`] for a test that returns nothing: the folder, or
/// `None` to skip; a panic naming the cause when the corpus is required
/// and missing, or `UBERSHADE_CORPUS` names no folder.
pub fn corpus_dir_or_skip(test: &str) -> Option<PathBuf> {
    corpus_dir_for(test).unwrap_or_else(|e| panic!("{e}"))
}

/// Every file under `dir` (recursively) accepted by `keep`, sorted: how a
/// test walks a corpus folder.
pub fn files_under(dir: &Path, keep: &dyn Fn(&Path) -> bool) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if keep(&path) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The names of the entries of `dir`, sorted: what a test compares to
/// see that an atomic write left no temporary file behind.
pub fn file_names_in(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut names = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<std::io::Result<Vec<_>>>()?;
    names.sort();
    Ok(names)
}

#[cfg(test)]
#[path = "tests/testdata.rs"]
mod tests;
