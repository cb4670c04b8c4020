//! `ductus trajectory`: the plans' own mean movement, glyph by glyph, as timed ink.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use ductus::Format;
use ductus::glyphs::{Loaded, load_for_text, read_plan_from};
use ductus::plan::layout::DEFAULT_X_HEIGHT;
use ductus::render::timed::Pressure;
use ductus::trajectory::{MAX_TEXT_CHARS, TrajectoryOptions, format_of, write_text};

use crate::args::InkFormat;
use ductus::files::StagedFile;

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
    // Checked before the set is loaded (a font is fitted on the fly).
    ductus::text::check_short(&args.text, MAX_TEXT_CHARS).context("--text")?;
    let glyphs = Path::new(&args.glyphs);
    let inputs = [args.plan.as_deref(), Some(glyphs)];
    crate::files::refuse_inputs(args.output.as_deref(), &inputs)?;
    let loaded = match &args.plan {
        Some(path) => load_plan(path)?,
        None => load_for_text(&args.glyphs, &args.text)?,
    };
    let layout = loaded
        .layout_for(&args.text, args.size)
        .map_err(crate::flagged)?;
    let options = TrajectoryOptions {
        format: format_of(args.format.map(Format::from), args.output.as_deref()),
        speed: args.speed,
        pressure: args.pressure.then(Pressure::default),
    };
    // Streamed: to a temporary file moved into place once complete, or to standard output.
    match args.output.as_deref().filter(|p| p.as_os_str() != "-") {
        Some(path) => {
            let file = StagedFile::create(path)?;
            let file = write_text(file, &layout, &args.text, &options).context(loaded.shown)?;
            Ok(file.commit()?)
        }
        None => {
            let out = std::io::BufWriter::new(std::io::stdout().lock());
            match write_text(out, &layout, &args.text, &options) {
                Ok(mut out) => match out.flush() {
                    Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                        Err(e).context("cannot write to standard output")
                    }
                    _ => Ok(()),
                },
                // A reader that stops early (`| head`) ends the output quietly.
                Err(e) if e.is_broken_pipe() => Ok(()),
                Err(e) => Err(e).context(loaded.shown),
            }
        }
    }
}

/// Reads and validates a glyph set from a file, or from standard input for `-`, with the name
/// to show in messages.
pub(crate) fn load_plan(path: &Path) -> Result<Loaded> {
    if path.as_os_str() != "-" {
        return Ok(ductus::glyphs::read_plan(path)?);
    }
    let set = read_plan_from(std::io::stdin().lock()).context("standard input")?;
    let shown = "standard input".to_owned();
    Ok(Loaded { shown, set })
}
