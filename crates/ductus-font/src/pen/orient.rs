//! Writing direction: which end of an open stroke the pen starts from, and where a loop starts.

use kurbo::{Affine, ParamCurve, ParamCurveArea, ParamCurveExtrema, PathSeg, Point, Vec2};

use super::Scale;
use super::piece::{Piece, with_end, with_start};

/// An open stroke whose chord (start to end) is at least this many times wider than tall is
/// written from its left end: horizontals go left to right. Below it the top end comes first:
/// verticals and diagonals are drawn downward. 1.5 puts the switch at about 34° from the
/// horizontal, so the 45° strokes of an 'x' are drawn downward while a bar or the long, flat
/// chord of a connected script letter (entry at the left, exit at the right) is drawn rightward.
pub const HORIZONTAL_DOMINANCE: f64 = 1.5;

/// The entry-stroke rule (cursive): the lower end must lie at most this many x-heights above
/// the baseline. Script entry strokes start on the baseline (EMS Allure) or at the joining height
/// about halfway up (Hershey scripts, 0.55 x-heights).
pub const ENTRY_MAX_HEIGHT_XH: f64 = 0.6;

/// The entry-stroke rule: the lower end may lie this many x-heights below the baseline.
pub const ENTRY_MIN_HEIGHT_XH: f64 = -0.2;

/// The entry-stroke rule: each end must lie within this fraction of the stroke's width from its
/// side of the bounding box: a connected letter enters at its left and leaves at its right. A
/// slash that turns into a loop at its top ('%' in Hershey fonts) does not.
pub const ENTRY_EDGE_FRACTION: f64 = 0.25;

/// The entry-stroke rule: the stroke must be at least this many times longer than its chord.
/// Letter bodies wind (up, round, down, up again); a straight slash '/' does not and is still
/// drawn from its top.
pub const ENTRY_MIN_WINDING: f64 = 1.25;

/// Direction, as an angle clockwise from straight up, of the point where a loop starts: the
/// loop's extreme point in this direction. 30° is "one o'clock", where writers start an 'o'.
pub const LOOP_START_ANGLE_DEG: f64 = 30.0;

/// Orients an open stroke so it starts where a writer puts the pen down.
///
/// Rules, first match wins (each depends only on the unordered pair of ends, so reversing the
/// input never changes the result):
/// 1. **Entry stroke**: the lower end is the left end, lies in the lower half of the x-height
///    band ([`ENTRY_MIN_HEIGHT_XH`]..[`ENTRY_MAX_HEIGHT_XH`]), the stroke leaves it rising to the
///    right, the ends lie at the left and right sides of the stroke ([`ENTRY_EDGE_FRACTION`]), and
///    the stroke winds ([`ENTRY_MIN_WINDING`]): a connected script letter, written from its
///    entry stroke.
/// 2. **Horizontal**: the chord is [`HORIZONTAL_DOMINANCE`] times wider than tall: left end first.
/// 3. Otherwise **top end first**.
pub(super) fn orient_open(piece: Piece, scale: &Scale) -> Piece {
    let (start, end) = (piece.start(), piece.end());
    let left_first = is_entry_stroke(&piece, scale)
        || (end.x - start.x).abs() >= HORIZONTAL_DOMINANCE * (end.y - start.y).abs();
    let keep = if left_first {
        start.x <= end.x
    } else {
        start.y >= end.y
    };
    if keep { piece } else { piece.reversed() }
}

/// Rule 1 of [`orient_open`].
fn is_entry_stroke(piece: &Piece, scale: &Scale) -> bool {
    let (start, end) = (piece.start(), piece.end());
    let (left, right, from_left) = if start.x <= end.x {
        (start, end, piece.clone())
    } else {
        (end, start, piece.reversed())
    };
    let leaving = from_left.entry_tangent(scale.eps);
    let chord = left.distance(right);
    let bbox = piece.bbox();
    let edge = ENTRY_EDGE_FRACTION * bbox.width();
    left.y < right.y
        && (ENTRY_MIN_HEIGHT_XH * scale.x_height..=ENTRY_MAX_HEIGHT_XH * scale.x_height)
            .contains(&left.y)
        && left.x <= bbox.x0 + edge
        && right.x >= bbox.x1 - edge
        && leaving.x > 0.0
        && leaving.y > 0.0
        && piece.arclen(scale.em) >= ENTRY_MIN_WINDING * chord
}

/// Starts a loop where a writer starts an 'o' and runs it counter-clockwise (y up).
///
/// The start is the loop's extreme point in the direction [`LOOP_START_ANGLE_DEG`] (one o'clock);
/// the segment through it is split there with `subsegment`, so the geometry is unchanged. A loop
/// enclosing no signed area (a line traced there and back) keeps its direction.
pub(super) fn orient_loop(piece: Piece, scale: &Scale) -> Piece {
    let area: f64 = piece.segs.iter().map(ParamCurveArea::signed_area).sum();
    let piece = if area < 0.0 { piece.reversed() } else { piece };
    let angle = LOOP_START_ANGLE_DEG.to_radians();
    let toward = Vec2::new(angle.sin(), angle.cos());
    let (index, t) = extreme_point(&piece.segs, toward);
    rotate_start(piece, index, t, scale.eps)
}

/// The segment index and parameter of the point farthest in direction `toward`; ties go to the
/// highest, then leftmost, point, so the choice does not depend on where the input started.
fn extreme_point(segs: &[PathSeg], toward: Vec2) -> (usize, f64) {
    // Rotating `toward` onto +y makes its extremes the y extremes of the rotated segment.
    let to_vertical = Affine::rotate(std::f64::consts::FRAC_PI_2 - toward.atan2());
    let mut best = (0, 0.0);
    let mut best_key = (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (index, seg) in segs.iter().enumerate() {
        let candidates = (to_vertical * *seg).extrema().into_iter().chain([0.0, 1.0]);
        for t in candidates {
            let p = seg.eval(t);
            let key = (p.to_vec2().dot(toward), p.y, -p.x);
            if key > best_key {
                best_key = key;
                best = (index, t);
            }
        }
    }
    best
}

/// The loop restarted at parameter `t` of segment `index`.
fn rotate_start(piece: Piece, index: usize, t: f64, eps: f64) -> Piece {
    let segs = piece.segs;
    let seg = segs[index];
    let split_point = seg.eval(t);
    let at_start = seg.eval(0.0).distance(split_point) <= eps;
    let at_end = seg.eval(1.0).distance(split_point) <= eps;
    let mut out = Vec::with_capacity(segs.len() + 1);
    if at_start || at_end {
        // Start at a segment boundary: just rotate the list.
        let first = (if at_start { index } else { index + 1 }) % segs.len();
        out.extend_from_slice(&segs[first..]);
        out.extend_from_slice(&segs[..first]);
    } else {
        out.push(with_start(seg.subsegment(t..1.0), split_point));
        out.extend_from_slice(&segs[index + 1..]);
        out.extend_from_slice(&segs[..index]);
        out.push(with_end(seg.subsegment(0.0..t), split_point));
    }
    close_exactly(&mut out);
    Piece {
        segs: out,
        closed: true,
    }
}

/// Makes the last segment end exactly where the first starts, so `ClosePath` adds nothing.
fn close_exactly(segs: &mut [PathSeg]) {
    let Some(first) = segs.first() else {
        return;
    };
    let start: Point = first.eval(0.0);
    if let Some(last) = segs.last_mut() {
        *last = with_end(*last, start);
    }
}
