//! End-to-end tests: the `ductus` binary as a user runs it.

mod animation;
mod bench;
mod docs;
mod figure;
mod glyphs;
mod library;
mod motion;
mod ocr;
mod outputs;
mod plan;
mod trajectory;
mod write;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The `ductus` binary, built once per test run with the cargo and profile running the tests
/// (cargo builds a test's own package's binaries, not another member's).
pub(crate) fn ductus() -> Command {
    static BINARY: OnceLock<PathBuf> = OnceLock::new();
    let bin = BINARY.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable path");
        let dir = exe
            .parent()
            .and_then(|deps| deps.parent())
            .expect("target/<profile>/deps")
            .to_path_buf();
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut build = Command::new(cargo);
        build.args(["build", "--quiet", "-p", "ductus-cli", "--bin", "ductus"]);
        if dir.file_name().is_some_and(|p| p == "release") {
            build.arg("--release");
        }
        let status = build.status().expect("run cargo build");
        assert!(status.success(), "building the ductus binary failed");
        dir.join(format!("ductus{}", std::env::consts::EXE_SUFFIX))
    });
    Command::new(bin)
}

/// What a run printed on standard error, for messages and checks.
pub(crate) fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A fresh, empty directory for one test under cargo's temporary directory for tests.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("end_to_end-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a scratch directory");
    dir
}

/// A vendored test font, e.g. `font("hershey/scripts.jhf")`.
pub(crate) fn font(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fonts")
        .join(name)
}

/// The names in a directory, sorted.
pub(crate) fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read a scratch directory")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
