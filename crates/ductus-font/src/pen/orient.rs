//! Writing direction: which end of an open stroke the pen starts from, and where a loop starts.

use kurbo::{Affine, ParamCurve, ParamCurveArea, ParamCurveExtrema, PathSeg, Point, Vec2};

use super::piece::{Piece, seg_points, with_end, with_start};
use super::{DEGENERATE_EM, MAX_RULE_PIECES, Scale};

/// An open stroke whose chord (start to end) is at least this many times wider than tall is
/// written from its left end: horizontals go left to right. Below it the top end comes first:
/// verticals and diagonals are drawn downward. 1.5 puts the switch at about 34° from the
/// horizontal, so the 45° strokes of an 'x' are drawn downward while a bar or the long, flat
/// chord of a connected script letter (entry at the left, exit at the right) is drawn rightward.
pub const HORIZONTAL_DOMINANCE: f64 = 1.5;

/// The entry-stroke rule (cursive): the lower end must lie at most this many x-heights above
/// the baseline. Script letters are entered at the joining height: 0.55 x-heights in Hershey
/// scripts, 0.61 in EMS Allure; some fonts enter on the baseline.
pub const ENTRY_MAX_HEIGHT_XH: f64 = 0.8;

/// The entry-stroke rule: the lower end may lie this many x-heights below the baseline.
pub const ENTRY_MIN_HEIGHT_XH: f64 = -0.2;

/// The entry-stroke rule: lower ends from this many x-heights up are at the joining height,
/// lower ones on the baseline, where a slash '/' or the foot of an 'A' also start and the rule
/// asks for more (see [`ENTRY_MIN_WINDING`]).
///
/// Also the **glyph entry** rule: in a glyph of several strokes, an open stroke with an end at
/// the joining height (this up to [`ENTRY_MAX_HEIGHT_XH`]) strictly left of every other stroke,
/// from which it rises to the right towards its other end, is the glyph's entry: it starts
/// there, straight or not (the lead-in of an EMS Allure 'k' is a straight line), and is written
/// first. Requiring it to stand clear of the others keeps the arm of an 'r' or a 'k', which
/// starts at the stem, out of it; requiring the joining height keeps out the foot of a '%' slash.
pub const ENTRY_JOIN_MIN_XH: f64 = 0.3;

/// The entry-stroke rule: an end must lie within this fraction of the stroke's width from its
/// side of the bounding box: the stroke enters at its left (and, from the baseline, leaves at its
/// right). A slash that turns into a loop at its top ('%' in Hershey fonts) does not.
pub const ENTRY_EDGE_FRACTION: f64 = 0.25;

/// The entry-stroke rule from the baseline: the stroke must be at least this many times longer
/// than its chord. Letter bodies wind (up, round, down, up again); a straight slash '/' does not
/// and is still drawn from its top.
pub const ENTRY_MIN_WINDING: f64 = 1.25;

/// The entry-stroke rule from the joining height: the stroke must be at least this many times
/// longer than its chord: the curved lead-in of an EMS Allure 'v' or the arm of an 'r' is, the
/// straight arm of a 'k' is not (it is drawn from its top).
pub const LEAD_IN_MIN_WINDING: f64 = 1.05;

/// Direction, as an angle clockwise from straight up, of the point where a loop starts: the
/// loop's extreme point in this direction. 30° is "one o'clock", where writers start an 'o'.
pub const LOOP_START_ANGLE_DEG: f64 = 30.0;

/// Orients an open stroke so it starts where a writer puts the pen down.
///
/// Rules, first match wins (each depends only on the unordered pair of ends, so reversing the
/// input never changes the result):
/// 1. **Entry stroke**: the lower end is the left end, at most [`ENTRY_MAX_HEIGHT_XH`] high
///    (and at least [`ENTRY_MIN_HEIGHT_XH`]), at the left side of the stroke
///    ([`ENTRY_EDGE_FRACTION`]), and the stroke leaves it rising to the right. From the joining
///    height ([`ENTRY_JOIN_MIN_XH`] up) the stroke must curve ([`LEAD_IN_MIN_WINDING`]); from the
///    baseline it must wind ([`ENTRY_MIN_WINDING`]) and end at its right side: a connected
///    script letter, or its lead-in, written from where it joins the previous letter.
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
    let bbox = piece.bbox();
    let edge = ENTRY_EDGE_FRACTION * bbox.width();
    let winding = piece.arclen(scale.em) / left.distance(right);
    let enters = left.x < right.x
        && left.y < right.y
        && left.x <= bbox.x0 + edge
        && starts_as_entry(&from_left, scale);
    if !enters {
        false
    } else if left.y >= ENTRY_JOIN_MIN_XH * scale.x_height {
        winding >= LEAD_IN_MIN_WINDING
    } else {
        winding >= ENTRY_MIN_WINDING && right.x >= bbox.x1 - edge
    }
}

