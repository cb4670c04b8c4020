//! Polyline simplification in linear time: the greedy sleeve (cone intersection) algorithm.

/// The points of `points` kept at `tolerance` (mm, or whatever unit the points are in), in
/// order.
///
/// The first and the last point are always kept. A point is dropped only when it lies within
/// `tolerance` of the *segment* (not the infinite line) joining the kept points around it, so
/// the simplified polyline stays within `tolerance` of every input point, and a pen that turns
/// back on itself keeps its turning point. A `tolerance` of 0 (or negative, or NaN) keeps every
/// point.
///
/// The selection is greedy, in one pass (the "sleeve" or cone-intersection method): from the
/// last kept point, the anchor, a candidate end moves on point by point while it stays valid,
/// then the last valid end is kept and becomes the anchor. Each point passed at a distance
/// r > `tolerance` from the anchor allows only the ends in the open wedge of half-angle
/// asin(`tolerance` / r) around its own direction and at least r from the anchor: then it is
/// within `tolerance` of the segment, with its projection on it (points within `tolerance` of
/// the anchor allow any end). The intersection of the wedges, less than a half-turn wide, is
/// kept as its two edges, so each point costs a square root and a few cross products (no
/// trigonometry), and the time is linear in the number of points whatever their shape. The
/// result is not the fewest possible points, but on handwriting it is about a tenth smaller
/// than Ramer–Douglas–Peucker's. Points are expected finite; NaN coordinates give an
/// unspecified selection of points, never a panic.
///
/// ```
/// use ductus_render::svg::simplify;
///
/// let line: Vec<[f64; 2]> = (0..1000).map(|i| [i as f64 * 0.1, 5.0]).collect();
/// assert_eq!(simplify(&line, 0.01), vec![[0.0, 5.0], [99.9, 5.0]]);
/// ```
pub fn simplify(points: &[[f64; 2]], tolerance: f64) -> Vec<[f64; 2]> {
    let mut scratch = Scratch::default();
    kept_indices(points, tolerance, &mut scratch);
    scratch.kept.iter().map(|&i| points[i]).collect()
}

/// Reusable buffer of [`kept_indices`].
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// The indices kept by the last call, increasing.
    pub(crate) kept: Vec<usize>,
}

/// Fills `scratch.kept` with the indices that [`simplify`] keeps, increasing.
pub(crate) fn kept_indices(points: &[[f64; 2]], tolerance: f64, scratch: &mut Scratch) {
    let kept = &mut scratch.kept;
    kept.clear();
    let n = points.len();
    // NaN is not greater than 0 either.
    if n <= 2 || tolerance.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        kept.extend(0..n);
        return;
    }
    let tolerance2 = tolerance * tolerance;
    kept.push(0);
    let mut sleeve = Sleeve::new(points[0]);
    for (j, &p) in points.iter().enumerate().skip(1) {
        let mut d = sleeve.offset(p);
        // `j - 1` was the last valid end: an anchor's successor is always valid (`Sleeve::new`
        // admits anything), so `j - 1` is past the anchor and the indices increase.
        if !sleeve.admits(d) {
            kept.push(j - 1);
            sleeve = Sleeve::new(points[j - 1]);
            d = sleeve.offset(p);
        }
        // `p` is now a point passed by the ends to come. When no direction is left for them,
        // `p`, a valid end, is the next anchor.
        if !sleeve.pass(d, tolerance, tolerance2) {
            kept.push(j);
            sleeve = Sleeve::new(p);
        }
    }
    if kept.last() != Some(&(n - 1)) {
        kept.push(n - 1);
    }
}

