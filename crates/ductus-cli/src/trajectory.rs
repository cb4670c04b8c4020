//! `ductus trajectory`: the plans' own mean movement, glyph by glyph, as timed ink.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ductus::glyphs::read_plan_from;
use ductus::plan::layout::DEFAULT_X_HEIGHT;
use ductus::render::ink::PenLift;
use ductus::render::timed::{InkOptions, Pressure};
use ductus::trajectory::{MAX_TEXT_CHARS, format_of, write_text};
use ductus::{Format, GlyphSet};

use crate::files::write_output;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum InkFormat {
    /// CSV: a row per sample (variant, stroke, pen, t, x, y, vx, vy, ax, ay) and a pen-up row
    /// after each stroke.
    Csv,
    /// JSON ("ductus-ink"): every sample, each stroke with its glyph as its word.
    Json,
    /// InkML (W3C): a trace group per glyph, its character as the truth.
    Inkml,
}

#[derive(Debug, Args)]
pub(crate) struct TrajectoryArgs {
    /// The glyph set (a `ductus plan` output), or `-` to read it from standard input. Without
    /// it, the embedded set named by --glyphs.
    plan: Option<PathBuf>,
    /// The glyphs when no PLAN is given, as `ductus write -g` takes them: an embedded set
    /// (`scripts`: connected cursive from Hershey scripts.jhf, printable ASCII; `readability`:
    /// print, EMS Readability, ASCII and Latin-1), a glyph-set file, or a font or drawing fitted
    /// on the fly (the characters of the text only).
    #[arg(
        short,
        long,
        value_name = "NAME|FILE",
        default_value = "scripts",
        conflicts_with = "plan"
    )]
    glyphs: String,
    /// The text: one glyph per character, each its own word of the output. Whitespace and
    /// glyphs without strokes write nothing but advance the pen.
    #[arg(long, value_name = "TEXT")]
    text: String,
    /// Output format (default: the one -o's extension names, .inkml, .json or .csv; else csv).
    #[arg(long, value_enum)]
    format: Option<InkFormat>,
    /// Write to this file (default, or `-`: standard output), atomically.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Writing speed: every target's duration is divided by S (default 1: the plan's timing).
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    speed: f64,
    /// x-height of the glyphs, mm.
    #[arg(long, value_name = "MM", default_value_t = DEFAULT_X_HEIGHT)]
    size: f64,
    /// Derive pen pressure from speed (InkML's F channel, the p of JSON and CSV).
    #[arg(long)]
    pressure: bool,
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
    let format = match args.format {
        Some(InkFormat::Csv) => Format::Csv,
        Some(InkFormat::Json) => Format::Json,
        Some(InkFormat::Inkml) => Format::Inkml,
        None => format_of(args.output.as_deref()),
    };
    let (shown, set) = match &args.plan {
        Some(path) => load_plan(path)?,
        None => crate::glyphs(&args.glyphs, &args.text)?,
    };
    let layout = crate::text_layout(&shown, &set, &args.text, args.size)?;
    let options = InkOptions {
        lift: PenLift::at_tempo(args.speed),
        pressure: args.pressure.then(Pressure::default),
        ..InkOptions::default()
    };
    let out = write_text(
        Vec::new(),
        format,
        &options,
        &layout,
        &args.text,
        args.speed,
    );
    write_output(args.output.as_deref(), &out.context(shown)?)
}

/// Reads and validates a glyph set from a file, or from standard input for `-`; returns the name
/// to show in messages with the set.
pub(crate) fn load_plan(path: &Path) -> Result<(String, GlyphSet)> {
    if path.as_os_str() != "-" {
        let loaded = ductus::glyphs::read_plan(path)?;
        return Ok((loaded.shown, loaded.set));
    }
    let set = read_plan_from(std::io::stdin().lock()).context("standard input")?;
    Ok(("standard input".to_owned(), set))
}
