//! `ductus plan`: a font or drawing fitted into a glyph set of motor plans.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use ductus::FitOptions;
use ductus::files::{refuse_source, write_atomic_all};
use ductus::font::GlyphSource;
use ductus::glyphs::{parse_axis, read_source};
use ductus::plan::fit::DEFAULT_FIDELITY;
use ductus::plan::{SetFit, fit_source_with_progress};
use ductus::planning::{fit_summary, label_set, read_licence};
use ductus::preview::contact_sheet;

use crate::files::write_stdout;

#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    /// The glyph source: a TrueType/OpenType font or collection (.ttf, .otf, .ttc), an SVG font
    /// or SVG drawing (.svg, told apart by content) or a Hershey stroke font (.jhf).
    source: PathBuf,
    /// The characters to plan, each once (default: every character the source maps).
    #[arg(long, value_name = "TEXT")]
    chars: Option<String>,
    /// Write the glyph set to this file (default, or `-`: standard output). The file is written
    /// atomically: complete or not at all.
    #[arg(short, long, value_name = "PLAN.json")]
    output: Option<PathBuf>,
    /// Also write an SVG contact sheet (mm): per glyph the source paths (grey), the targets as
    /// 1-σ ellipses (blue) with their means, and the regenerated mean movement (dark; delayed
    /// strokes dashed).
    #[arg(long, value_name = "SHEET.svg")]
    preview: Option<PathBuf>,
    /// How closely the regenerated movement must follow each stroke, 0 to 1. The tolerance on
    /// the Hausdorff distance is 0.1 · 0.03^F em: 10 % of the em at 0 (targets at salient
    /// points only), 2.5 % at the default 0.4, 1.7 % at 0.5, 0.86 % at 0.7, 0.3 % at 1. Higher
    /// fidelity adds targets.
    #[arg(long, value_name = "F", default_value_t = DEFAULT_FIDELITY, value_parser = parse_fidelity)]
    fidelity: f64,
    /// Most targets a glyph may have, over all its strokes (0: no limit). Where the fidelity
    /// needs more, the targets whose removal costs least go: raise it for fonts of many strokes
    /// per letter (serifed "complex" Hershey fonts).
    #[arg(long, value_name = "N", default_value_t = ductus::plan::fit::DEFAULT_BUDGET)]
    budget: usize,
    /// Name of the glyph set (default: the name the source gives).
    #[arg(long, value_name = "N")]
    name: Option<String>,
    /// Read the set's licence from this file, trimmed (default: the licence the source carries,
    /// or "unknown" with a warning).
    #[arg(long, value_name = "FILE")]
    licence_file: Option<PathBuf>,
    /// Face index within a font collection (.ttc); OpenType sources only.
    #[arg(long, value_name = "INDEX", default_value_t = 0)]
    face: u32,
    /// A variation-axis value of a variable font, e.g. `--variation wght=700`; repeatable.
    /// OpenType sources only (default: the font's default instance).
    #[arg(long = "variation", value_name = "TAG=VALUE", value_parser = parse_axis)]
    variations: Vec<(String, f32)>,
}

fn parse_fidelity(s: &str) -> Result<f64, String> {
    let f: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (0.0..=1.0).contains(&f) {
        Ok(f)
    } else {
        Err(format!("must be within 0..=1, found {s}"))
    }
}

pub(crate) fn run(args: &PlanArgs) -> Result<()> {
    let start = Instant::now();
    let shown = args.source.display().to_string();
    let source = read_source(&args.source, args.face, &args.variations)?;
    let chars: Option<Vec<char>> = args.chars.as_ref().map(|t| t.chars().collect());
    if chars.as_ref().is_some_and(Vec::is_empty) {
        bail!("--chars is empty: give the characters to plan, or leave it out for all");
    }
    let options = FitOptions {
        fidelity: args.fidelity,
        budget: (args.budget > 0).then_some(args.budget),
        ..FitOptions::default()
    };
    let licence = args.licence_file.as_deref().map(read_licence).transpose()?;
    let mut fit = fit_with_progress(&source, chars.as_deref(), &options).context(shown.clone())?;
    let (name, licence) = (args.name.as_deref(), licence.as_deref());
    if !label_set(&mut fit.set, &args.source, &source, name, licence) {
        note!(
            "warning: {shown}: no licence found; the set says \"unknown\" (give one with \
             --licence-file)"
        );
    }
    fit.set
        .validate()
        .with_context(|| format!("{shown}: the fitted set is not valid"))?;
    let json = fit.set.to_json();

    let sheet = args.preview.as_ref().map(|_| contact_sheet(&source, &fit));
    let output = args.output.as_deref().filter(|p| p.as_os_str() != "-");
    let mut files: Vec<(&Path, &[u8])> = Vec::new();
    if let Some(path) = output {
        files.push((path, json.as_bytes()));
    }
    if let (Some(path), Some(svg)) = (&args.preview, &sheet) {
        files.push((path, svg.as_bytes()));
    }
    refuse_source(files.iter().map(|(path, _)| *path), &args.source)?;
    write_atomic_all(&files)?;
    if output.is_none() {
        write_stdout(json.as_bytes())?;
    }
    let elapsed = start.elapsed().as_secs_f64();
    note!("{}, {elapsed:.2} s", fit_summary(&fit));
    Ok(())
}

/// Fewest glyphs for which `ductus plan` shows a progress bar (a few hundred fit in a second).
const PROGRESS_MIN_GLYPHS: u64 = 300;

/// [`ductus::plan::fit_source`] with a progress bar on a terminal, for runs long enough to want
/// one (indicatif hides it when standard error is not a terminal).
fn fit_with_progress(
    source: &GlyphSource,
    chars: Option<&[char]>,
    options: &FitOptions,
) -> Result<SetFit> {
    let count = chars.map_or(source.glyphs.len(), <[char]>::len) as u64;
    let template = "fitting {bar:40} {pos}/{len} glyphs, {eta} left";
    let bar = crate::progress_bar(count, PROGRESS_MIN_GLYPHS, template);
    // (`total` is the count without repeated characters.)
    let progress = |_: usize, total: usize| {
        bar.set_length(total as u64);
        bar.inc(1);
    };
    let fit = fit_source_with_progress(source, chars, options, &progress);
    bar.finish_and_clear();
    Ok(fit?)
}
