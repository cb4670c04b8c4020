//! Main or delayed: which strokes are small marks written after the word body.

use kurbo::{ParamCurve, PathSeg, Point, Rect};

use super::piece::Piece;
use super::{MAX_RULE_PIECES, Scale};
use crate::StrokeKind;
use crate::centerline::segment_distance;

/// Mark rule: a mark is at most this many x-heights in its larger dimension. An i dot is about
/// 0.2, an acute accent 0.4, a tilde 0.6 x-heights.
pub const MARK_MAX_SIZE_XH: f64 = 0.7;

/// Mark rule: the mark's bottom lies at least this many x-heights above the baseline, i.e. above
/// (or, allowing for approximate font metrics, nearly above) the x-height. Marks below the
/// baseline (cedillas, ogoneks) are usually attached to the letter and stay main.
pub const MARK_MIN_BOTTOM_XH: f64 = 0.8;

/// Mark rule: another stroke must be at least this many times larger than the mark. Strokes of
/// equal size (the two dots of ':' or the two bars of '=') are both main.
pub const MARK_DOMINANCE: f64 = 1.5;

/// Mark rule: the mark's bottom may dip this many x-heights below the top of the larger stroke
/// and still count as lying above it (dots placed close to the stem).
pub const MARK_OVERLAP_XH: f64 = 0.1;

/// Bar rule: a bar's bounding box is at most this fraction as tall as wide (about 19°).
pub const BAR_MAX_FLATNESS: f64 = 0.35;

/// Bar rule: a bar is at most this many x-heights wide: t and f bars are about half an x-height,
/// the crossbar of a wide capital is not a delayed stroke.
pub const BAR_MAX_WIDTH_XH: f64 = 1.0;

/// Bar rule: the stroke the bar crosses is at least this many times taller than the bar is wide:
/// a t stem is, the vertical of a '+' is not.
pub const BAR_STEM_RATIO: f64 = 1.5;

/// Bar rule, for a bar that ends at the stem instead of crossing it (the side of a t or f bar
/// too short to survive as a centerline of a filled glyph): the bar must sit at the x-height,
/// within this many x-heights (a t bar does; the middle bars of E, F and H, at about 0.7, do
/// not) ...
pub const TOUCH_BAR_LEVEL_XH: f64 = 0.2;

/// ... and one of its ends, not both, lies within this many x-heights of the stem, away from the
/// stem's ends ([`STEM_END_MARGIN`]).
pub const TOUCH_DISTANCE_XH: f64 = 0.05;

/// Bar rule: a crossing counts when it lies at least this fraction of the bar's length from
/// either end of the bar (the bar reaches out on both sides of the stem; an H bar that ends at
/// the stems does not cross them) ...
pub const BAR_CROSS_MARGIN: f64 = 0.1;

/// ... and at least this fraction of the stem's length from either end of the stem (a 'T' stem
/// hanging from the middle of its bar is not crossed).
pub const STEM_END_MARGIN: f64 = 0.05;

/// Cross rule: in a glyph of exactly two strokes, each at most this many x-heights tall (a
/// lower-case x, not a capital X or a '+' of the full height) ...
pub const CROSS_MAX_HEIGHT_XH: f64 = 1.3;

/// ... that cross each other at least this fraction of each one's length from its ends (an x,
/// not a 'v' or a 'k' whose strokes meet at an end), the crossing stroke is written after the
/// word: the straighter of the two (the body of a cursive x is its curved, joining stroke), or,
/// for two equally straight ones, the one rising to the right (the '/' of a print x), provided
/// it is a diagonal (not the bar of a '+').
pub const CROSS_MARGIN: f64 = 0.2;

/// Straightness (chord over length) within which two strokes count as equally straight.
const CROSS_STRAIGHTNESS_TIE: f64 = 0.02;

/// The crossing stroke is a diagonal: its chord lies between these angles from the horizontal
/// (degrees), which leaves out the bars of a '+'.
const CROSS_DIAGONAL_DEG: (f64, f64) = (25.0, 75.0);

/// Points per curve segment when curves are flattened for the crossing test: crossings are
/// judged with margins of a tenth of a stroke, so a coarse polyline suffices.
const CROSS_SAMPLES_PER_CURVE: usize = 16;

