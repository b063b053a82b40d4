//! What the command-line tests share: running the `cardray` binary and reading its output.
#![allow(dead_code)] // each test file uses its own subset

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `cardray` binary built for these tests.
pub(crate) fn cardray(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cardray"))
        .args(args)
        .output()
        .expect("running cardray")
}

/// The path of an example scene, `examples/scenes/NAME`.
pub(crate) fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/scenes")
        .join(name)
        .display()
        .to_string()
}

/// What a run printed on standard error.
pub(crate) fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A temporary path as the `&str` an argument list takes.
pub(crate) fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}
