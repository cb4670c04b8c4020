//! `ductus write`: the README's main command, variants as layers and as files, byte-identical
//! output at any thread count, the text and glyph inputs, and bad input refused before anything
//! is written.

use std::io::Write as _;
use std::path::Path;
use std::process::{Output, Stdio};

use crate::{ductus, entries, export_set, font, scratch, stderr};

pub(crate) fn run(args: &[&str], dir: &Path) -> Output {
    ductus()
        .arg("write")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run ductus write")
}

pub(crate) fn ok(args: &[&str], dir: &Path) -> Output {
    let out = run(args, dir);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    out
}

/// The run fails, says `what` on standard error, and leaves `dir` as it was.
pub(crate) fn fails(args: &[&str], dir: &Path, what: &str) {
    let before = entries(dir);
    let out = run(args, dir);
    let err = stderr(&out);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(err.contains(what), "{args:?}: expected {what:?} in: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert_eq!(entries(dir), before, "{args:?} left files behind");
}

/// `(label, path count)` of each Inkscape layer, and the page size in mm.
pub(crate) fn layers(svg: &str) -> (Vec<(String, usize)>, (f64, f64)) {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is XML");
    let root = doc.root_element();
    let ns = "http://www.inkscape.org/namespaces/inkscape";
    let layers = root
        .children()
        .filter(|n| n.attribute((ns, "groupmode")) == Some("layer"))
        .map(|g| {
            let label = g.attribute((ns, "label")).unwrap_or("").to_owned();
            let paths = g.descendants().filter(|n| n.has_tag_name("path")).count();
            (label, paths)
        })
        .collect();
    let mm = |name: &str| -> f64 {
        let v = root.attribute(name).expect("width and height");
        v.strip_suffix("mm").expect("sizes in mm").parse().unwrap()
    };
    (layers, (mm("width"), mm("height")))
}

/// The README's main command: one SVG in millimetres, one layer, one path per pen-down stroke,
/// every point on the page, readable by usvg.
#[test]
fn hello_world_is_one_layer_of_pen_strokes_on_the_page() {
    let dir = scratch("write-hello");
    let out = ok(&["hello world", "-o", "hello.svg"], &dir);
    assert!(stderr(&out).contains("wrote 1 variant of 2 words"));
    let svg = std::fs::read_to_string(dir.join("hello.svg")).unwrap();
    let (layers, (w, h)) = layers(&svg);
    assert_eq!(layers.len(), 1);
    assert_eq!(layers[0].0, "variant 1");
    // h-e-l-l-o joined in the cursive set, w-o-r-l-d too, with at most a few lifts.
    let paths = layers[0].1;
    assert!((2..=6).contains(&paths), "{paths} paths");
    assert!(svg.contains("fill=\"none\""));
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    let size = tree.size();
    assert!((size.width() as f64 - w * 96.0 / 25.4).abs() < 0.5);
    let bounds = tree.root().abs_bounding_box().expect("something is drawn");
    let (px_w, px_h) = (size.width(), size.height());
    assert!(bounds.left() > 0.0 && bounds.top() > 0.0, "{bounds:?}");
    assert!(
        bounds.right() < px_w && bounds.bottom() < px_h,
        "{bounds:?} in {px_w}×{px_h}"
    );
    assert!(w > 40.0 && h > 15.0, "{w} × {h} mm");
}

/// Variants in one file are layers; in a folder, files; the same variant is the same paths
/// either way and whatever the number of threads; another seed changes it.
#[test]
fn variants_are_byte_identical_at_any_thread_count() {
    let dir = scratch("write-variants");
    let text = "Pack my box with five dozen liquor jugs";
    ok(&[text, "-k", "5", "-o", "one.svg", "--jobs", "1"], &dir);
    ok(&[text, "-k", "5", "-o", "two.svg", "--jobs", "2"], &dir);
    let one = std::fs::read(dir.join("one.svg")).unwrap();
    assert_eq!(one, std::fs::read(dir.join("two.svg")).unwrap());
    let svg = String::from_utf8(one).unwrap();
    let (found, _) = layers(&svg);
    let labels: Vec<&str> = found.iter().map(|(l, _)| l.as_str()).collect();
    assert_eq!(
        labels,
        [
            "variant 1",
            "variant 2",
            "variant 3",
            "variant 4",
            "variant 5"
        ]
    );

    ok(&[text, "-k", "5", "--out-dir", "each", "--jobs", "2"], &dir);
    assert_eq!(
        entries(&dir.join("each")),
        [
            "variant-1.svg",
            "variant-2.svg",
            "variant-3.svg",
            "variant-4.svg",
            "variant-5.svg"
        ]
    );
    let paths = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| l.starts_with("<path"))
            .map(str::to_owned)
            .collect()
    };
    let all = paths(&svg);
    let per_layer = all.len() / 5;
    for v in 0..5 {
        let file =
            std::fs::read_to_string(dir.join(format!("each/variant-{}.svg", v + 1))).unwrap();
        assert_eq!(paths(&file), all[v * per_layer..(v + 1) * per_layer]);
    }
    assert_ne!(all[..per_layer], all[per_layer..2 * per_layer]);
    ok(&[text, "-k", "1", "-o", "seed2.svg", "--seed", "2"], &dir);
    let other = std::fs::read_to_string(dir.join("seed2.svg")).unwrap();
    assert_ne!(paths(&other), all[..per_layer]);
}

