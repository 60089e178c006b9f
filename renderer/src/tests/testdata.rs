//! Tests of `testdata.rs`.

use super::*;

#[test]
fn the_default_folder_is_beside_the_workspace() {
    let dir = default_corpus_dir();
    assert!(
        dir.ends_with("../shared/testdata"),
        "{} is not ../shared/testdata",
        dir.display()
    );
    assert!(
        dir.parent()
            .and_then(Path::parent)
            .and_then(Path::parent)
            .is_some_and(|root| root.join("Cargo.toml").is_file()),
        "{} is not beside the workspace",
        dir.display()
    );
}
