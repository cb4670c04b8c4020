//! `ductus write --format`: PNG pictures and contact sheets, the guide layer, the plotter SVG as
//! vpype reads it, and bad output options refused before anything is written.

use std::process::Command;

use crate::scratch;
use crate::write::{fails, layers, ok};

/// Width and height of a PNG, from its header.
fn png_size(png: &[u8]) -> (u32, u32) {
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    let be = |at: usize| u32::from_be_bytes(png[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The dark pixels (luma < 128) of a PNG in the rectangle `[x0, x1) × [y0, y1)`.
fn ink(png: &[u8], [x0, y0, x1, y1]: [u32; 4]) -> usize {
    let pixmap = resvg::tiny_skia::Pixmap::decode_png(png).expect("a PNG resvg decodes");
    let width = pixmap.width();
    pixmap
        .pixels()
        .iter()
        .enumerate()
        .filter(|(i, p)| {
            let (x, y) = (*i as u32 % width, *i as u32 / width);
            (x0..x1).contains(&x) && (y0..y1).contains(&y) && p.green() < 128
        })
        .count()
}

/// `--format png` (or a `.png` output) is the plotter SVG of the same run drawn by resvg at
/// `--dpi`: the same pixels as rendering that SVG.
#[test]
fn a_png_is_the_plotter_svg_drawn_at_its_resolution() {
    let dir = scratch("outputs-png");
    ok(&["hello world", "-o", "hello.svg", "--seed", "3"], &dir);
    ok(
        &[
            "hello world",
            "-o",
            "hello.png",
            "--seed",
            "3",
            "--dpi",
            "150",
        ],
        &dir,
    );
    ok(
        &[
            "hello world",
            "-o",
            "hello.picture",
            "--format",
            "png",
            "--seed",
            "3",
            "--dpi",
            "150",
        ],
        &dir,
    );
    let svg = std::fs::read(dir.join("hello.svg")).unwrap();
    let png = std::fs::read(dir.join("hello.png")).unwrap();
    assert_eq!(png, std::fs::read(dir.join("hello.picture")).unwrap());
    let (_, (w, h)) = layers(std::str::from_utf8(&svg).unwrap());
    let (pw, ph) = png_size(&png);
    assert_eq!(pw, (w / 25.4 * 150.0).round() as u32);
    assert_eq!(ph, (h / 25.4 * 150.0).round() as u32);
    assert_eq!(png, ductus_render::svg_to_png(&svg, 150.0).unwrap());
    // A 84 mm line of writing at 150 dpi: thousands of dark pixels.
    let dark = ink(&png, [0, 0, pw, ph]);
    assert!(dark > 2_000, "{dark} dark pixels");
}

/// The variants of one PNG are a contact sheet, a grid of pages; with `--out-dir` each is a
/// picture of its own of one page.
#[test]
fn variants_of_a_png_make_a_contact_sheet() {
    let dir = scratch("outputs-sheet");
    ok(
        &["minimum", "-k", "4", "-o", "sheet.png", "--dpi", "100"],
        &dir,
    );
    ok(
        &[
            "minimum",
            "-k",
            "4",
            "--out-dir",
            "each",
            "--format",
            "png",
            "--dpi",
            "100",
        ],
        &dir,
    );
    let sheet = std::fs::read(dir.join("sheet.png")).unwrap();
    let one = std::fs::read(dir.join("each/variant-1.png")).unwrap();
    let (cw, ch) = png_size(&one);
    let (sw, sh) = png_size(&sheet);
    // Two by two pages (each side rounded once).
    assert!(
        sw.abs_diff(2 * cw) <= 1 && sh.abs_diff(2 * ch) <= 1,
        "{sw}×{sh} vs {cw}×{ch}"
    );
    let cells: Vec<usize> = (0..4)
        .map(|i| {
            let (x, y) = ((i % 2) * cw, (i / 2) * ch);
            ink(&sheet, [x, y, x + cw, y + ch])
        })
        .collect();
    let alone = ink(&one, [0, 0, cw, ch]);
    // Every cell is written, and the first one is variant 1 (its ink within 2 % of the file of
    // its own: the same strokes, on a page offset by whole cells).
    assert!(cells.iter().all(|&c| c > 300), "{cells:?}");
    assert!(
        cells[0].abs_diff(alone) * 50 <= alone,
        "{cells:?} vs {alone}"
    );
    let mut names = crate::entries(&dir.join("each"));
    names.sort();
    assert_eq!(
        names,
        [
            "variant-1.png",
            "variant-2.png",
            "variant-3.png",
            "variant-4.png"
        ]
    );
}

/// `--guides`: one last layer, named with a `%`, with two lines per line of text and an
/// ellipse per Gaussian target of every variant.
#[test]
fn guides_are_one_last_layer_with_every_target() {
    let dir = scratch("outputs-guides");
    ok(&["hello world", "-k", "2", "-o", "plain.svg"], &dir);
    ok(
        &["hello world", "-k", "2", "-o", "guided.svg", "--guides"],
        &dir,
    );
    let plain = std::fs::read_to_string(dir.join("plain.svg")).unwrap();
    let guided = std::fs::read_to_string(dir.join("guided.svg")).unwrap();
    let (plain_layers, _) = layers(&plain);
    let (guided_layers, _) = layers(&guided);
    assert_eq!(guided_layers.len(), 3);
    assert_eq!(guided_layers[..2], plain_layers[..]);
    // The baseline and the x-height line of the one line of text.
    assert_eq!(guided_layers[2], ("% guides".to_owned(), 2));
    let ellipses = guided.matches("<ellipse ").count();
    let strokes: usize = plain_layers.iter().map(|(_, n)| n).sum();
    // Each stroke has several targets (a joined word has dozens).
    assert!(
        ellipses > 5 * strokes,
        "{ellipses} ellipses, {strokes} strokes"
    );
    // Both variants draw the same number of targets.
    assert_eq!(ellipses % 2, 0);
    let tree = usvg::Tree::from_str(&guided, &usvg::Options::default()).unwrap();
    assert!(tree.root().has_children());
    fails(
        &["hello", "-o", "x.png", "--guides"],
        &dir,
        "--guides draws a layer of an SVG drawing",
    );
}

/// vpype, the plotter toolbox, reads the plotter SVG: one layer per variant named as written,
/// one path per pen-down stroke, the page in millimetres. Needs vpype (`pip install vpype`;
/// .ci/run installs it).
#[test]
fn vpype_reads_every_variant_as_a_layer_of_its_strokes() {
    let dir = scratch("outputs-vpype");
    ok(
        &[
            "the quick brown fox",
            "-k",
            "3",
            "-o",
            "fox.svg",
            "--guides",
        ],
        &dir,
    );
    let svg = std::fs::read_to_string(dir.join("fox.svg")).unwrap();
    let (ours, (w, h)) = layers(&svg);
    let script = "import json, sys, vpype\n\
        doc = vpype.read_multilayer_svg(sys.argv[1], 0.05)\n\
        print(json.dumps({'page': doc.page_size, 'layers': [[i, lc.property('vp_name'), len(lc)] \
        for i, lc in sorted(doc.layers.items())]}))\n";
    let out = Command::new("python3")
        .args(["-c", script, "fox.svg"])
        .current_dir(&dir)
        .output()
        .expect("run python3");
    assert!(
        out.status.success(),
        "vpype cannot read the SVG (is it installed? `pip install vpype`; .ci/run does this): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let layers = read["layers"].as_array().unwrap();
    assert_eq!(layers.len(), ours.len());
    for (k, ((label, paths), theirs)) in ours.iter().zip(layers).enumerate() {
        assert_eq!(theirs[0].as_u64(), Some(k as u64 + 1));
        assert_eq!(theirs[1].as_str(), Some(label.as_str()));
        if label.starts_with('%') {
            // Two guide lines, and every ellipse as a path of its own.
            assert_eq!(
                theirs[2].as_u64(),
                Some((2 + svg.matches("<ellipse ").count()) as u64)
            );
        } else {
            assert_eq!(theirs[2].as_u64(), Some(*paths as u64), "{label}");
        }
    }
    // vpype's unit is the CSS pixel, 96 to the inch.
    let page = read["page"].as_array().unwrap();
    let px = |mm: f64| mm / 25.4 * 96.0;
    assert!((page[0].as_f64().unwrap() - px(w)).abs() < 0.01);
    assert!((page[1].as_f64().unwrap() - px(h)).abs() < 0.01);
}

/// Unknown formats, absurd resolutions, pictures beyond the pixel limit, pages too small for
/// the text and unwritable outputs: a clear error, and no file.
#[test]
fn bad_output_options_are_refused_before_anything_is_written() {
    let dir = scratch("outputs-bad");
    fails(
        &["hello", "-o", "x.svg", "--format", "bogus"],
        &dir,
        "invalid value 'bogus' for '--format",
    );
    fails(&["hello", "-o", "x.png", "--dpi", "0"], &dir, "--dpi 0");
    fails(&["hello", "-o", "x.png", "--dpi", "1e6"], &dir, "MAX_DPI");
    fails(&["hello", "-o", "x.png", "--dpi", "NaN"], &dir, "--dpi NaN");
    fails(
        &["hello", "-k", "400", "-o", "x.png", "--dpi", "2400"],
        &dir,
        "beyond the limit of 100000000 (MAX_PIXELS)",
    );
    fails(
        &[
            "hello world",
            "--page",
            "60x20",
            "--margin",
            "2",
            "--size",
            "10",
            "-o",
            "x.svg",
        ],
        &dir,
        "too small for the text: a line at this size",
    );
    fails(
        &[
            "supercalifragilistic",
            "--page",
            "60x60",
            "--margin",
            "5",
            "-o",
            "x.svg",
        ],
        &dir,
        "too small for the text: its widest line",
    );
    fails(
        &["hello", "-o", "/proc/ductus-test.png"],
        &dir,
        "/proc/ductus-test.png: cannot write",
    );
}

/// `--format animated` is the plotter drawing with an animation on each path: viewers without
/// SMIL (resvg here) show the finished writing, pixel for pixel; `--speed` divides every time.
#[test]
fn an_animated_svg_is_the_plotter_drawing_set_in_motion() {
    let dir = scratch("outputs-animated");
    ok(&["hello world", "-o", "still.svg"], &dir);
    ok(
        &["hello world", "-o", "moving.svg", "--format", "animated"],
        &dir,
    );
    ok(
        &[
            "hello world",
            "-o",
            "fast.svg",
            "--format",
            "animated",
            "--speed",
            "4",
        ],
        &dir,
    );
    let still = std::fs::read(dir.join("still.svg")).unwrap();
    let moving = std::fs::read_to_string(dir.join("moving.svg")).unwrap();
    let fast = std::fs::read_to_string(dir.join("fast.svg")).unwrap();
    assert_eq!(
        ductus_render::svg_to_gray(&still, 200.0).unwrap(),
        ductus_render::svg_to_gray(moving.as_bytes(), 200.0).unwrap()
    );
    let (paths, _) = layers(std::str::from_utf8(&still).unwrap());
    let animations = moving.matches("<animate ").count();
    assert_eq!(animations, paths[0].1, "one animation per stroke");
    // The last stroke's end: the longest `dur`, in seconds, four times shorter at --speed 4.
    let longest = |svg: &str| -> f64 {
        svg.split("dur=\"")
            .skip(1)
            .filter_map(|rest| rest.split("s\"").next()?.parse::<f64>().ok())
            .fold(0.0, f64::max)
    };
    let (real, quick) = (longest(&moving), longest(&fast));
    assert!(real > 1.0, "{real} s");
    assert!((real / quick - 4.0).abs() < 0.01, "{real} vs {quick} s");
    crate::write::fails(
        &[
            "hello", "-o", "x.svg", "--format", "animated", "--speed", "0",
        ],
        &dir,
        "--speed",
    );
}

/// `--format inkml|json|csv` (or those extensions): the same timed samples in three formats,
/// every variant on its own time line, pressure only with `--pressure`.
#[test]
fn timed_ink_formats_carry_the_same_samples() {
    let dir = scratch("outputs-timed");
    let args = |out: &str| -> Vec<String> {
        ["minimum", "-k", "2", "--seed", "4", "-o", out]
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    let run = |out: &str, extra: &[&str]| {
        let mut all = args(out);
        all.extend(extra.iter().map(|s| s.to_string()));
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        ok(&all, &dir);
    };
    run("ink.inkml", &[]);
    run("ink-f.inkml", &["--pressure"]);
    run("ink.json", &[]);
    run("ink.csv", &[]);
    run("ink.svg", &[]);
    // InkML: three channels, four with pressure, and as many values in every point.
    for (file, channels) in [("ink.inkml", 3), ("ink-f.inkml", 4)] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("InkML is XML");
        let ns = "http://www.w3.org/2003/InkML";
        assert_eq!(doc.root_element().tag_name().namespace(), Some(ns));
        let names: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name((ns, "channel")))
            .filter_map(|n| n.attribute("name"))
            .collect();
        assert_eq!(names.len(), channels, "{file}: {names:?}");
        let traces: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name((ns, "trace")))
            .collect();
        assert!(!traces.is_empty());
        for trace in &traces {
            for point in trace.text().unwrap().split(',') {
                assert_eq!(point.split_whitespace().count(), channels, "{file}");
            }
        }
        // A group per variant, and in each one per word with its text as the truth.
        let groups: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name((ns, "traceGroup")))
            .collect();
        let variants: Vec<_> = groups
            .iter()
            .filter(|g| g.parent_element() == Some(doc.root_element()))
            .collect();
        assert_eq!(variants.len(), 2);
        for v in variants {
            let words: Vec<_> = v
                .children()
                .filter(|n| n.has_tag_name((ns, "traceGroup")))
                .collect();
            assert_eq!(words.len(), 1, "{file}");
            let truth = words[0]
                .children()
                .find(|n| n.has_tag_name((ns, "annotation")))
                .and_then(|n| n.text());
            assert_eq!(truth, Some("minimum"));
        }
    }
    // JSON: the strokes of the plotter SVG, as many samples as CSV rows, times increasing.
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("ink.json")).unwrap()).unwrap();
    assert_eq!(json["format"], "ductus-ink");
    assert_eq!(json["variants"][0]["strokes"][0]["word"], "minimum");
    let variants = json["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 2);
    let (svg_layers, _) = layers(&std::fs::read_to_string(dir.join("ink.svg")).unwrap());
    let mut samples = 0;
    for (variant, (_, paths)) in variants.iter().zip(&svg_layers) {
        let strokes = variant["strokes"].as_array().unwrap();
        assert_eq!(strokes.len(), *paths);
        let mut last = -1.0;
        for stroke in strokes {
            for s in stroke["samples"].as_array().unwrap() {
                let t = s["t"].as_f64().unwrap();
                assert!(t > last, "time goes back: {t} after {last}");
                last = t;
                samples += 1;
            }
        }
    }
    let csv = std::fs::read_to_string(dir.join("ink.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let down = rows.iter().filter(|r| r.contains(",down,")).count();
    let up = rows.iter().filter(|r| r.contains(",up,")).count();
    assert_eq!(down, samples);
    assert_eq!(up, svg_layers.iter().map(|(_, n)| n).sum::<usize>());
    fails(
        &["hello", "-o", "x.svg", "--pressure"],
        &dir,
        "--pressure is a channel of timed ink",
    );
}

/// Every SVG format parses with usvg and renders with resvg: ink where the plotter's ink is,
/// in plausible amounts. Brush and nib files are filled outlines, one path per word.
#[test]
fn every_svg_format_parses_and_renders_where_the_writing_is() {
    let dir = scratch("outputs-svg-formats");
    let text = "Sphinx of black quartz";
    let mut ink_of = Vec::new();
    for format in ["plotter", "brush", "nib", "animated"] {
        let file = format!("{format}.svg");
        ok(
            &[text, "-o", &file, "--format", format, "--guides"]
                .into_iter()
                .filter(|a| format != "animated" || *a != "--guides")
                .collect::<Vec<_>>(),
            &dir,
        );
        let svg = std::fs::read(dir.join(&file)).unwrap();
        let tree = usvg::Tree::from_data(&svg, &usvg::Options::default())
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(tree.root().has_children(), "{file}");
        let gray = ductus_render::svg_to_gray(&svg, 150.0).unwrap();
        let dark = gray.pixels.iter().filter(|&&p| p < 128).count();
        ink_of.push((format, dark, gray));
        if format == "brush" || format == "nib" {
            let text = String::from_utf8(svg).unwrap();
            let (layers, _) = layers(&text);
            // Four words, each one filled path; nothing stroked in the writing's layer.
            assert_eq!(layers[0].1, 4, "{file}: {layers:?}");
            assert_eq!(text.matches("fill-rule=\"nonzero\"").count(), 4);
        }
    }
    let plotter = &ink_of[0];
    for (format, dark, gray) in &ink_of[1..] {
        // The brush and nib are wider than the 0.35 mm pen in places and thinner in others:
        // within a factor of three of its ink, and on the same places (the animation: exactly).
        let ratio = *dark as f64 / plotter.1 as f64;
        assert!((0.33..3.0).contains(&ratio), "{format}: {ratio}");
        let near = |image: &ductus_render::GrayImage, x: u32, y: u32| {
            (x.saturating_sub(3)..x + 4).any(|i| {
                (y.saturating_sub(3)..y + 4).any(|j| image.get(i, j).is_some_and(|p| p < 128))
            })
        };
        let (w, h) = (gray.width, gray.height);
        let (mut inked, mut near_plotter) = (0usize, 0usize);
        for y in 0..h {
            for x in 0..w {
                if gray.get(x, y).is_some_and(|p| p < 128) {
                    inked += 1;
                    near_plotter += usize::from(near(&plotter.2, x, y));
                }
            }
        }
        assert!(
            near_plotter as f64 >= 0.97 * inked as f64,
            "{format}: {near_plotter}/{inked}"
        );
    }
}
