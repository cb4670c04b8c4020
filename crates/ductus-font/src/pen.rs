//! Pen strokes: the paths of one glyph in writing order and direction.
//!
//! [`pen_strokes`] takes the pen paths of a single-line glyph (Hershey, SVG fonts, drawings) and
//! returns them as a writer would draw them, in five steps:
//!
//! 1. **Clean**: every subpath becomes a piece; subpaths with a NaN or infinite coordinate are
//!    dropped; a zero-length subpath (or a lone `MoveTo`) is kept as a dot.
//! 2. **Merge**: open pieces whose ends meet within [`JOIN_TOLERANCE_EM`] are joined into one
//!    movement (Hershey fonts often split one movement into pieces); a piece whose own ends meet
//!    is a loop. Ends further apart are a real pen lift and are never joined.
//! 3. **Orient**: open strokes start from the end a writer starts from (see
//!    [`HORIZONTAL_DOMINANCE`] and the entry-stroke rule, [`ENTRY_BASELINE_BAND_XH`]); loops start at
//!    one o'clock and run counter-clockwise ([`LOOP_START_ANGLE_DEG`]).
//! 4. **Classify**: small marks above the body (dots, accents) and short bars crossing a stem
//!    (t, f) are [`StrokeKind::Delayed`], written after the word body (see [`MARK_MAX_SIZE_XH`]
//!    and [`BAR_MAX_FLATNESS`] for the rules); everything else is [`StrokeKind::Main`].
//! 5. **Order**: main strokes first, top to bottom, then left to right, by where each starts
//!    (starts within [`ORDER_BAND_EM`] of each other in height count as level); delayed strokes
//!    after them, left to right.
//!
//! Geometry is never changed: strokes are only joined, reversed, or split (loops) at a point of
//! a segment with `subsegment`. The only addition is a straight bridge across a join or closure
//! gap that is not exactly zero (at most [`JOIN_TOLERANCE_EM`] long).

mod classify;
mod merge;
mod orient;
mod piece;
#[cfg(test)]
mod tests;

use kurbo::{BezPath, Point, Vec2};
use serde::{Deserialize, Serialize};

use crate::{Metrics, SourceGlyph};

pub use classify::{
    BAR_CROSS_MARGIN, BAR_MAX_FLATNESS, BAR_MAX_WIDTH_XH, BAR_STEM_RATIO, MARK_DOMINANCE,
    MARK_MAX_SIZE_XH, MARK_MIN_BOTTOM_XH, MARK_OVERLAP_XH, STEM_END_MARGIN,
};
pub use merge::MAX_MERGE_PIECES;
pub use orient::{
    ENTRY_BASELINE_BAND_XH, ENTRY_MIN_WINDING, HORIZONTAL_DOMINANCE, LOOP_START_ANGLE_DEG,
};

use piece::Piece;

/// Ends of two paths closer than this (in ems) continue each other: 5 units at 1000 units per
/// em. Hershey pieces meet exactly; SVG fonts written with rounded decimals meet to well under
/// this; distinct strokes of a letter are far further apart than this where the pen lifts.
pub const JOIN_TOLERANCE_EM: f64 = 0.005;

/// Lengths below this (in ems) are zero: a stroke this small is a dot, and control points this
/// close give no direction. Far below any drawn detail, far above rounding error.
pub const DEGENERATE_EM: f64 = 1e-9;

/// Strokes starting within this height (in ems) of the highest remaining start are level with
/// it, and are taken left to right: the two stems of an 'H' start at the same height.
pub const ORDER_BAND_EM: f64 = 0.05;

/// Units per em assumed when the metrics give no usable one (not finite or not positive).
pub const FALLBACK_UNITS_PER_EM: f64 = 1000.0;

/// x-height, as a fraction of the em, assumed when the metrics give none: typical of Latin fonts.
pub const FALLBACK_X_HEIGHT_EM: f64 = 0.5;

/// Whether a stroke belongs to the letter body or is written after the word.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrokeKind {
    /// Part of the letter body, written in order.
    #[default]
    Main,
    /// A small mark (i/j dot, t/f bar, accent) written after the word body.
    Delayed,
}

/// One stroke of a glyph, oriented in writing direction.
#[derive(Clone, Debug, PartialEq)]
pub struct PenStroke {
    /// The pen path (one subpath) in font units, y up, starting where the pen goes down.
    pub path: BezPath,
    /// Main or delayed.
    pub kind: StrokeKind,
    /// Where the pen goes down.
    pub entry: Point,
    /// Unit direction of travel at the entry.
    pub entry_tangent: Vec2,
    /// Where the pen lifts.
    pub exit: Point,
    /// Unit direction of travel at the exit.
    pub exit_tangent: Vec2,
}

