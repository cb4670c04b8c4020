//! `ductus write`: text → connected handwriting, many seeded variants, in any of the formats
//! of [`crate::output`] (plotter, brush and nib SVG, animation, timed ink, PNG).
//!
//! Two passes over the text: the first lays it out to size the page (only line widths are
//! kept), the second writes it chunk by chunk (a chunk is at most [`CHUNK_WORDS`] words), so a
//! book streams through in bounded memory. Variants of a short text are written together, in
//! parallel across variants and words and sharing every word's backward passes; those of a long
//! one one after the other, each streamed to its file.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{self, BufWriter, IsTerminal};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use ductus_plan::layout::{find_control_character, paragraphs};
use ductus_plan::{
    Align, Extent, FitOptions, GlyphSet, InkStroke, Join, Layout, LayoutOptions, Size, Variation,
    WordSlot, WriteOptions, Writer, place,
};
use ductus_render::animate::AnimationOptions;
use ductus_render::brush::{Brush, Nib, SpeedBrush};
use ductus_render::ink::PenLift;
use ductus_render::svg::{Page, SvgOptions};
use ductus_render::timed::Pressure;
use indicatif::{ProgressBar, ProgressStyle};

use crate::files::{Staged, read_limited, read_to_limit, write_stdout};
use crate::output::{Format, GuideOptions, OutputOptions, PngPen, Sink};
use crate::plan::label;

/// Largest text accepted, bytes. A long novel is 1–2 MB; every megabyte takes about a minute
/// per variant and writes a few hundred megabytes of SVG, so anything much larger is a mistake
/// (split it, or write it in parts).
pub(crate) const MAX_TEXT_BYTES: usize = 8 << 20;

/// Most variants in one run: each is a full copy of the text's pen movement.
pub(crate) const MAX_VARIANTS: u64 = 100_000;

/// Words written per chunk: the unit of streaming. Memory is bounded by one chunk's prepared
/// words (plans, problems and backward passes, about 0.3 MB for a word of six letters) and
/// movements.
pub(crate) const CHUNK_WORDS: usize = 400;

/// Most (word, smoothness level) preparations held at once when variants of a short text are
/// written together (about 0.3 MB each): the bound on sharing backward passes across variants.
pub(crate) const MAX_PREPARED: u64 = 800;

/// Most word-variants written in one parallel block (their movements are held until written).
const MAX_BLOCK_JOBS: u64 = 4_000;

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
enum JoinArg {
    /// Join a letter to the next when the pen's exit and entry are close (cursive sets).
    Auto,
    /// Join every letter of a word.
    Always,
    /// Lift the pen after every stroke.
    Never,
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
    /// Write to this SVG file (`-`: standard output); K variants become K Inkscape layers.
    #[arg(short, long, value_name = "FILE", conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// Write each variant to its own file in this folder (variant-1.svg, …; created if needed).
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
    #[arg(long, value_name = "MM", default_value_t = ductus_plan::layout::DEFAULT_X_HEIGHT,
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
    #[arg(long, value_name = "X", default_value_t = ductus_plan::DEFAULT_NEATNESS,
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
    format: Option<Format>,
    /// Resolution of PNG pictures, dots per inch.
    #[arg(
        long,
        value_name = "DPI",
        default_value_t = 300.0,
        help_heading = "Output"
    )]
    dpi: f64,
    /// The pen of --format png: single lines, the brush or the broad nib.
    #[arg(long, value_enum, default_value_t = PngPen::Line, help_heading = "Output")]
    pen: PngPen,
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

/// Most pages in one run: a long novel at A5 is about 400.
pub(crate) const MAX_PAGES: u64 = 10_000;

