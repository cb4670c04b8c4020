//! `ductus write`: text → connected handwriting, many seeded variants, in any of the formats
//! of [`crate::output`] (plotter, brush and nib SVG, animation, timed ink, PNG).
//!
//! Two passes over the text: the first lays it out to size the page (only line widths are
//! kept), the second writes it chunk by chunk (a chunk is at most [`CHUNK_WORDS`] words), so a
//! book streams through in bounded memory. Variants of a short text are written together, in
//! parallel across variants and words and sharing every word's backward passes; those of a long
//! one one after the other, each streamed to its file.

use std::collections::BTreeSet;
use std::io::{self, IsTerminal};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ductus::plan::layout::find_control_character;
use ductus::plan::stream::{MAX_TEXT_BYTES, MAX_VARIANTS};
use ductus::render::animate::AnimationOptions;
use ductus::render::brush::{Nib, SpeedBrush};
use ductus::render::ink::PenLift;
use ductus::render::svg::{Page, SvgOptions};
use ductus::render::timed::Pressure;
use ductus::{
    Align, Format, Job, JobOptions, Layout, LayoutOptions, OutputFiles, OutputOptions, Size,
    Variation, WriteOptions, Writer,
};
use indicatif::{ProgressBar, ProgressStyle};

use crate::args::{FormatArg, JoinArg, PngPenArg};
use crate::files::write_stdout;
use ductus::files::{StagedFile, read_limited, read_to_limit};
use ductus::label;

