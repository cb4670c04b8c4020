//! The `ductus` command line.

/// Writes a line to standard error, as `eprintln!` does but without its panic when standard
/// error is full or closed (`2>/dev/full`): a message that cannot be shown is no reason to
/// fail, the run's outcome is its exit status and its files.
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod args;
mod bench;
mod defaults;
mod edit;
mod figure;
mod files;
mod font;
mod plan;
mod trajectory;
mod verify;
mod write;

use std::process::ExitCode;

use anyhow::anyhow;
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

/// ductus: natural, connected handwriting from font outlines, by model predictive control.
///
/// `ductus write` writes a text as connected handwriting (SVG for screens and pen plotters,
/// brush and nib outlines, animations, timed ink, PNG); `ductus figure` draws a word's motor
/// plan and its distribution as in the paper;
/// `ductus plan` fits a font or drawing into a glyph set of motor plans (Gaussian targets for a
/// pen); `ductus trajectory` regenerates the pen movement of a text from such a set.
#[derive(Debug, Parser)]
#[command(name = "ductus", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Time the solvers and samplers on the fixed reference problem.
    ///
    /// The reference problem: an integrator chain of the given order in the plane, dt = 0.01,
    /// four Gaussian targets at (i, i mod 2) with variance 0.01 followed one after the other,
    /// R = 1e-6·I, the pen starting at rest at the origin and brought to rest at the end.
    /// Cases: iterative (Riccati + rollout), batch (least squares with its distribution),
    /// exact-sample (one O(N) sample after the shared backward pass) and eigen-sample (one sample
    /// from the top 9 eigenpairs after the decomposition). Times are medians on one thread.
    Bench(bench::BenchArgs),
    /// Fit the glyphs of a font or drawing into a glyph set of motor plans (JSON).
    ///
    /// Each glyph's pen strokes become Gaussian targets whose mean movement follows the stroke
    /// within the tolerance that --fidelity asks for. Glyphs are fitted in parallel; the output
    /// is byte-identical whatever the number of threads (RAYON_NUM_THREADS). A one-line summary
    /// (glyphs, strokes, targets, worst deviation, time) goes to standard error.
    Plan(plan::PlanArgs),
    /// Write the plans' own mean movement of every glyph of a text as timed ink.
    ///
    /// Each stroke of each character is solved on its own (letters are not joined, nothing
    /// varies); the glyphs go along one line at --size x-height, in mm with y down, each a
    /// word of the document: CSV, the "ductus-ink" JSON or InkML, as `ductus write` writes.
    Trajectory(trajectory::TrajectoryArgs),
    /// Write a text as connected handwriting: plotter, brush or nib SVG, animated SVG, timed ink
    /// (InkML, JSON, CSV) or PNG, many seeded variants.
    ///
    /// Letters are joined into words by the optimal control (ligatures by concatenation of
    /// their motor plans), dots and bars written after each word, and every variant drawn from
    /// seeded randomness: the same text, options and seed give byte-identical files whatever the
    /// number of threads. Without --glyphs the embedded cursive set is used.
    ///
    /// Examples:
    ///   ductus write "hello world" -o hello.svg
    ///   ductus write -i letter.txt --width 150 -k 20 --out-dir letters/
    ///   ductus write "Dear Ada," --glyphs readability --neatness 0.4 -k 3 -o dear.svg
    ///   ductus write "hello" --format brush -o hello-brush.svg
    ///   ductus write "hello" --format animated -o hello-live.svg
    ///   ductus write "hello" -k 100 --out-dir ink/ --format inkml --pressure
    ///   ductus write "hello" -k 9 -o sheet.png --dpi 150
    #[command(verbatim_doc_comment)]
    Write(Box<write::WriteArgs>),
    /// List the glyph sets embedded in the binary, or write one out as a starting point to edit.
    ///
    /// The sets are the files of the repository's glyphs/ folder (see glyphs/README.md for their
    /// sources, licences and the commands that regenerate them).
    Glyphs(defaults::GlyphsArgs),
    /// Draw a figure like the paper's Fig. 2–4 (Gaussians, mean, samples, profiles).
    ///
    /// The text's Gaussian targets as ellipses, its mean movement in black, gray samples of the
    /// trajectory distribution (exact sampler, seeded), and under the trace the speed and command
    /// magnitude profiles over time. Without GLYPHS the embedded cursive set is used.
    ///
    /// Examples:
    ///   ductus figure --text N -o n.svg
    ///   ductus figure my-plan.json --text hello -k 20 --seed 3 -o hello.svg
    #[command(verbatim_doc_comment)]
    Figure(figure::FigureArgs),
    /// Make a handwriting font (TTF or WOFF2) of a glyph set: K forms of every character,
    /// written by the writer and outlined by the pen, that the OpenType `calt` feature cycles
    /// through as the text runs (spaces included), so repeated letters and words differ. Or a
    /// single-line SVG font of the pen's centerlines, for plotters (`-o hand.svg`).
    ///
    /// Examples:
    ///   ductus font -o scripts.ttf
    ///   ductus font -g readability -k 8 --pen nib --name "My Hand" -o hand.woff2
    ///   ductus font -k 1 -o scripts-single-line.svg
    #[command(verbatim_doc_comment)]
    Font(font::FontArgs),
    /// Edit a glyph set's motor plans in the browser: drag the Gaussian targets and see the mean
    /// movement, samples of its distribution, the speed profile and the fidelity at once, and a
    /// line of text written with the edited set.
    ///
    /// Serves one page on 127.0.0.1 (printed on standard output) until Ctrl-C. Save writes the
    /// plan file atomically after validating the set.
    ///
    /// Examples:
    ///   ductus edit my-plan.json
    ///   ductus edit scripts -o my-scripts.json --open
    #[command(verbatim_doc_comment)]
    Edit(edit::EditArgs),
    /// Check that the parts of a run split with `write --shard I/N` make the whole run: every
    /// part there once, of one run, each file with the size and SHA-256 its manifest lists.
    ///
    /// Prints "N of N shards, F files as written (run …)" and exits 0, or names every missing
    /// part, missing or changed file and exits 1.
    ///
    /// Examples:
    ///   ductus verify out/ductus-manifest-*.json
    #[command(verbatim_doc_comment)]
    Verify(verify::VerifyArgs),
}

