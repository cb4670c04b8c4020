//! The catalogue of hostile inputs, `tests/hostile/*.case`: each case is data (what to run,
//! what must come of it; the format is in `tests/hostile/README.md`), run here through bash in
//! a scratch folder of its own with the binary first on `PATH`. Every case must also end
//! without a panic.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::{ductus, repo, scratch};

/// One case of the catalogue.
#[derive(Debug, Default)]
struct Case {
    setup: Vec<String>,
    run: String,
    exit: Option<i32>,
    stderr: Vec<String>,
    unchanged: Vec<String>,
    check: Vec<String>,
    within: Option<f64>,
}

/// The case in `text` (the file `name`, for messages).
fn parse(name: &str, text: &str) -> Case {
    let mut case = Case::default();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let (key, value) = line
            .split_once(':')
            .unwrap_or_else(|| panic!("{name}:{}: not `key: value`", i + 1));
        let value = value.trim().to_owned();
        match key {
            "setup" => case.setup.push(value),
            "run" => case.run = value,
            "exit" => case.exit = Some(value.parse().expect("an exit status")),
            "stderr" => case.stderr.push(value),
            "unchanged" => case.unchanged.push(value),
            "check" => case.check.push(value),
            "within" => case.within = Some(value.parse().expect("seconds")),
            _ => panic!("{name}:{}: unknown key `{key}`", i + 1),
        }
    }
    assert!(!case.run.is_empty(), "{name}: no `run:`");
    assert!(case.exit.is_some(), "{name}: no `exit:`");
    case
}

/// `command` through bash in `dir`, the binary's folder first on `PATH`.
fn bash(command: &str, dir: &Path, path: &str) -> Command {
    let mut bash = Command::new("bash");
    bash.arg("-c")
        .arg(command)
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null());
    bash
}

/// Runs the case, and returns what went wrong (nothing: it held).
fn run(name: &str, case: &Case, path: &str) -> Vec<String> {
    let dir = scratch(&format!("hostile-{}", name.trim_end_matches(".case")));
    for link in ["tests", "glyphs"] {
        std::os::unix::fs::symlink(repo().join(link), dir.join(link)).expect("link the repository");
    }
    let mut failures = Vec::new();
    for setup in &case.setup {
        let out = bash(setup, &dir, path).output().expect("run bash");
        assert!(
            out.status.success(),
            "{name}: setup `{setup}` failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let before: BTreeMap<&String, Vec<u8>> = case
        .unchanged
        .iter()
        .map(|f| {
            (
                f,
                std::fs::read(dir.join(f)).expect("a file the setup made"),
            )
        })
        .collect();
    let started = Instant::now();
    let out = bash(&case.run, &dir, path).output().expect("run bash");
    let took = started.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let code = out.status.code();
    if code != case.exit {
        failures.push(format!("exit status {code:?}, not {:?}", case.exit));
    }
    if code == Some(101) || stderr.contains("panicked") {
        failures.push("panicked".into());
    }
    for want in &case.stderr {
        if !stderr.contains(want.as_str()) {
            failures.push(format!("standard error lacks {want:?}"));
        }
    }
    for (file, bytes) in &before {
        if std::fs::read(dir.join(file)).ok().as_ref() != Some(bytes) {
            failures.push(format!("{file} changed"));
        }
    }
    for check in &case.check {
        if !bash(check, &dir, path)
            .status()
            .expect("run bash")
            .success()
        {
            failures.push(format!("check `{check}` failed"));
        }
    }
    let within = Duration::from_secs_f64(case.within.unwrap_or(60.0));
    if took > within {
        failures.push(format!("took {took:?}, more than {within:?}"));
    }
    if !failures.is_empty() {
        failures.push(format!("standard error: {}", stderr.trim()));
    }
    failures
}

/// Every case of `tests/hostile/` holds.
#[test]
fn the_hostile_catalogue_holds() {
    let binary = ductus().get_program().to_owned();
    let bin_dir = Path::new(&binary).parent().expect("the binary's folder");
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut names: Vec<String> = std::fs::read_dir(repo().join("tests/hostile"))
        .expect("tests/hostile/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".case"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "only {} cases", names.len());
    let mut failed = Vec::new();
    for name in &names {
        let text = std::fs::read_to_string(repo().join("tests/hostile").join(name)).unwrap();
        let case = parse(name, &text);
        let failures = run(name, &case, &path);
        if !failures.is_empty() {
            failed.push(format!("{name}:\n  {}", failures.join("\n  ")));
        }
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// The reader of cases takes every key and refuses what it does not know.
#[test]
fn cases_are_read_key_by_key() {
    let case = parse(
        "x.case",
        "# a comment\nsetup: touch a\nsetup: touch b\nrun: ductus glyphs\nexit: 0\n\
         stderr: one\nunchanged: a\ncheck: true\nwithin: 2.5\n",
    );
    assert_eq!(case.setup, ["touch a", "touch b"]);
    assert_eq!(case.run, "ductus glyphs");
    assert_eq!(case.exit, Some(0));
    assert_eq!(case.within, Some(2.5));
    assert_eq!(
        (case.stderr.len(), case.unchanged.len(), case.check.len()),
        (1, 1, 1)
    );
    let bad = std::panic::catch_unwind(|| parse("y.case", "run: x\nexit: 0\ncolour: red\n"));
    assert!(bad.is_err());
}