/// The kind of each stroke (same order as `pieces`).
///
/// A stroke is **delayed** when, with more than one stroke in the glyph, it is
/// - a **mark** (dot, accent): at most [`MARK_MAX_SIZE_XH`] in size, its bottom above
///   [`MARK_MIN_BOTTOM_XH`], and lying above (within [`MARK_OVERLAP_XH`]) a stroke at least
///   [`MARK_DOMINANCE`] times its size; or
/// - a **bar** (t, f, ŧ, đ): flat ([`BAR_MAX_FLATNESS`]), narrow ([`BAR_MAX_WIDTH_XH`]), and
///   crossing a stroke [`BAR_STEM_RATIO`] times taller than the bar is wide, away from the
///   bar's and the stem's ends ([`BAR_CROSS_MARGIN`], [`STEM_END_MARGIN`]) — or, at the
///   x-height ([`TOUCH_BAR_LEVEL_XH`]), ending on it with one end ([`TOUCH_DISTANCE_XH`]); or
/// - the **crossing stroke of an x**: one of exactly two strokes of at most
///   [`CROSS_MAX_HEIGHT_XH`] that cross in their middles ([`CROSS_MARGIN`]).
///
/// Everything else is main, and so is every stroke of a glyph with more than
/// [`MAX_RULE_PIECES`] strokes. Punctuation follows from the same rules: the dot of '!' or '?' sits on
/// the baseline, so it stays main and is written right after the bar (it is part of the glyph,
/// not a mark added after the word); the dots of ':' are of equal size, so both are main. The
/// largest stroke can never be delayed, and if the rules ever marked all strokes, the largest is
/// made main again, so a glyph always keeps a main stroke.
pub(super) fn classify(pieces: &[Piece], scale: &Scale) -> Vec<StrokeKind> {
    let boxes: Vec<Rect> = pieces.iter().map(Piece::bbox).collect();
    let mut kinds = vec![StrokeKind::Main; pieces.len()];
    if pieces.len() < 2 || pieces.len() > MAX_RULE_PIECES {
        return kinds;
    }
    for i in 0..pieces.len() {
        if is_mark(i, &boxes, scale) || is_bar(i, pieces, &boxes, scale) {
            kinds[i] = StrokeKind::Delayed;
        }
    }
    if let Some(i) = crossing_stroke(pieces, &boxes, scale) {
        kinds[i] = StrokeKind::Delayed;
    }
    if kinds.iter().all(|k| *k == StrokeKind::Delayed) {
        let largest = (0..pieces.len())
            .max_by(|&a, &b| size(&boxes[a]).total_cmp(&size(&boxes[b])))
            .unwrap_or(0);
        kinds[largest] = StrokeKind::Main;
    }
    kinds
}

/// Larger side of a box.
fn size(b: &Rect) -> f64 {
    b.width().max(b.height())
}

/// The mark rule of [`classify`].
fn is_mark(i: usize, boxes: &[Rect], scale: &Scale) -> bool {
    let mark = boxes[i];
    let xh = scale.x_height;
    size(&mark) <= MARK_MAX_SIZE_XH * xh
        && mark.y0 >= MARK_MIN_BOTTOM_XH * xh
        && boxes.iter().enumerate().any(|(j, body)| {
            j != i
                && size(body) >= MARK_DOMINANCE * size(&mark)
                && size(body) > scale.eps
                && mark.y0 >= body.y1 - MARK_OVERLAP_XH * xh
        })
}

/// The bar rule of [`classify`].
fn is_bar(i: usize, pieces: &[Piece], boxes: &[Rect], scale: &Scale) -> bool {
    let bar = boxes[i];
    if bar.width() <= scale.eps
        || bar.height() > BAR_MAX_FLATNESS * bar.width()
        || bar.width() > BAR_MAX_WIDTH_XH * scale.x_height
    {
        return false;
    }
    let bar_line = Polyline::new(&pieces[i]);
    let others: Vec<(usize, Polyline)> = (0..pieces.len())
        .filter(|&j| j != i)
        .map(|j| (j, Polyline::new(&pieces[j])))
        .collect();
    let is_stem = |j: usize| boxes[j].height() >= BAR_STEM_RATIO * bar.width();
    if others
        .iter()
        .any(|(j, stem)| is_stem(*j) && bar_line.crosses(stem))
    {
        return true;
    }
    let level = (bar.y0 + bar.y1) / 2.0 / scale.x_height;
    if (level - 1.0).abs() > TOUCH_BAR_LEVEL_XH {
        return false;
    }
    // One end on a stem, the other free: an H's bar, ending on a stem at both ends, is not.
    let (Some(&first), Some(&last)) = (bar_line.points.first(), bar_line.points.last()) else {
        return false;
    };
    let near = TOUCH_DISTANCE_XH * scale.x_height;
    let on_stem = |p: Point| {
        others.iter().any(|(j, stem)| {
            let (distance, along) = stem.nearest(p);
            let total = stem.total();
            is_stem(*j)
                && total > 0.0
                && distance <= near
                && (STEM_END_MARGIN..=1.0 - STEM_END_MARGIN).contains(&(along / total))
        })
    };
    let free = |p: Point| others.iter().all(|(_, other)| other.nearest(p).0 > near);
    (on_stem(first) && free(last)) || (on_stem(last) && free(first))
}

