//! End-to-end tests: the `ductus` binary as a user runs it.

mod animation;
mod bench;
mod docs;
mod edit;
mod edit_browser;
mod figure;
mod font;
mod glyphs;
mod golden;
mod hostile;
mod library;
mod motion;
mod ocr;
mod outputs;
mod plan;
mod shard;
mod trajectory;
mod write;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `ductus` binary of this build: these tests are ductus-cli's, so cargo builds the binary
/// with them, with the same features and profile.
pub(crate) fn ductus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ductus"))
}

/// The repository's root (these tests belong to `crates/ductus-cli`).
pub(crate) fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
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

/// Debian's Chromium, or `None` when it is not installed: then `test` is skipped, with a line
/// saying so, unless `CI` is set, where a missing Chromium is a failure (`.ci/run` installs it).
pub(crate) fn chromium(test: &str) -> Option<PathBuf> {
    let found = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists());
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but chromium is missing: install Debian's chromium (.ci/run does)"
        );
        eprintln!("skipped {test}: chromium is not installed (Debian: apt-get install chromium)");
    }
    found
}

/// The flags every headless Chromium of the tests starts with: no sandbox (CI runs as root), no
/// GPU, no first-run pages, no network of its own, no scrollbars in screenshots.
pub(crate) const HEADLESS: [&str; 6] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--hide-scrollbars",
];

/// A vendored test font, e.g. `font("hershey/scripts.jhf")`.
pub(crate) fn font(name: &str) -> PathBuf {
    repo().join("tests/fonts").join(name)
}

/// Runs `ductus glyphs SET -o FILE` in `dir` and checks that it succeeds.
pub(crate) fn export_set(dir: &Path, set: &str, file: &str) {
    let out = ductus()
        .args(["glyphs", set, "-o", file])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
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
