//! `ductus trajectory`: the mean pen movement of each glyph of a text, as CSV or JSON rows.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ductus::GlyphSet;
use ductus::glyphs::MAX_PLAN_BYTES;
use ductus::trajectory::{MAX_TEXT_CHARS, mean_motions, to_csv, to_json};

use crate::files::{read_to_limit, write_output};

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
    let glyphs = mean_motions(&set, &text, args.speed).context(shown)?;
    let out = match args.format {
        Format::Csv => to_csv(&glyphs),
        Format::Json => to_json(&set, &glyphs),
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
