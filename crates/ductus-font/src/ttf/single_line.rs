//! Single-line fonts stored as outlines: telling them apart from filled fonts, and taking each
//! pen path once.
//!
//! TrueType and CFF have no open contours: every contour is closed implicitly. Fonts made for
//! plotters and engravers ("single-line" or "stick" fonts) get around this in two ways:
//!
//! - **double-line contours** go out along the pen path and come back along the same points, so
//!   they enclose (almost) no area. [`single_pass`] finds the two turnarounds and keeps the path
//!   from one to the other, once, as an open path;
//! - **open contours** simply end where the pen lifts, and the implicit closing segment back to
//!   the start is not part of the drawing. A single contour cannot tell, so the decision is made
//!   for the whole font by [`is_single_line_font`]: in a filled font no contour is thin, in a
//!   single-line font every straight stroke is a contour that encloses nothing.
//!
//! Filled fonts are left alone: their contours stay closed.

use kurbo::{BezPath, ParamCurve, ParamCurveArclen, PathEl, PathSeg, Point, Shape as _};

/// A contour is *thin* when its effective width `2·|area| / perimeter` (the width of a strip
/// with that area and outline) is at most this fraction of the em. A pen path stored as a
/// contour encloses nothing: a retraced path or an open straight stroke has width 0, up to the
/// rounding of points to integer font units (below 1/1000 em at 1 000 units per em). Filled
/// fonts never come this close: the thinnest contours of DejaVu Sans, Dancing Script and
/// Ecolier court (tiny counters, hairlines) measure 2.3/1000 em and more; Allura has 9
/// degenerate contours among 1 308.
pub const THIN_CONTOUR_WIDTH_EM: f64 = 0.002;

/// A font is single-line when at least this fraction of its contours is thin. Ordinary filled
/// fonts have essentially none (DejaVu Sans 0 of 15 156, Ecolier court 0 of 355, Dancing Script
/// 0 of 419, Allura 9 of 1 308), double-line fonts have all, and fonts with open contours have all
/// their straight strokes (l, i, t, x, bars) thin, while the implicit closing chord of a curved or
/// bent stroke (c, v) encloses area: one in three leaves a wide margin on both sides.
pub const SINGLE_LINE_THIN_FRACTION: f64 = 1.0 / 3.0;

/// Two passes of a double-line contour may differ by this fraction of the em: retraced points
/// are rounded to integer font units, and curves may be re-fitted on the way back; 1/100 em is
/// still far below the width of any stroke a filled font draws.
pub const DOUBLE_LINE_TOLERANCE_EM: f64 = 0.01;

/// Points compared along the two passes of a candidate double-line contour.
const DOUBLE_LINE_SAMPLES: usize = 32;

/// Contours with more segments than this are not searched for a retrace (they stay open
/// contours): a retraced letter stroke has tens of segments, and the search tries every joint,
/// so a hostile contour of 65 535 points must not make it quadratic.
pub const DOUBLE_LINE_MAX_SEGMENTS: usize = 4096;

/// Accuracy of arc lengths, as a fraction of the em.
const ARCLEN_ACCURACY_EM: f64 = 1.0e-4;

/// Arc length of a segment; the chord where kurbo's formula is not finite (degenerate quadratics
/// with collinear points give NaN).
fn seg_length(seg: PathSeg, accuracy: f64) -> f64 {
    let len = seg.arclen(accuracy);
    if len.is_finite() {
        len
    } else {
        let (start, end) = match seg {
            PathSeg::Line(l) => (l.p0, l.p1),
            PathSeg::Quad(q) => (q.p0, q.p2),
            PathSeg::Cubic(c) => (c.p0, c.p3),
        };
        start.distance(end)
    }
}

/// Effective width of a closed contour, `2·|area| / perimeter`, in font units (0 for a contour
/// of zero length).
pub(crate) fn effective_width(contour: &BezPath, units_per_em: f64) -> f64 {
    let accuracy = ARCLEN_ACCURACY_EM * units_per_em;
    let perimeter: f64 = contour.segments().map(|s| seg_length(s, accuracy)).sum();
    if perimeter > 0.0 {
        2.0 * contour.area().abs() / perimeter
    } else {
        0.0
    }
}