/// Fewest word-variants for which a progress bar is shown (on a terminal only).
const PROGRESS_MIN_WORDS: u64 = 5_000;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MissingPolicy {
    /// Leave the character out, with a warning naming it.
    Skip,
    /// Stop with an error naming every missing character.
    Fail,
    /// Take it from the --fallback set (required), and skip what that lacks too.
    Fallback,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum AlignArg {
    Left,
    Center,
    Right,
}

#[derive(Debug, Args)]
pub(crate) struct WriteArgs {
    /// The text to write (UTF-8). Without it, --input, or standard input when it is not a
    /// terminal. Newlines start new lines; --width wraps long ones.
    text: Option<String>,
    /// Read the text from this file (`-`: standard input).
    #[arg(short, long, value_name = "FILE", conflicts_with = "text")]
    input: Option<PathBuf>,
    /// The glyphs: an embedded set (`scripts`: connected cursive, the default; `readability`:
    /// print), a glyph-set file (`.json`, from `ductus plan`), or a font or drawing to fit on
    /// the fly (the characters of the text only).
    #[arg(short, long, value_name = "NAME|FILE", default_value = "scripts")]
    glyphs: String,
    /// A second set for the characters the first lacks (same forms as --glyphs), scaled to
    /// the first's x-height.
    #[arg(long, value_name = "NAME|FILE")]
    fallback: Option<String>,
    /// What to do with characters the glyphs lack (default: `fallback` when --fallback is
    /// given, else `skip`).
    #[arg(long, value_enum, value_name = "POLICY")]
    missing: Option<MissingPolicy>,
    /// Write to this file (`-`: standard output), in the format its extension names (.svg:
    /// plotter, .png, .inkml, .json, .csv) unless --format says. K variants go into it as K
    /// Inkscape layers (SVG), trace groups (timed ink) or contact-sheet cells (PNG).
    #[arg(short, long, value_name = "FILE", conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// Write each variant to its own file in this folder, created if needed: variant-1.svg …
    /// variant-9.svg, numbers padded to the width of K (variant-01.svg … for 10 to 99), and
    /// variant-1-page-1.svg … for a text of several pages; the extension is the format's.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// How many variants to write.
    #[arg(short = 'k', long, value_name = "K", default_value_t = 1)]
    variants: u64,
    /// Seed of every random draw: the same seed and options give byte-identical files.
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: one per core). The output does not depend on it.
    #[arg(short, long, value_name = "J")]
    jobs: Option<usize>,

    /// x-height of the writing, mm.
    #[arg(long, value_name = "MM", default_value_t = ductus::plan::layout::DEFAULT_X_HEIGHT,
          help_heading = "Layout")]
    size: f64,
    /// Cap height instead of x-height, mm.
    #[arg(
        long,
        value_name = "MM",
        conflicts_with = "size",
        help_heading = "Layout"
    )]
    cap_height: Option<f64>,
    /// Wrap lines at this width, mm (default: break only at newlines).
    #[arg(long, value_name = "MM", help_heading = "Layout")]
    width: Option<f64>,
    /// Baseline-to-baseline distance, mm (default: 1.15 × the set's ascender-to-descender).
    #[arg(long, value_name = "MM", help_heading = "Layout")]
    line_height: Option<f64>,
    /// Alignment of the lines.
    #[arg(long, value_enum, default_value_t = AlignArg::Left, help_heading = "Layout")]
    align: AlignArg,
    /// Forward slant, degrees.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_hyphen_values = true,
        help_heading = "Layout"
    )]
    slant: f64,
    /// Extra space between letters, em.
    #[arg(
        long,
        value_name = "EM",
        default_value_t = 0.0,
        allow_hyphen_values = true,
        help_heading = "Layout"
    )]
    letter_spacing: f64,
    /// Width of a space, as a multiple of the set's.
    #[arg(long, value_name = "F", default_value_t = 1.0, help_heading = "Layout")]
    word_spacing: f64,
    /// Page size: `a3`, `a4`, `a5`, `letter` or `WxH` in mm (e.g. `150x100`). The text wraps at
    /// the page's width (or --width) and flows onto as many pages as it needs, one file each.
    /// Default: one page the size of the text.
    #[arg(long, value_name = "SIZE", value_parser = parse_page, help_heading = "Layout")]
    page: Option<Page>,
    /// Page margin around the text, mm.
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 10.0,
        help_heading = "Layout"
    )]
    margin: f64,
    /// Which letters are joined into one pen-down movement.
    #[arg(long, value_enum, default_value_t = JoinArg::Auto, help_heading = "Layout")]
    join: JoinArg,
    /// Writing speed relative to the plans' own pace (about 2 letters a second for the embedded
    /// sets): 2 writes twice as fast with the same letter shapes, 0.5 half as fast. Every timed
    /// output follows it (animation, timed ink, pressure, brush width). From 0.25 to 4.
    #[arg(long, value_name = "F", default_value_t = 1.0, help_heading = "Layout")]
    tempo: f64,

    /// Master of all variability: 1 writes the plans' mean movement, 0 is messy but legible.
    #[arg(long, value_name = "X", default_value_t = ductus::plan::DEFAULT_NEATNESS,
          help_heading = "Variability")]
    neatness: f64,
    /// Factor on the sampled trajectory spread (the distribution of section 4.1.1).
    #[arg(long, value_name = "F", help_heading = "Variability")]
    vary_sampling: Option<f64>,
    /// Target means moved by F standard deviations of their covariances (Fig. 8).
    #[arg(long, value_name = "F", help_heading = "Variability")]
    vary_targets: Option<f64>,
    /// Per-word baseline jitter, standard deviation in x-heights.
    #[arg(long, value_name = "F", help_heading = "Variability")]
    vary_baseline: Option<f64>,
    /// Per-line baseline drift, standard deviation of the slope in degrees.
    #[arg(long, value_name = "DEG", help_heading = "Variability")]
    vary_drift: Option<f64>,
    /// Per-variant and per-line slant change, standard deviation in degrees.
    #[arg(long, value_name = "DEG", help_heading = "Variability")]
    vary_slant: Option<f64>,
    /// Letter and word spacing, standard deviation in em.
    #[arg(long, value_name = "EM", help_heading = "Variability")]
    vary_spacing: Option<f64>,
    /// Word and variant size, relative standard deviation.
    #[arg(long, value_name = "F", help_heading = "Variability")]
    vary_size: Option<f64>,
    /// Pen smoothness per variant, standard deviation of log d (eq. 10).
    #[arg(long, value_name = "F", help_heading = "Variability")]
    vary_smoothness: Option<f64>,

    /// Pen width drawn in the SVG, mm.
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 0.35,
        help_heading = "Output"
    )]
    stroke_width: f64,
    /// Decimals of the coordinates, mm.
    #[arg(long, value_name = "N", default_value_t = 2, help_heading = "Output")]
    precision: usize,
    /// What to write; by default the one -o's extension names (.png, .inkml, .json, .csv),
    /// else plotter SVG.
    #[arg(long, value_enum, help_heading = "Output")]
    format: Option<FormatArg>,
    /// Resolution of PNG pictures, dots per inch.
    #[arg(
        long,
        value_name = "DPI",
        default_value_t = 300.0,
        help_heading = "Output"
    )]
    dpi: f64,
    /// The pen of --format png: single lines, the brush or the broad nib.
    #[arg(long, value_enum, default_value_t = PngPenArg::default(), help_heading = "Output")]
    pen: PngPenArg,
    /// Widest mark of the brush, mm, where the pen is slowest (it thins to 0.2 mm, or to
    /// this when smaller, where the pen is fast and at the tips).
    #[arg(long, value_name = "MM", default_value_t = SpeedBrush::default().full, help_heading = "Output")]
    brush_width: f64,
    /// Length of the broad nib's edge, mm: the widest mark, across the nib.
    #[arg(long, value_name = "MM", default_value_t = Nib::default().width, help_heading = "Output")]
    nib_width: f64,
    /// Angle of the broad nib's edge to the baseline, degrees (italic hands hold it at 30–45).
    #[arg(long, value_name = "DEG", default_value_t = Nib::default().angle, help_heading = "Output")]
    nib_angle: f64,
    /// Derive pen pressure from speed for the timed-ink formats (InkML's F channel, the p of
    /// JSON and CSV): 1 at rest, ½ at 60 mm/s, less when faster.
    #[arg(long, help_heading = "Output")]
    pressure: bool,
    /// Playback speed of --format animated: 1 is the pen's own time, 2 twice as fast.
    #[arg(long, value_name = "F", default_value_t = 1.0, help_heading = "Output")]
    speed: f64,
    /// Time to lift the pen and put it down between strokes, seconds (animation, timed ink;
    /// default: 0.1 divided by --tempo).
    #[arg(long, value_name = "S", help_heading = "Output")]
    lift_pause: Option<f64>,
    /// Speed of the pen in the air between strokes, mm/s (animation, timed ink; default: 200
    /// times --tempo).
    #[arg(long, value_name = "MM/S", help_heading = "Output")]
    lift_speed: Option<f64>,
    /// Add a documentation layer after the variants: baselines, x-height lines and every
    /// variant's Gaussian targets at one standard deviation, labelled "% guides" so that plotter
    /// drivers skip it. Plotter, brush and nib SVG.
    #[arg(long, help_heading = "Output")]
    guides: bool,
}

