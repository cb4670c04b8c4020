//! The pen strokes of a source's glyph, whatever the source: the paths themselves for pen-path
//! sources, the centerlines of the outline for filled fonts.

use kurbo::{PathEl, Point};

use crate::centerline::{CenterlineError, CenterlineOptions, centerlines};
use crate::{GlyphSource, PenStroke, SourceGlyph, pen_strokes};

/// Work one glyph's centerlines may take before [`glyph_strokes`] gives up on it, by default
/// ([`CenterlineOptions::work_limit`] units): 200 times the heaviest glyph of DejaVu Sans,
/// Dancing Script and Ecolier (about 245 000 units each), while twenty thousand overlapping
/// hairline contours reach it while filling (both tested). A count rather than a time, so that
/// a glyph converts or fails alike on every machine and under any load.
pub const GLYPH_WORK_LIMIT: u64 = 50_000_000;

/// The options [`glyph_strokes`] uses unless told otherwise: the defaults of
/// [`CenterlineOptions`] with [`GLYPH_WORK_LIMIT`].
pub fn default_centerline_options() -> CenterlineOptions {
    CenterlineOptions {
        work_limit: Some(GLYPH_WORK_LIMIT),
        ..CenterlineOptions::default()
    }
}

/// The pen strokes of `glyph` (a glyph of `source`), ordered and oriented like a writer
/// ([`pen_strokes`]): of its paths, or, when the source is [`filled`](GlyphSource::filled), of
/// the centerlines of its outline, each stroke with the median stroke width around it.
///
/// # Errors
///
/// The centerline errors of a filled glyph: a non-finite coordinate, a glyph too large to
/// rasterise, the work limit.
pub fn glyph_strokes(
    source: &GlyphSource,
    glyph: &SourceGlyph,
    options: &CenterlineOptions,
) -> Result<Vec<PenStroke>, CenterlineError> {
    if !source.filled {
        return Ok(pen_strokes(glyph, &source.metrics));
    }
    let lines = centerlines(&glyph.paths, source.metrics.units_per_em, options)?;
    let traced = SourceGlyph {
        name: glyph.name.clone(),
        advance: glyph.advance,
        paths: lines.iter().map(|l| l.path.clone()).collect(),
    };
    let mut strokes = pen_strokes(&traced, &source.metrics);
    let vertices: Vec<(Point, f64)> = lines
        .iter()
        .flat_map(|l| points(&l.path).into_iter().zip(l.widths.iter().copied()))
        .collect();
    for stroke in &mut strokes {
        stroke.width = median_width(&stroke.path, &vertices);
    }
    Ok(strokes)
}

/// The median of the widths of the centerline vertices nearest to the vertices of `path`
/// (`None` without any).
fn median_width(path: &kurbo::BezPath, vertices: &[(Point, f64)]) -> Option<f64> {
    let mut widths: Vec<f64> = points(path)
        .into_iter()
        .filter_map(|p| {
            vertices
                .iter()
                .min_by(|a, b| a.0.distance_squared(p).total_cmp(&b.0.distance_squared(p)))
                .map(|v| v.1)
        })
        .filter(|w| w.is_finite() && *w > 0.0)
        .collect();
    if widths.is_empty() {
        return None;
    }
    widths.sort_by(f64::total_cmp);
    Some(widths[widths.len() / 2])
}

/// The end points of a path's elements, in order (`ClosePath` adds none).
fn points(path: &kurbo::BezPath) -> Vec<Point> {
    path.elements()
        .iter()
        .filter_map(|e| match *e {
            PathEl::MoveTo(p) | PathEl::LineTo(p) => Some(p),
            PathEl::QuadTo(_, p) => Some(p),
            PathEl::CurveTo(_, _, p) => Some(p),
            PathEl::ClosePath => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::StrokeKind;

    use crate::test_support::outline_font as font;

    /// Pen strokes of DejaVu Sans from its centerlines: how many, and which are delayed (`d`)
    /// or main (`m`), in writing order.
    #[test]
    fn dejavu_sans_letters_have_a_writers_strokes() {
        let source = font("DejaVuSans.ttf");
        let cases: &[(&str, &str)] = &[
            // One movement each: open curves, loops, lines, zigzags (the c e l o s, and
            // letters drawn the same way, in Latin, Greek and Cyrillic).
            ("celosuvwzCGOSIL27-.,", "m"),
            ("οςσΟΣосг", "m"),
            // A stem or body and a mark written after the word: the dots of i and j, the bars
            // of t and f (at the x-height), the crossing stroke of x, accents.
            ("ijtfxéà", "md"),
            ("öü", "mdd"),
            // Two strokes of the letter itself: a T's bar hangs from the stem's end, an X is a
            // capital (not a lower-case x); the dot of '!' and '?' sits on the baseline and the
            // cedilla below it (part of the glyph, not a mark); ':' has two equal dots.
            ("TX!?ç:", "mm"),
        ];
        let options = default_centerline_options();
        for (chars, kinds) in cases {
            for c in chars.chars() {
                let glyph = source.glyph(c).unwrap();
                let strokes = glyph_strokes(&source, glyph, &options).unwrap();
                let found: String = strokes
                    .iter()
                    .map(|s| match s.kind {
                        StrokeKind::Main => 'm',
                        StrokeKind::Delayed => 'd',
                    })
                    .collect();
                assert_eq!(&found, kinds, "{c:?}");
                // The width of a filled stroke comes with it: DejaVu's stems are about 0.09 em.
                for s in &strokes {
                    let w = s.width.unwrap() / source.metrics.units_per_em;
                    assert!((0.02..0.2).contains(&w), "{c:?}: width {w} em");
                }
            }
        }
    }

    /// Every mapped glyph of every filled test font gives pen strokes without error; glyphs with
    /// nothing to draw (space) give none. (DejaVu Sans's 5 918 glyphs go through the centerline
    /// tests and, to plans, through the end-to-end ones.)
    #[test]
    fn every_glyph_of_every_filled_font_converts() {
        let options = default_centerline_options();
        for name in [
            "DancingScript-Regular.otf",
            "Allura-Regular.ttf",
            "Ecolier-court.ttf",
        ] {
            let source = font(name);
            assert!(source.filled, "{name}");
            let mut drawn = 0;
            for (c, glyph) in &source.glyphs {
                let strokes = glyph_strokes(&source, glyph, &options)
                    .unwrap_or_else(|e| panic!("{name} {c:?}: {e}"));
                if glyph.paths.is_empty() {
                    assert!(strokes.is_empty(), "{name} {c:?}");
                } else {
                    drawn += usize::from(!strokes.is_empty());
                }
            }
            assert!(
                glyph_strokes(&source, &source.glyphs[&' '], &options)
                    .unwrap()
                    .is_empty()
            );
            assert!(drawn > 100, "{name}: {drawn} glyphs drawn");
        }
    }

    /// Pen-path sources are taken as they are, without widths.
    #[test]
    fn single_line_sources_keep_their_paths() {
        let source = font("SingleLine-Open.ttf");
        assert!(!source.filled);
        let (c, glyph) = source
            .glyphs
            .iter()
            .find(|(_, g)| !g.paths.is_empty())
            .unwrap();
        let strokes = glyph_strokes(&source, glyph, &default_centerline_options()).unwrap();
        assert_eq!(strokes, pen_strokes(glyph, &source.metrics), "{c:?}");
        assert!(strokes.iter().all(|s| s.width.is_none()));
    }
}
