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
//!    [`HORIZONTAL_DOMINANCE`] and the entry-stroke rule, [`ENTRY_MAX_HEIGHT_XH`]); loops start at
//!    one o'clock and run counter-clockwise ([`LOOP_START_ANGLE_DEG`]). A separate lead-in stroke
//!    at the glyph's left, at the joining height, is the glyph's entry ([`ENTRY_JOIN_MIN_XH`]).
//! 4. **Classify**: small marks above the body (dots, accents) and short bars crossing a stem
//!    (t, f) are [`StrokeKind::Delayed`], written after the word body (see [`MARK_MAX_SIZE_XH`]
//!    and [`BAR_MAX_FLATNESS`] for the rules); everything else is [`StrokeKind::Main`].
//! 5. **Order**: main strokes first, the glyph's entry (if any) before the others, then top to
//!    bottom by the top of each stroke, then left to right (tops within [`ORDER_BAND_EM`] of each
//!    other count as level); delayed strokes after them, left to right.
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

use crate::{Metrics, SourceGlyph};

pub use classify::{
    BAR_CROSS_MARGIN, BAR_MAX_FLATNESS, BAR_MAX_WIDTH_XH, BAR_STEM_RATIO, CROSS_MARGIN,
    CROSS_MAX_HEIGHT_XH, MARK_DOMINANCE, MARK_MAX_SIZE_XH, MARK_MIN_BOTTOM_XH, MARK_OVERLAP_XH,
    STEM_END_MARGIN, TOUCH_BAR_LEVEL_XH, TOUCH_DISTANCE_XH,
};
pub use orient::{
    ENTRY_EDGE_FRACTION, ENTRY_JOIN_MIN_XH, ENTRY_MAX_HEIGHT_XH, ENTRY_MIN_HEIGHT_XH,
    ENTRY_MIN_WINDING, HORIZONTAL_DOMINANCE, LEAD_IN_MIN_WINDING, LOOP_START_ANGLE_DEG,
};

use piece::Piece;

/// Ends of two paths closer than this (in ems) continue each other: 5 units at 1000 units per
/// em. Hershey pieces meet exactly; SVG fonts written with rounded decimals meet to well under
/// this; distinct strokes of a letter are far further apart than this where the pen lifts.
pub const JOIN_TOLERANCE_EM: f64 = 0.005;

/// Lengths below this (in ems) are zero: a stroke this small is a dot, and control points this
/// close give no direction. Far below any drawn detail, far above rounding error.
pub const DEGENERATE_EM: f64 = 1e-9;

/// Strokes whose tops are within this height (in ems) of the highest remaining top are level with
/// it, and are taken left to right: the two stems of an 'H' reach the same height. Likewise, left
/// sides within this distance count as level, and the start points decide.
pub const ORDER_BAND_EM: f64 = 0.05;

/// Most strokes a glyph may have for the merge and classification rules to run. Both compare all
/// pairs of strokes (merging repeatedly, so its cost grows with the cube of the count); real
/// glyphs have a few dozen paths at most. A larger glyph is left unmerged, without a glyph entry
/// and all main rather than made slow; it is still oriented and ordered.
pub const MAX_RULE_PIECES: usize = 512;

/// Paths with a coordinate larger than this (in font units, either sign) are dropped like NaN
/// ones: far beyond any font (TrueType coordinates stop at 32 767), and small enough that squares
/// and sums of coordinates stay finite, so lengths and directions never overflow.
pub const MAX_COORDINATE: f64 = 1e12;

/// Units per em assumed when the metrics give no usable one (not finite or not positive).
pub const FALLBACK_UNITS_PER_EM: f64 = 1000.0;

/// x-height, as a fraction of the em, assumed when the metrics give none: typical of Latin fonts.
pub const FALLBACK_X_HEIGHT_EM: f64 = 0.5;

/// Whether a stroke belongs to the letter body or is written after the word.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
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
    /// The pen's width along the stroke (the median, font units), where the source gives one:
    /// the stroke width of a filled outline whose centerline this is.
    pub width: Option<f64>,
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
    let mut pieces: Vec<Piece> = merge::merge(pieces, JOIN_TOLERANCE_EM * scale.em, scale.eps)
        .into_iter()
        .map(|p| orient(p, &scale))
        .collect();
    let entry = orient::orient_glyph_entry(&mut pieces, &scale);
    let kinds = classify::classify(&pieces, &scale);
    writing_order(&pieces, &kinds, entry, &scale)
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

