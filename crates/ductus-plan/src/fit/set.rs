//! Whole glyph sets: characters of a source fitted and assembled with its metadata.

use ductus_font::GlyphSource;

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
pub fn wanted_chars(source: &GlyphSource, chars: Option<&[char]>) -> Result<Vec<char>> {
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
/// Independent per character: [`fit_source`] calls it in order; a caller may call it in
/// parallel and [`assemble`] the results into the same set.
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
        .map_err(|source| Error::Centerline { glyph: c, source })?;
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
pub fn assemble(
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

/// Fits the glyphs of `chars` (every mapped character when `None`) of a source into a set.
///
/// Characters the source lacks are an error listing them. Kerning between fitted characters is
/// carried over.
pub fn fit_source(
    source: &GlyphSource,
    chars: Option<&[char]>,
    options: &FitOptions,
) -> Result<SetFit> {
    options.validate()?;
    let wanted = wanted_chars(source, chars)?;
    let glyphs = wanted
        .iter()
        .map(|&c| Ok((c, fit_char(source, c, &wanted, options)?)))
        .collect::<Result<Vec<_>>>()?;
    Ok(assemble(source, options, glyphs))
}