/// Where the variants go.
enum Destination {
    /// One SVG (or standard output), one layer per variant.
    Layers(Option<PathBuf>),
    /// One variant over several pages: one SVG per page, named after this one.
    Pages(PathBuf),
    /// One SVG per variant (and page) in this folder.
    Folder(PathBuf),
}

/// A page size for `--page` ([`Page::parse`]).
fn parse_page(s: &str) -> Result<Page, String> {
    Page::parse(s).map_err(|e| match e {
        ductus::render::Error::Option { reason, .. } => reason,
        e => e.to_string(),
    })
}

pub(crate) fn run(args: &WriteArgs) -> Result<()> {
    let start = Instant::now();
    if args.variants == 0 {
        bail!("--variants 0: nothing to write (give at least 1)");
    }
    if args.variants > MAX_VARIANTS {
        bail!(
            "--variants {} is more than the limit of {MAX_VARIANTS}",
            args.variants
        );
    }
    let destination = match (&args.output, &args.out_dir) {
        (Some(path), None) => {
            Destination::Layers(Some(path.clone()).filter(|p| p.as_path() != Path::new("-")))
        }
        (None, Some(dir)) => Destination::Folder(dir.clone()),
        _ => {
            bail!("say where to write: -o FILE.svg (or -o - for standard output), or --out-dir DIR")
        }
    };
    let variation = variation(args)?;
    let (shown_text, text) = read_text(args)?;
    if let Some(at) = find_control_character(&text) {
        bail!(
            "{shown_text}: line {}, column {}: control character U+{:04X} (only newlines and \
             tabs are allowed)",
            at.line,
            at.column,
            u32::from(at.char)
        );
    }
    let used: BTreeSet<char> = text.chars().filter(|c| !c.is_whitespace()).collect();
    if used.is_empty() {
        bail!("{shown_text} is empty: give something to write");
    }
    let used: Vec<char> = used.into_iter().collect();
    let (shown, mut set) = crate::glyphs(&args.glyphs, &used)?;
    let policy = args.missing.unwrap_or(if args.fallback.is_some() {
        MissingPolicy::Fallback
    } else {
        MissingPolicy::Skip
    });
    let mut missing = set.missing(&used.iter().collect::<String>());
    if !missing.is_empty() {
        match policy {
            MissingPolicy::Fail => {
                return Err(ductus::plan::Error::MissingGlyphs { chars: missing })
                    .context(format!("{shown} (--missing fail)"));
            }
            MissingPolicy::Fallback => {
                let Some(name) = &args.fallback else {
                    bail!("--missing fallback needs a --fallback set");
                };
                let (_, fallback) = crate::glyphs(name, &missing)?;
                set = set.with_fallback(&fallback, &missing);
                missing = set.missing(&used.iter().collect::<String>());
            }
            MissingPolicy::Skip => {}
        }
        if !missing.is_empty() {
            let list: Vec<String> = missing.iter().map(|c| label(*c)).collect();
            eprintln!(
                "warning: {shown} has no glyph for {}: left out",
                list.join(", ")
            );
        }
    }
    if used.iter().all(|c| missing.contains(c)) {
        bail!("{shown_text}: nothing to write: {shown} has none of the text's characters");
    }
    let layout = Layout::new(
        &set,
        LayoutOptions {
            size: match args.cap_height {
                Some(mm) => Size::CapHeight(mm),
                None => Size::XHeight(args.size),
            },
            line_height: args.line_height,
            // The page's width inside the margins, when there is room (Job::new says when not).
            width: args.width.or(args
                .page
                .map(|p| p.width - 2.0 * args.margin)
                .filter(|w| *w > 0.0)),
            align: match args.align {
                AlignArg::Left => Align::Left,
                AlignArg::Center => Align::Center,
                AlignArg::Right => Align::Right,
            },
            slant: args.slant,
            letter_spacing: args.letter_spacing,
            word_spacing: args.word_spacing,
        },
    )
    .map_err(crate::flagged)?;
    let writer = Writer::new(
        layout,
        WriteOptions {
            join: args.join.into(),
            variation,
            seed: args.seed,
            tempo: args.tempo,
        },
    )
    .map_err(crate::flagged)?;
    let format = args
        .format
        .map(|f| f.0)
        .or(args.output.as_deref().and_then(Format::of_path))
        .unwrap_or(Format::Plotter);
    if args.guides && !format.has_guides() {
        bail!(
            "--guides draws a layer of an SVG drawing (plotter, brush or nib): it does not apply \
             to --format {}",
            format.name()
        );
    }
    if args.pressure && !format.is_timed_ink() {
        bail!(
            "--pressure is a channel of timed ink: it applies to --format inkml, json and csv, \
             not {}",
            format.name()
        );
    }
    let output = OutputOptions {
        format,
        svg: SvgOptions {
            precision: args.precision,
            stroke_width: args.stroke_width,
            ..SvgOptions::default()
        },
        dpi: args.dpi,
        pen: args.pen.0,
        brush: SpeedBrush {
            full: args.brush_width,
            thin: SpeedBrush::default().thin.min(args.brush_width),
            ..SpeedBrush::default()
        },
        nib: Nib {
            width: args.nib_width,
            angle: args.nib_angle,
            hairline: Nib::default().hairline.min(args.nib_width),
        },
        animation: AnimationOptions {
            speed: args.speed,
            lift: PenLift {
                pause: args
                    .lift_pause
                    .unwrap_or(PenLift::default().pause / args.tempo),
                speed: args
                    .lift_speed
                    .unwrap_or(PenLift::default().speed * args.tempo),
            },
            ..AnimationOptions::default()
        },
        pressure: args.pressure.then(Pressure::default),
        guides: args.guides,
    };
    if let Some(brush) = output.brush() {
        brush
            .validate()
            .context("--brush-width, --nib-width or --nib-angle")?;
    }
    output
        .animation
        .validate()
        .context("--speed, --lift-pause or --lift-speed")?;
    output
        .svg
        .validate()
        .context("--precision or --stroke-width")?;
    // What is left to check is the resolution, whose message names its flag ("dpi …").
    output.validate().map_err(|e| match e {
        e @ ductus::Error::Dpi { .. } => anyhow::anyhow!("--{e}"),
        e => e.into(),
    })?;
    let keep = |c: &char| !missing.contains(c);
    let text: String = text.chars().filter(keep).collect();
    if args.jobs == Some(0) {
        bail!("--jobs 0: give at least one thread");
    }
    let options = JobOptions {
        variants: args.variants,
        page: args.page,
        margin: args.margin,
        output,
        title: None,
        description: Some(ductus::description(
            &set.name,
            args.seed,
            Some(args.neatness),
        )),
    };
    let job = Job::new(&writer, &text, options).map_err(|e| match e {
        ductus::Error::Plan(e @ ductus::plan::Error::PageTooSmall { .. }) => {
            let (w, h) = args.page.map_or((0.0, 0.0), |p| (p.width, p.height));
            anyhow::anyhow!(
                "--page {w} × {h} mm is {e} (lower --size, --margin, or take a larger page)"
            )
        }
        e @ (ductus::Error::Margin { .. }
        | ductus::Error::NoRoom { .. }
        | ductus::Error::WiderThanThePage) => anyhow::anyhow!("--{e}"),
        e => e.into(),
    })?;
    let pages = job.pages();
    let destination = match destination {
        Destination::Layers(Some(path)) if pages > 1 => {
            if args.variants > 1 {
                bail!(
                    "the text fills {pages} pages: write its {} variants with --out-dir DIR \
                     (one file per variant and page)",
                    args.variants
                );
            }
            Destination::Pages(path)
        }
        Destination::Layers(None) if pages > 1 => {
            bail!("the text fills {pages} pages: write them to files (-o FILE or --out-dir DIR)")
        }
        other => other,
    };

    // 0: rayon's default, one thread per core.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let interrupted = interrupt_flag();
    let extent = *job.extent();
    let bar = progress_bar(extent.words * args.variants);
    let progress = |words: u64| bar.inc(words);
    let job = job.cancel_on(&interrupted).progress(&progress);
    let written = pool.install(|| match &destination {
        Destination::Layers(path) => write_layers(&job, path.as_deref()),
        Destination::Pages(path) => write_pages(&job, path),
        Destination::Folder(dir) => write_folder(&job, dir),
    });
    bar.finish_and_clear();
    let files = written.map_err(|e| match e.downcast_ref::<ductus::Error>() {
        Some(ductus::Error::Plan(ductus::plan::Error::Cancelled)) => {
            anyhow::anyhow!("interrupted: no file written")
        }
        _ => e,
    })?;
    let page = job.page();
    eprintln!(
        "wrote {} variant{} of {} word{} on {} line{}{} ({:.0} × {:.0} mm) to {}, {:.2} s",
        args.variants,
        plural(args.variants),
        extent.words,
        plural(extent.words),
        extent.lines,
        plural(extent.lines),
        if pages > 1 {
            format!(" and {pages} pages")
        } else {
            String::new()
        },
        page.width,
        page.height,
        files,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The variability of `--neatness`, with each `--vary-*` given replacing its knob.
fn variation(args: &WriteArgs) -> Result<Variation> {
    let mut v = Variation::from_neatness(args.neatness).context("--neatness")?;
    let knobs = [
        (&mut v.sampling, args.vary_sampling),
        (&mut v.targets, args.vary_targets),
        (&mut v.baseline, args.vary_baseline),
        (&mut v.drift, args.vary_drift),
        (&mut v.slant, args.vary_slant),
        (&mut v.spacing, args.vary_spacing),
        (&mut v.size, args.vary_size),
        (&mut v.smoothness, args.vary_smoothness),
    ];
    for (knob, given) in knobs {
        if let Some(value) = given {
            *knob = value;
        }
    }
    v.validate().context("--vary-*")?;
    Ok(v)
}

/// The text and the name to show for it.
fn read_text(args: &WriteArgs) -> Result<(String, String)> {
    let (shown, bytes) = match (&args.text, &args.input) {
        (Some(text), _) => {
            if text.len() > MAX_TEXT_BYTES {
                bail!("the text is longer than the limit of {MAX_TEXT_BYTES} bytes");
            }
            return Ok(("the text".to_owned(), text.clone()));
        }
        (None, Some(path)) if path.as_os_str() != "-" => {
            let shown = path.display().to_string();
            let bytes = read_limited(path, MAX_TEXT_BYTES, "a text")?;
            (shown, bytes)
        }
        (None, input) => {
            let stdin = io::stdin();
            if input.is_none() && stdin.is_terminal() {
                bail!("no text: give it as an argument, with --input FILE, or on standard input");
            }
            let bytes =
                read_to_limit(stdin.lock(), MAX_TEXT_BYTES, "a text").context("standard input")?;
            ("standard input".to_owned(), bytes)
        }
    };
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        anyhow::anyhow!("{shown}: not UTF-8 text (invalid byte at offset {at})")
    })?;
    Ok((shown, text))
}