/// Applies the glyph entry rule (see [`ENTRY_JOIN_MIN_XH`]) to oriented pieces: reverses the
/// entry stroke if needed and returns its index.
pub(super) fn orient_glyph_entry(pieces: &mut [Piece], scale: &Scale) -> Option<usize> {
    if pieces.len() < 2 || pieces.len() > MAX_RULE_PIECES {
        return None;
    }
    let boxes: Vec<kurbo::Rect> = pieces.iter().map(Piece::bbox).collect();
    let low = ENTRY_JOIN_MIN_XH * scale.x_height;
    let high = ENTRY_MAX_HEIGHT_XH * scale.x_height;
    let entry = (0..pieces.len()).find_map(|i| {
        let piece = &pieces[i];
        if piece.closed || piece.is_dot(scale.eps) {
            return None;
        }
        let from_left = if piece.start().x <= piece.end().x {
            piece.clone()
        } else {
            piece.reversed()
        };
        let (left, right) = (from_left.start(), from_left.end());
        let clear = (0..pieces.len()).all(|j| j == i || left.x < boxes[j].x0 - scale.eps);
        (clear
            && left.x < right.x
            && left.y < right.y
            && (low..=high).contains(&left.y)
            && starts_as_entry(&from_left, scale))
        .then_some((i, from_left))
    });
    let (index, oriented) = entry?;
    pieces[index] = oriented;
    Some(index)
}

/// Whether an oriented stroke starts like a script entry: in the entry band
/// ([`ENTRY_MIN_HEIGHT_XH`]..[`ENTRY_MAX_HEIGHT_XH`]) and rising to the right.
pub(super) fn starts_as_entry(piece: &Piece, scale: &Scale) -> bool {
    let start = piece.start();
    let leaving = piece.entry_tangent(scale.eps);
    (ENTRY_MIN_HEIGHT_XH * scale.x_height..=ENTRY_MAX_HEIGHT_XH * scale.x_height).contains(&start.y)
        && leaving.x > 0.0
        && leaving.y > 0.0
}

/// Starts a loop where a writer starts an 'o' and runs it counter-clockwise (y up).
///
/// The start is the loop's extreme point in the direction [`LOOP_START_ANGLE_DEG`] (one o'clock);
/// the segment through it is split there with `subsegment`, so the geometry is unchanged. A loop
/// enclosing no signed area (to [`DEGENERATE_EM`] of its size squared: a line traced there and
/// back, a symmetric figure eight) leaves its start leftward.
pub(super) fn orient_loop(piece: Piece, scale: &Scale) -> Piece {
    let area: f64 = piece.segs.iter().map(ParamCurveArea::signed_area).sum();
    let no_area = area.abs() <= DEGENERATE_EM * ductus_maths::powi(piece.size(), 2);
    let piece = if area < 0.0 { piece.reversed() } else { piece };
    let angle = LOOP_START_ANGLE_DEG.to_radians();
    let toward = Vec2::new(ductus_maths::sin(angle), ductus_maths::cos(angle));
    let mut candidates: Vec<Piece> = extreme_points(&piece.segs, toward, scale.eps)
        .into_iter()
        .map(|(index, t)| rotate_start(piece.clone(), index, t, scale.eps))
        .collect();
    if no_area {
        let reversed: Vec<Piece> = candidates.iter().map(Piece::reversed).collect();
        candidates.extend(reversed);
    }
    candidates
        .into_iter()
        .reduce(|best, next| {
            if goes_left_first(&next, &best, scale.eps) {
                next
            } else {
                best
            }
        })
        .unwrap_or(piece)
}

/// Whether `a`, compared point by point (control points included) in travel order with `b`,
/// first goes further left, or at equal x higher. This settles the choices the loop rule leaves
/// open (which way round a loop without area goes, where to start when the loop passes its
/// start point twice) the way an anticlockwise loop leaves its top right: leftward. It makes
/// the result independent of the input's direction and start.
fn goes_left_first(a: &Piece, b: &Piece, eps: f64) -> bool {
    let points = |p: &Piece| -> Vec<Point> { p.segs.iter().flat_map(seg_points).collect() };
    for (p, q) in points(a).into_iter().zip(points(b)) {
        if (p.x - q.x).abs() > eps {
            return p.x < q.x;
        }
        if (p.y - q.y).abs() > eps {
            return p.y > q.y;
        }
    }
    false
}

/// The segment indices and parameters of the point farthest in direction `toward` (every place
/// the loop passes through it, within `eps`); ties between distinct points go to the highest,
/// then leftmost.
fn extreme_points(segs: &[PathSeg], toward: Vec2, eps: f64) -> Vec<(usize, f64)> {
    // Rotating `toward` onto +y makes its extremes the y extremes of the rotated segment: the
    // rotation by π/2 less its angle, whose cosine and sine are its unit vector's y and x (no
    // trigonometry, so no platform libm: `ductus_maths`).
    let u = toward.normalize();
    let to_vertical = Affine::new([u.y, u.x, -u.x, u.y, 0.0, 0.0]);
    let candidates: Vec<(usize, f64, Point)> = segs
        .iter()
        .enumerate()
        .flat_map(|(index, seg)| {
            let ts = (to_vertical * *seg).extrema().into_iter().chain([0.0, 1.0]);
            ts.map(move |t| (index, t, seg.eval(t)))
        })
        .collect();
    let key = |p: Point| (p.to_vec2().dot(toward), p.y, -p.x);
    let Some(best) = candidates
        .iter()
        .map(|c| c.2)
        .reduce(|a, b| if key(b) > key(a) { b } else { a })
    else {
        return Vec::new();
    };
    candidates
        .into_iter()
        .filter(|c| c.2.distance(best) <= eps)
        .map(|(index, t, _)| (index, t))
        .collect()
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
