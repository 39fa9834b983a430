//! Running the `txtmp` binary in tests, and where its files go.
#![allow(dead_code)] // each test file uses its own share of these

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `txtmp` with `args`.
pub fn txtmp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_txtmp"))
        .args(args)
        .output()
        .expect("txtmp runs")
}

/// Asserts that `run` exited 0, showing its error output if not.
#[track_caller]
pub fn assert_ok(run: &Output) {
    assert!(
        run.status.success(),
        "exit {:?}\n{}",
        run.status.code(),
        String::from_utf8_lossy(&run.stderr)
    );
}

/// A path in the workspace.
pub fn workspace(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
