//! `ductus figure`: the paper's Fig. 2–4 for a text — from the embedded set and from a plan
//! file, a document usvg reads and resvg renders, deterministic per seed, and bad input refused
//! with its cause before anything is written.

use std::path::Path;
use std::process::Output;

use crate::{ductus, entries, export_set, scratch, stderr};

fn run(args: &[&str], dir: &Path) -> Output {
    ductus()
        .arg("figure")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run ductus figure")
}

fn ok(args: &[&str], dir: &Path) -> Output {
    let out = run(args, dir);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    out
}

/// The run fails, says each of `what` on standard error, and leaves `dir` as it was.
fn fails(args: &[&str], dir: &Path, what: &[&str]) {
    let before = entries(dir);
    let out = run(args, dir);
    let err = stderr(&out);
    assert!(!out.status.success(), "{args:?} succeeded");
    for w in what {
        assert!(err.contains(w), "{args:?}: expected {w:?} in: {err}");
    }
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert_eq!(entries(dir), before, "{args:?} left files behind");
}

/// `(ellipses, mean paths, sample paths)` of the top panel, and the page size in mm.
fn census(svg: &str) -> ((usize, usize, usize), (f64, f64)) {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is XML");
    let count = |id: &str, tag: &str| {
        doc.descendants()
            .find(|n| n.attribute("id") == Some(id))
            .map_or(0, |g| g.children().filter(|n| n.has_tag_name(tag)).count())
    };
    let root = doc.root_element();
    let mm = |name: &str| -> f64 {
        let v = root.attribute(name).expect("width and height");
        v.strip_suffix("mm").expect("sizes in mm").parse().unwrap()
    };
    (
        (
            count("gaussians", "ellipse"),
            count("mean", "path"),
            count("samples", "path"),
        ),
        (mm("width"), mm("height")),
    )
}

#[test]
fn the_letter_n_of_the_embedded_set_is_a_figure_with_profiles() {
    let dir = scratch("figure-n");
    let out = ok(&["--text", "N", "-o", "n.svg"], &dir);
    assert!(
        stderr(&out).contains("with 10 samples each"),
        "{}",
        stderr(&out)
    );
    let svg = std::fs::read_to_string(dir.join("n.svg")).unwrap();
    let ((ellipses, means, samples), (w, h)) = census(&svg);
    // Hershey's script N: a few strokes, each with its targets and 10 samples.
    assert!(
        means >= 1 && samples == 10 * means,
        "{means} means, {samples} samples"
    );
    assert!(ellipses >= 3 * means, "{ellipses} ellipses");
    assert!(svg.contains(&format!("viewBox=\"0 0 {w:.2} {h:.2}\"")));
    for label in [
        "speed (mm/s)",
        "command (snap) |u| (mm/s⁴)",
        "time (s)",
        "2 standard deviations",
    ] {
        assert!(svg.contains(label), "no {label:?}");
    }
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    assert!((f64::from(tree.size().width()) - w * 96.0 / 25.4).abs() < 0.5);
    let image = ductus_render::svg_to_gray(svg.as_bytes(), 100.0).unwrap();
    let dark = (0..image.height)
        .flat_map(|y| (0..image.width).map(move |x| (x, y)))
        .filter(|&(x, y)| image.get(x, y).is_some_and(|l| l < 100))
        .count();
    assert!(dark > 500, "{dark} dark pixels");
    // Same seed, same bytes; another seed moves the samples but not the mean.
    ok(&["--text", "N", "-o", "again.svg"], &dir);
    assert_eq!(svg, std::fs::read_to_string(dir.join("again.svg")).unwrap());
    ok(&["--text", "N", "--seed", "7", "-o", "seed7.svg"], &dir);
    let other = std::fs::read_to_string(dir.join("seed7.svg")).unwrap();
    assert_ne!(svg, other);
    let mean_of = |s: &str| {
        let start = s.find("<g id=\"mean\"").unwrap();
        s[start..start + s[start..].find("</g>").unwrap()].to_owned()
    };
    assert_eq!(mean_of(&svg), mean_of(&other));
}

#[test]
fn a_plan_file_written_by_ductus_glyphs_draws_the_same_figure() {
    let dir = scratch("figure-plan");
    export_set(&dir, "scripts", "scripts.json");
    ok(
        &["scripts.json", "--text", "ink", "-k", "3", "-o", "file.svg"],
        &dir,
    );
    ok(&["--text", "ink", "-k", "3", "-o", "embedded.svg"], &dir);
    let file = std::fs::read_to_string(dir.join("file.svg")).unwrap();
    assert_eq!(
        file,
        std::fs::read_to_string(dir.join("embedded.svg")).unwrap()
    );
    let ((ellipses, means, samples), _) = census(&file);
    // i-n-k joined, the i's dot delayed: at least two movements, 3 samples each.
    assert!(means >= 2 && samples == 3 * means && ellipses > means);
    // Two words, no profiles.
    ok(
        &["--text", "ink well", "--no-profiles", "-o", "two.svg"],
        &dir,
    );
    let two = std::fs::read_to_string(dir.join("two.svg")).unwrap();
    assert!(!two.contains("id=\"speed\""));
    let ((_, two_means, _), (w, _)) = census(&two);
    assert!(two_means > means && w > 100.0);
    usvg::Tree::from_str(&two, &usvg::Options::default()).unwrap();
}

#[test]
fn bad_input_names_its_cause_and_writes_nothing() {
    let dir = scratch("figure-bad");
    std::fs::write(dir.join("broken.json"), "{\"format\": \"ductus-glyph-set\"").unwrap();
    fails(
        &["--text", "N€", "-o", "f.svg"],
        &dir,
        &["no glyph for", "'€'"],
    );
    fails(
        &["--text", "  ", "-o", "f.svg"],
        &dir,
        &["--text: nothing to write: the text is empty"],
    );
    // The library's checks of a figure's text, named after the flag, before any set is loaded.
    fails(
        &["--text", "N\u{7}", "-o", "f.svg"],
        &dir,
        &["--text: line 1, column 2: control character U+0007"],
    );
    let long = "N".repeat(201);
    fails(
        &["--text", &long, "-o", "f.svg"],
        &dir,
        &["--text: a text of 201 characters is beyond the limit of 200"],
    );
    fails(
        &["broken.json", "--text", "N", "-o", "f.svg"],
        &dir,
        &["broken.json"],
    );
    fails(
        &["missing.json", "--text", "N", "-o", "f.svg"],
        &dir,
        &["missing.json"],
    );
    fails(
        &["nonsense", "--text", "N", "-o", "f.svg"],
        &dir,
        &["nonsense"],
    );
    fails(
        &["--text", "N", "-o", "no-such-dir/f.svg"],
        &dir,
        &["no-such-dir/f.svg", "cannot write"],
    );
    fails(
        &["--text", "N", "--sigmas", "9", "-o", "f.svg"],
        &dir,
        &["sigmas"],
    );
    fails(
        &["--text", "N", "--variability=-1", "-o", "f.svg"],
        &dir,
        &["variability"],
    );
    fails(
        &["--text", "N", "-k", "5000", "-o", "f.svg"],
        &dir,
        &["5000 samples"],
    );
}
