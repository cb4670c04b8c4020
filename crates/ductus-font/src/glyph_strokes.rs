//! The pen strokes of a source's glyph, whatever the source: the paths themselves for pen-path
//! sources, the centerlines of the outline for filled fonts.

use kurbo::{PathEl, Point};

use crate::centerline::{Centerline, CenterlineError, CenterlineOptions, centerlines};
use crate::{GlyphSource, PenStroke, SourceGlyph, pen_strokes};

/// Time one glyph's centerlines may take before [`glyph_strokes`] gives up on it, by default:
/// a glyph of a real font takes about a millisecond; a hundred times more is a pathological
/// outline (thousands of self-intersecting contours), reported rather than waited for.
pub const GLYPH_TIME_LIMIT: std::time::Duration = std::time::Duration::from_secs(2);

/// The options [`glyph_strokes`] uses unless told otherwise: the defaults of
/// [`CenterlineOptions`] with [`GLYPH_TIME_LIMIT`].
pub fn default_centerline_options() -> CenterlineOptions {
    CenterlineOptions {
        time_limit: Some(GLYPH_TIME_LIMIT),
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
/// rasterise, the time limit.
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
    for stroke in &mut strokes {
        stroke.width = median_width(&stroke.path, &lines);
    }
    Ok(strokes)
}

/// The median of the centerline widths nearest to the vertices of `path` (`None` without any).
fn median_width(path: &kurbo::BezPath, lines: &[Centerline]) -> Option<f64> {
    let vertices: Vec<(Point, f64)> = lines
        .iter()
        .flat_map(|l| {
            points(&l.path)
                .into_iter()
                .zip(l.widths.iter().copied())
                .collect::<Vec<_>>()
        })
        .collect();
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
