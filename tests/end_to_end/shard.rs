//! `ductus write --shard I/N` and `ductus verify`: a run split into parts, as a batch system
//! runs it, writes the whole run's files byte for byte, and the parts' manifests check it.

use std::fs;
use std::path::Path;

use crate::{ductus, entries, scratch, stderr};

/// Runs `ductus write` with `args` and `extra`, asserting success.
fn write(args: &[&str], extra: &[&str]) {
    let out = ductus().args(args).args(extra).output().unwrap();
    assert!(out.status.success(), "{args:?} {extra:?}: {}", stderr(&out));
}

/// The manifests in `dir`.
fn manifests(dir: &Path) -> Vec<String> {
    entries(dir)
        .into_iter()
        .filter(|n| n.starts_with("ductus-manifest-"))
        .map(|n| dir.join(n).display().to_string())
        .collect()
}

/// Shards 1/4 … 4/4, each on its own thread count, write between them exactly the files of
/// the run written whole — in every format that writes a file per variant, and for a text of
/// several pages — and `ductus verify` accepts their manifests.
#[test]
fn four_shards_are_the_whole_run_byte_for_byte() {
    let cases: [(&str, &[&str]); 3] = [
        ("svg", &["hello world", "-k", "7", "--seed", "3"]),
        (
            "inkml",
            &["minimum", "-k", "5", "--format", "inkml", "--pressure"],
        ),
        (
            "pages",
            &[
                "the quick brown fox jumps\nover the lazy dog",
                "-k",
                "3",
                "--page",
                "80x40",
                "--format",
                "brush",
            ],
        ),
    ];
    for (name, args) in cases {
        let dir = scratch(&format!("shard-{name}"));
        let (whole, parts) = (dir.join("whole"), dir.join("parts"));
        let mut run = vec!["write"];
        run.extend_from_slice(args);
        write(&run, &["--out-dir", whole.to_str().unwrap()]);
        for (i, jobs) in [(1, "1"), (2, "2"), (3, "3"), (4, "1")] {
            let shard = format!("{i}/4");
            let extra = [
                "--out-dir",
                parts.to_str().unwrap(),
                "--shard",
                &shard,
                "-j",
                jobs,
            ];
            write(&run, &extra);
        }
        let files: Vec<String> = entries(&whole);
        assert!(files.len() >= 3, "{name}: {files:?}");
        let mut union = entries(&parts);
        union.retain(|n| !n.starts_with("ductus-manifest-"));
        assert_eq!(union, files, "{name}");
        for file in &files {
            assert_eq!(
                fs::read(whole.join(file)).unwrap(),
                fs::read(parts.join(file)).unwrap(),
                "{name}: {file}"
            );
        }
        let manifests = manifests(&parts);
        assert_eq!(manifests.len(), 4, "{name}");
        let out = ductus().arg("verify").args(&manifests).output().unwrap();
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let shown = String::from_utf8_lossy(&out.stdout).into_owned();
        let expected = format!("4 of 4 shards, {} files as written (run ", files.len());
        assert!(shown.starts_with(&expected), "{name}: {shown}");
    }
}

/// `ductus verify` exits 1 naming a missing shard or a changed file, and 1 with the file's
/// name for a manifest that is not one; `--shard` and `--manifest` need --out-dir and a
/// proper I/N.
#[test]
fn verify_names_what_is_wrong() {
    let dir = scratch("shard-wrong");
    let parts = dir.join("parts");
    for i in 1..=3 {
        let shard = format!("{i}/3");
        write(
            &["write", "ink", "-k", "6"],
            &["--out-dir", parts.to_str().unwrap(), "--shard", &shard],
        );
    }
    let all = manifests(&parts);
    let out = ductus().arg("verify").args(&all[..2]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("missing shards: 3/3"), "{err}");
    assert!(
        err.contains("error: the run is not whole and as written: 1 problem"),
        "{err}"
    );
    assert!(out.stdout.is_empty());

    fs::write(parts.join("variant-4.svg"), "<svg/>").unwrap();
    let out = ductus().arg("verify").args(&all).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("variant-4.svg: differs from"),
        "{}",
        stderr(&out)
    );

    let bad = dir.join("bad.json");
    fs::write(&bad, "[1, 2]").unwrap();
    let out = ductus().arg("verify").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.starts_with(&format!("error: {}: not a ductus manifest", bad.display())),
        "{err}"
    );

    for (args, expected) in [
        (
            &["write", "ink", "--shard", "1/2", "-o", "x.svg"][..],
            "cannot be used with",
        ),
        (&["write", "ink", "--shard", "1/2"][..], "--out-dir"),
        (
            &["write", "ink", "--shard", "3/2", "--out-dir", "o"][..],
            "numbered 1 to 2",
        ),
        (
            &["write", "ink", "--shard", "two", "--out-dir", "o"][..],
            "is not I/N",
        ),
        (
            &["write", "ink", "--manifest", "-o", "x.svg"][..],
            "cannot be used with",
        ),
        (&["verify"][..], "MANIFEST"),
    ] {
        let out = ductus().args(args).current_dir(&dir).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&out).contains(expected),
            "{args:?}: {}",
            stderr(&out)
        );
    }
    assert!(!dir.join("x.svg").exists() && !dir.join("o").exists());
}

/// Ctrl-C in the middle of a run of a file per variant stops it at the next chunk, keeps the
/// files complete by then, says how many, and leaves nothing else (no temporary file).
#[test]
fn an_interrupted_run_counts_the_files_it_kept() {
    let dir = scratch("shard-interrupted");
    let out = dir.join("out");
    let text = "the quick brown fox jumps over the lazy dog ".repeat(12);
    let child = ductus()
        .args([
            "write",
            &text,
            "-k",
            "2000",
            "-j",
            "1",
            "--width",
            "150",
            "--out-dir",
        ])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while entries_or_none(&out)
        .iter()
        .filter(|n| n.starts_with("variant-"))
        .count()
        < 3
    {
        assert!(
            start.elapsed().as_secs() < 60,
            "no file written in a minute"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let result = child.wait_with_output().unwrap();
    assert_eq!(result.status.code(), Some(1), "{}", stderr(&result));
    let err = stderr(&result);
    let left = entries(&out);
    assert!(
        left.iter()
            .all(|n| n.starts_with("variant-") && n.ends_with(".svg")),
        "{left:?}"
    );
    assert!(left.len() >= 3 && left.len() < 2000, "{}", left.len());
    let expected = format!(
        "error: interrupted: {} files complete before it, kept; no other file written",
        left.len()
    );
    assert!(err.contains(&expected), "{err}");
}

/// The names in `dir`, or none while it does not exist.
fn entries_or_none(dir: &Path) -> Vec<String> {
    if dir.exists() {
        entries(dir)
    } else {
        Vec::new()
    }
}
