//! `ductus trajectory`: the mean movement of a text's glyphs as CSV and JSON, and plan errors
//! reported with the JSON path.
//!
//! The glyph set is fitted here from hand-made pen strokes (an 'l' of one curve, an 'i' of a
//! stem and a delayed dot, an 'o'-less '-' without strokes), so these tests do not depend on
//! the font readers' stroke extraction.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ductus_font::{GlyphSource, Metrics, PenStroke, SourceFormat, StrokeKind};
use ductus_plan::{FitOptions, GlyphSet, Motion, fit_glyph, fit_source, stroke_problem};
use kurbo::{BezPath, ParamCurve, Vec2};

use crate::{ductus, entries, font, scratch, stderr};

fn pen(path: BezPath, kind: StrokeKind) -> PenStroke {
    let first = path.segments().next().unwrap();
    let last = path.segments().last().unwrap();
    PenStroke {
        entry: first.eval(0.0),
        entry_tangent: Vec2::new(0.0, -1.0),
        exit: last.eval(1.0),
        exit_tangent: Vec2::new(1.0, 0.0),
        path,
        kind,
        width: None,
    }
}

fn line(a: (f64, f64), b: (f64, f64)) -> BezPath {
    let mut p = BezPath::new();
    p.move_to(a);
    p.line_to(b);
    p
}

/// The test set: 'l', 'i' (with a delayed dot) and '-' without strokes, 1000 units per em.
fn test_set() -> GlyphSet {
    let source = GlyphSource {
        name: "Strokes".into(),
        format: SourceFormat::SvgDrawing,
        licence: Some("CC0".into()),
        metrics: Metrics {
            units_per_em: 1000.0,
            ascender: 800.0,
            descender: -200.0,
            x_height: Some(500.0),
            cap_height: None,
        },
        glyphs: BTreeMap::new(),
        kerning: BTreeMap::new(),
        filled: false,
    };
    let options = FitOptions::default();
    let mut set = fit_source(&source, Some(&[][..]), &options).unwrap().set;
    let mut curve = BezPath::new();
    curve.move_to((100.0, 700.0));
    curve.curve_to((100.0, 100.0), (150.0, 0.0), (300.0, 50.0));
    let glyphs = [
        ('l', vec![pen(curve, StrokeKind::Main)]),
        (
            'i',
            vec![
                pen(line((150.0, 450.0), (150.0, 0.0)), StrokeKind::Main),
                pen(line((150.0, 650.0), (152.0, 652.0)), StrokeKind::Delayed),
            ],
        ),
        ('-', vec![]),
    ];
    for (c, strokes) in glyphs {
        let fit = fit_glyph(c, &strokes, 400.0, 1000.0, &options).unwrap();
        set.glyphs.insert(c, fit.plan);
    }
    set.validate().unwrap();
    set
}

fn write_set(dir: &Path) -> (GlyphSet, PathBuf) {
    let set = test_set();
    let path = dir.join("set.json");
    std::fs::write(&path, set.to_json()).unwrap();
    (set, path)
}

/// The motions of every stroke of `c`, solved in-process.
fn motions(set: &GlyphSet, c: char, speed: f64) -> Vec<Motion> {
    set.glyphs[&c]
        .strokes
        .iter()
        .map(|s| {
            stroke_problem(s, &set.dynamics, set.units_per_em, speed)
                .unwrap()
                .mean()
                .unwrap()
        })
        .collect()
}

