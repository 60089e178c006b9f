//! Atomic file replacement, for every file the project writes:
//! [`write_atomic`] (temporary file, fsync, rename, folder fsync), and
//! [`replace_keeping_backup`], which also keeps the replaced content as
//! `<name>.bak` ([`super::save_scene`] uses it; the order of its steps is
//! in docs/reliability-files.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{RendererError, Result};

/// What [`save_scene`] appends to a file name for the backup it keeps.
const BACKUP_SUFFIX: &str = ".bak";

/// `path` with [`BACKUP_SUFFIX`] appended to its file name.
fn backup_path(path: &Path) -> Result<PathBuf> {
    let mut name = file_name(path)?.to_os_string();
    name.push(BACKUP_SUFFIX);
    Ok(path.with_file_name(name))
}

/// [`write_atomic`], but the content `path` had (if any, and if it differs
/// from `bytes`) is first written to its backup. Order: the new content
/// goes to the temporary file and is synced; the previous content is
/// written atomically to the backup; only then is the temporary file
/// renamed over `path`. A failure at any step removes the temporary file
/// and leaves `path` untouched.
pub(super) fn replace_keeping_backup(path: &Path, bytes: &[u8]) -> Result<()> {
    let temp = write_temporary(path, bytes)?;
    let replaced = keep_backup(path, bytes).and_then(|()| rename_into_place(&temp, path));
    if replaced.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    replaced
}

/// Writes what `path` holds now to its backup, unless `path` does not
/// exist yet or already holds `bytes` (saving unchanged content keeps the
/// backup of the version before it).
fn keep_backup(path: &Path, bytes: &[u8]) -> Result<()> {
    let previous = match std::fs::read(path) {
        Ok(previous) => previous,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => {
            return Err(output_error(
                path,
                format!("cannot read the file being replaced to back it up: {e}"),
            ));
        }
    };
    if previous == bytes {
        return Ok(());
    }
    let backup = backup_path(path)?;
    write_atomic(&backup, &previous).map_err(|e| {
        output_error(
            path,
            format!("not saved, the backup could not be written ({e})"),
        )
    })
}

/// Writes `bytes` to `<name>.tmp-<pid>` beside `path`, flushes it, then
/// renames it over `path`, so a reader never sees a half-written file. The
/// temporary file is removed when anything fails. One writer per `path` at
/// a time: two threads of one process writing the same path share the
/// temporary name.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let temp = write_temporary(path, bytes)?;
    let renamed = rename_into_place(&temp, path);
    if renamed.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    renamed
}

pub(super) fn output_error(path: &Path, reason: String) -> RendererError {
    RendererError::Output {
        path: path.to_path_buf(),
        reason,
    }
}

fn file_name(path: &Path) -> Result<&std::ffi::OsStr> {
    path.file_name()
        .ok_or_else(|| output_error(path, "not a file name".into()))
}

/// Writes and syncs `bytes` to `<name>.tmp-<pid>` beside `path` and returns
/// that path; on failure nothing is left behind.
fn write_temporary(path: &Path, bytes: &[u8]) -> Result<PathBuf> {
    let mut temp_name = file_name(path)?.to_os_string();
    temp_name.push(format!(".tmp-{}", std::process::id()));
    let temp = path.with_file_name(temp_name);
    let written = std::fs::File::create(&temp).and_then(|mut file| {
        file.write_all(bytes)?;
        file.sync_all()
    });
    match written {
        Ok(()) => Ok(temp),
        Err(e) => {
            let _ = std::fs::remove_file(&temp);
            Err(output_error(
                path,
                format!("cannot write {}: {e}", temp.display()),
            ))
        }
    }
}

/// Renames `temp` over `path`, then (Unix) syncs the folder so the rename
/// itself survives a power cut. The folder sync is best effort: the file is
/// already in place when it fails.
fn rename_into_place(temp: &Path, path: &Path) -> Result<()> {
    std::fs::rename(temp, path)
        .map_err(|e| output_error(path, format!("cannot rename {} to it: {e}", temp.display())))?;
    #[cfg(unix)]
    {
        let folder = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if let Ok(folder) = std::fs::File::open(folder) {
            let _ = folder.sync_all();
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "tests/atomic.rs"]
mod tests;