/// Text from a file and from standard input is the text given as an argument; long lines wrap
/// at --width, which makes the page taller.
#[test]
fn text_comes_from_an_argument_a_file_or_standard_input() {
    let dir = scratch("write-inputs");
    let text = "Sphinx of black quartz, judge my vow.\nSecond line";
    std::fs::write(dir.join("in.txt"), format!("{text}\n")).unwrap();
    ok(&[text, "-o", "arg.svg"], &dir);
    ok(&["-i", "in.txt", "-o", "file.svg"], &dir);
    let mut child = ductus()
        .args(["write", "-o", "stdin.svg"])
        .current_dir(&dir)
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    assert!(child.wait_with_output().unwrap().status.success());
    let arg = std::fs::read(dir.join("arg.svg")).unwrap();
    assert_eq!(arg, std::fs::read(dir.join("file.svg")).unwrap());
    assert_eq!(arg, std::fs::read(dir.join("stdin.svg")).unwrap());

    ok(&[text, "-o", "narrow.svg", "--width", "60"], &dir);
    let (_, (w1, h1)) = layers(&String::from_utf8(arg).unwrap());
    let (_, (w2, h2)) = layers(&std::fs::read_to_string(dir.join("narrow.svg")).unwrap());
    assert!(w2 < w1 && h2 > h1, "{w1}×{h1} → {w2}×{h2}");
    // Standard output.
    let out = ok(&["abc", "-o", "-"], &dir);
    assert!(String::from_utf8(out.stdout).unwrap().starts_with("<?xml"));
}

/// Characters the set lacks are named once each and left out, or taken from --fallback, or
/// refused with --missing fail.
#[test]
fn missing_characters_are_skipped_borrowed_or_refused() {
    let dir = scratch("write-missing");
    let out = ok(&["naïve café ☃s", "-o", "skip.svg"], &dir);
    let err = stderr(&out);
    assert!(
        err.contains("'ï'") && err.contains("'é'") && err.contains("'☃'"),
        "{err}"
    );
    assert_eq!(err.matches("'é'").count(), 1, "{err}");
    let out = ok(
        &[
            "naïve café ☃s",
            "-o",
            "borrow.svg",
            "--fallback",
            "readability",
        ],
        &dir,
    );
    let err = stderr(&out);
    assert!(err.contains("'☃'") && !err.contains("'é'"), "{err}");
    let skip = std::fs::read_to_string(dir.join("skip.svg")).unwrap();
    let borrow = std::fs::read_to_string(dir.join("borrow.svg")).unwrap();
    assert!(layers(&borrow).0[0].1 > layers(&skip).0[0].1);
    fails(
        &["naïve", "-o", "x.svg", "--missing", "fail"],
        &dir,
        "no glyph for 'ï'",
    );
    fails(
        &["naïve", "-o", "x.svg", "--missing", "fallback"],
        &dir,
        "needs a --fallback",
    );
}

