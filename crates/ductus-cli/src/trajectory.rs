//! `ductus trajectory`: the mean pen movement of each glyph of a text, as CSV or JSON rows.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ductus::plan::{GlyphSet, Motion, StrokeKind, stroke_problem};
use rayon::prelude::*;

use ductus::glyphs::MAX_PLAN_BYTES;

use crate::files::{read_to_limit, write_output};
use crate::plan::label;

/// Most characters in `--text`: one run writes at most this many glyphs (a long novel chapter).
pub(crate) const MAX_TEXT_CHARS: usize = 100_000;

/// Decimals of `t`, seconds (µs).
const TIME_DECIMALS: usize = 6;
/// Decimals of positions and velocities, font units.
const VALUE_DECIMALS: usize = 4;

/// The `format` tag of the JSON output.
const FORMAT: &str = "ductus-trajectory";
/// Its version.
const VERSION: u32 = 1;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    /// One row per time step with a header line.
    Csv,
    /// One document with the glyphs, their strokes and their points.
    Json,
}

#[derive(Debug, Args)]
pub(crate) struct TrajectoryArgs {
    /// The glyph set (a `ductus plan` output), or `-` to read it from standard input. Without
    /// it, the embedded set named by --glyphs.
    plan: Option<PathBuf>,
    /// The embedded glyph set to use when no PLAN is given: `scripts` (connected cursive from
    /// Hershey scripts.jhf, printable ASCII) or `readability` (print, EMS Readability, ASCII and
    /// Latin-1).
    #[arg(
        long,
        value_name = "NAME",
        default_value = "scripts",
        conflicts_with = "plan"
    )]
    glyphs: String,
    /// The text to write: one glyph per character. Spaces and characters without strokes give
    /// no rows but keep their index.
    #[arg(long, value_name = "TEXT")]
    text: String,
    /// Output format: `csv` (columns glyph, char, stroke, kind, step, t, x, y, vx, vy) or `json`.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    /// Write to this file (default, or `-`: standard output), atomically.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Writing speed: every target's duration is divided by S (default 1: the plan's timing).
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    speed: f64,
}

/// The solved strokes of one character of the text.
struct GlyphMotion {
    index: usize,
    c: char,
    strokes: Vec<(StrokeKind, Motion)>,
}

pub(crate) fn run(args: &TrajectoryArgs) -> Result<()> {
    if !(args.speed.is_finite() && args.speed > 0.0) {
        bail!("--speed must be positive and finite, found {}", args.speed);
    }
    let text: Vec<char> = args.text.chars().collect();
    if text.iter().all(|c| c.is_whitespace()) {
        bail!("--text is empty: give the characters to write");
    }
    if text.len() > MAX_TEXT_CHARS {
        bail!(
            "--text has {} characters, more than the limit of {MAX_TEXT_CHARS}",
            text.len()
        );
    }
    let (shown, set) = match &args.plan {
        Some(path) => load_plan(path)?,
        None => {
            let loaded = ductus::glyphs::embedded(&args.glyphs)?;
            (loaded.shown, loaded.set)
        }
    };
    let wanted: String = text.iter().filter(|c| !c.is_whitespace()).collect();
    let missing = set.missing(&wanted);
    if !missing.is_empty() {
        return Err(ductus::plan::Error::MissingGlyphs { chars: missing })
            .context(format!("{shown}: --text"));
    }
    let glyphs = solve(&set, &text, args.speed).context(shown)?;
    let out = match args.format {
        Format::Csv => csv(&glyphs),
        Format::Json => json(&set, &glyphs),
    };
    write_output(args.output.as_deref(), out.as_bytes())
}

/// Reads and validates a glyph set from a file, or from standard input for `-`; returns the name
/// to show in messages with the set.
pub(crate) fn load_plan(path: &Path) -> Result<(String, GlyphSet)> {
    if path.as_os_str() != "-" {
        let loaded = ductus::glyphs::read_plan(path)?;
        return Ok((loaded.shown, loaded.set));
    }
    let bytes = read_to_limit(std::io::stdin().lock(), MAX_PLAN_BYTES, "a glyph set")
        .context("standard input")?;
    let set = ductus::glyphs::plan_from_bytes(&bytes).context("standard input")?;
    Ok(("standard input".to_owned(), set))
}

/// The mean movement of every stroke of every character, in text order (strokes solved in
/// parallel, results in order).
fn solve(set: &GlyphSet, text: &[char], speed: f64) -> Result<Vec<GlyphMotion>> {
    let jobs: Vec<(usize, char, usize)> = text
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            let n = set.glyphs.get(c).map_or(0, |g| g.strokes.len());
            (0..n).map(move |s| (i, *c, s))
        })
        .collect();
    let solved: Vec<Result<Motion>> = jobs
        .par_iter()
        .map(|&(i, c, s)| {
            let stroke = &set.glyphs[&c].strokes[s];
            stroke_problem(stroke, &set.dynamics, set.units_per_em, speed)
                .and_then(|p| p.mean())
                .with_context(|| format!("glyph {} (text index {i}), stroke {s}", label(c)))
        })
        .collect();
    let mut glyphs: Vec<GlyphMotion> = text
        .iter()
        .enumerate()
        .map(|(index, &c)| GlyphMotion {
            index,
            c,
            strokes: Vec::new(),
        })
        .collect();
    for ((i, c, s), motion) in jobs.into_iter().zip(solved) {
        let kind = set.glyphs[&c].strokes[s].kind;
        glyphs[i].strokes.push((kind, motion?));
    }
    Ok(glyphs)
}