/// Indices of the pieces in writing order: main strokes first, then delayed ones.
///
/// Main strokes go top to bottom, then left to right, chosen one at a time among those left:
/// the strokes whose top (of the bounding box) is within [`ORDER_BAND_EM`] of the highest top;
/// of these, those whose left side is within the band of the leftmost; of these, the one starting
/// furthest left (the two diagonals of an 'x' share their box, the one starting at the top left
/// comes first); then the longest; then the earliest in the input. Using the box rather than the
/// start point keeps strokes that start low (the 'Λ' of an 'A', written up from the baseline)
/// before lower strokes that start higher (its bar).
///
/// One exception comes first: the glyph's **entry** stroke, if it has one (see
/// [`ENTRY_JOIN_MIN_XH`]): where the previous letter joins, such as the separate lead-in of an
/// EMS Allure 'v'.
///
/// Delayed strokes go left to right by the left side of their box (ties: the higher first, then
/// input order).
fn writing_order(
    pieces: &[Piece],
    kinds: &[StrokeKind],
    entry: Option<usize>,
    scale: &Scale,
) -> Vec<usize> {
    let keys: Vec<OrderKey> = pieces
        .iter()
        .map(|p| {
            let b = p.bbox();
            OrderKey {
                top: b.y1,
                left: b.x0,
                start_x: p.start().x,
                length: p.arclen(scale.em),
            }
        })
        .collect();
    let band = ORDER_BAND_EM * scale.em;
    let mut order = Vec::with_capacity(pieces.len());
    let mut main: Vec<usize> = (0..pieces.len())
        .filter(|&i| kinds[i] == StrokeKind::Main)
        .collect();
    if let Some(entry) = entry.filter(|i| main.contains(i)) {
        main.retain(|&i| i != entry);
        order.push(entry);
    }
    while let Some(next) = next_main(&main, &keys, band, scale.eps) {
        main.retain(|&i| i != next);
        order.push(next);
    }
    let mut delayed: Vec<usize> = (0..pieces.len())
        .filter(|&i| kinds[i] == StrokeKind::Delayed)
        .collect();
    delayed.sort_by(|&a, &b| {
        let (ka, kb) = (&keys[a], &keys[b]);
        ka.left
            .total_cmp(&kb.left)
            .then(kb.top.total_cmp(&ka.top))
            .then(a.cmp(&b))
    });
    order.extend(delayed);
    order
}

/// What [`writing_order`] compares.
#[derive(Clone, Copy, Debug)]
struct OrderKey {
    /// Top of the bounding box.
    top: f64,
    /// Left side of the bounding box.
    left: f64,
    /// x of the start point.
    start_x: f64,
    /// Arc length.
    length: f64,
}

/// The next main stroke among `remaining`, by the rule of [`writing_order`].
fn next_main(remaining: &[usize], keys: &[OrderKey], band: f64, eps: f64) -> Option<usize> {
    let highest = remaining
        .iter()
        .map(|&i| keys[i].top)
        .max_by(f64::total_cmp)?;
    let level: Vec<usize> = remaining
        .iter()
        .copied()
        .filter(|&i| keys[i].top >= highest - band)
        .collect();
    let leftmost = min_of(&level, |i| keys[i].left)?;
    let left: Vec<usize> = level
        .into_iter()
        .filter(|&i| keys[i].left <= leftmost + band)
        .collect();
    let first_start = min_of(&left, |i| keys[i].start_x)?;
    left.into_iter()
        .filter(|&i| keys[i].start_x <= first_start + eps)
        .min_by(|&a, &b| keys[b].length.total_cmp(&keys[a].length).then(a.cmp(&b)))
}

/// Smallest value of `f` over `indices`.
fn min_of(indices: &[usize], f: impl Fn(usize) -> f64) -> Option<f64> {
    indices.iter().map(|&i| f(i)).min_by(f64::total_cmp)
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
        width: None,
    }
}