/// Lengths the rules are measured in, from the metrics.
#[derive(Clone, Copy, Debug)]
struct Scale {
    /// Units per em.
    em: f64,
    /// x-height in font units.
    x_height: f64,
    /// [`DEGENERATE_EM`] in font units.
    eps: f64,
}

impl Scale {
    fn new(metrics: &Metrics) -> Self {
        let em = if metrics.units_per_em.is_finite() && metrics.units_per_em > 0.0 {
            metrics.units_per_em
        } else {
            FALLBACK_UNITS_PER_EM
        };
        let x_height = metrics
            .x_height
            .filter(|h| h.is_finite() && *h > 0.0)
            .unwrap_or(FALLBACK_X_HEIGHT_EM * em);
        Scale {
            em,
            x_height,
            eps: DEGENERATE_EM * em,
        }
    }
}

/// Orders and orients the paths of one glyph like a writer.
///
/// See the [module documentation](self) for the steps and rules. Never panics: malformed or
/// non-finite paths are dropped or kept as dots, and an empty glyph gives no strokes.
pub fn pen_strokes(glyph: &SourceGlyph, metrics: &Metrics) -> Vec<PenStroke> {
    let scale = Scale::new(metrics);
    let pieces: Vec<Piece> = glyph.paths.iter().flat_map(piece::split_subpaths).collect();
    let pieces: Vec<Piece> = merge::merge(pieces, JOIN_TOLERANCE_EM * scale.em, scale.eps)
        .into_iter()
        .map(|p| orient(p, &scale))
        .collect();
    let kinds = classify::classify(&pieces, &scale);
    writing_order(&pieces, &kinds, &scale)
        .into_iter()
        .map(|i| to_stroke(&pieces[i], kinds[i], &scale))
        .collect()
}

/// Gives a piece its writing direction (dots are kept as they are).
fn orient(piece: Piece, scale: &Scale) -> Piece {
    if piece.is_dot(scale.eps) {
        piece
    } else if piece.closed {
        orient::orient_loop(piece, scale)
    } else {
        orient::orient_open(piece, scale)
    }
}

/// Indices of the pieces in writing order: main strokes top to bottom (level starts, within
/// [`ORDER_BAND_EM`], left to right; same start, the longer first, as the stem of an 'E' comes
/// before its top bar), then delayed strokes left to right (ties: higher first).
fn writing_order(pieces: &[Piece], kinds: &[StrokeKind], scale: &Scale) -> Vec<usize> {
    let band = ORDER_BAND_EM * scale.em;
    let lengths: Vec<f64> = pieces.iter().map(|p| p.arclen(scale.em)).collect();
    let mut order = Vec::with_capacity(pieces.len());
    let mut main: Vec<usize> = (0..pieces.len())
        .filter(|&i| kinds[i] == StrokeKind::Main)
        .collect();
    while let Some(next) = next_main(&main, pieces, &lengths, band, scale.eps) {
        main.retain(|&i| i != next);
        order.push(next);
    }
    let mut delayed: Vec<usize> = (0..pieces.len())
        .filter(|&i| kinds[i] == StrokeKind::Delayed)
        .collect();
    delayed.sort_by(|&a, &b| {
        let (pa, pb) = (pieces[a].start(), pieces[b].start());
        pa.x.total_cmp(&pb.x)
            .then(pb.y.total_cmp(&pa.y))
            .then(a.cmp(&b))
    });
    order.extend(delayed);
    order
}

/// The next main stroke: among those starting within `band` of the highest start, the leftmost;
/// among those starting at the same place, the longest; then the earliest in the input.
fn next_main(
    remaining: &[usize],
    pieces: &[Piece],
    lengths: &[f64],
    band: f64,
    eps: f64,
) -> Option<usize> {
    let start = |i: usize| pieces[i].start();
    let top = remaining
        .iter()
        .map(|&i| start(i).y)
        .max_by(f64::total_cmp)?;
    let level: Vec<usize> = remaining
        .iter()
        .copied()
        .filter(|&i| start(i).y >= top - band)
        .collect();
    let left = level.iter().map(|&i| start(i).x).min_by(f64::total_cmp)?;
    level
        .into_iter()
        .filter(|&i| start(i).x <= left + eps)
        .min_by(|&a, &b| lengths[b].total_cmp(&lengths[a]).then(a.cmp(&b)))
}

/// The public form of a finished piece.
fn to_stroke(piece: &Piece, kind: StrokeKind, scale: &Scale) -> PenStroke {
    PenStroke {
        path: piece.to_path(),
        kind,
        entry: piece.start(),
        entry_tangent: piece.entry_tangent(scale.eps),
        exit: piece.end(),
        exit_tangent: piece.exit_tangent(scale.eps),
    }
}