fn kind_name(kind: StrokeKind) -> &'static str {
    match kind {
        StrokeKind::Main => "main",
        StrokeKind::Delayed => "delayed",
    }
}

fn csv(glyphs: &[GlyphMotion]) -> String {
    let mut out = String::from("glyph,char,stroke,kind,step,t,x,y,vx,vy\n");
    for g in glyphs {
        let c = csv_field(g.c);
        for (s, (kind, motion)) in g.strokes.iter().enumerate() {
            for (step, (p, v)) in motion.positions.iter().zip(&motion.velocities).enumerate() {
                let _ = writeln!(
                    out,
                    "{},{c},{s},{},{step},{},{},{},{},{}",
                    g.index,
                    kind_name(*kind),
                    fixed(step as f64 * motion.dt, TIME_DECIMALS),
                    fixed(p[0], VALUE_DECIMALS),
                    fixed(p[1], VALUE_DECIMALS),
                    fixed(v[0], VALUE_DECIMALS),
                    fixed(v[1], VALUE_DECIMALS),
                );
            }
        }
    }
    out
}

/// A character as a CSV field, quoted when it is a comma, a quote or a control character.
fn csv_field(c: char) -> String {
    if c == '"' {
        "\"\"\"\"".to_owned()
    } else if c == ',' || c.is_control() {
        format!("\"{c}\"")
    } else {
        c.to_string()
    }
}

fn json(set: &GlyphSet, glyphs: &[GlyphMotion]) -> String {
    let number = |v: f64| serde_json::Value::from(v).to_string();
    let mut out = String::new();
    let _ = writeln!(out, "{{");
    let _ = writeln!(out, "  \"format\": \"{FORMAT}\",");
    let _ = writeln!(out, "  \"version\": {VERSION},");
    let _ = writeln!(out, "  \"units_per_em\": {},", number(set.units_per_em));
    let _ = writeln!(out, "  \"dt\": {},", number(set.dynamics.dt));
    out.push_str("  \"glyphs\": [");
    for (gi, g) in glyphs.iter().enumerate() {
        out.push_str(if gi == 0 { "\n" } else { ",\n" });
        let c = serde_json::Value::from(g.c.to_string()).to_string();
        let _ = write!(
            out,
            "    {{ \"index\": {}, \"char\": {c}, \"strokes\": [",
            g.index
        );
        for (si, (kind, motion)) in g.strokes.iter().enumerate() {
            out.push_str(if si == 0 { "\n" } else { ",\n" });
            let _ = write!(
                out,
                "      {{ \"kind\": \"{}\", \"points\": [",
                kind_name(*kind)
            );
            for (step, (p, v)) in motion.positions.iter().zip(&motion.velocities).enumerate() {
                out.push_str(if step == 0 { "\n" } else { ",\n" });
                let _ = write!(
                    out,
                    "        [{}, {}, {}, {}, {}]",
                    fixed(step as f64 * motion.dt, TIME_DECIMALS),
                    fixed(p[0], VALUE_DECIMALS),
                    fixed(p[1], VALUE_DECIMALS),
                    fixed(v[0], VALUE_DECIMALS),
                    fixed(v[1], VALUE_DECIMALS),
                );
            }
            out.push_str(if motion.is_empty() {
                "] }"
            } else {
                "\n      ] }"
            });
        }
        out.push_str(if g.strokes.is_empty() {
            "] }"
        } else {
            "\n    ] }"
        });
    }
    out.push_str(if glyphs.is_empty() { "]\n" } else { "\n  ]\n" });
    out.push_str("}\n");
    out
}

/// `v` with `decimals` decimals, never negative zero.
fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].bytes().all(|b| b == b'0' || b == b'.') {
        s[1..].to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_and_numbers() {
        assert_eq!(csv_field(','), "\",\"");
        assert_eq!(csv_field('"'), "\"\"\"\"");
        assert_eq!(csv_field('a'), "a");
        assert_eq!(fixed(-0.00001, 4), "0.0000");
        assert_eq!(fixed(2.5, 6), "2.500000");
    }

    #[test]
    fn json_of_glyphs_without_strokes_is_valid() {
        let glyphs = [
            GlyphMotion {
                index: 0,
                c: ' ',
                strokes: vec![],
            },
            GlyphMotion {
                index: 1,
                c: '"',
                strokes: vec![(
                    StrokeKind::Delayed,
                    Motion {
                        dt: 0.01,
                        positions: vec![[1.0, 2.0], [-0.0, 3.0]],
                        velocities: vec![[0.0, 0.0], [1.0, -1.0]],
                        accelerations: vec![],
                    },
                )],
            },
        ];
        let set = GlyphSet::from_json(
            r#"{"format":"ductus-glyph-set","version":1,"name":"n","source":"s","licence":"l",
            "units_per_em":1000,"metrics":{"ascender":800,"descender":-200},
            "dynamics":{"order":4,"dt":0.01,"max_displacement":50,"segment_time":0.15},
            "glyphs":{}}"#,
        )
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&json(&set, &glyphs)).unwrap();
        assert_eq!(v["glyphs"][0]["strokes"].as_array().unwrap().len(), 0);
        assert_eq!(v["glyphs"][1]["char"], "\"");
        assert_eq!(v["glyphs"][1]["strokes"][0]["kind"], "delayed");
        assert_eq!(
            v["glyphs"][1]["strokes"][0]["points"][1],
            serde_json::json!([0.01, 0.0, 3.0, 1.0, -1.0])
        );
        let v: serde_json::Value = serde_json::from_str(&json(&set, &[])).unwrap();
        assert!(v["glyphs"].as_array().unwrap().is_empty());
    }
}
