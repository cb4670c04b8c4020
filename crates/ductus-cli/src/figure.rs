//! `ductus figure`: a figure like the paper's Fig. 2–4 — the Gaussians of a text's motor plans
//! as ellipses, the mean movement, gray samples of its distribution, and the speed and command
//! profiles under the trace.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use ductus::counted;
use ductus::figure::{MAX_TEXT_CHARS, text_figure};
use ductus::glyphs::load_for_text;
use ductus::plan::FigureOptions;
use ductus::render::figure_svg;
use ductus::text::check_short;

use crate::args::JoinArg;
use crate::files::write_output;

/// `ductus figure`'s arguments.
#[derive(Debug, Args)]
pub(crate) struct FigureArgs {
    /// The glyph set: a plan file (`.json`, e.g. from `ductus plan` or `ductus glyphs`), the
    /// name of an embedded set (`scripts`, `readability`) or a font (fitted on the fly).
    #[arg(value_name = "GLYPHS", default_value = "scripts")]
    glyphs: String,
    /// The text to draw (a word or a short phrase; newlines start new lines).
    #[arg(long, value_name = "TEXT")]
    text: String,
    /// Write the SVG to this file, atomically (`-`: standard output).
    #[arg(short, long, value_name = "FILE.svg")]
    output: PathBuf,
    /// Samples of the trajectory distribution drawn per stroke.
    #[arg(short = 'k', long, value_name = "K", default_value_t = 10)]
    samples: usize,
    /// Seed of the samples: the same seed gives the same file.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Factor on the sampler's spread (the covariance scale σ = J*/(D·N)); 0 draws the mean.
    #[arg(long, value_name = "FACTOR", default_value_t = 1.0)]
    variability: f64,
    /// Draw the trace only, without the speed and command plots.
    #[arg(long)]
    no_profiles: bool,
    /// Height of the lower-case letters, mm.
    #[arg(long, value_name = "MM", default_value_t = 15.0)]
    size: f64,
    /// Which strokes are joined into one pen-down movement.
    #[arg(long, value_enum, default_value_t = JoinArg::Auto)]
    join: JoinArg,
    /// Standard deviations at which the Gaussians are drawn (0 < S ≤ 5).
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    sigmas: f64,
}

pub(crate) fn run(args: &FigureArgs) -> Result<()> {
    let started = Instant::now();
    // Checked before the set is loaded (a font is fitted on the fly).
    check_short(&args.text, MAX_TEXT_CHARS).context("--text")?;
    let render_options = ductus::render::FigureOptions {
        sigmas: args.sigmas,
        profiles: !args.no_profiles,
        ..ductus::render::FigureOptions::default()
    };
    render_options.validate().context("--sigmas")?;
    let glyphs = std::path::Path::new(&args.glyphs);
    crate::files::refuse_inputs(Some(&args.output), &[Some(glyphs)])?;
    let loaded = load_for_text(&args.glyphs, &args.text)?;
    let layout = loaded
        .layout_for(&args.text, args.size)
        .map_err(crate::flagged)?;
    let options = FigureOptions {
        join: args.join.into(),
        letter_spacing: layout.letter_spacing(),
        samples: args.samples,
        variability: args.variability,
        seed: args.seed,
    };
    options.validate().context("ductus figure")?;
    let words = ductus::plan::Extent::of(&layout, &args.text).words;
    let figure = text_figure(&layout, &args.text, &options).context(loaded.shown)?;
    let svg = figure_svg(&figure, &render_options).context("drawing the figure")?;
    write_output(Some(&args.output), svg.as_bytes())?;
    note!(
        "drew {} of {} with {} each in {:.2} s",
        counted(figure.strokes.len() as u64, "stroke"),
        counted(words, "word"),
        counted(args.samples as u64, "sample"),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
