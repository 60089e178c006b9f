//! The binary's file exports replace an existing file whole and leave no
//! temporary file behind, and a failed export leaves the old file as it
//! was (docs/reliability-files.md). `tangents --out` needs no GPU; the
//! PNG writers (`render --out`, the editor's screenshot) share
//! `editor::files::screenshot::write_png`, tested with a device in the lib tests.

use std::path::Path;
use std::process::{Command, Output};
use ubershade_renderer::testdata::file_names_in;

type TestResult = Result<(), Box<dyn std::error::Error>>;

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                    vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";

fn tangents(obj: &Path, out: &Path) -> std::io::Result<Output> {
    Command::new(env!("CARGO_BIN_EXE_ubershade"))
        .arg("tangents")
        .arg(obj)
        .arg("--out")
        .arg(out)
        .output()
}

#[test]
fn tangents_out_replaces_the_file_whole_or_not_at_all() -> TestResult {
    let dir = tempfile::tempdir()?;
    let obj = dir.path().join("quad.obj");
    std::fs::write(&obj, QUAD)?;
    let out = dir.path().join("tangents.csv");
    std::fs::write(&out, "old content\n")?;

    let done = tangents(&obj, &out)?;
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let csv = std::fs::read_to_string(&out)?;
    assert!(csv.starts_with("index,tx,ty,tz,w,flag\n"), "{csv}");
    assert_eq!(csv.lines().count(), 1 + 4, "a header and one row a vertex");
    assert_eq!(file_names_in(dir.path())?, ["quad.obj", "tangents.csv"]);

    // A failed run (the model is missing) keeps the previous table.
    let failed = tangents(&dir.path().join("missing.obj"), &out)?;
    assert!(!failed.status.success());
    assert_eq!(std::fs::read_to_string(&out)?, csv, "the old table is kept");
    assert_eq!(file_names_in(dir.path())?, ["quad.obj", "tangents.csv"]);
    Ok(())
}