/// Every variant as a layer of one file (or of standard output).
fn write_layers(job: &Job<'_>, path: Option<&Path>) -> Result<String> {
    match path {
        Some(path) => {
            let shown = path.display().to_string();
            let file = job
                .write_document(StagedFile::create(path)?)
                .map_err(with_hint)
                .context(shown.clone())?;
            file.commit()?;
            Ok(shown)
        }
        None => {
            let bytes = job.write_document(Vec::new()).context("standard output")?;
            write_stdout(&bytes)?;
            Ok("standard output".to_owned())
        }
    }
}

/// The library's error, with what to change on the command line where that helps.
fn with_hint(e: ductus::Error) -> anyhow::Error {
    match e {
        e @ ductus::Error::TooManyPixels { .. } => anyhow::anyhow!(
            "{e}: lower --dpi, or write the variants to separate files with --out-dir"
        ),
        e => e.into(),
    }
}

/// One variant, one file per page named after `path` (`name-page-1.svg`, …).
fn write_pages(job: &Job<'_>, path: &Path) -> Result<String> {
    let names = OutputFiles::pages(path, job);
    job.write_files(&names)?;
    let (first, last) = (names.name(0, 0), names.name(0, job.pages() - 1));
    Ok(format!("{} … {}", first.display(), last.display()))
}

/// Each variant (and page) to its own file in `dir`.
fn write_folder(job: &Job<'_>, dir: &Path) -> Result<String> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
    let names = OutputFiles::folder(dir, job);
    job.write_files(&names)?;
    let count = job.variants() * job.pages();
    Ok(if count == 1 {
        names.name(0, 0).display().to_string()
    } else {
        format!("{} ({count} files)", dir.display())
    })
}

/// The plural ending for `n` things.
fn plural(n: u64) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn progress_bar(total: u64) -> ProgressBar {
    let bar = if total >= PROGRESS_MIN_WORDS {
        ProgressBar::new(total)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("writing {bar:40} {pos}/{len} words, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// A flag raised by Ctrl-C (or a termination signal): the run stops at the next chunk and
/// removes its unfinished files.
fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let raised = Arc::clone(&flag);
    // Without a handler (one is already installed), Ctrl-C kills the process; the temporary
    // files it leaves are hidden and never carry an output's name.
    let _ = ctrlc::set_handler(move || raised.store(true, Ordering::Relaxed));
    flag
}
