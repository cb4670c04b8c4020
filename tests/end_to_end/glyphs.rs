//! `glyphs/`: the committed default sets regenerate byte for byte with the commands of
//! `glyphs/README.md`, and the binary embeds them.

use std::path::PathBuf;

use ductus_plan::GlyphSet;

use super::{ductus, export_set, scratch, stderr};

fn repo(relative: &str) -> PathBuf {
    super::repo().join(relative)
}

/// The commands of glyphs/README.md, run from the repository root into a scratch folder.
#[test]
fn committed_sets_regenerate_byte_for_byte() {
    let dir = scratch("glyphs-regenerate");
    let readme = std::fs::read_to_string(repo("glyphs/README.md")).unwrap();
    let commands: [(&str, &[&str]); 2] = [
        (
            "hershey-scripts.json",
            &[
                "plan",
                "tests/fonts/hershey/scripts.jhf",
                "--name",
                "Hershey Script Simplex",
                "--licence-file",
                "tests/fonts/hershey/COPYRIGHT",
            ],
        ),
        (
            "ems-readability.json",
            &["plan", "tests/fonts/svg-fonts/EMSReadability.svg"],
        ),
    ];
    for (file, args) in commands {
        // The README shows this very command.
        let shown = args[1..].iter().map(|a| {
            if a.contains(' ') {
                format!("\"{a}\"")
            } else {
                a.to_string()
            }
        });
        for word in shown {
            assert!(
                readme.contains(&word),
                "glyphs/README.md does not show `{word}` for {file}"
            );
        }
        let out_path = dir.join(file);
        let out = ductus()
            .current_dir(repo(""))
            .args(args)
            .arg("-o")
            .arg(&out_path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        let fresh = std::fs::read(&out_path).unwrap();
        let committed = std::fs::read(repo("glyphs").join(file)).unwrap();
        assert!(
            fresh == committed,
            "glyphs/{file} is not what `ductus {}` makes today: regenerate it (glyphs/README.md)",
            args.join(" ")
        );
    }
}

#[test]
fn the_binary_embeds_the_committed_sets() {
    let dir = scratch("glyphs-embedded");
    let listed = ductus().arg("glyphs").output().unwrap();
    assert!(listed.status.success());
    let listing = String::from_utf8(listed.stdout).unwrap();
    for (name, file) in [
        ("scripts", "hershey-scripts.json"),
        ("readability", "ems-readability.json"),
    ] {
        assert!(
            listing.contains(name) && listing.contains(file),
            "{listing}"
        );
        export_set(&dir, name, file);
        assert_eq!(
            std::fs::read(dir.join(file)).unwrap(),
            std::fs::read(repo("glyphs").join(file)).unwrap()
        );
    }
    // Without a plan file, trajectory writes with the default (scripts) set.
    let default = ductus()
        .args(["trajectory", "--text", "ductus"])
        .output()
        .unwrap();
    assert!(default.status.success(), "{}", stderr(&default));
    let explicit = ductus()
        .arg("trajectory")
        .arg(repo("glyphs/hershey-scripts.json"))
        .args(["--text", "ductus"])
        .output()
        .unwrap();
    assert_eq!(default.stdout, explicit.stdout);
    let set =
        GlyphSet::from_json(&std::fs::read_to_string(repo("glyphs/hershey-scripts.json")).unwrap())
            .unwrap();
    let strokes: usize = "ductus".chars().map(|c| set.glyphs[&c].strokes.len()).sum();
    let text = String::from_utf8(default.stdout).unwrap();
    assert!(text.starts_with("variant,stroke,pen,t,x,y,vx,vy,ax,ay\r\n"));
    let lifts = text
        .lines()
        .filter(|l| l.split(',').nth(2) == Some("up"))
        .count();
    assert_eq!(lifts, strokes, "one pen lift per stroke");
    // An accented letter is in the print set only.
    let cursive = ductus()
        .args(["trajectory", "--text", "é"])
        .output()
        .unwrap();
    assert_eq!(cursive.status.code(), Some(1));
    assert!(stderr(&cursive).contains("'é' (U+00E9)"));
    let print = ductus()
        .args(["trajectory", "--glyphs", "readability", "--text", "é"])
        .output()
        .unwrap();
    assert!(print.status.success());
    for empty in ["", "  \n"] {
        let out = ductus()
            .args(["trajectory", "--text", empty])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        assert!(stderr(&out).contains("--text: nothing to write: the text is empty"));
        assert!(out.stdout.is_empty());
    }
    let unknown = ductus()
        .args(["trajectory", "--glyphs", "gothic", "--text", "a"])
        .output()
        .unwrap();
    assert_eq!(unknown.status.code(), Some(1));
    assert!(stderr(&unknown).contains("scripts, readability"));
}
