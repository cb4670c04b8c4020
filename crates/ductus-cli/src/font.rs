//! `ductus font`: a handwriting font (TTF, WOFF2 or a single-line SVG font) whose letters cycle
//! through their forms.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use ductus::typeface::{FontFormat, FontOptions, write_font};
use ductus::{Variation, counted};

use crate::args::FontPenArg;
use crate::files::write_output;

/// `ductus font`'s arguments.
#[derive(Debug, Args)]
pub(crate) struct FontArgs {
    /// The glyph set: an embedded set (scripts, readability), a plan file or a font (fitted).
    #[arg(short, long, value_name = "SET|FILE", default_value = "scripts")]
    glyphs: String,
    /// The font file, written atomically: .ttf (installable), .woff2 (for the web) or .svg (a
    /// single-line SVG font for plotters: the pen's centerlines, as Inkscape's Hershey Text reads).
    #[arg(short, long, value_name = "FILE.ttf|FILE.woff2|FILE.svg")]
    output: PathBuf,
    /// Forms of each character, cycled by the `calt` feature as the text runs.
    #[arg(short = 'k', long, value_name = "K", default_value_t = 5)]
    alternates: usize,
    /// Seed of the forms: the same seed gives the same font, byte for byte.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The pen that draws the outlines.
    #[arg(long, value_enum, default_value_t = FontPenArg::Brush)]
    pen: FontPenArg,
    /// Factor on the pen's widths (0.1 to 5).
    #[arg(long, value_name = "FACTOR", default_value_t = 1.0)]
    weight: f64,
    /// Family name (default "Ductus " and the set's name).
    #[arg(long, value_name = "FAMILY")]
    name: Option<String>,
    /// Only these characters (the space is always in).
    #[arg(long, value_name = "CHARS")]
    chars: Option<String>,
    /// How alike the forms are: 1 makes them identical, 0 messy but legible.
    #[arg(long, value_name = "0..1", default_value_t = ductus::plan::DEFAULT_NEATNESS)]
    neatness: f64,
    /// Only the forms written alone: no joined forms for a script's letters (TTF, WOFF2).
    #[arg(long)]
    unjoined: bool,
}

pub(crate) fn run(args: &FontArgs) -> Result<()> {
    let started = Instant::now();
    let Some(format) = FontFormat::of_path(&args.output) else {
        bail!(
            "{}: a font file ends in .ttf, .woff2 or .svg",
            args.output.display()
        );
    };
    // Checked before the set is loaded (a font is fitted on the fly).
    let variation = Variation::from_neatness(args.neatness).context("--neatness")?;
    ductus::files::refuse_source([args.output.as_path()], std::path::Path::new(&args.glyphs))?;
    let chars: Option<Vec<char>> = args.chars.as_ref().map(|s| s.chars().collect());
    let options = FontOptions {
        family: args.name.clone(),
        alternates: args.alternates,
        seed: args.seed,
        pen: args.pen.into(),
        weight: args.weight,
        chars,
        variation,
        // The reproducible-builds convention; without it, a fixed time (1970).
        timestamp: std::env::var("SOURCE_DATE_EPOCH")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0),
        join: !args.unjoined,
    };
    options.validate().map_err(|e| match e {
        ductus::Error::FontOption { name, reason } => anyhow!("--{name} {reason}"),
        e => e.into(),
    })?;
    let loaded = ductus::glyphs::load(&args.glyphs, options.chars.as_deref())?;
    let font = write_font(&loaded.set, &options, format).context(loaded.shown)?;
    write_output(Some(&args.output), &font)?;
    note!(
        "wrote {} ({} bytes, {} of each character) in {:.2} s",
        args.output.display(),
        font.len(),
        counted(args.alternates as u64, "form"),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
