//! Tests of `pipelines.rs`.

use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            rust_files(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

#[test]
fn every_pipeline_is_created_through_the_factory() -> std::io::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // The factory itself, and this test, which names the calls it looks for.
    let exempt = [
        root.join("src/pipelines.rs"),
        root.join("src/tests/pipelines.rs"),
    ];
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files)?;
    rust_files(&root.join("../app/src"), &mut files)?;
    assert!(files.len() > 50, "found only {} source files", files.len());
    let mut offenders = Vec::new();
    for file in files.iter().filter(|f| !exempt.contains(f)) {
        let text = std::fs::read_to_string(file)?;
        for (number, line) in text.lines().enumerate() {
            if line.contains(".create_render_pipeline(")
                || line.contains(".create_compute_pipeline(")
            {
                offenders.push(format!(
                    "{}:{}: {}",
                    file.display(),
                    number + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "pipelines created outside PipelineFactory (not counted):\n{}",
        offenders.join("\n")
    );
    Ok(())
}
