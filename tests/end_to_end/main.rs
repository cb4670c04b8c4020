//! End-to-end tests: the `ductus` binary as a user runs it.

mod bench;

use std::path::PathBuf;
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
