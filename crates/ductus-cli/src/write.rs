//! `ductus write`: text → connected handwriting, many seeded variants, in any of the formats
//! of [`ductus::Format`] (plotter, brush and nib SVG, animation, timed ink, PNG).
//!
//! Two passes over the text ([`ductus::Job`]): the first lays it out to size the page (only
//! line widths are kept), the second writes it chunk by chunk (a chunk is at most
//! [`ductus::plan::stream::CHUNK_WORDS`] words), so a book streams through in bounded memory.
//! Variants of a short text are written together, in parallel across variants and words and
//! sharing every word's backward passes; those of a long one one after the other, each
//! streamed to its file.

use std::io::{self, IsTerminal};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use ductus::plan::stream::{MAX_TEXT_BYTES, MAX_VARIANTS};
use ductus::render::brush::{Nib, SpeedBrush};
use ductus::render::svg::Page;
use ductus::render::timed::Pressure;
use ductus::text::Missing;
use ductus::{
    Format, Job, JobOptions, Layout, LayoutOptions, OutputOptions, Shard, Size, Variation,
    WriteOptions, Writer,
};

use crate::args::{AlignArg, FormatArg, JoinArg, MissingArg, PngPenArg};
use crate::files::write_stdout_whole;

/// Fewest word-variants for which a progress bar is shown (on a terminal only).
const PROGRESS_MIN_WORDS: u64 = 5_000;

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
    missing: Option<MissingArg>,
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
    /// Write only part I of N of the variants (a contiguous block), for a run split over
    /// machines or batch tasks: the files of the N parts are, byte for byte, the whole run's.
    /// Needs --out-dir, and writes the part's manifest there (see --manifest).
    #[arg(long, value_name = "I/N", requires = "out_dir", conflicts_with = "output", value_parser = parse_shard)]
    shard: Option<Shard>,
    /// Write a manifest into --out-dir beside the files, ductus-manifest-I-of-N.json: each
    /// file's size and SHA-256 and what identifies the run, for `ductus verify`.
    #[arg(long, requires = "out_dir", conflicts_with = "output")]
    manifest: bool,
    /// Worker threads, 1 to 512 (default: one per core). The output does not depend on it.
    #[arg(short, long, value_name = "J")]
    jobs: Option<usize>,

    #[command(flatten)]
    layout: LayoutArgs,
    #[command(flatten)]
    vary: VaryArgs,
    #[command(flatten)]
    out: OutputArgs,
}

/// `ductus write`'s layout options (negative numbers are values: `--slant -5`).
#[derive(Debug, Args)]
#[command(next_help_heading = "Layout", allow_negative_numbers = true)]
struct LayoutArgs {
    /// x-height of the writing, mm.
    #[arg(long, value_name = "MM", default_value_t = ductus::plan::layout::DEFAULT_X_HEIGHT)]
    size: f64,
    /// Cap height instead of x-height, mm.
    #[arg(long, value_name = "MM", conflicts_with = "size")]
    cap_height: Option<f64>,
    /// Wrap lines at this width, mm (default: break only at newlines).
    #[arg(long, value_name = "MM")]
    width: Option<f64>,
    /// Baseline-to-baseline distance, mm (default: 1.15 × the set's ascender-to-descender).
    #[arg(long, value_name = "MM")]
    line_height: Option<f64>,
    /// Alignment of the lines.
    #[arg(long, value_enum, default_value_t = AlignArg::Left)]
    align: AlignArg,
    /// Forward slant, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    slant: f64,
    /// Extra space between letters, em.
    #[arg(long, value_name = "EM", default_value_t = 0.0)]
    letter_spacing: f64,
    /// Width of a space, as a multiple of the set's.
    #[arg(long, value_name = "F", default_value_t = 1.0)]
    word_spacing: f64,
    /// Page size: `a3`, `a4`, `a5`, `letter` or `WxH` in mm (e.g. `150x100`). The text wraps at
    /// the page's width (or --width) and flows onto as many pages as it needs, one file each.
    /// Default: one page the size of the text.
    #[arg(long, value_name = "SIZE", value_parser = parse_page)]
    page: Option<Page>,
    /// Page margin around the text, mm.
    #[arg(long, value_name = "MM", default_value_t = 10.0)]
    margin: f64,
    /// Which letters are joined into one pen-down movement.
    #[arg(long, value_enum, default_value_t = JoinArg::Auto)]
    join: JoinArg,
    /// Writing speed relative to the plans' own pace (about 2 letters a second for the embedded
    /// sets): 2 writes twice as fast with the same letter shapes, 0.5 half as fast. Every timed
    /// output follows it (animation, timed ink, pressure, brush width). From 0.25 to 4.
    #[arg(long, value_name = "F", default_value_t = 1.0)]
    tempo: f64,
}