/// A page size for `--page`.
fn parse_page(s: &str) -> Result<Page, String> {
    let page = match s.to_ascii_lowercase().as_str() {
        "a3" => Page::A3,
        "a4" => Page::A4,
        "a5" => Page {
            width: 148.0,
            height: 210.0,
        },
        "letter" => Page::LETTER,
        other => {
            let (w, h) = other
                .split_once('x')
                .ok_or_else(|| format!("`{s}`: give a3, a4, a5, letter or WxH in mm"))?;
            let mm = |v: &str| -> Result<f64, String> {
                let v: f64 = v.trim().parse().map_err(|e| format!("`{s}`: {e}"))?;
                if v.is_finite() && v > 0.0 && v <= ductus_render::svg::MAX_PAGE_SIZE {
                    Ok(v)
                } else {
                    Err(format!(
                        "`{s}`: sides must be positive and at most {} mm",
                        ductus_render::svg::MAX_PAGE_SIZE
                    ))
                }
            };
            Page {
                width: mm(w)?,
                height: mm(h)?,
            }
        }
    };
    Ok(page)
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
    let (shown, mut set) = load_glyphs(&args.glyphs, &used)?;
    let policy = args.missing.unwrap_or(if args.fallback.is_some() {
        MissingPolicy::Fallback
    } else {
        MissingPolicy::Skip
    });
    let mut missing = set.missing(&used.iter().collect::<String>());
    if !missing.is_empty() {
        match policy {
            MissingPolicy::Fail => {
                return Err(ductus_plan::Error::MissingGlyphs { chars: missing })
                    .context(format!("{shown} (--missing fail)"));
            }
            MissingPolicy::Fallback => {
                let Some(name) = &args.fallback else {
                    bail!("--missing fallback needs a --fallback set");
                };
                let (_, fallback) = load_glyphs(name, &missing)?;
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
    if !(args.margin.is_finite() && (0.0..=1000.0).contains(&args.margin)) {
        bail!(
            "--margin must be between 0 and 1000 mm, found {}",
            args.margin
        );
    }
    if let Some(page) = args.page {
        let room = page.width.min(page.height) - 2.0 * args.margin;
        if room <= 0.0 {
            bail!(
                "--page {} × {} mm has no room inside the {} mm margins",
                page.width,
                page.height,
                args.margin
            );
        }
        if args
            .width
            .is_some_and(|w| w > page.width - 2.0 * args.margin)
        {
            bail!("--width is wider than the page inside its margins");
        }
    }
    let layout = Layout::new(
        &set,
        LayoutOptions {
            size: match args.cap_height {
                Some(mm) => Size::CapHeight(mm),
                None => Size::XHeight(args.size),
            },
            line_height: args.line_height,
            width: args
                .width
                .or(args.page.map(|p| p.width - 2.0 * args.margin)),
            align: match args.align {
                AlignArg::Left => Align::Left,
                AlignArg::Center => Align::Center,
                AlignArg::Right => Align::Right,
            },
            slant: args.slant,
            letter_spacing: args.letter_spacing,
            word_spacing: args.word_spacing,
        },
    )?;
    if !(args.tempo.is_finite()
        && (ductus_plan::writer::MIN_TEMPO..=ductus_plan::writer::MAX_TEMPO).contains(&args.tempo))
    {
        bail!(
            "--tempo: must be between {} and {}, found {}",
            ductus_plan::writer::MIN_TEMPO,
            ductus_plan::writer::MAX_TEMPO,
            args.tempo
        );
    }
    let writer = Writer::new(
        layout,
        WriteOptions {
            join: match args.join {
                JoinArg::Auto => Join::Auto,
                JoinArg::Always => Join::Always,
                JoinArg::Never => Join::Never,
            },
            variation,
            seed: args.seed,
            tempo: args.tempo,
        },
    )?;
    let format = args
        .format
        .or(args.output.as_deref().and_then(Format::of_path))
        .unwrap_or(Format::Plotter);
    if args.guides && !format.has_guides() {
        bail!(
            "--guides draws a layer of an SVG drawing (plotter, brush or nib): it does not apply \
             to --format {}",
            format.name()
        );
    }
    let brush_of = |pen: PngPen| match pen {
        PngPen::Line => None,
        PngPen::Brush => {
            let default = SpeedBrush::default();
            Some(Brush::Speed(SpeedBrush {
                full: args.brush_width,
                thin: default.thin.min(args.brush_width),
                ..default
            }))
        }
        PngPen::Nib => {
            let default = Nib::default();
            Some(Brush::Nib(Nib {
                width: args.nib_width,
                angle: args.nib_angle,
                hairline: default.hairline.min(args.nib_width),
            }))
        }
    };
    let brush = match format {
        Format::Brush => brush_of(PngPen::Brush),
        Format::Nib => brush_of(PngPen::Nib),
        Format::Png => brush_of(args.pen),
        _ => None,
    };
    if let Some(brush) = &brush {
        brush
            .validate()
            .context("--brush-width, --nib-width or --nib-angle")?;
    }
    if args.pressure && !matches!(format, Format::Inkml | Format::Json | Format::Csv) {
        bail!(
            "--pressure is a channel of timed ink: it applies to --format inkml, json and csv, \
             not {}",
            format.name()
        );
    }
    let animation = AnimationOptions {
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
    };
    animation
        .validate()
        .context("--speed, --lift-pause or --lift-speed")?;
    let svg_options = SvgOptions {
        precision: args.precision,
        stroke_width: args.stroke_width,
        ..SvgOptions::default()
    };
    svg_options
        .validate()
        .context("--precision or --stroke-width")?;
    let keep = |c: &char| !missing.contains(c);
    let text: String = text.chars().filter(keep).collect();
    let measure = Extent::of(writer.layout(), &text);
    if let Some(page) = args.page {
        let layout = writer.layout();
        let (room_w, room_h) = (
            page.width - 2.0 * args.margin,
            page.height - 2.0 * args.margin,
        );
        let line = layout.ascent() + layout.descent();
        if line > room_h {
            bail!(
                "--page {} × {} mm is too small for the text: a line at this size is {line:.1} mm \
                 from ascender to descender, and the page has {room_h:.1} mm inside its margins \
                 (lower --size, --margin, or take a larger page)",
                page.width,
                page.height
            );
        }
        if measure.widest > room_w + 1e-9 {
            bail!(
                "--page {} × {} mm is too small for the text: its widest line (a word longer \
                 than the page is wide) is {:.1} mm, and the page has {room_w:.1} mm inside its \
                 margins (lower --size, --margin, or take a larger page)",
                page.width,
                page.height,
                measure.widest
            );
        }
    }
    let (page, lines_per_page) = match args.page {
        Some(page) => {
            let per_page = Extent::lines_per_page(writer.layout(), page.height - 2.0 * args.margin);
            (page, Some(per_page))
        }
        None => (page_of(&writer, &measure, args.margin), None),
    };
    let pages = lines_per_page.map_or(1, |n| measure.lines.div_ceil(n).max(1));
    if pages > MAX_PAGES {
        bail!("the text needs {pages} pages, more than the limit of {MAX_PAGES}");
    }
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

    if args.jobs == Some(0) {
        bail!("--jobs 0: give at least one thread");
    }
    // 0: rayon's default, one thread per core.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let interrupted = interrupt_flag();
    let job = Job {
        writer: &writer,
        text: &text,
        measure: &measure,
        page,
        output: OutputOptions {
            format,
            svg: svg_options,
            dpi: args.dpi,
            animation,
            pressure: args.pressure.then(Pressure::default),
            brush,
            guides: args.guides.then(|| GuideOptions {
                block: measure.block(writer.layout()),
                x_height: writer.layout().x_height(),
            }),
        },
        margin: args.margin,
        lines_per_page,
        pages,
        variants: args.variants,
        interrupted: &interrupted,
        progress: progress_bar(measure.words * args.variants),
        title: title_of(&text),
        description: format!(
            "Written by ductus {} with {}, seed {}, neatness {}",
            env!("CARGO_PKG_VERSION"),
            set.name,
            args.seed,
            args.neatness
        ),
    };
    let written = pool.install(|| match &destination {
        Destination::Layers(path) => job.write_layers(path.as_deref()),
        Destination::Pages(path) => job.write_pages(path),
        Destination::Folder(dir) => job.write_folder(dir),
    });
    job.progress.finish_and_clear();
    let files = written?;
    eprintln!(
        "wrote {} variant{} of {} word{} on {} line{}{} ({:.0} × {:.0} mm) to {}, {:.2} s",
        args.variants,
        plural(args.variants),
        measure.words,
        plural(measure.words),
        measure.lines,
        plural(measure.lines),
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
            let bytes = read_limited(path, MAX_TEXT_BYTES, "a text").context(shown.clone())?;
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

/// A glyph set by embedded name, plan file or font/drawing (fitted for `chars` only).
pub(crate) fn load_glyphs(spec: &str, chars: &[char]) -> Result<(String, GlyphSet)> {
    let path = Path::new(spec);
    let is_file = path.extension().is_some() || path.exists();
    if !is_file {
        return crate::defaults::load(spec);
    }
    let is_plan = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_plan {
        return crate::trajectory::load_plan(path);
    }
    let shown = path.display().to_string();
    let source = crate::plan::load_source(path, 0, &[]).context(shown.clone())?;
    let mut wanted: Vec<char> = chars
        .iter()
        .copied()
        .filter(|c| source.glyphs.contains_key(c))
        .collect();
    if source.glyphs.contains_key(&' ') {
        wanted.push(' ');
    }
    if wanted.is_empty() {
        bail!("{shown}: has none of the text's characters");
    }
    let fit = crate::plan::fit_parallel(&source, Some(&wanted), &FitOptions::default())
        .context(shown.clone())?;
    Ok((shown, fit.set))
}

/// The page: the text block, room for the slant and the margins.
fn page_of(writer: &Writer<'_>, m: &Extent, margin: f64) -> Page {
    let layout = writer.layout();
    let block = m.block(layout);
    let lean = layout.ascent() * layout.options().slant.to_radians().tan().abs();
    let height = m.height(layout);
    // Whole tenths of a millimetre, rounded up: a page size that reads well in any tool.
    let tenths = |mm: f64| (mm * 10.0).ceil() / 10.0;
    Page {
        width: tenths(block + lean + 2.0 * margin),
        height: tenths(height + 2.0 * margin),
    }
}

/// Everything the second pass needs.
struct Job<'a> {
    writer: &'a Writer<'a>,
    text: &'a str,
    measure: &'a Extent,
    page: Page,
    output: OutputOptions,
    margin: f64,
    lines_per_page: Option<u64>,
    pages: u64,
    variants: u64,
    interrupted: &'a AtomicBool,
    progress: ProgressBar,
    title: String,
    description: String,
}

impl Job<'_> {
    /// How many variants are written together: all of a short text's, one at a time otherwise.
    ///
    /// A group shares each word's preparation at each smoothness level in use (at most
    /// [`ductus_plan::writer::LEVELS`]), so it holds about `words × min(group, LEVELS)` of them.
    fn group(&self) -> u64 {
        let words = self.measure.words.max(1);
        if words > CHUNK_WORDS as u64 {
            return 1;
        }
        let levels = ductus_plan::writer::LEVELS;
        let group = if words * levels <= MAX_PREPARED {
            MAX_BLOCK_JOBS / words
        } else {
            MAX_PREPARED / words
        };
        group.clamp(1, self.variants)
    }

    /// Every variant as a layer of one SVG.
    fn write_layers(&self, path: Option<&Path>) -> Result<String> {
        match path {
            Some(path) => {
                let (staged, file) = Staged::create(path)?;
                let shown = path.display().to_string();
                let mut sink = self.sink(file, &shown, self.variants)?;
                self.write_variants(0..self.variants, &mut |v, event| {
                    layer_event(&mut sink, v, event)
                })
                .with_context(|| shown.clone())?;
                let file = sink
                    .finish()
                    .with_context(|| format!("{shown}: cannot write"))?;
                staged.commit(file)?;
                Ok(shown)
            }
            None => {
                let mut sink = self.sink(Vec::new(), "standard output", self.variants)?;
                self.write_variants(0..self.variants, &mut |v, event| {
                    layer_event(&mut sink, v, event)
                })?;
                let bytes = sink.finish().context("cannot write the output")?;
                write_stdout(&bytes)?;
                Ok("standard output".to_owned())
            }
        }
    }

    /// One variant, one file per page named after `path` (`name-page-1.svg`, …).
    fn write_pages(&self, path: &Path) -> Result<String> {
        let stem = path
            .file_stem()
            .map_or_else(|| "page".into(), |s| s.to_string_lossy().into_owned());
        let ext = path.extension().map_or_else(
            || self.output.format.extension().into(),
            |s| s.to_string_lossy().into_owned(),
        );
        let dir = path.parent().unwrap_or(Path::new(""));
        let digits = self.pages.to_string().len();
        let name = |_: u64, page: u64| dir.join(format!("{stem}-page-{:0digits$}.{ext}", page + 1));
        self.write_files(&name)?;
        Ok(format!(
            "{} … {}",
            name(0, 0).display(),
            name(0, self.pages - 1).display()
        ))
    }

    /// Each variant (and page) to its own file in `dir`.
    fn write_folder(&self, dir: &Path) -> Result<String> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
        let digits = self.variants.to_string().len();
        let page_digits = self.pages.to_string().len();
        let paged = self.pages > 1;
        let ext = self.output.format.extension();
        let name = |v: u64, page: u64| {
            dir.join(if paged {
                format!(
                    "variant-{:0digits$}-page-{:0page_digits$}.{ext}",
                    v + 1,
                    page + 1
                )
            } else {
                format!("variant-{:0digits$}.{ext}", v + 1)
            })
        };
        let count = self.variants * self.pages;
        self.write_files(&name)?;
        Ok(if count == 1 {
            name(0, 0).display().to_string()
        } else {
            format!("{} ({count} files)", dir.display())
        })
    }

    /// Writes every variant, one file per variant and page named by `name(variant, page)`, each
    /// moved into place as soon as it is complete.
    fn write_files(&self, name: &dyn Fn(u64, u64) -> PathBuf) -> Result<()> {
        type Open = Option<(u64, u64, Staged, Sink<BufWriter<File>>)>;
        let close = |open: &mut Open| -> Result<()> {
            if let Some((v, page, staged, mut sink)) = open.take() {
                let shown = name(v, page).display().to_string();
                sink.end().with_context(|| shown.clone())?;
                let file = sink.finish().with_context(|| shown.clone())?;
                staged.commit(file)?;
            }
            Ok(())
        };
        let mut current: Open = None;
        self.write_variants(0..self.variants, &mut |v, event| match event {
            Event::Begin => Ok(()),
            Event::Strokes(slot, strokes) => {
                if current
                    .as_ref()
                    .is_none_or(|(w, p, _, _)| (*w, *p) != (v, slot.page))
                {
                    close(&mut current)?;
                    let path = name(v, slot.page);
                    let (staged, file) = Staged::create(&path)?;
                    let mut sink = self.sink(file, &path.display().to_string(), 1)?;
                    sink.begin(&format!("variant {}", v + 1))?;
                    current = Some((v, slot.page, staged, sink));
                }
                if let Some((_, _, _, sink)) = current.as_mut() {
                    sink.word(slot, strokes)?;
                }
                Ok(())
            }
            Event::End => close(&mut current),
        })
    }

    fn sink<W: io::Write>(&self, out: W, shown: &str, variants: u64) -> Result<Sink<W>> {
        Sink::new(
            out,
            self.page,
            variants,
            &self.output,
            &self.title,
            &self.description,
            self.text,
        )
        .with_context(|| format!("{shown}: cannot write"))
    }

    /// Writes `variants`, calling `sink` with each variant's begin, strokes (in writing order)
    /// and end, variants in order.
    fn write_variants(
        &self,
        variants: std::ops::Range<u64>,
        sink: &mut dyn FnMut(u64, Event<'_>) -> Result<()>,
    ) -> Result<()> {
        let group = self.group();
        let mut first = variants.start;
        while first < variants.end {
            let last = (first + group).min(variants.end);
            let together = first..last;
            if together.end - together.start > 1 {
                // A short text: one chunk, every variant of the group at once.
                let slots: Vec<WordSlot> = self.chunks().flatten().collect();
                let ink = self.write_block(&slots, together.clone())?;
                for (v, words) in together.clone().zip(ink) {
                    sink(v, Event::Begin)?;
                    for (slot, strokes) in slots.iter().zip(&words) {
                        sink(v, Event::Strokes(slot, strokes))?;
                    }
                    sink(v, Event::End)?;
                }
            } else {
                let v = together.start;
                sink(v, Event::Begin)?;
                for slots in self.chunks() {
                    let ink = self.write_block(&slots, v..v + 1)?;
                    for words in ink {
                        for (slot, strokes) in slots.iter().zip(&words) {
                            sink(v, Event::Strokes(slot, strokes))?;
                        }
                    }
                }
                sink(v, Event::End)?;
            }
            first = last;
        }
        Ok(())
    }

    fn write_block(
        &self,
        slots: &[WordSlot],
        variants: std::ops::Range<u64>,
    ) -> Result<Vec<Vec<Vec<InkStroke>>>> {
        if self.interrupted.load(Ordering::Relaxed) {
            bail!("interrupted: no file written");
        }
        let count = variants.end - variants.start;
        let ink = self.writer.write_block(slots, variants)?;
        self.progress.inc(slots.len() as u64 * count);
        Ok(ink)
    }

    /// The words of the text on the page, [`CHUNK_WORDS`] at a time, in order.
    fn chunks(&self) -> impl Iterator<Item = Vec<WordSlot>> + '_ {
        let layout = self.writer.layout();
        let block = self.measure.block(layout);
        let mut words = place(
            layout,
            self.text,
            self.margin,
            self.margin,
            block,
            self.lines_per_page,
        );
        std::iter::from_fn(move || {
            let chunk: Vec<WordSlot> = words.by_ref().take(CHUNK_WORDS).collect();
            (!chunk.is_empty()).then_some(chunk)
        })
    }
}

/// What a sink of written variants receives, for one variant.
enum Event<'a> {
    Begin,
    /// A word's place and strokes, in writing order.
    Strokes(&'a WordSlot, &'a [InkStroke]),
    End,
}

fn layer_event<W: io::Write>(sink: &mut Sink<W>, v: u64, event: Event<'_>) -> Result<()> {
    match event {
        Event::Begin => sink.begin(&format!("variant {}", v + 1)),
        Event::Strokes(slot, strokes) => sink.word(slot, strokes),
        Event::End => sink.end(),
    }
}

/// The plural ending for `n` things.
fn plural(n: u64) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// The SVG title: the text's first line, shortened.
fn title_of(text: &str) -> String {
    let first = paragraphs(text)
        .find(|p| !p.trim().is_empty())
        .unwrap_or("");
    let mut title: String = first.trim().chars().take(60).collect();
    if first.trim().chars().count() > 60 {
        title.push('…');
    }
    title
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