/// A glyph-set file written out by `ductus glyphs` writes what the embedded set writes; a font
/// file is fitted on the fly for the text's characters.
#[test]
fn glyphs_come_from_a_name_a_plan_file_or_a_font() {
    let dir = scratch("write-glyphs");
    export_set(&dir, "readability", "set.json");
    ok(&["Hello", "-g", "readability", "-o", "named.svg"], &dir);
    ok(&["Hello", "-g", "set.json", "-o", "file.svg"], &dir);
    assert_eq!(
        std::fs::read(dir.join("named.svg")).unwrap(),
        std::fs::read(dir.join("file.svg")).unwrap()
    );
    let futural = font("hershey/futural.jhf");
    ok(
        &["Hello", "-g", futural.to_str().unwrap(), "-o", "font.svg"],
        &dir,
    );
    let svg = std::fs::read_to_string(dir.join("font.svg")).unwrap();
    assert!(
        layers(&svg).0[0].1 >= 5,
        "a print font: a stroke or more per letter"
    );
}

/// Bad input: a clear error, a non-zero exit and no file.
#[test]
fn bad_input_is_refused_before_anything_is_written() {
    let dir = scratch("write-bad");
    fails(&["", "-o", "x.svg"], &dir, "empty");
    fails(&["  \n\t ", "-o", "x.svg"], &dir, "empty");
    fails(&["☃☃ ☂", "-o", "x.svg"], &dir, "nothing to write");
    fails(&["ab\ncd\u{7}", "-o", "x.svg"], &dir, "line 2, column 3");
    fails(&["hello", "-k", "0", "-o", "x.svg"], &dir, "--variants 0");
    fails(&["hello"], &dir, "say where to write");
    fails(
        &["hello", "-o", "x.svg", "--neatness", "2"],
        &dir,
        "neatness",
    );
    fails(&["hello", "-o", "x.svg", "--size", "0"], &dir, "size");
    fails(&["hello", "-o", "x.svg", "--vary-slant=-1"], &dir, "slant");
    fails(
        &["hello", "-o", "x.svg", "-g", "nosuchset"],
        &dir,
        "no embedded glyph set",
    );
    fails(
        &["hello", "-o", "no/such/folder/x.svg"],
        &dir,
        "no/such/folder/x.svg",
    );
    // Unwritable even for root.
    fails(
        &["hello", "-o", "/proc/ductus.svg"],
        &dir,
        "/proc/ductus.svg",
    );
    fails(
        &["hello", "--out-dir", "/proc/ductus"],
        &dir,
        "/proc/ductus",
    );
    std::fs::write(dir.join("a-file"), "").unwrap();
    fails(&["hello", "--out-dir", "a-file/sub"], &dir, "a-file/sub");
    std::fs::write(dir.join("latin1.txt"), b"caf\xe9").unwrap();
    fails(&["-i", "latin1.txt", "-o", "x.svg"], &dir, "not UTF-8");
    // A 10 MB text is beyond the named limit.
    let big = "lorem ipsum ".repeat(900_000);
    std::fs::write(dir.join("big.txt"), &big).unwrap();
    assert!(big.len() >= 10_000_000);
    fails(&["-i", "big.txt", "-o", "x.svg"], &dir, "exceeds the limit");
    // Every broken glyph-set document is refused with its file name.
    let broken = crate::repo().join("tests/plans/broken");
    for entry in std::fs::read_dir(&broken).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let shown = path.to_str().unwrap();
            fails(&["hello", "-g", shown, "-o", "x.svg"], &dir, shown);
        }
    }
}