/// A progress bar of `total` steps drawn with `template`, shown for runs of `min` steps or more
/// (and only on a terminal: indicatif hides it when standard error is not one).
fn progress_bar(total: u64, min: u64, template: &str) -> ProgressBar {
    let bar = if total >= min {
        ProgressBar::new(total)
    } else {
        ProgressBar::hidden()
    };
    let style = ProgressStyle::with_template(template);
    bar.set_style(style.unwrap_or_else(|_| ProgressStyle::default_bar()));
    bar
}

/// A library error, its option named as the flag that sets it ("--letter-spacing: …") when it
/// is about one (the layout's and the writer's options are named after their flags).
fn flagged(e: impl Into<ductus::Error>) -> anyhow::Error {
    match e.into() {
        ductus::Error::Plan(ductus::plan::Error::Option { name, reason }) => {
            anyhow!("--{}: {reason}", name.replace(' ', "-"))
        }
        e => e.into(),
    }
}

/// Most worker threads (`--jobs`, `RAYON_NUM_THREADS`): beyond the cores they only cost.
/// Starting and stopping the pool grows faster than its size — on the development machine
/// 0.03 s for 256 threads, 0.35 s for 512, 1.5 s for 1 024, minutes for 10 000 — and few
/// machines have more cores.
pub(crate) const MAX_JOBS: usize = 512;

/// Refuses a `RAYON_NUM_THREADS` beyond [`MAX_JOBS`] (rayon's pool would take it as it is).
fn check_thread_count() -> anyhow::Result<()> {
    if let Some(n) = std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        && n > MAX_JOBS
    {
        anyhow::bail!("RAYON_NUM_THREADS={n} is more than the limit of {MAX_JOBS} threads");
    }
    Ok(())
}

/// Catches SIGXFSZ, whose default kills the process when a file outgrows `ulimit -f`: caught,
/// the write fails with EFBIG instead, which is an error naming the file, and the unfinished
/// temporary file is removed as on any error.
fn survive_file_size_limits() {
    #[cfg(unix)]
    {
        let ignored = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let _ = signal_hook::flag::register(signal_hook::consts::SIGXFSZ, ignored);
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    survive_file_size_limits();
    if let Err(e) = check_thread_count() {
        note!("error: {}", message(&e));
        return ExitCode::FAILURE;
    }
    let result = match cli.command {
        Command::Bench(args) => bench::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Trajectory(args) => trajectory::run(&args),
        Command::Glyphs(args) => defaults::run(&args),
        Command::Write(args) => write::run(&args),
        Command::Figure(args) => figure::run(&args),
        Command::Font(args) => font::run(&args),
        Command::Edit(args) => edit::run(&args),
        Command::Verify(args) => verify::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            note!("error: {}", message(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error with its contexts and causes, outermost first, joined by `: `, each once: a
/// cause whose text the message already holds (a context that quotes it) is not repeated.
fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
    }
    out
}
