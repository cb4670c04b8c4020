//! `ductus font`: fonts checked by the tools fonts are judged with — fontTools (every table,
//! a TTX round trip), OTS (the sanitiser browsers run), fontbakery's universal profile — and
//! by Chromium using the WOFF2 through `@font-face`; bad requests refused with nothing written.
//!
//! Needs Python with fontTools, opentype-sanitizer and fontbakery, and Debian's chromium
//! (`.ci/run` installs them all).

use std::path::Path;
use std::process::{Command, Output};

use crate::{ductus, entries, font, scratch, stderr};

/// Runs `ductus font ARGS` in `dir`.
fn run(args: &[&str], dir: &Path) -> Output {
    ductus()
        .arg("font")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run ductus font")
}

fn ok(args: &[&str], dir: &Path) {
    let out = run(args, dir);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
}

/// Runs a Python script with `args` in `dir`; its standard output. A missing module is a
/// failure that says how to install it.
fn python(script: &str, args: &[&str], dir: &Path) -> String {
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run python3");
    assert!(
        out.status.success(),
        "python3 failed (are fonttools, opentype-sanitizer and fontbakery installed? \
         .ci/run installs them): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// fontTools reads every table of both embedded sets' fonts and compiles them again from
/// TTX; OTS passes them (the TTF and the WOFF2); the glyph count is 1 + K × characters.
#[test]
fn fonts_pass_fonttools_and_ots() {
    let dir = scratch("font-tools");
    ok(&["-o", "scripts.ttf"], &dir);
    ok(&["-g", "readability", "-k", "3", "-o", "print.woff2"], &dir);
    ok(
        &["-k", "2", "--pen", "single-line", "-o", "single.ttf"],
        &dir,
    );
    let script = r#"
import io, json, sys
import xml.etree.ElementTree as ET
import ots
from fontTools.ttLib import TTFont
out = {}
for path in sys.argv[1:]:
    font = TTFont(path)
    tables = sorted(font.keys())
    for tag in tables:
        font[tag]  # decompile every table
    xml = io.StringIO()
    font.saveXML(xml)
    again = TTFont()
    again.importXML(io.StringIO(xml.getvalue()))
    buffer = io.BytesIO()
    again.save(buffer)
    sanitized = ots.sanitize(path, path + ".ots", capture_output=True)
    cmap = font.getBestCmap()
    out[path] = {
        "tables": tables,
        "glyphs": len(font.getGlyphOrder()),
        "chars": len(cmap),
        "ots": sanitized.returncode,
        "ots_says": (sanitized.stdout + sanitized.stderr).decode(),
        "roundtrip": len(buffer.getvalue()),
        "family": font["name"].getDebugName(1),
        "calt": "calt" in [r.FeatureTag for r in font["GSUB"].table.FeatureList.FeatureRecord],
        "svg": [(start, end, ET.fromstring(doc).find(".//{http://www.w3.org/2000/svg}g").get("id"),
                 doc.count("<path"))
                for doc, start, end in font["SVG "].docList] if "SVG " in font else [],
        "ligatures": sum(1 for g in font.getGlyphOrder() if "_" in g and "." not in g),
        "joined": sum(1 for g in font.getGlyphOrder()
                      if any(f in g for f in (".init.", ".medi.", ".fina.")) and ".alt" not in g),
    }
print(json.dumps(out))
"#;
    let report = python(script, &["scripts.ttf", "print.woff2", "single.ttf"], &dir);
    let report: serde_json::Value = serde_json::from_str(&report).unwrap();
    // The single-line font: a document per glyph with ink (every glyph but .notdef and the
    // spaces), each naming its glyph and drawing one path, and OTS keeps the table.
    let single = &report["single.ttf"];
    assert_eq!(
        single["ots"], 0,
        "single.ttf: OTS says {}",
        single["ots_says"]
    );
    let docs = single["svg"].as_array().unwrap();
    let glyphs = single["glyphs"].as_u64().unwrap() as usize;
    assert_eq!(docs.len(), glyphs - 1 - 2, "single.ttf: {glyphs} glyphs");
    for doc in docs {
        let (start, end) = (doc[0].as_u64().unwrap(), doc[1].as_u64().unwrap());
        assert_eq!(start, end);
        assert_eq!(doc[2], format!("glyph{start}"));
        assert_eq!(doc[3], 1, "{doc}");
    }
    // The cursive set has no U+00A0 (the font maps it to the space); the print set has one.
    for (file, k, family, shared) in [
        ("scripts.ttf", 5, "Ductus Hershey Script Simplex", 1),
        ("print.woff2", 3, "Ductus EMS Readability", 0),
    ] {
        let r = &report[file];
        assert_eq!(r["ots"], 0, "{file}: OTS says {}", r["ots_says"]);
        assert!(r["roundtrip"].as_u64().unwrap() > 1000, "{file}: {r}");
        assert_eq!(r["family"], family);
        assert_eq!(r["calt"], true);
        // .notdef, then K alternates of every character (the space included) and, for the
        // script, of its ligatures and every joined form of its letters and ligatures (three
        // to eight per letter).
        let glyphs = r["glyphs"].as_u64().unwrap();
        let chars = r["chars"].as_u64().unwrap();
        let joined = r["joined"].as_u64().unwrap();
        let ligatures = r["ligatures"].as_u64().unwrap();
        assert_eq!((glyphs - 1) % k, 0, "{file}: {glyphs} glyphs");
        assert_eq!(
            (glyphs - 1) / k,
            chars - shared + ligatures + joined,
            "{file}: {glyphs} glyphs, {chars} characters, {ligatures} ligatures, {joined} joined forms"
        );
        let letters = if file == "scripts.ttf" {
            52 + ligatures
        } else {
            0
        };
        assert!(
            (3 * letters..=8 * letters).contains(&joined),
            "{file}: {joined} joined forms"
        );
        let tables: Vec<&str> = r["tables"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t.as_str().unwrap())
            .collect();
        for tag in [
            "GSUB", "OS/2", "cmap", "gasp", "glyf", "head", "hhea", "hmtx", "loca",
        ] {
            assert!(tables.contains(&tag), "{file}: no {tag} in {tables:?}");
        }
    }
}

/// fontbakery's universal profile finds nothing at FAIL level (or worse) in the joined cursive,
/// the print and the single-line fonts but what is documented in docs/fonts.md: the print set
/// has Ð and no ð (the source lacks it), which `case_mapping` reports. The one check that needs
/// the network is left out.
#[test]
fn fonts_pass_fontbakery_universal() {
    let dir = scratch("font-fontbakery");
    ok(&["-o", "scripts.ttf"], &dir);
    ok(&["-g", "readability", "-o", "print.ttf"], &dir);
    ok(
        &["-k", "2", "--pen", "single-line", "-o", "single.ttf"],
        &dir,
    );
    let fonts = ["scripts", "print", "single"];
    // One run per font: together, fontbakery would judge them as one family.
    let runs: Vec<_> = fonts
        .iter()
        .map(|name| {
            Command::new("fontbakery")
                .args(["check-universal", "-x", "fontdata_namecheck", "--json"])
                .arg(format!("{name}.json"))
                .arg(format!("{name}.ttf"))
                .current_dir(&dir)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .expect("run fontbakery (pip install fontbakery; .ci/run does)")
        })
        .collect();
    let mut bad = Vec::new();
    for (name, run) in fonts.iter().zip(runs) {
        let out = run.wait_with_output().unwrap();
        let report = std::fs::read_to_string(dir.join(format!("{name}.json")))
            .unwrap_or_else(|_| panic!("fontbakery wrote no report: {}", stderr(&out)));
        let report: serde_json::Value = serde_json::from_str(&report).unwrap();
        for section in report["sections"].as_array().unwrap() {
            for check in section["checks"].as_array().unwrap() {
                let status = check["result"].as_str().unwrap_or("");
                if matches!(status, "FAIL" | "FATAL" | "ERROR") {
                    let id = check["key"][1].as_str().unwrap_or("?").to_owned();
                    bad.push((status.to_owned(), id, format!("{name}.ttf")));
                }
            }
        }
    }
    // The ligatures have their carets (fontbakery warns of ligatures without).
    let report = std::fs::read_to_string(dir.join("scripts.json")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&report).unwrap();
    let carets: Vec<&str> = report["sections"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| s["checks"].as_array().unwrap())
        .filter(|c| {
            c["key"][1]
                .as_str()
                .is_some_and(|k| k.contains("ligature_carets"))
        })
        .filter_map(|c| c["result"].as_str())
        .collect();
    assert_eq!(
        carets,
        ["PASS"],
        "fontbakery ligature_carets on scripts.ttf"
    );
    let documented = |(status, id, file): &(String, String, String)| {
        status == "FAIL" && id.contains("case_mapping") && file.ends_with("print.ttf")
    };
    let undocumented: Vec<_> = bad.iter().filter(|b| !documented(b)).collect();
    assert!(undocumented.is_empty(), "fontbakery: {undocumented:?}");
}

/// Chromium loads the WOFF2 through `@font-face` (the FontFace's status is "loaded") and draws
/// the text with it: ink where the text is, and not the fallback font's shapes.
#[test]
fn chromium_writes_with_the_woff2() {
    let Some(chromium) = crate::chromium("the @font-face test") else {
        return;
    };
    let dir = scratch("font-chromium");
    ok(
        &["-o", "hand.woff2", "--chars", "abcdefghijklmnopqrstuvwxyz"],
        &dir,
    );
    let page = |family: &str| {
        format!(
            "<!doctype html><html><head><style>\
             @font-face {{ font-family: Hand; src: url(hand.woff2) format('woff2'); }}\
             body {{ margin: 0; background: #fff; }}\
             p {{ font: 64px {family}; margin: 40px; color: #000; }}\
             </style></head><body><p id=t>hello minimum</p>\
             <script>document.fonts.load('64px Hand').then(f => \
             document.title = 'fonts: ' + f.map(x => x.status).join());</script></body></html>"
        )
    };
    std::fs::write(dir.join("hand.html"), page("Hand, monospace")).unwrap();
    std::fs::write(dir.join("fallback.html"), page("monospace")).unwrap();
    let browse = |html: &str, what: &str| headless(&chromium, &dir, html, (900, 200), what);
    let dom = browse("hand.html", "--dump-dom");
    assert!(dom.contains("<title>fonts: loaded</title>"), "{dom}");
    for html in ["hand.html", "fallback.html"] {
        let png = dir.join(html.replace(".html", ".png"));
        browse(html, &format!("--screenshot={}", png.display()));
    }
    let dark = |file: &str| -> Vec<bool> {
        let png = std::fs::read(dir.join(file)).unwrap();
        let pixmap = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        pixmap.pixels().iter().map(|p| p.green() < 128).collect()
    };
    let (hand, fallback) = (dark("hand.png"), dark("fallback.png"));
    let ink = hand.iter().filter(|d| **d).count();
    assert!(ink > 2000, "{ink} dark pixels: no text drawn");
    let differ = hand.iter().zip(&fallback).filter(|(a, b)| a != b).count();
    assert!(
        differ > ink / 2,
        "{differ} of {ink} pixels differ from the fallback font's: the WOFF2 is not used"
    );
}

/// Headless Chromium on the page `html` of `dir` in a window of `window` pixels, with its own
/// profile, doing `what` (`--dump-dom`, `--screenshot=FILE`): its standard output.
fn headless(chromium: &Path, dir: &Path, html: &str, window: (usize, usize), what: &str) -> String {
    let profile = dir.join(format!("{html}.profile"));
    let out = Command::new(chromium)
        .args(crate::HEADLESS)
        .arg("--virtual-time-budget=5000")
        .arg(format!("--window-size={},{}", window.0, window.1))
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(what)
        .arg(format!("file://{}", dir.join(html).display()))
        .output()
        .expect("run chromium");
    assert!(out.status.success(), "chromium: {}", stderr(&out));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The pen-down strokes `ductus write` makes of `word` (from its CSV: pen-down rows by stroke).
fn written_strokes(word: &str, dir: &Path) -> usize {
    ductus_ok(&["write", word, "--format", "csv", "-o", "word.csv"], dir);
    let csv = std::fs::read_to_string(dir.join("word.csv")).unwrap();
    let strokes: std::collections::BTreeSet<&str> = csv
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(2) == Some("down"))
        .filter_map(|l| l.split(',').nth(1))
        .collect();
    strokes.len()
}

fn ductus_ok(args: &[&str], dir: &Path) {
    let out = ductus().args(args).current_dir(dir).output().unwrap();
    assert!(out.status.success(), "ductus {args:?}: {}", stderr(&out));
}

/// The pieces of ink of a screenshot: 8-connected components of dark pixels (green < 160),
/// those of at least `least` pixels, in each band of `bands` rows: their sizes and boxes
/// (x0, y0, x1, y1).
fn ink_pieces(png: &Path, bands: usize, least: usize) -> Vec<Vec<(usize, [usize; 4])>> {
    let pixmap = resvg::tiny_skia::Pixmap::decode_png(&std::fs::read(png).unwrap()).unwrap();
    let (w, h) = (pixmap.width() as usize, pixmap.height() as usize);
    let dark: Vec<bool> = pixmap.pixels().iter().map(|p| p.green() < 160).collect();
    let mut seen = vec![false; w * h];
    let mut pieces = vec![Vec::new(); bands];
    for start in 0..w * h {
        if !dark[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let (mut stack, mut size) = (vec![start], 0);
        let mut bounds = [usize::MAX, usize::MAX, 0, 0];
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % w, i / w);
            bounds = [
                bounds[0].min(x),
                bounds[1].min(y),
                bounds[2].max(x),
                bounds[3].max(y),
            ];
            let (x, y) = (x as isize, y as isize);
            for (dx, dy) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w as isize || ny >= h as isize {
                    continue;
                }
                let n = ny as usize * w + nx as usize;
                if dark[n] && !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        if size >= least {
            pieces[(bounds[1] * bands / h).min(bands - 1)].push((size, bounds));
        }
    }
    pieces
}

/// Joined cursive as a browser draws it: each word that `ductus write` writes in one pen-down
/// stroke is one piece of ink in Chromium with the font (its glyphs overlap at every join, at
/// a large and a text size), while with `--unjoined` "rococo" falls apart into its letters.
#[test]
fn chromium_joins_each_word_into_one_piece_of_ink() {
    let Some(chromium) = crate::chromium("the joined-font test") else {
        return;
    };
    let dir = scratch("font-joined");
    let words = ["common", "banana", "summer", "rococo", "moon", "rose"];
    for word in words {
        assert_eq!(
            written_strokes(word, &dir),
            1,
            "ductus write lifts the pen in {word}"
        );
    }
    let chars = "abcemnorsu";
    ok(&["-o", "joined.ttf", "--chars", chars], &dir);
    ok(&["-o", "plain.ttf", "--chars", chars, "--unjoined"], &dir);
    for (font, size) in [("joined", 96), ("joined", 37), ("plain", 96)] {
        let lines: String = words.iter().map(|w| format!("<p>{w}</p>")).collect();
        let html = format!(
            "<!doctype html><html><head><style>\
             @font-face {{ font-family: Hand; src: url({font}.ttf); }}\
             body {{ margin: 0; background: #fff; }}\
             p {{ font: {size}px Hand; height: {line}px; margin: 0 20px; color: #000; }}\
             </style></head><body>{lines}</body></html>",
            line = 2 * size
        );
        let page = format!("{font}-{size}.html");
        std::fs::write(dir.join(&page), html).unwrap();
        let png = dir.join(format!("{font}-{size}.png"));
        let window = (900, 2 * size * words.len());
        headless(
            &chromium,
            &dir,
            &page,
            window,
            &format!("--screenshot={}", png.display()),
        );
        let pieces = ink_pieces(&png, words.len(), 6);
        if font == "joined" {
            for (pieces, word) in pieces.iter().zip(words) {
                assert_eq!(pieces.len(), 1, "{word} at {size}px: {pieces:?}");
            }
        } else {
            // The plain forms touch where a letter starts at its neighbour's exit, and part
            // where it starts elsewhere (the o of "rococo" at the top of its bowl).
            let counts: Vec<usize> = pieces.iter().map(Vec::len).collect();
            assert!(counts[3] >= 2, "unjoined {words:?}: {counts:?} pieces");
        }
    }
}

/// A bad request fails with a message naming the problem and writes nothing.
#[test]
fn bad_font_requests_are_refused() {
    let dir = scratch("font-bad");
    let dancing = font("outline/DancingScript-Regular.otf");
    let dancing = dancing.to_str().unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["-o", "x.pdf"], "a font file ends in .ttf, .woff2 or .svg"),
        (&["-o", "x.ttf", "-k", "0"], "--alternates must be 1 to 64"),
        (
            &["-o", "x.ttf", "-k", "1000"],
            "--alternates must be 1 to 64",
        ),
        (
            &["-o", "x.ttf", "--weight", "0"],
            "weight must be between 0.1 and 5",
        ),
        (&["-o", "x.ttf", "--chars", "aé"], "'é'"),
        (&["-o", "x.ttf", "--neatness", "2"], "--neatness"),
        (&["-o", "missing/x.ttf"], "missing/x.ttf"),
        (
            &[
                "-g",
                dancing,
                "--chars",
                "a",
                "--name",
                "Dancing Script Hand",
                "-o",
                "x.ttf",
            ],
            "a Reserved Font Name of the source's licence",
        ),
    ];
    for (args, expected) in cases {
        let before = entries(&dir);
        let out = run(args, &dir);
        let err = stderr(&out);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(
            err.contains(expected),
            "{args:?}: expected {expected:?} in {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(entries(&dir), before, "{args:?} left files behind");
    }
}

/// The single-line SVG font is a glyph source like the EMS fonts: ductus writes with it again
/// (fitted on the fly), every letter of the text found.
#[test]
fn the_svg_font_is_a_source_to_write_with() {
    let dir = scratch("font-svg");
    ok(&["-k", "2", "--chars", "helo", "-o", "single.svg"], &dir);
    let svg = std::fs::read_to_string(dir.join("single.svg")).unwrap();
    assert!(svg.contains("<font-face font-family=\"Ductus Hershey Script Simplex\""));
    let out = ductus()
        .args(["write", "hello", "-g", "single.svg", "-o", "hello.svg"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let written = std::fs::read_to_string(dir.join("hello.svg")).unwrap();
    assert!(written.matches("<path").count() >= 1, "{written}");
}

/// A kerned source font's kerning is the font's: fontTools finds DejaVu Sans's A–V pair
/// (negative: closer) for every form of A and V, and none for o–o.
#[test]
fn kerning_comes_from_the_source_font() {
    let dir = scratch("font-kerning");
    let dejavu = font("outline/DejaVuSans.ttf");
    ok(
        &[
            "-g",
            dejavu.to_str().unwrap(),
            "--chars",
            "AVo",
            "-k",
            "2",
            "-o",
            "dv.ttf",
        ],
        &dir,
    );
    let script = r#"
import sys
from fontTools.ttLib import TTFont
font = TTFont(sys.argv[1])
def kern(a, b):
    total = 0
    for lookup in font["GPOS"].table.LookupList.Lookup:
        for sub in lookup.SubTable:
            if a not in sub.Coverage.glyphs:
                continue
            c1 = sub.ClassDef1.classDefs.get(a, 0)
            c2 = sub.ClassDef2.classDefs.get(b, 0)
            value = sub.Class1Record[c1].Class2Record[c2].Value1
            total += getattr(value, "XAdvance", 0) or 0
    return total
print(kern("A", "V"), kern("A.alt1", "V.alt1"), kern("A", "V.alt1"), kern("o", "o"))
"#;
    let out = python(script, &["dv.ttf"], &dir);
    let values: Vec<i64> = out.split_whitespace().map(|v| v.parse().unwrap()).collect();
    assert!(values[0] < 0, "A–V: {out}");
    assert_eq!(values[0], values[1], "{out}");
    assert_eq!(values[0], values[2], "{out}");
    assert_eq!(values[3], 0, "{out}");
}
