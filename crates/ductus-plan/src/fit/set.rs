//! Whole glyph sets: characters of a source fitted and assembled with its metadata.

use std::sync::atomic::{AtomicUsize, Ordering};

use ductus_font::GlyphSource;
use kurbo::ParamCurve;
use rayon::prelude::*;

use super::{FitOptions, GlyphFit, fit_glyph, round};
use crate::model::{GlyphSet, Metrics};
use crate::{Error, FORMAT, Result, VERSION};

/// A fitted glyph set with the fit of each glyph.
#[derive(Clone, Debug)]
pub struct SetFit {
    /// The set.
    pub set: GlyphSet,
    /// Per character, its fit (in the set's order).
    pub glyphs: Vec<(char, GlyphFit)>,
}

impl SetFit {
    /// Strokes over all glyphs.
    pub fn stroke_count(&self) -> usize {
        self.glyphs.iter().map(|(_, g)| g.strokes.len()).sum()
    }

    /// Targets over all strokes of all glyphs.
    pub fn target_count(&self) -> usize {
        self.glyphs
            .iter()
            .flat_map(|(_, g)| &g.strokes)
            .map(|s| s.plan.targets.len())
            .sum()
    }

    /// The glyph furthest from its source and its deviation in font units (the first of equals),
    /// or `None` when no glyph has strokes.
    pub fn worst(&self) -> Option<(char, f64)> {
        self.glyphs
            .iter()
            .filter(|(_, g)| !g.strokes.is_empty())
            .map(|(c, g)| (*c, g.deviation()))
            .fold(None, |acc, (c, d)| match acc {
                Some((_, best)) if best >= d => acc,
                _ => Some((c, d)),
            })
    }
}

/// The characters to fit: `chars` without repeats, in order, or every mapped character of the
/// source when `None`. Characters the source lacks are an error listing them.
pub(crate) fn wanted_chars(source: &GlyphSource, chars: Option<&[char]>) -> Result<Vec<char>> {
    let wanted: Vec<char> = match chars {
        Some(list) => {
            let mut seen = Vec::with_capacity(list.len());
            for &c in list {
                if !seen.contains(&c) {
                    seen.push(c);
                }
            }
            seen
        }
        None => source.glyphs.keys().copied().collect(),
    };
    let missing: Vec<char> = wanted
        .iter()
        .copied()
        .filter(|c| source.glyph(*c).is_none())
        .collect();
    if missing.is_empty() {
        Ok(wanted)
    } else {
        Err(Error::MissingGlyphs { chars: missing })
    }
}

/// Fits the glyph of `c`: its pen strokes ([`ductus_font::glyph_strokes`]: the paths, or the
/// centerlines of a filled glyph), each fitted, and the
/// source's kerning from `c` towards the characters of `planned`.
///
/// Independent per character: [`fit_source`] calls it for every character, in parallel.
pub fn fit_char(
    source: &GlyphSource,
    c: char,
    planned: &[char],
    options: &FitOptions,
) -> Result<GlyphFit> {
    options.validate()?;
    let glyph = source
        .glyph(c)
        .ok_or(Error::MissingGlyphs { chars: vec![c] })?;
    let strokes = ductus_font::glyph_strokes(source, glyph, &options.centerline)
        .map_err(|error| Error::Centerline { glyph: c, error })?;
    let mut fit = fit_glyph(
        c,
        &strokes,
        glyph.advance,
        source.metrics.units_per_em,
        options,
    )?;
    for (&(_, d), &k) in source.kerning.range((c, '\0')..=(c, char::MAX)) {
        if k != 0.0 && planned.contains(&d) {
            fit.plan.kerning.insert(d, round(k, 1e3));
        }
    }
    Ok(fit)
}

/// The set of fitted glyphs, with the source's metadata and the options' dynamics in font units.
pub(crate) fn assemble(
    source: &GlyphSource,
    options: &FitOptions,
    glyphs: Vec<(char, GlyphFit)>,
) -> SetFit {
    let em = source.metrics.units_per_em;
    let mut dynamics = options.dynamics.clone();
    dynamics.max_displacement *= em;
    let set = GlyphSet {
        format: FORMAT.into(),
        version: VERSION,
        name: source.name.clone(),
        source: source.name.clone(),
        licence: source.licence.clone().unwrap_or_default(),
        units_per_em: em,
        metrics: Metrics {
            ascender: source.metrics.ascender,
            descender: source.metrics.descender,
            x_height: source.metrics.x_height,
            cap_height: source.metrics.cap_height,
        },
        dynamics,
        glyphs: glyphs.iter().map(|(c, g)| (*c, g.plan.clone())).collect(),
    };
    SetFit { set, glyphs }
}

/// Fits the glyphs of `chars` (every mapped character when `None`) of a source into a set, in
/// parallel on the current rayon pool.
///
/// Characters the source lacks are an error listing them. Kerning between fitted characters is
/// carried over. The output does not depend on the number of threads: every character is fitted
/// on its own and the fits are assembled in the order of `chars` (the first error in that order
/// wins).
pub fn fit_source(
    source: &GlyphSource,
    chars: Option<&[char]>,
    options: &FitOptions,
) -> Result<SetFit> {
    fit_source_with_progress(source, chars, options, &|_, _| {})
}

/// [`fit_source`], calling `progress(done, total)` after each glyph (from the worker threads, in
/// no particular order): for a progress bar over the thousands of glyphs of a large font.
pub fn fit_source_with_progress(
    source: &GlyphSource,
    chars: Option<&[char]>,
    options: &FitOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SetFit> {
    options.validate()?;
    let wanted = wanted_chars(source, chars)?;
    // The longest glyphs first, one at a time to whichever thread is free: a long glyph started
    // last would keep one core busy while the others idle. The fits go back into the order of
    // `wanted` before assembly, so the output does not depend on it.
    let cost: Vec<f64> = wanted.iter().map(|&c| path_length(source, c)).collect();
    let mut order: Vec<usize> = (0..wanted.len()).collect();
    order.sort_by(|&a, &b| cost[b].total_cmp(&cost[a]).then(a.cmp(&b)));
    let done = AtomicUsize::new(0);
    let mut results: Vec<(usize, Result<GlyphFit>)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&i| {
            let fit = fit_char(source, wanted[i], &wanted, options);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, wanted.len());
            (i, fit)
        })
        .collect();
    results.sort_by_key(|&(i, _)| i);
    let glyphs = results
        .into_iter()
        .map(|(i, fit)| Ok((wanted[i], fit?)))
        .collect::<Result<Vec<_>>>()?;
    Ok(assemble(source, options, glyphs))
}

/// The length of the source's paths of `c` (their chords), font units: about what fitting it
/// costs.
fn path_length(source: &GlyphSource, c: char) -> f64 {
    source.glyph(c).map_or(0.0, |glyph| {
        glyph
            .paths
            .iter()
            .flat_map(|path| path.segments())
            .map(|segment| (segment.end() - segment.start()).hypot())
            .sum()
    })
}