/// `ductus write`'s variability: `--neatness` and the knobs that override it.
#[derive(Debug, Args)]
#[command(next_help_heading = "Variability")]
struct VaryArgs {
    /// Master of all variability: 1 writes the plans' mean movement, 0 is messy but legible.
    #[arg(long, value_name = "X", default_value_t = ductus::plan::DEFAULT_NEATNESS)]
    neatness: f64,
    /// Factor on the sampled trajectory spread (the distribution of section 4.1.1).
    #[arg(long, value_name = "F")]
    vary_sampling: Option<f64>,
    /// Target means moved by F standard deviations of their covariances (Fig. 8).
    #[arg(long, value_name = "F")]
    vary_targets: Option<f64>,
    /// Per-word baseline jitter, standard deviation in x-heights.
    #[arg(long, value_name = "F")]
    vary_baseline: Option<f64>,
    /// Per-line baseline drift, standard deviation of the slope in degrees.
    #[arg(long, value_name = "DEG")]
    vary_drift: Option<f64>,
    /// Per-variant and per-line slant change, standard deviation in degrees.
    #[arg(long, value_name = "DEG")]
    vary_slant: Option<f64>,
    /// Letter and word spacing, standard deviation in em.
    #[arg(long, value_name = "EM")]
    vary_spacing: Option<f64>,
    /// Word and variant size, relative standard deviation.
    #[arg(long, value_name = "F")]
    vary_size: Option<f64>,
    /// Pen smoothness per variant, standard deviation of log d (eq. 10).
    #[arg(long, value_name = "F")]
    vary_smoothness: Option<f64>,
}

/// `ductus write`'s output options.
#[derive(Debug, Args)]
#[command(next_help_heading = "Output")]
struct OutputArgs {
    /// Pen width drawn in the SVG, mm.
    #[arg(long, value_name = "MM", default_value_t = 0.35)]
    stroke_width: f64,
    /// Decimals of the coordinates, mm.
    #[arg(long, value_name = "N", default_value_t = 2)]
    precision: usize,
    /// What to write; by default the one -o's extension names (.png, .inkml, .json, .csv),
    /// else plotter SVG.
    #[arg(long, value_enum)]
    format: Option<FormatArg>,
    /// Resolution of PNG pictures, dots per inch.
    #[arg(long, value_name = "DPI", default_value_t = 300.0)]
    dpi: f64,
    /// The pen of --format png: single lines, the brush or the broad nib.
    #[arg(long, value_enum, default_value_t = PngPenArg::default())]
    pen: PngPenArg,
    /// Widest mark of the brush, mm, where the pen is slowest (it thins to 0.2 mm, or to
    /// this when smaller, where the pen is fast and at the tips).
    #[arg(long, value_name = "MM", default_value_t = SpeedBrush::default().full)]
    brush_width: f64,
    /// Length of the broad nib's edge, mm: the widest mark, across the nib.
    #[arg(long, value_name = "MM", default_value_t = Nib::default().width)]
    nib_width: f64,
    /// Angle of the broad nib's edge to the baseline, degrees (italic hands hold it at 30–45).
    #[arg(long, value_name = "DEG", default_value_t = Nib::default().angle)]
    nib_angle: f64,
    /// Derive pen pressure from speed for the timed-ink formats (InkML's F channel, the p of
    /// JSON and CSV): 1 at rest, ½ at 60 mm/s, less when faster.
    #[arg(long)]
    pressure: bool,
    /// Playback speed of --format animated: 1 is the pen's own time, 2 twice as fast.
    #[arg(long, value_name = "F", default_value_t = 1.0)]
    speed: f64,
    /// Time to lift the pen and put it down between strokes, seconds (animation, timed ink;
    /// default: 0.1 divided by --tempo).
    #[arg(long, value_name = "S")]
    lift_pause: Option<f64>,
    /// Speed of the pen in the air between strokes, mm/s (animation, timed ink; default: 200
    /// times --tempo).
    #[arg(long, value_name = "MM/S")]
    lift_speed: Option<f64>,
    /// Add a documentation layer after the variants: baselines, x-height lines and every
    /// variant's Gaussian targets at one standard deviation, labelled "% guides" so that plotter
    /// drivers skip it. Plotter, brush and nib SVG.
    #[arg(long)]
    guides: bool,
}