/// With --page, lines flow onto as many pages as they need, one file per page (and variant),
/// each the page's size with every stroke inside it; the words are those of the one-page text
/// wrapped at the same width.
#[test]
fn long_texts_flow_onto_pages() {
    let dir = scratch("write-pages");
    let text: String = (1..=12)
        .map(|i| format!("this is line {i} of a text that needs pages\n"))
        .collect();
    ok(&[&text, "--page", "150x60", "-o", "doc.svg"], &dir);
    let files: Vec<String> = entries(&dir)
        .into_iter()
        .filter(|n| n.starts_with("doc-page-"))
        .collect();
    assert!(files.len() >= 3, "{files:?}");
    assert_eq!(files[0], "doc-page-01.svg");
    let mut paths = 0;
    for name in &files {
        let svg = std::fs::read_to_string(dir.join(name)).unwrap();
        let (found, (w, h)) = layers(&svg);
        assert_eq!((w, h), (150.0, 60.0), "{name}");
        paths += found[0].1;
        let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
        let bounds = tree.root().abs_bounding_box().unwrap();
        let size = tree.size();
        assert!(
            bounds.top() > 0.0 && bounds.bottom() < size.height(),
            "{name}: {bounds:?}"
        );
        assert!(
            bounds.left() > 0.0 && bounds.right() < size.width(),
            "{name}: {bounds:?}"
        );
    }
    ok(&[&text, "--width", "130", "-o", "one.svg"], &dir);
    let one = std::fs::read_to_string(dir.join("one.svg")).unwrap();
    assert_eq!(layers(&one).0[0].1, paths);
    // Several variants of several pages go to a folder, one file each.
    fails(
        &[&text, "--page", "150x60", "-k", "2", "-o", "x.svg"],
        &dir,
        "--out-dir",
    );
    ok(
        &[&text, "--page", "150x60", "-k", "2", "--out-dir", "both"],
        &dir,
    );
    let both = entries(&dir.join("both"));
    assert_eq!(both.len(), 2 * files.len(), "{both:?}");
    assert!(
        both.contains(&"variant-2-page-01.svg".to_owned()),
        "{both:?}"
    );
    fails(&["hello", "--page", "a4x", "-o", "x.svg"], &dir, "--page");
    fails(
        &["hello", "--page", "15x15", "-o", "x.svg"],
        &dir,
        "no room",
    );
}

/// A filled font end to end: `ductus plan` traces its centerlines (with the stroke width, the
/// t bar and the i dot delayed), `ductus write` writes with it directly.
#[test]
fn a_filled_font_plans_and_writes() {
    let dir = scratch("write-filled");
    let dejavu = font("outline/DejaVuSans.ttf");
    let dejavu = dejavu.to_str().unwrap();
    let out = ductus()
        .args(["plan", dejavu, "--chars", "tix", "-o", "set.json"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let set =
        ductus_plan::GlyphSet::from_json(&std::fs::read_to_string(dir.join("set.json")).unwrap())
            .unwrap();
    for c in ['t', 'i', 'x'] {
        let strokes = &set.glyphs[&c].strokes;
        assert_eq!(strokes.len(), 2, "{c:?}");
        assert_eq!(strokes[1].kind, ductus_plan::StrokeKind::Delayed, "{c:?}");
        assert!(strokes.iter().all(|s| s.width.is_some()), "{c:?}");
    }
    for f in [dejavu, font("outline/Allura-Regular.ttf").to_str().unwrap()] {
        ok(&["Hello, world", "-g", f, "-o", "filled.svg"], &dir);
        let svg = std::fs::read_to_string(dir.join("filled.svg")).unwrap();
        let paths = layers(&svg).0[0].1;
        assert!(paths >= 2, "{f}: {paths} paths");
    }
}

/// A full device behind standard output (`/dev/full`, a real write failure): the error names
/// standard output and its cause once (the message does not repeat a cause that a context
/// already quotes), and the exit status is 1, for a drawing, timed ink and a glyph set alike.
#[test]
fn a_full_standard_output_is_named_once() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        panic!("/dev/full is part of every Linux system this runs on");
    };
    for args in [
        &["write", "hello", "-o", "-"][..],
        &["write", "hello", "-o", "-", "--format", "csv"],
        &["glyphs", "scripts"],
    ] {
        let out = ductus()
            .args(args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.starts_with("error: cannot write to standard output: No space left on device"),
            "{args:?}: {err}"
        );
        assert_eq!(err.matches("No space left").count(), 1, "{args:?}: {err}");
    }
}

/// Negative numbers are values of the layout's flags: a back slant, tighter letters.
#[test]
fn negative_layout_values_are_taken() {
    let dir = scratch("write-negative");
    ok(&["hello", "-o", "upright.svg"], &dir);
    ok(&["hello", "--slant", "-8", "-o", "back.svg"], &dir);
    ok(
        &["hello", "--letter-spacing", "-0.05", "-o", "tight.svg"],
        &dir,
    );
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    assert_ne!(read("back.svg"), read("upright.svg"));
    // Four gaps of 0.05 em closer: the page of the tighter word is narrower.
    let width = |f: &str| layers(&read(f)).1.0;
    assert!(
        width("tight.svg") < width("upright.svg") - 1.0,
        "{} {}",
        width("tight.svg"),
        width("upright.svg")
    );
}