/// Whether a contour is thin in the sense of [`THIN_CONTOUR_WIDTH_EM`].
pub(crate) fn is_thin(contour: &BezPath, units_per_em: f64) -> bool {
    effective_width(contour, units_per_em) <= THIN_CONTOUR_WIDTH_EM * units_per_em
}

/// The font-level decision of [`SINGLE_LINE_THIN_FRACTION`], from the count of thin contours.
pub(crate) fn is_single_line_font(thin: usize, total: usize) -> bool {
    total > 0 && thin as f64 >= SINGLE_LINE_THIN_FRACTION * total as f64
}

/// A contour of a single-line font as a pen path: one pass of a double-line contour, otherwise
/// the contour open (its implicit closing segment dropped) unless it returns to its start.
pub(crate) fn pen_path(contour: &BezPath, units_per_em: f64) -> BezPath {
    let could_retrace =
        effective_width(contour, units_per_em) <= DOUBLE_LINE_TOLERANCE_EM * units_per_em;
    if could_retrace && let Some(pass) = single_pass(contour, units_per_em) {
        return pass;
    }
    open_contour(contour, units_per_em)
}

/// Drops the `ClosePath` of a contour whose last point is not its start; a contour that comes
/// back to its start keeps it (the closing segment is then of zero length).
pub(crate) fn open_contour(contour: &BezPath, units_per_em: f64) -> BezPath {
    let tolerance = DOUBLE_LINE_TOLERANCE_EM * units_per_em;
    let mut elements: Vec<PathEl> = contour.elements().to_vec();
    if elements.last() == Some(&PathEl::ClosePath) {
        elements.pop();
    }
    let start = match elements.first() {
        Some(PathEl::MoveTo(p)) => *p,
        _ => return contour.clone(),
    };
    let end = elements.last().and_then(PathEl::end_point).unwrap_or(start);
    let mut path = BezPath::from_vec(elements);
    if path.elements().len() > 1 && end.distance(start) <= tolerance {
        path.close_path();
    }
    path
}

/// A closed contour measured along its arc length.
struct Arclen {
    segments: Vec<PathSeg>,
    /// `starts[i]` is the arc length where segment `i` begins; the last entry is the total.
    starts: Vec<f64>,
    accuracy: f64,
}

impl Arclen {
    fn new(contour: &BezPath, accuracy: f64) -> Self {
        let mut segments = Vec::new();
        let mut starts = vec![0.0];
        let mut total = 0.0;
        for seg in contour.segments() {
            let len = seg_length(seg, accuracy);
            if len > 0.0 {
                total += len;
                segments.push(seg);
                starts.push(total);
            }
        }
        Self {
            segments,
            starts,
            accuracy,
        }
    }

    fn total(&self) -> f64 {
        self.starts.last().copied().unwrap_or(0.0)
    }

    /// Segment index and parameter at arc length `s` (taken modulo the total).
    fn locate(&self, s: f64) -> Option<(usize, f64)> {
        let total = self.total();
        if total <= 0.0 || self.segments.is_empty() {
            return None;
        }
        let s = s.rem_euclid(total);
        let i = self
            .starts
            .partition_point(|&start| start <= s)
            .saturating_sub(1)
            .min(self.segments.len() - 1);
        let seg = self.segments[i];
        let along = s - self.starts[i];
        let t = seg.inv_arclen(along, self.accuracy);
        let t = if t.is_finite() {
            t
        } else {
            along / (self.starts[i + 1] - self.starts[i])
        };
        Some((i, t.clamp(0.0, 1.0)))
    }

    fn point(&self, s: f64) -> Option<Point> {
        let (i, t) = self.locate(s)?;
        Some(self.segments[i].eval(t))
    }

    /// The open path along the contour from arc length `from` to `from + length`.
    fn extract(&self, from: f64, length: f64) -> Option<BezPath> {
        let (i0, t0) = self.locate(from)?;
        let (i1, t1) = self.locate(from + length)?;
        let n = self.segments.len();
        let mut path = BezPath::new();
        path.move_to(self.segments[i0].eval(t0));
        let mut i = i0;
        let mut t = t0;
        // Walk whole segments until the one holding the end (at most n + 1 steps).
        for _ in 0..=n {
            let end_t = if i == i1 && (i != i0 || t1 > t) {
                t1
            } else {
                1.0
            };
            if end_t > t {
                push_seg(&mut path, self.segments[i].subsegment(t..end_t));
            }
            if i == i1 && end_t == t1 {
                return Some(path);
            }
            i = (i + 1) % n;
            t = 0.0;
        }
        Some(path)
    }
}