#[test]
fn csv_has_a_header_and_one_row_per_step() {
    let dir = scratch("trajectory-csv");
    let (set, path) = write_set(&dir);
    let run = |speed: &str| {
        let out = ductus()
            .arg("trajectory")
            .arg(&path)
            .args(["--text", "l i-l", "--speed", speed])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        String::from_utf8(out.stdout).unwrap()
    };
    let text = run("1");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("glyph,char,stroke,kind,step,t,x,y,vx,vy")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let (l, i) = (motions(&set, 'l', 1.0), motions(&set, 'i', 1.0));
    let steps = |m: &[Motion]| m.iter().map(Motion::len).sum::<usize>();
    assert_eq!(rows.len(), 2 * steps(&l) + steps(&i));
    assert!(rows.iter().all(|r| r.len() == 10));
    // Indices keep their place in the text: the space (1) and '-' (3) give no rows.
    let indices: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert!(!indices.contains(&"1") && !indices.contains(&"3"));
    assert_eq!(rows[0][..6], ["0", "l", "0", "main", "0", "0.000000"]);
    let dot: Vec<&Vec<&str>> = rows.iter().filter(|r| r[0] == "2" && r[2] == "1").collect();
    assert_eq!(dot.len(), i[1].len());
    assert!(dot.iter().all(|r| r[1] == "i" && r[3] == "delayed"));
    // Values are the library's mean, at fixed precision (4 decimals; t with 6).
    let last = rows.iter().rfind(|r| r[0] == "0").unwrap();
    let end = l[0].positions[l[0].len() - 1];
    assert_eq!(last[4], (l[0].len() - 1).to_string());
    assert_eq!(last[6], format!("{:.4}", end[0]));
    assert_eq!(last[7], format!("{:.4}", end[1]));
    assert_eq!(last[5].split('.').nth(1).unwrap().len(), 6);
    let t: f64 = last[5].parse().unwrap();
    assert!((t - (l[0].len() - 1) as f64 * set.dynamics.dt).abs() < 1e-9);

    // Twice the speed: about half the steps.
    let fast = run("2").lines().count() - 1;
    let expected = 2 * steps(&motions(&set, 'l', 2.0)) + steps(&motions(&set, 'i', 2.0));
    assert_eq!(fast, expected);
    assert!(fast < rows.len() * 3 / 4, "{fast} vs {}", rows.len());
}

#[test]
fn json_holds_every_glyph_with_its_points() {
    let dir = scratch("trajectory-json");
    let (set, path) = write_set(&dir);
    let output = dir.join("out.json");
    let out = ductus()
        .arg("trajectory")
        .arg(&path)
        .args(["--text", "i l", "--format", "json", "-o"])
        .arg(&output)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
    assert_eq!(v["format"], "ductus-trajectory");
    assert_eq!(v["version"], 1);
    assert_eq!(v["units_per_em"], 1000.0);
    assert_eq!(v["dt"], set.dynamics.dt);
    let glyphs = v["glyphs"].as_array().unwrap();
    assert_eq!(glyphs.len(), 3);
    assert_eq!(glyphs[1]["index"], 1);
    assert_eq!(glyphs[1]["char"], " ");
    assert!(glyphs[1]["strokes"].as_array().unwrap().is_empty());
    let i = &glyphs[0]["strokes"];
    assert_eq!(i[0]["kind"], "main");
    assert_eq!(i[1]["kind"], "delayed");
    let motion = &motions(&set, 'i', 1.0)[0];
    let points = i[0]["points"].as_array().unwrap();
    assert_eq!(points.len(), motion.len());
    let p = points[5].as_array().unwrap();
    assert_eq!(p.len(), 5);
    let expected = [
        5.0 * set.dynamics.dt,
        motion.positions[5][0],
        motion.positions[5][1],
        motion.velocities[5][0],
        motion.velocities[5][1],
    ];
    for (got, want) in p.iter().zip(expected) {
        assert!(
            (got.as_f64().unwrap() - want).abs() <= 5e-5,
            "{p:?} vs {expected:?}"
        );
    }
}