/// The cross rule of [`classify`]: which of an x's two strokes is written after the word.
fn crossing_stroke(pieces: &[Piece], boxes: &[Rect], scale: &Scale) -> Option<usize> {
    if pieces.len() != 2
        || boxes
            .iter()
            .any(|b| b.height() > CROSS_MAX_HEIGHT_XH * scale.x_height || size(b) <= scale.eps)
    {
        return None;
    }
    let (a, b) = (Polyline::new(&pieces[0]), Polyline::new(&pieces[1]));
    if !a.crosses_with(&b, CROSS_MARGIN, CROSS_MARGIN) {
        return None;
    }
    let straightness = |p: &Polyline| {
        let chord = p.points[0].distance(p.points[p.points.len() - 1]);
        chord / p.total()
    };
    let (sa, sb) = (straightness(&a), straightness(&b));
    let chosen = if (sa - sb).abs() > CROSS_STRAIGHTNESS_TIE {
        if sa > sb { 0 } else { 1 }
    } else {
        let rises = |p: &Piece| {
            let d = p.end() - p.start();
            d.x * d.y > 0.0
        };
        if rises(&pieces[1]) || !rises(&pieces[0]) {
            1
        } else {
            0
        }
    };
    let d = pieces[chosen].end() - pieces[chosen].start();
    let angle = ductus_maths::atan2(d.y.abs(), d.x.abs()).to_degrees();
    (CROSS_DIAGONAL_DEG.0..=CROSS_DIAGONAL_DEG.1)
        .contains(&angle)
        .then_some(chosen)
}

/// A stroke flattened to points with their arc length from the start.
struct Polyline {
    points: Vec<Point>,
    /// Arc length at each point.
    lengths: Vec<f64>,
}

impl Polyline {
    fn new(piece: &Piece) -> Self {
        let mut points = vec![piece.start()];
        for seg in &piece.segs {
            let samples = match seg {
                PathSeg::Line(_) => 1,
                _ => CROSS_SAMPLES_PER_CURVE,
            };
            for k in 1..=samples {
                points.push(seg.eval(k as f64 / samples as f64));
            }
        }
        let mut lengths = Vec::with_capacity(points.len());
        let mut total = 0.0;
        for (k, p) in points.iter().enumerate() {
            if k > 0 {
                total += p.distance(points[k - 1]);
            }
            lengths.push(total);
        }
        Polyline { points, lengths }
    }

    fn total(&self) -> f64 {
        self.lengths.last().copied().unwrap_or(0.0)
    }

    /// Distance from `p` to the polyline and the arc length of the nearest point.
    fn nearest(&self, p: Point) -> (f64, f64) {
        let mut best = (f64::INFINITY, 0.0);
        for k in 1..self.points.len() {
            let (distance, u) = segment_distance(p, self.points[k - 1], self.points[k]);
            if distance < best.0 {
                best = (distance, lerp(self.lengths[k - 1], self.lengths[k], u));
            }
        }
        best
    }

    /// Whether `self` (the bar) crosses `stem` away from the ends of both.
    fn crosses(&self, stem: &Polyline) -> bool {
        self.crosses_with(stem, BAR_CROSS_MARGIN, STEM_END_MARGIN)
    }

    /// Whether `self` crosses `other` at least `own` of its length from its ends and `others`
    /// of the other's from its ends.
    fn crosses_with(&self, stem: &Polyline, own: f64, others: f64) -> bool {
        let (bar_total, stem_total) = (self.total(), stem.total());
        if bar_total <= 0.0 || stem_total <= 0.0 {
            return false;
        }
        for a in 1..self.points.len() {
            for b in 1..stem.points.len() {
                let Some((u, v)) = intersect(
                    self.points[a - 1],
                    self.points[a],
                    stem.points[b - 1],
                    stem.points[b],
                ) else {
                    continue;
                };
                let along_bar = lerp(self.lengths[a - 1], self.lengths[a], u) / bar_total;
                let along_stem = lerp(stem.lengths[b - 1], stem.lengths[b], v) / stem_total;
                if (own..=1.0 - own).contains(&along_bar)
                    && (others..=1.0 - others).contains(&along_stem)
                {
                    return true;
                }
            }
        }
        false
    }
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// Parameters (u on p0→p1, v on q0→q1, both in [0, 1]) where two line segments meet, if they do
/// at a single point.
fn intersect(p0: Point, p1: Point, q0: Point, q1: Point) -> Option<(f64, f64)> {
    let (d, e) = (p1 - p0, q1 - q0);
    let denom = d.cross(e);
    if denom == 0.0 {
        return None;
    }
    let w = q0 - p0;
    let u = w.cross(e) / denom;
    let v = w.cross(d) / denom;
    ((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)).then_some((u, v))
}