fn push_seg(path: &mut BezPath, seg: PathSeg) {
    match seg {
        PathSeg::Line(l) => path.line_to(l.p1),
        PathSeg::Quad(q) => path.quad_to(q.p1, q.p2),
        PathSeg::Cubic(c) => path.curve_to(c.p1, c.p2, c.p3),
    }
}

/// One pass of a double-line contour, from one turnaround to the other, or `None` when the
/// contour does not retrace itself within [`DOUBLE_LINE_TOLERANCE_EM`].
///
/// A turnaround is searched at every joint between segments: from a turnaround at arc length
/// `a`, the point at `a + s` must match the point at `a − s` for every `s` up to half the length.
pub(crate) fn single_pass(contour: &BezPath, units_per_em: f64) -> Option<BezPath> {
    let tolerance = DOUBLE_LINE_TOLERANCE_EM * units_per_em;
    if contour.elements().len() > DOUBLE_LINE_MAX_SEGMENTS + 2 {
        return None;
    }
    let arclen = Arclen::new(contour, ARCLEN_ACCURACY_EM * units_per_em);
    let total = arclen.total();
    if total <= 2.0 * tolerance {
        return None;
    }
    let half = total / 2.0;
    let retraces_from = |a: f64| {
        (1..DOUBLE_LINE_SAMPLES).all(|k| {
            let s = half * k as f64 / DOUBLE_LINE_SAMPLES as f64;
            match (arclen.point(a + s), arclen.point(a - s)) {
                (Some(p), Some(q)) => p.distance(q) <= tolerance,
                _ => false,
            }
        })
    };
    let turnaround = arclen.starts[..arclen.segments.len()]
        .iter()
        .copied()
        .find(|&a| retraces_from(a))?;
    let mut pass = arclen.extract(turnaround, half)?;
    // A loop traced around and back: its one pass returns to its start.
    let start = pass.elements().first().and_then(PathEl::end_point);
    let end = pass.current_position();
    if let (Some(start), Some(end)) = (start, end)
        && start.distance(end) <= tolerance
    {
        pass.close_path();
    }
    Some(pass)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::end_points;

    fn path(points: &[(f64, f64)]) -> BezPath {
        let mut p = BezPath::new();
        p.move_to(points[0]);
        for &q in &points[1..] {
            p.line_to(q);
        }
        p.close_path();
        p
    }

    #[test]
    fn retraced_polyline_gives_one_pass() {
        // Out a-b-c and back c-b-a, starting mid-way at b.
        let contour = path(&[(0.0, 500.0), (0.0, 0.0), (300.0, 0.0), (0.0, 0.0)]);
        let pass = single_pass(&contour, 1000.0).expect("retraced");
        let pts = end_points(&pass);
        assert_eq!(pts.len(), 3);
        let ends = [pts[0], pts[2]];
        assert!(ends.contains(&Point::new(0.0, 500.0)));
        assert!(ends.contains(&Point::new(300.0, 0.0)));
        assert!(pass.elements().iter().all(|e| *e != PathEl::ClosePath));
    }

    #[test]
    fn triangle_is_not_retraced_and_not_thin() {
        let contour = path(&[(0.0, 0.0), (500.0, 0.0), (250.0, 400.0)]);
        assert!(single_pass(&contour, 1000.0).is_none());
        assert!(!is_thin(&contour, 1000.0));
        let open = open_contour(&contour, 1000.0);
        assert_eq!(open.elements().len(), 3);
    }

    #[test]
    fn degenerate_line_is_thin() {
        let contour = path(&[(0.0, 0.0), (0.0, 700.0)]);
        assert!(is_thin(&contour, 1000.0));
        // A two-point contour is its own retrace.
        let pass = pen_path(&contour, 1000.0);
        assert_eq!(pass.segments().count(), 1);
    }

    #[test]
    fn retrace_with_other_segmentation_and_rounding() {
        // Out along one cubic, back along its two halves, the return points rounded.
        let out = kurbo::CubicBez::new((0.0, 0.0), (100.0, 400.0), (400.0, 400.0), (500.0, 0.0));
        let (first, second) = out.subdivide();
        let round = |p: Point| Point::new(p.x.round(), p.y.round() + 1.0);
        let mut contour = BezPath::new();
        contour.move_to(out.p0);
        contour.curve_to(out.p1, out.p2, out.p3);
        contour.curve_to(round(second.p2), round(second.p1), round(second.p0));
        contour.curve_to(round(first.p2), round(first.p1), first.p0);
        contour.close_path();
        let pass = single_pass(&contour, 1000.0).expect("retraced within tolerance");
        let ends = end_points(&pass);
        let (a, b) = (ends[0], ends[ends.len() - 1]);
        let near = |p: Point, q: (f64, f64)| p.distance(Point::from(q)) < 2.0;
        assert!(
            near(a, (0.0, 0.0)) && near(b, (500.0, 0.0))
                || near(a, (500.0, 0.0)) && near(b, (0.0, 0.0))
        );
        assert!((kurbo::Shape::perimeter(&pass, 0.01) - out.arclen(0.01)).abs() < 2.0);
    }

    #[test]
    fn loop_traced_around_and_back_is_one_closed_loop() {
        let square = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)];
        let mut contour = BezPath::new();
        contour.move_to(square[0]);
        for &p in &square[1..] {
            contour.line_to(p);
        }
        contour.line_to(square[0]);
        for &p in square[1..].iter().rev() {
            contour.line_to(p);
        }
        contour.close_path();
        let pass = single_pass(&contour, 1000.0).expect("retraced");
        assert_eq!(pass.elements().last(), Some(&PathEl::ClosePath));
        assert!((kurbo::Shape::perimeter(&pass, 0.01) - 400.0).abs() < 1e-6);
    }

    proptest::proptest! {
        // Most random polylines of up to 8 points fold back near themselves somewhere and are
        // left out: allow the rejections that costs.
        #![proptest_config(proptest::prelude::ProptestConfig {
            max_global_rejects: 1 << 20,
            ..proptest::prelude::ProptestConfig::default()
        })]

        /// Any polyline traced out and back, starting anywhere along the way, gives one pass as
        /// long as the polyline.
        #[test]
        fn any_retraced_polyline_gives_one_pass(
            points in proptest::collection::vec((0i32..1000, 0i32..1000), 2..8),
            rotation in 0usize..16,
        ) {
            let points: Vec<Point> =
                points.iter().map(|&(x, y)| Point::new(f64::from(x), f64::from(y))).collect();
            let length: f64 = points.windows(2).map(|w| w[0].distance(w[1])).sum();
            proptest::prop_assume!(points.windows(2).all(|w| w[0].distance(w[1]) > 20.0));
            // A polyline that folds back onto itself (two points, or a segment and a point,
            // within a few times the matching tolerance of 10 units) retraces itself in more
            // than one way: its pass is not unique, so leave such inputs out.
            proptest::prop_assume!(points.iter().enumerate().all(|(i, p)| {
                points.windows(2).enumerate().all(|(k, w)| {
                    k == i || k + 1 == i || kurbo::ParamCurveNearest::nearest(&kurbo::Line::new(w[0], w[1]), *p, 1e-9).distance_sq > 40.0 * 40.0
                })
            }));
            proptest::prop_assume!(points.windows(3).all(|w| {
                let (u, v) = (w[1] - w[0], w[2] - w[1]);
                u.dot(v) > -0.9 * u.hypot() * v.hypot()
            }));
            // Out through every point and back, without repeating the first point.
            let mut cycle = points.clone();
            cycle.extend(points[1..points.len() - 1].iter().rev());
            let start = rotation % cycle.len();
            cycle.rotate_left(start);
            let mut contour = BezPath::new();
            contour.move_to(cycle[0]);
            for &p in &cycle[1..] {
                contour.line_to(p);
            }
            contour.close_path();
            let pass = single_pass(&contour, 1000.0).expect("a retrace");
            let pass_length = kurbo::Shape::perimeter(&pass, 1e-6);
            proptest::prop_assert!((pass_length - length).abs() < 1e-6 * length.max(1.0),
                "{pass_length} vs {length}");
        }
    }

    #[test]
    fn font_decision_threshold() {
        assert!(!is_single_line_font(0, 100));
        assert!(is_single_line_font(40, 100));
        assert!(!is_single_line_font(0, 0));
    }
}
