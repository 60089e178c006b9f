//! Tests of `scene_file/save/atomic.rs`.

use super::*;
use crate::testdata::file_names_in;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

#[test]
fn write_atomic_replaces_the_file_and_names_it_on_failure() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("out.txt");
    write_atomic(&path, b"first")?;
    write_atomic(&path, b"second")?;
    assert_eq!(std::fs::read(&path)?, b"second");
    assert_eq!(std::fs::read_dir(dir.path())?.count(), 1);
    let missing = dir.path().join("no such folder").join("out.txt");
    let error = write_atomic(&missing, b"x").err().ok_or("must fail")?;
    assert!(error.to_string().contains("no such folder"), "{error}");
    Ok(())
}

#[test]
fn the_backup_rotates_and_a_blocked_backup_stops_the_replacement() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("notes.txt");
    let bak = dir.path().join("notes.txt.bak");
    replace_keeping_backup(&path, b"one")?;
    assert!(!bak.exists());
    replace_keeping_backup(&path, b"two")?;
    assert_eq!(
        (std::fs::read(&path)?, std::fs::read(&bak)?),
        (b"two".to_vec(), b"one".to_vec())
    );
    replace_keeping_backup(&path, b"three")?;
    assert_eq!(
        (std::fs::read(&path)?, std::fs::read(&bak)?),
        (b"three".to_vec(), b"two".to_vec())
    );
    std::fs::remove_file(&bak)?;
    std::fs::create_dir(&bak)?;
    let error = replace_keeping_backup(&path, b"four")
        .err()
        .ok_or("a replacement without its backup must fail")?;
    assert!(error.to_string().contains("backup"), "{error}");
    assert_eq!(std::fs::read(&path)?, b"three");
    assert_eq!(file_names_in(dir.path())?, ["notes.txt", "notes.txt.bak"]);
    Ok(())
}
