//! `ductus trajectory`: the mean movement of a text's glyphs as timed ink (CSV, JSON, InkML)
//! in mm along a line, and plan errors reported with the JSON path.
//!
//! The glyph set is fitted here from hand-made pen strokes (an 'l' of one curve, an 'i' of a
//! stem and a delayed dot, an 'o'-less '-' without strokes), so these tests do not depend on
//! the font readers' stroke extraction.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;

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

/// mm per font unit at the default 4 mm x-height of the test set (x-height 500 units).
const SCALE: f64 = 4.0 / 500.0;

/// Runs `ductus trajectory SOURCE ARGS…`.
fn trajectory(source: &Path, args: &[&str]) -> Output {
    ductus()
        .arg("trajectory")
        .arg(source)
        .args(args)
        .output()
        .unwrap()
}

/// Runs `ductus trajectory SET --text TEXT -o OUTPUT`: its exit code and standard error.
fn trajectory_to(set: &Path, text: &str, output: &Path) -> (Option<i32>, String) {
    let output = output.to_str().unwrap();
    let out = trajectory(set, &["--text", text, "-o", output]);
    (out.status.code(), stderr(&out))
}

/// `x` (mm, as printed with 3 decimals) is `want` within the printing.
fn near(x: &str, want: f64) -> bool {
    (x.parse::<f64>().unwrap() - want).abs() <= 6e-4
}