/// The directions and distances from an anchor that a segment's end may take so that every
/// point passed since the anchor lies within the tolerance of the segment.
///
/// The allowed directions are the open wedge swept counterclockwise (x right, y up: a positive
/// cross product) from `lo` to `hi`, always less than a half-turn wide: then a direction `d` is
/// inside exactly when `lo × d > 0` and `d × hi > 0`. The vectors are not normalized (the signs
/// of the cross products do not depend on their lengths).
#[derive(Debug, Clone, Copy)]
struct Sleeve {
    anchor: [f64; 2],
    /// No point passed so far is farther than the tolerance from the anchor: every end works.
    open: bool,
    lo: [f64; 2],
    hi: [f64; 2],
    /// The largest squared distance from the anchor of a point that restricts the wedge.
    reach2: f64,
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

impl Sleeve {
    fn new(anchor: [f64; 2]) -> Self {
        Self {
            anchor,
            open: true,
            lo: [0.0; 2],
            hi: [0.0; 2],
            reach2: 0.0,
        }
    }

    /// `p` from the anchor, and its squared length.
    fn offset(&self, p: [f64; 2]) -> ([f64; 2], f64) {
        let d = [p[0] - self.anchor[0], p[1] - self.anchor[1]];
        (d, d[0] * d[0] + d[1] * d[1])
    }

    /// Whether the end at `d` from the anchor (squared length `r2`) may end the segment: every
    /// point passed is within the tolerance of it. The wedge is open, so a point exactly at the
    /// tolerance is not dropped (unless it is within the tolerance of the anchor). False when
    /// `d` has NaN coordinates, unless no point has restricted the sleeve yet.
    fn admits(&self, (d, r2): ([f64; 2], f64)) -> bool {
        // Far enough that every point passed projects inside the segment, and within their
        // wedges: then each one's distance to the segment is r·sin(angle) < tolerance.
        self.open || (r2 >= self.reach2 && cross(self.lo, d) > 0.0 && cross(d, self.hi) > 0.0)
    }

    /// Narrows the sleeve to the ends that also keep the point at `d` from the anchor (squared
    /// length `r2`) within `tolerance` (> 0, squared `tolerance2`) of the segment; false when
    /// no direction is left (or on NaN).
    fn pass(&mut self, (d, r2): ([f64; 2], f64), tolerance: f64, tolerance2: f64) -> bool {
        // Within the tolerance of the anchor, hence of any segment from it. (NaN goes on, and
        // leaves no direction.)
        if r2 <= tolerance2 {
            return true;
        }
        // The wedge's edges: `d` turned by ∓α with sin α = tolerance / r and cos α = c / r,
        // scaled by r (their length is r²). α is less than a quarter-turn, the wedge less than a
        // half-turn.
        let c = (r2 - tolerance2).sqrt();
        let lo = [d[0] * c + d[1] * tolerance, d[1] * c - d[0] * tolerance];
        let hi = [d[0] * c - d[1] * tolerance, d[1] * c + d[0] * tolerance];
        if self.open {
            self.open = false;
            (self.lo, self.hi, self.reach2) = (lo, hi, r2);
            return cross(lo, hi) > 0.0;
        }
        // Two wedges of less than a half-turn meet in one wedge (or none), which starts at the
        // start of one of them lying in the other (closed wedges), and ends likewise. Four
        // cross products tell which edge lies in which wedge.
        let (old_lo, old_hi) = (self.lo, self.hi);
        let lo_after_old_lo = cross(old_lo, lo);
        let lo_before_old_hi = cross(lo, old_hi);
        let hi_after_old_lo = cross(old_lo, hi);
        let hi_before_old_hi = cross(hi, old_hi);
        if lo_after_old_lo >= 0.0 && lo_before_old_hi >= 0.0 {
            self.lo = lo;
        } else if !(lo_after_old_lo <= 0.0 && hi_after_old_lo >= 0.0) {
            return false;
        }
        if hi_after_old_lo >= 0.0 && hi_before_old_hi >= 0.0 {
            self.hi = hi;
        } else if !(lo_before_old_hi >= 0.0 && hi_before_old_hi <= 0.0) {
            return false;
        }
        self.reach2 = self.reach2.max(r2);
        // Empty (or a single direction, which the open wedge does not contain) when the edges
        // do not turn counterclockwise; this also catches rounding and NaN.
        cross(self.lo, self.hi) > 0.0
    }
}