#[test]
fn stdin_plans_and_thread_counts_give_the_same_bytes() {
    let dir = scratch("trajectory-stdin");
    let (_, path) = write_set(&dir);
    let run = |threads: &str, stdin: bool| {
        let mut cmd = ductus();
        cmd.env("RAYON_NUM_THREADS", threads).arg("trajectory");
        if stdin {
            cmd.arg("-").stdin(std::fs::File::open(&path).unwrap());
        } else {
            cmd.arg(&path);
        }
        let out = cmd.args(["--text", "lil i"]).output().unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        out.stdout
    };
    let one = run("1", false);
    assert!(one.len() > 1000);
    assert!(one == run("2", false), "1 and 2 threads differ");
    assert!(one == run("2", true), "stdin differs from the file");
}

#[test]
fn a_planned_font_gives_a_row_per_step() {
    let dir = scratch("trajectory-pipeline");
    let plan = dir.join("script.json");
    let out = ductus()
        .arg("plan")
        .arg(font("hershey/scripts.jhf"))
        .args(["--chars", "hello", "-o"])
        .arg(&plan)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let out = ductus()
        .arg("trajectory")
        .arg(&plan)
        .args(["--text", "hello hello"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let set = GlyphSet::from_json(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    let steps: usize = "hellohello"
        .chars()
        .flat_map(|c| motions(&set, c, 1.0))
        .map(|m| m.len())
        .sum();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 1 + steps);
}

#[test]
fn bad_plans_fail_with_the_json_path_and_write_nothing() {
    let dir = scratch("trajectory-bad");
    let good = test_set().to_json();
    let mean = "\"mean\": [";
    assert!(good.contains(mean), "the test edits the first mean");
    let cases = [
        (
            good.replacen("\"advance\"", "\"colour\": 1,\n      \"advance\"", 1),
            "at `glyphs.-.colour`",
            "unknown field `colour`",
        ),
        (
            good.replacen(mean, &format!("{mean}1e999, "), 1),
            "at `glyphs.i.strokes[0].targets[0].mean",
            "",
        ),
        (
            good.replacen("\"duration\": ", "\"duration\": -", 1),
            "at `glyphs.i.strokes[0].targets[0].duration`",
            "positive",
        ),
        (
            good.replacen("\"version\": 2", "\"version\": 7", 1),
            "at `version`",
            "not supported",
        ),
        ("{".to_owned(), "at `", ""),
    ];
    // Too large: refused from its size (sparse file, nothing is read).
    let huge = dir.join("huge.json");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len((256 << 20) + 1)
        .unwrap();
    let out = ductus()
        .arg("trajectory")
        .arg(&huge)
        .args(["--text", "l"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.starts_with(&format!("error: {}: ", huge.display()))
            && err.contains("exceeds the limit"),
        "{err}"
    );
    std::fs::remove_file(&huge).unwrap();
    for (n, (text, path, reason)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad-{n}.json"));
        std::fs::write(&file, text).unwrap();
        let output = dir.join("out.csv");
        let out = ductus()
            .arg("trajectory")
            .arg(&file)
            .args(["--text", "il", "-o"])
            .arg(&output)
            .output()
            .unwrap();
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "case {n}: {err}");
        assert!(
            err.starts_with(&format!("error: {}: {path}", file.display())),
            "case {n}: {err}"
        );
        assert!(err.contains(reason), "case {n}: {err}");
        assert!(!output.exists(), "case {n}");
    }

    // Characters the set lacks are listed; whitespace needs no glyph.
    let (_, path) = write_set(&dir);
    let output = dir.join("out.csv");
    let out = ductus()
        .arg("trajectory")
        .arg(&path)
        .args(["--text", "lé x\ti", "-o"])
        .arg(&output)
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no glyph for 'é' (U+00E9), 'x' (U+0078)\n"),
        "{err}"
    );
    assert!(!output.exists());
    let out = ductus()
        .arg("trajectory")
        .arg(&path)
        .args(["--text", "l", "--speed", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        entries(&dir)
            .iter()
            .filter(|n| !n.starts_with("bad-"))
            .collect::<Vec<_>>(),
        ["set.json"]
    );
}
