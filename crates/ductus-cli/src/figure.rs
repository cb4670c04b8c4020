//! `ductus figure`: a figure like the paper's Fig. 2–4 — the Gaussians of a text's motor plans
//! as ellipses, the mean movement, gray samples of its distribution, and the speed and command
//! profiles under the trace.

use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ductus::plan::{
    Extent, FigureOptions, Join, Layout, LayoutOptions, Size, StrokeFigure, WordFigure, word_figure,
};
use ductus::render::ink::{Clock, PenLift};
use ductus::render::{Figure, FigureStroke, Gaussian, Trace, figure_svg};
use rayon::prelude::*;

use crate::files::{Staged, write_stdout};

/// Most characters in `--text`: a figure is a word or a short phrase; a long text makes a
/// figure wider than any page and its profiles unreadable.
pub(crate) const MAX_FIGURE_CHARS: usize = 200;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum JoinArg {
    /// Join a letter to the next when the pen's exit and entry are close (cursive sets).
    Auto,
    /// Join every letter of a word.
    Always,
    /// Lift the pen after every stroke.
    Never,
}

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
    let count = args.text.chars().count();
    if args.text.chars().all(char::is_whitespace) {
        bail!("--text is empty: give the word to draw");
    }
    if count > MAX_FIGURE_CHARS {
        bail!(
            "--text has {count} characters, more than the limit of {MAX_FIGURE_CHARS} for a figure"
        );
    }
    if let Some(c) = args.text.chars().find(|c| c.is_control() && *c != '\n') {
        bail!("--text has the control character U+{:04X}", u32::from(c));
    }
    let render_options = ductus::render::FigureOptions {
        sigmas: args.sigmas,
        profiles: !args.no_profiles,
        ..ductus::render::FigureOptions::default()
    };
    render_options.validate().context("--sigmas")?;
    let mut used: Vec<char> = args.text.chars().filter(|c| !c.is_whitespace()).collect();
    used.sort_unstable();
    used.dedup();
    let (shown, set) = crate::glyphs(&args.glyphs, &used)?;
    let missing = set.missing(&used.iter().collect::<String>());
    if !missing.is_empty() {
        return Err(ductus::plan::Error::MissingGlyphs { chars: missing })
            .context(format!("{shown}: --text"));
    }
    let layout = Layout::new(
        &set,
        LayoutOptions {
            size: Size::XHeight(args.size),
            ..LayoutOptions::default()
        },
    )
    .context("--size")?;
    let options = FigureOptions {
        join: match args.join {
            JoinArg::Auto => Join::Auto,
            JoinArg::Always => Join::Always,
            JoinArg::Never => Join::Never,
        },
        letter_spacing: layout.letter_spacing(),
        samples: args.samples,
        variability: args.variability,
        seed: args.seed,
    };
    options.validate().context("ductus figure")?;
    let extent = Extent::of(&layout, &args.text);
    let slots: Vec<_> =
        ductus::plan::place(&layout, &args.text, 0.0, 0.0, extent.block(&layout), None).collect();
    let words: Vec<WordFigure> = slots
        .par_iter()
        .map(|slot| word_figure(&set, &slot.chars, slot.index, &options))
        .collect::<ductus::plan::Result<_>>()
        .context(shown.clone())?;
    let scale = layout.scale();
    let mut clock = Clock::new(PenLift::default());
    let mut strokes = Vec::new();
    for (slot, word) in slots.iter().zip(&words) {
        for stroke in &word.strokes {
            let page = |p: [f64; 2]| [slot.x + scale * p[0], slot.baseline - scale * p[1]];
            let figure = on_page(stroke, scale, page);
            let (first, last) = match (figure.mean.points.first(), figure.mean.points.last()) {
                (Some(a), Some(b)) => (*a, *b),
                _ => continue,
            };
            let duration = figure.mean.points.len().saturating_sub(1) as f64 * stroke.dt;
            let start = clock.start(first, last, duration);
            strokes.push(FigureStroke { start, ..figure });
        }
    }
    let order = set.dynamics.order;
    let figure = Figure {
        title: args.text.replace('\n', " "),
        strokes,
        command_label: format!("command ({}) |u|", derivative_name(order)),
        command_unit: format!("mm/s{}", superscript(order)),
    };
    let svg = figure_svg(&figure, &render_options).context("drawing the figure")?;
    if args.output.as_os_str() == "-" {
        write_stdout(svg.as_bytes())?;
    } else {
        let shown_out = args.output.display().to_string();
        let write = || -> Result<()> {
            let (staged, mut file) = Staged::create(&args.output)?;
            file.write_all(svg.as_bytes())?;
            staged.commit(file)
        };
        write().with_context(|| format!("{shown_out}: cannot write the figure"))?;
    }
    eprintln!(
        "drew {} stroke{} of {} word{} with {} sample{} each in {:.2} s",
        figure.strokes.len(),
        plural(figure.strokes.len()),
        words.len(),
        plural(words.len()),
        args.samples,
        plural(args.samples),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// A stroke of font units (y up) on the page: positions through `page`, lengths times `scale`
/// mm per font unit, covariances mirrored (y down).
fn on_page(stroke: &StrokeFigure, scale: f64, page: impl Fn([f64; 2]) -> [f64; 2]) -> FigureStroke {
    let trace = |p: &ductus::plan::Profile| Trace {
        points: p.positions.iter().map(|&q| page(q)).collect(),
        speeds: p.speeds.iter().map(|v| v * scale).collect(),
        commands: p.commands.iter().map(|v| v * scale).collect(),
    };
    let s2 = scale * scale;
    FigureStroke {
        start: 0.0,
        dt: stroke.dt,
        gaussians: stroke
            .targets
            .iter()
            .map(|t| {
                let [[a, b], [c, d]] = t.covariance;
                Gaussian {
                    mean: page(t.mean),
                    covariance: [[a * s2, -b * s2], [-c * s2, d * s2]],
                    start: t.start,
                    end: t.end,
                }
            })
            .collect(),
        mean: trace(&stroke.mean),
        samples: stroke.samples.iter().map(trace).collect(),
    }
}

/// The name of the n-th derivative of position (the command of a chain of order n).
fn derivative_name(order: usize) -> &'static str {
    match order {
        1 => "velocity",
        2 => "acceleration",
        3 => "jerk",
        4 => "snap",
        5 => "crackle",
        6 => "pop",
        _ => "derivative",
    }
}

/// `n` in superscript digits (`⁴`; nothing for 1).
fn superscript(n: usize) -> String {
    if n == 1 {
        return String::new();
    }
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string()
        .bytes()
        .map(|b| DIGITS[usize::from(b - b'0')])
        .collect()
}