#[test]
fn csv_has_a_row_per_sample_and_a_lift_per_stroke() {
    let dir = scratch("trajectory-csv");
    let (set, path) = write_set(&dir);
    let run = |speed: &str| {
        let out = trajectory(&path, &["--text", "l i-l", "--speed", speed]);
        assert!(out.status.success(), "{}", stderr(&out));
        String::from_utf8(out.stdout).unwrap()
    };
    let text = run("1");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("variant,stroke,pen,t,x,y,vx,vy,ax,ay"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let (l, i) = (motions(&set, 'l', 1.0), motions(&set, 'i', 1.0));
    let steps = |m: &[Motion]| m.iter().map(Motion::len).sum::<usize>();
    let down = rows.iter().filter(|r| r[2] == "down").count();
    let up = rows.iter().filter(|r| r[2] == "up").count();
    // The space and '-' write nothing; l, the i's stem and dot, l again: four strokes.
    assert_eq!(down, 2 * steps(&l) + steps(&i));
    assert_eq!(up, 4);
    assert!(rows.iter().all(|r| r.len() == 10 && r[0] == "mean"));
    // The first l at the origin, y down from the baseline, at 4 mm x-height.
    let start = l[0].positions[0];
    assert_eq!(rows[0][..4], ["mean", "1", "down", "0.000000"]);
    assert!(near(rows[0][4], start[0] * SCALE) && near(rows[0][5], -start[1] * SCALE));
    let end = l[0].positions[l[0].len() - 1];
    let last = &rows[l[0].len() - 1];
    assert!(
        near(last[4], end[0] * SCALE) && near(last[5], -end[1] * SCALE),
        "{last:?}"
    );
    let t: f64 = last[3].parse().unwrap();
    assert!((t - (l[0].len() - 1) as f64 * set.dynamics.dt).abs() < 1e-6);
    let v = l[0].velocities[3];
    let row = &rows[3];
    assert!(
        near(row[6], v[0] * SCALE) && near(row[7], -v[1] * SCALE),
        "{row:?}"
    );
    // The second l starts after l (400 units), the space (0.3 em), i and '-' (400 each).
    let second: Vec<&Vec<&str>> = rows.iter().filter(|r| r[1] == "4").collect();
    assert_eq!(second.len(), l[0].len() + 1);
    assert!(
        near(second[0][4], (1500.0 + start[0]) * SCALE),
        "{:?}",
        second[0]
    );
    // One time line: every stroke starts after the last one's lift.
    let times: Vec<f64> = rows.iter().map(|r| r[3].parse().unwrap()).collect();
    assert!(times.windows(2).all(|w| w[1] >= w[0]));
    // The dot is the i's second stroke, right after its stem.
    let dot: Vec<&Vec<&str>> = rows
        .iter()
        .filter(|r| r[1] == "3" && r[2] == "down")
        .collect();
    assert_eq!(dot.len(), i[1].len());

    // Twice the speed: about half the samples.
    let fast = run("2").lines().count() - 1 - 4;
    let expected = 2 * steps(&motions(&set, 'l', 2.0)) + steps(&motions(&set, 'i', 2.0));
    assert_eq!(fast, expected);
    assert!(fast < down * 3 / 4, "{fast} vs {down}");
}

#[test]
fn json_and_inkml_name_each_strokes_glyph() {
    let dir = scratch("trajectory-json");
    let (set, path) = write_set(&dir);
    let write = |name: &str, format: Option<&str>| {
        let output = dir.join(name);
        let mut cmd = ductus();
        cmd.arg("trajectory")
            .arg(&path)
            .args(["--text", "i l", "-o"])
            .arg(&output);
        if let Some(format) = format {
            cmd.args(["--format", format]);
        }
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(out.stdout.is_empty());
        std::fs::read_to_string(&output).unwrap()
    };
    // The format follows the extension unless --format says.
    let v: serde_json::Value = serde_json::from_str(&write("out.json", None)).unwrap();
    assert_eq!(
        v,
        serde_json::from_str::<serde_json::Value>(&write("out.txt", Some("json"))).unwrap()
    );
    assert_eq!(v["format"], "ductus-ink");
    assert_eq!(v["text"], "i l");
    assert_eq!(v["axes"], "x right, y down");
    let variants = v["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 1);
    assert_eq!(variants[0]["label"], "mean");
    let strokes = variants[0]["strokes"].as_array().unwrap();
    let words: Vec<&str> = strokes
        .iter()
        .map(|s| s["word"].as_str().unwrap())
        .collect();
    assert_eq!(words, ["i", "i", "l"]);
    let motion = &motions(&set, 'i', 1.0)[1];
    let dot = &strokes[1];
    assert_eq!(dot["dt"], set.dynamics.dt);
    let samples = dot["samples"].as_array().unwrap();
    assert_eq!(samples.len(), motion.len());
    let s = &samples[1];
    let f = |k: &str| s[k].as_f64().unwrap();
    let start = dot["start"].as_f64().unwrap();
    assert!((f("t") - start - set.dynamics.dt).abs() < 1e-6, "{s}");
    let expected = [
        ("x", motion.positions[1][0] * SCALE),
        ("y", -motion.positions[1][1] * SCALE),
        ("vx", motion.velocities[1][0] * SCALE),
        ("vy", -motion.velocities[1][1] * SCALE),
        ("ax", motion.accelerations[1][0] * SCALE),
        ("ay", -motion.accelerations[1][1] * SCALE),
    ];
    for (k, want) in expected {
        assert!((f(k) - want).abs() <= 6e-4, "{k}: {s} vs {want}");
    }

    // InkML: a trace group per glyph under the variant's, its truth the character.
    let inkml = write("out.inkml", None);
    let doc = roxmltree::Document::parse(&inkml).unwrap();
    let groups: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("traceGroup"))
        .collect();
    assert_eq!(groups.len(), 3, "{inkml}");
    let truth = |g: &roxmltree::Node| {
        g.children()
            .find(|c| c.has_tag_name("annotation") && c.attribute("type") == Some("truth"))
            .and_then(|c| c.text())
            .map(str::to_owned)
    };
    assert_eq!(truth(&groups[1]).as_deref(), Some("i"));
    assert_eq!(truth(&groups[2]).as_deref(), Some("l"));
    let traces = |g: &roxmltree::Node| g.children().filter(|c| c.has_tag_name("trace")).count();
    assert_eq!((traces(&groups[1]), traces(&groups[2])), (2, 1));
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
    let out = trajectory(&plan, &["--text", "hello hello"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let set = GlyphSet::from_json(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    let steps: usize = "hellohello"
        .chars()
        .flat_map(|c| motions(&set, c, 1.0))
        .map(|m| m.len())
        .sum();
    // The font fitted on the fly for the text's characters moves the same (without a space:
    // the plan of "hello" has none, the font fitted on the fly its own).
    let run = |glyphs: &[&std::ffi::OsStr]| {
        let out = ductus()
            .arg("trajectory")
            .args(glyphs)
            .args(["--text", "hellohello"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        out.stdout
    };
    let fitted = run(&["-g".as_ref(), font("hershey/scripts.jhf").as_os_str()]);
    assert!(fitted.len() > 10_000, "{} bytes", fitted.len());
    assert!(
        fitted == run(&[plan.as_os_str()]),
        "-g FONT and the plan of the font differ"
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // A header, the samples, and a pen-up row after each stroke.
    let strokes: usize = "hellohello"
        .chars()
        .map(|c| set.glyphs[&c].strokes.len())
        .sum();
    assert_eq!(text.lines().count(), 1 + steps + strokes);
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
    let out = trajectory(&huge, &["--text", "l"]);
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
        let (code, err) = trajectory_to(&file, "il", &output);
        assert_eq!(code, Some(1), "case {n}: {err}");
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
    let (code, err) = trajectory_to(&path, "lé x\ti", &output);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("no glyph for 'é' (U+00E9), 'x' (U+0078)\n"),
        "{err}"
    );
    assert!(!output.exists());
    let out = trajectory(&path, &["--text", "l", "--speed", "0"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        entries(&dir)
            .iter()
            .filter(|n| !n.starts_with("bad-"))
            .collect::<Vec<_>>(),
        ["set.json"]
    );
}

/// The peak resident memory of a run, KiB: its `VmHWM` read from `/proc` until it ends (the
/// last reading before the process is reaped).
pub(crate) fn peak_memory_kib(mut child: std::process::Child) -> (std::process::ExitStatus, u64) {
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(status) = std::fs::read_to_string(&status_file)
            && let Some(line) = status.lines().find(|l| l.starts_with("VmHWM:"))
        {
            let kib = line
                .split_whitespace()
                .nth(1)
                .and_then(|v| v.parse::<u64>().ok());
            peak = peak.max(kib.unwrap_or(0));
        }
        if let Some(status) = child.try_wait().unwrap() {
            return (status, peak);
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// A long text's trajectory streams to its file: 25 000 characters (2 million samples,
/// 100 MB of CSV) in well under 100 MB of memory, where holding it whole took 270 MB.
#[test]
fn a_long_trajectory_streams_in_bounded_memory() {
    let dir = scratch("trajectory-memory");
    let text: String = "the quick brown fox jumps over the lazy dog "
        .repeat(1000)
        .chars()
        .take(25_000)
        .collect();
    let out = dir.join("long.csv");
    let child = ductus()
        .args(["trajectory", "--size", "1.5", "--text", &text, "-o"])
        .arg(&out)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let (status, peak) = peak_memory_kib(child);
    assert!(status.success());
    let bytes = std::fs::metadata(&out).unwrap().len();
    assert!(bytes > 80 << 20, "{bytes} bytes");
    assert!(peak > 0 && peak < 100 << 10, "peak {peak} KiB");
}
