//! Golden bytes across the pipeline: a short line written as plotter SVG (with its guide layer),
//! brush SVG, CSV timed ink and PNG, and the plan fitted to two glyphs of a filled TrueType font,
//! each compared byte for byte with its file in `tests/end_to_end/golden/`.
//!
//! What it protects: users split one job over machines of different kinds and need identical
//! bytes. ductus's transcendental functions are portable (`ductus-maths`, docs/method.md,
//! "Portable maths"), but a different machine, a different version of `libm`, of kurbo, resvg or
//! any dependency, or a change of ours could still move a last bit that reaches a file; then
//! this test fails loudly instead of the files drifting apart unnoticed.
//!
//! After a change meant to move the bytes: `DUCTUS_BLESS=1 cargo test -p ductus-cli --test
//! end_to_end golden` rewrites the files; review their diff and commit it with the change.

use std::path::{Path, PathBuf};

use crate::{ductus, repo, scratch, stderr};

/// The runs whose output is pinned: the file the run writes (its golden file's name) and the
/// arguments before `-o FILE`.
const RUNS: [(&str, &[&str]); 5] = [
    ("plotter.svg", &["write", "Ductus, 16 ways.", "--guides"]),
    (
        "brush.svg",
        &["write", "Ductus, 16 ways.", "--format", "brush"],
    ),
    ("ink.csv", &["write", "ink", "--pressure"]),
    ("line.png", &["write", "Ductus", "--dpi", "40"]),
    (
        "plan.json",
        &[
            "plan",
            "tests/fonts/outline/DejaVuSans.ttf",
            "--chars",
            "ag",
        ],
    ),
];

fn golden_path(name: &str) -> PathBuf {
    repo().join("tests/end_to_end/golden").join(name)
}

/// Where `now` first differs from `pinned`, as a byte offset and the line it is on.
fn first_difference(now: &[u8], pinned: &[u8]) -> String {
    let at = now
        .iter()
        .zip(pinned)
        .position(|(a, b)| a != b)
        .unwrap_or(now.len().min(pinned.len()));
    let line = 1 + pinned[..at].iter().filter(|&&b| b == b'\n').count();
    format!(
        "{} bytes now, {} pinned; the first difference at byte {at} (line {line})",
        now.len(),
        pinned.len()
    )
}

fn run(dir: &Path, file: &str, args: &[&str]) -> Vec<u8> {
    let out_path = dir.join(file);
    let out = ductus()
        .current_dir(repo())
        .args(args)
        .arg("-o")
        .arg(&out_path)
        .output()
        .expect("run ductus");
    assert!(
        out.status.success(),
        "ductus {}: {}",
        args.join(" "),
        stderr(&out)
    );
    std::fs::read(&out_path).expect("the run's output")
}

#[test]
fn outputs_keep_their_golden_bytes() {
    let dir = scratch("golden-bytes");
    let bless = std::env::var_os("DUCTUS_BLESS").is_some();
    let mut changed = Vec::new();
    for (file, args) in RUNS {
        let now = run(&dir, file, args);
        let path = golden_path(file);
        if bless {
            std::fs::write(&path, &now).expect("write the golden file");
            continue;
        }
        let pinned = std::fs::read(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}: make it with DUCTUS_BLESS=1 cargo test -p ductus-cli --test end_to_end golden",
                path.display()
            )
        });
        if now != pinned {
            changed.push(format!(
                "`ductus {} -o {file}`: {}",
                args.join(" "),
                first_difference(&now, &pinned)
            ));
        }
    }
    assert!(
        changed.is_empty(),
        "outputs differ from their golden bytes (tests/end_to_end/golden/):\n  {}\n\
         A different machine, libm or dependency must not change them; if a change of ours is \
         meant to: DUCTUS_BLESS=1 cargo test -p ductus-cli --test end_to_end golden",
        changed.join("\n  ")
    );
}
