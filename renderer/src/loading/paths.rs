//! Where the file names inside OBJ and MTL files point: candidate paths
//! ([`texture_candidates`]) and the confinement rule ([`resolve_inside`]).
//!
//! # Confinement
//! A model is a folder: the OBJ, its material libraries and its textures.
//! Names written in an OBJ or MTL file are resolved **inside the OBJ's
//! folder** (subfolders included) and nowhere else:
//! - backslashes count as separators (`tex\wood.png`);
//! - an absolute name (`/etc/shadow`, `C:\art\wood.png`, `\\server\x.png`,
//!   `file:///…`) is never opened as written: its file name is looked up in
//!   the model's folder instead;
//! - a relative name that climbs out (`../../etc/passwd`), or a symbolic link
//!   inside the folder whose target lies outside, is refused; the file name
//!   alone is then tried inside the folder;
//! - only regular files are opened: folders, devices, FIFOs and sockets are
//!   refused.
//!
//! Files the user picks in a dialog (a texture slot's Load…, File → Open)
//! are the user's choice and are not confined. Scene files (`.ron`) are the
//! user's own documents; their references are followed as written, since
//! saved scenes refer to assets in other folders by design
//! (`scene_file/save.rs`), but the same regular-file rule and decoding limits
//! apply.

use std::path::{Path, PathBuf};

/// Whether a name is absolute on some system: `/x`, `C:\x`, `\\server`, `file:`.
fn is_foreign_absolute(name: &str) -> bool {
    let bytes = name.as_bytes();
    name.starts_with('/')
        || name.starts_with("file:")
        || (bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':')
}

/// Candidate paths for a texture or material-library name, in the order they
/// are tried.
///
/// Backslashes count as separators. A relative name is joined onto the OBJ's
/// folder (then the MTL's folder, when different); an absolute or Windows path
/// is not opened as written but replaced by its file name inside those folders,
/// which is also the last resort for a relative name that is not found.
/// Candidates are not confined yet: [`resolve_inside`] picks the first one
/// that is allowed.
pub fn texture_candidates(name: &str, obj_dir: &Path, mtl_dir: &Path) -> Vec<PathBuf> {
    let name = name.replace('\\', "/");
    let file_name = name.rsplit('/').next().unwrap_or_default();
    let mut candidates = Vec::new();
    let dirs = [obj_dir, mtl_dir];
    if !is_foreign_absolute(&name) {
        candidates.extend(dirs.iter().map(|d| d.join(&name)));
    }
    if !file_name.is_empty() && file_name != ".." && file_name != "." {
        candidates.extend(dirs.iter().map(|d| d.join(file_name)));
    }
    let mut unique = Vec::new();
    for c in candidates {
        if !unique.contains(&c) {
            unique.push(c);
        }
    }
    unique
}

/// The outcome of resolving a name inside a model's folder.
#[derive(Debug, PartialEq)]
pub enum Resolved {
    /// The first allowed candidate: a regular file inside the folder
    /// (canonical path).
    File(PathBuf),
    /// No candidate exists.
    NotFound,
    /// Candidates exist but each is refused; the reasons, one per candidate.
    Refused(Vec<String>),
}

/// The first of `candidates` that exists, lies inside `root` (after
/// resolving `..` and symbolic links) and is a regular file.
pub fn resolve_inside(candidates: &[PathBuf], root: &Path) -> Resolved {
    let root = if root.as_os_str().is_empty() {
        Path::new(".")
    } else {
        root
    };
    let root = match root.canonicalize() {
        Ok(root) => root,
        // The model's own folder cannot be resolved: nothing inside it can.
        Err(_) => return Resolved::NotFound,
    };
    let mut refused = Vec::new();
    for candidate in candidates {
        let Ok(real) = candidate.canonicalize() else {
            continue;
        };
        if !real.starts_with(&root) {
            refused.push(format!(
                "{} is outside the model's folder {}",
                candidate.display(),
                root.display()
            ));
            continue;
        }
        match std::fs::metadata(&real) {
            Ok(meta) if meta.is_file() => return Resolved::File(real),
            Ok(_) => refused.push(format!("{} is not a regular file", candidate.display())),
            Err(e) => refused.push(format!("{}: {e}", candidate.display())),
        }
    }
    if refused.is_empty() {
        Resolved::NotFound
    } else {
        Resolved::Refused(refused)
    }
}

/// `path`'s extension in lower case (`None` without one, or when it is not
/// UTF-8): what every "open by extension" rule compares.
pub fn lowercase_extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

#[cfg(test)]
#[path = "tests/paths.rs"]
mod tests;
