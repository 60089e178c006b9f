//! Smoke test of the binary's argument handling. Its presence also makes
//! `cargo test --workspace` build the `ubershade` binary that the CLI tests
//! in `tests/` run.

use std::process::Command;

#[test]
fn help_lists_every_subcommand() {
    let output = Command::new(env!("CARGO_BIN_EXE_ubershade"))
        .arg("--help")
        .output();
    let Ok(output) = output else {
        panic!("cannot run the ubershade binary");
    };
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success());
    for subcommand in ["render", "brdf", "tangents", "bench", "info"] {
        assert!(
            text.contains(subcommand),
            "--help does not list {subcommand}: {text}"
        );
    }
}

#[test]
fn unknown_flag_fails_without_a_panic() {
    let output = Command::new(env!("CARGO_BIN_EXE_ubershade"))
        .args(["render", "--no-such-flag"])
        .output();
    let Ok(output) = output else {
        panic!("cannot run the ubershade binary");
    };
    assert!(!output.status.success());
    assert!(!String::from_utf8_lossy(&output.stderr).contains("panicked"));
}