/// A part of the run for `--shard` ([`Shard`]).
fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse::<Shard>().map_err(|e| match e {
        ductus::Error::Shard { reason } => reason,
        e => e.to_string(),
    })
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
    let k = args.variants;
    if k > MAX_VARIANTS {
        bail!("--variants {k} is more than the limit of {MAX_VARIANTS}");
    }
    match args.jobs {
        Some(0) => bail!("--jobs 0: give at least one thread"),
        Some(j) if j > crate::MAX_JOBS => {
            bail!(
                "--jobs {j} is more than the limit of {} threads",
                crate::MAX_JOBS
            )
        }
        _ => {}
    }
    if args.output.is_none() && args.out_dir.is_none() {
        bail!("say where to write: -o FILE.svg (or -o - for standard output), or --out-dir DIR");
    }
    let variation = args.vary.variation()?;
    let (glyphs, fallback) = (
        Path::new(&args.glyphs),
        args.fallback.as_deref().map(Path::new),
    );
    let inputs = [args.input.as_deref(), Some(glyphs), fallback];
    crate::files::refuse_inputs(args.output.as_deref(), &inputs)?;
    let (shown_text, text) = read_text(args)?;
    ductus::text::check(&text).context(shown_text.clone())?;
    let used = ductus::text::chars_of(&text);
    if used.is_empty() {
        bail!("{shown_text} is empty: give something to write");
    }
    let fallback = args.fallback.as_deref();
    let missing = args.missing.map(Missing::from);
    let glyphs =
        ductus::text::glyphs_for(&args.glyphs, fallback, missing, &used).map_err(|e| match e {
            ductus::Error::MissingGlyphs { set, chars } => {
                let e = ductus::plan::Error::MissingGlyphs { chars };
                anyhow!("{set} (--missing fail): {e}")
            }
            ductus::Error::NoFallback => anyhow!("--missing fallback needs a --fallback set"),
            e => e.into(),
        })?;
    let (shown, set) = (&glyphs.shown, &glyphs.set);
    if !glyphs.left_out.is_empty() {
        let list = ductus::labels(&glyphs.left_out);
        note!("warning: {shown} has no glyph for {list}: left out");
    }
    if glyphs.left_out.len() == used.len() {
        bail!("{shown_text}: nothing to write: {shown} has none of the text's characters");
    }
    let l = &args.layout;
    let options = LayoutOptions {
        size: l.cap_height.map_or(Size::XHeight(l.size), Size::CapHeight),
        line_height: l.line_height,
        // The page's width inside the margins, when there is room (Job::new says when not).
        width: l.width.or(ductus::wrap_width(l.page, l.margin)),
        align: l.align.into(),
        slant: l.slant,
        letter_spacing: l.letter_spacing,
        word_spacing: l.word_spacing,
    };
    let layout = Layout::new(set, options).map_err(crate::flagged)?;
    let options = WriteOptions {
        join: l.join.into(),
        variation,
        seed: args.seed,
        tempo: l.tempo,
    };
    let writer = Writer::new(layout, options).map_err(crate::flagged)?;
    let o = &args.out;
    let format = Format::of_output(o.format.map(|f| f.0), args.output.as_deref());
    let name = format.name();
    if o.guides && !format.has_guides() {
        bail!(
            "--guides draws a layer of an SVG drawing (plotter, brush or nib): it does not apply \
             to --format {name}"
        );
    }
    if o.pressure && !format.is_timed_ink() {
        bail!(
            "--pressure is a channel of timed ink: it applies to --format inkml, json and csv, \
             not {name}"
        );
    }
    let mut output = OutputOptions::at_tempo(format, l.tempo);
    output.svg.precision = o.precision;
    output.svg.stroke_width = o.stroke_width;
    output.dpi = o.dpi;
    output.pen = o.pen.into();
    // The brush thins to its default thin width, or to its full width when that is smaller;
    // the nib's hairline likewise.
    output.brush.full = o.brush_width;
    output.brush.thin = output.brush.thin.min(o.brush_width);
    output.nib.width = o.nib_width;
    output.nib.angle = o.nib_angle;
    output.nib.hairline = output.nib.hairline.min(o.nib_width);
    output.animation.speed = o.speed;
    let lift = &mut output.animation.lift;
    lift.pause = o.lift_pause.unwrap_or(lift.pause);
    lift.speed = o.lift_speed.unwrap_or(lift.speed);
    output.pressure = o.pressure.then(Pressure::default);
    output.guides = o.guides;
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
        e @ ductus::Error::Dpi { .. } => anyhow!("--{e}"),
        e => e.into(),
    })?;
    let text = glyphs.keep(&text);
    let description = ductus::description(&set.name, args.seed, Some(args.vary.neatness));
    let options = JobOptions {
        variants: args.variants,
        page: l.page,
        margin: l.margin,
        output,
        title: None,
        description: Some(description),
    };
    let job = Job::new(&writer, &text, options).map_err(|e| match e {
        ductus::Error::Plan(e @ ductus::plan::Error::PageTooSmall { .. }) => {
            let (w, h) = l.page.map_or((0.0, 0.0), |p| (p.width, p.height));
            anyhow!("--page {w} × {h} mm is {e} (lower --size, --margin, or take a larger page)")
        }
        e @ (ductus::Error::Margin { .. }
        | ductus::Error::NoRoom { .. }
        | ductus::Error::WiderThanThePage) => anyhow!("--{e}"),
        e => e.into(),
    })?;
    let pages = job.pages();
    if args.output.as_deref() == Some(Path::new("-")) && pages > 1 {
        bail!("the text fills {pages} pages: write them to files (-o FILE or --out-dir DIR)");
    }

    // 0: rayon's default, one thread per core.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let interrupted = interrupt_flag();
    let template = "writing {bar:40} {pos}/{len} words, {eta} left";
    let job = job.sharded(args.shard.unwrap_or(Shard::WHOLE));
    let written = job.written_variants();
    let words = job.extent().words * (written.end - written.start);
    let bar = crate::progress_bar(words, PROGRESS_MIN_WORDS, template);
    let progress = |words: u64| bar.inc(words);
    let job = job.cancel_on(&interrupted).progress(&progress);
    let written = pool.install(|| write(&job, args));
    bar.finish_and_clear();
    let files = written.map_err(|e| match e.downcast_ref::<ductus::Error>() {
        Some(ductus::Error::Plan(ductus::plan::Error::Cancelled)) => {
            anyhow!("interrupted: no file written")
        }
        _ => e,
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    note!("wrote {} to {files}, {elapsed:.2} s", job.summary());
    Ok(())
}

impl VaryArgs {
    /// The variability of `--neatness`, with each `--vary-*` given replacing its knob.
    fn variation(&self) -> Result<Variation> {
        let mut v = Variation::from_neatness(self.neatness).context("--neatness")?;
        let knobs = [
            (&mut v.sampling, self.vary_sampling),
            (&mut v.targets, self.vary_targets),
            (&mut v.baseline, self.vary_baseline),
            (&mut v.drift, self.vary_drift),
            (&mut v.slant, self.vary_slant),
            (&mut v.spacing, self.vary_spacing),
            (&mut v.size, self.vary_size),
            (&mut v.smoothness, self.vary_smoothness),
        ];
        for (knob, given) in knobs {
            *knob = given.unwrap_or(*knob);
        }
        v.validate().context("--vary-*")?;
        Ok(v)
    }
}

/// The text and the name to show for it.
fn read_text(args: &WriteArgs) -> Result<(String, String)> {
    match (&args.text, &args.input) {
        (Some(text), _) => {
            if text.len() > MAX_TEXT_BYTES {
                bail!("the text is longer than the limit of {MAX_TEXT_BYTES} bytes");
            }
            Ok(("the text".to_owned(), text.clone()))
        }
        (None, Some(path)) if path.as_os_str() != "-" => {
            Ok((path.display().to_string(), ductus::text::read_text(path)?))
        }
        (None, input) => {
            let stdin = io::stdin();
            if input.is_none() && stdin.is_terminal() {
                bail!("no text: give it as an argument, with --input FILE, or on standard input");
            }
            let text = ductus::text::read_text_from(stdin.lock()).context("standard input")?;
            Ok(("standard input".to_owned(), text))
        }
    }
}

/// Writes the job where the arguments say: each variant and page to a file of --out-dir, every
/// variant to the -o file (or its pages to files named after it), or to standard output.
/// Returns the files written, for the summary.
fn write(job: &Job<'_>, args: &WriteArgs) -> Result<String> {
    let written = match (&args.output, &args.out_dir) {
        (_, Some(dir)) => {
            let written = job.write_to_folder(dir)?;
            if args.manifest || args.shard.is_some() {
                job.write_manifest(dir)?;
            }
            if let ductus::Written::Folder {
                earlier: n @ 1.., ..
            } = written
            {
                let files = ductus::counted(n, "file");
                note!(
                    "warning: {} also holds {files} named variant-… that this run did not write \
                     (an earlier run's): left as they were",
                    dir.display()
                );
            }
            written
        }
        (Some(path), None) if path.as_os_str() != "-" => {
            job.write_to_file(path).map_err(|e| with_hint(e, job))?
        }
        _ => {
            let bytes = job.write_document(Vec::new()).context("standard output")?;
            return Ok(if write_stdout_whole(&bytes)? {
                "standard output".to_owned()
            } else {
                "standard output, whose reader stopped early".to_owned()
            });
        }
    };
    Ok(written.to_string())
}

/// The library's error in writing one file, with what to change on the command line where
/// that helps.
fn with_hint(e: ductus::Error, job: &Job<'_>) -> anyhow::Error {
    match e {
        ductus::Error::At { at, error } if matches!(*error, ductus::Error::FileTooLarge { .. }) => {
            anyhow!("{at}: {error}: write the variants to separate files with --out-dir DIR")
        }
        ductus::Error::PagesOfVariants { pages, variants } => anyhow!(
            "the text fills {pages} pages: write its {variants} variants with --out-dir DIR \
             (one file per variant and page)"
        ),
        ductus::Error::At { at, error }
            if job.pages() == 1 && matches!(*error, ductus::Error::TooManyPixels { .. }) =>
        {
            anyhow!(
                "{at}: {error}: lower --dpi, or write the variants to separate files with --out-dir"
            )
        }
        e => e.into(),
    }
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
