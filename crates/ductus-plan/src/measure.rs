//! Measures of a regenerated movement: distance to its source and the speed–curvature law.
//!
//!
//! Over 800 lines, half of it tests: the distances and the kinematics share the polyline index,
//! and the tests check each against brute force on the same fixtures.

use kurbo::{BezPath, Line, ParamCurveNearest, PathEl, Point};

/// The polyline of `path` flattened to within `tolerance`: the points of its `MoveTo`s and
/// `LineTo`s, in order (a `ClosePath` adds none).
pub fn flatten(path: &BezPath, tolerance: f64) -> Vec<Point> {
    let mut line = Vec::new();
    kurbo::flatten(path.iter(), tolerance, |el| match el {
        PathEl::MoveTo(p) | PathEl::LineTo(p) => line.push(p),
        _ => {}
    });
    line
}

/// The symmetric Hausdorff distance between two polylines (every vertex of each to the segments
/// of the other). Empty polylines are infinitely far from anything; a single point is a polyline
/// of one vertex.
pub fn hausdorff(a: &[Point], b: &[Point]) -> f64 {
    directed(a, b).max(directed(b, a))
}

/// The largest distance from a vertex of `from` to the polyline `to`.
pub fn directed(from: &[Point], to: &[Point]) -> f64 {
    let index = PolylineIndex::new(to);
    from.iter().map(|&p| index.distance(p)).fold(0.0, f64::max)
}

/// A polyline's segments bucketed in a uniform grid, for nearest-distance queries that look at
/// the segments near the query point only.
#[derive(Clone, Debug)]
pub struct PolylineIndex {
    points: Vec<Point>,
    /// Per segment its start, its direction (end − start) and that direction's squared length,
    /// what every distance to it needs.
    segments: Vec<Segment>,
    origin: Point,
    cell: f64,
    columns: usize,
    rows: usize,
    /// Where the segment indices of each cell (row-major, `r * columns + c`) begin in `members`;
    /// one more entry for the end of the last.
    first: Vec<u32>,
    /// The segment indices of every cell, in order, each cell's in increasing order.
    members: Vec<u32>,
}

/// One segment of a [`PolylineIndex`].
#[derive(Clone, Copy, Debug)]
struct Segment {
    start: Point,
    direction: kurbo::Vec2,
    length2: f64,
    /// Both ends are the same point.
    point: bool,
}

/// Cells per side of the grid at most.
const GRID_SIDE: usize = 64;

impl PolylineIndex {
    /// Indexes the polyline through `points`.
    pub fn new(points: &[Point]) -> Self {
        let points = points.to_vec();
        let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in &points {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let extent = (hi.x - lo.x).max(hi.y - lo.y);
        let mut index = Self {
            points,
            segments: Vec::new(),
            origin: lo,
            cell: 1.0,
            columns: 0,
            rows: 0,
            first: Vec::new(),
            members: Vec::new(),
        };
        if index.points.len() < 3 || !(extent.is_finite() && extent > 0.0) {
            return index;
        }
        index.segments = index
            .points
            .windows(2)
            .map(|w| {
                let direction = w[1] - w[0];
                Segment {
                    start: w[0],
                    direction,
                    length2: direction.hypot2(),
                    point: w[0] == w[1],
                }
            })
            .collect();
        // About one segment per cell, within the grid limit.
        let side = ((index.points.len() as f64).sqrt().ceil() as usize).clamp(1, GRID_SIDE);
        index.cell = extent / side as f64;
        index.columns = ((hi.x - lo.x) / index.cell).floor() as usize + 1;
        index.rows = ((hi.y - lo.y) / index.cell).floor() as usize + 1;
        // The cells each segment's box covers: counted, then filled in the segments' order.
        let boxes: Vec<((usize, usize), (usize, usize))> = index
            .points
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                (
                    index.cell_of(Point::new(a.x.min(b.x), a.y.min(b.y))),
                    index.cell_of(Point::new(a.x.max(b.x), a.y.max(b.y))),
                )
            })
            .collect();
        let mut first = vec![0u32; index.columns * index.rows + 1];
        for &((c0, r0), (c1, r1)) in &boxes {
            for r in r0..=r1 {
                for c in c0..=c1 {
                    first[r * index.columns + c + 1] += 1;
                }
            }
        }
        for i in 1..first.len() {
            first[i] += first[i - 1];
        }
        let mut next = first.clone();
        let mut members = vec![0u32; first[first.len() - 1] as usize];
        for (i, &((c0, r0), (c1, r1))) in boxes.iter().enumerate() {
            for r in r0..=r1 {
                for c in c0..=c1 {
                    let slot = &mut next[r * index.columns + c];
                    members[*slot as usize] = i as u32;
                    *slot += 1;
                }
            }
        }
        index.first = first;
        index.members = members;
        index
    }

    /// The cell holding `p`, or the nearest cell when `p` is outside the grid.
    fn cell_of(&self, p: Point) -> (usize, usize) {
        let c = ((p.x - self.origin.x) / self.cell).floor();
        let r = ((p.y - self.origin.y) / self.cell).floor();
        (
            c.clamp(0.0, (self.columns - 1) as f64) as usize,
            r.clamp(0.0, (self.rows - 1) as f64) as usize,
        )
    }

    /// The smallest of `best` and the squared distances from `p` to the segments of cell
    /// `(c, r)`.
    #[inline]
    fn cell_distance2(&self, c: usize, r: usize, p: Point, best: f64) -> f64 {
        let cell = r * self.columns + c;
        let members = &self.members[self.first[cell] as usize..self.first[cell + 1] as usize];
        members.iter().fold(best, |best, &i| {
            best.min(segment_distance2(&self.segments[i as usize], p))
        })
    }

    /// Distance from `p` to the polyline (infinite when it is empty).
    ///
    /// Searches rings of cells around `p`'s cell (or the cell nearest to `p`): a segment in ring
    /// `k` is at least `(k − 1)·cell` from the projection of `p` onto the grid, hence from `p`.
    ///
    /// The smallest squared distance is kept and its square root taken once a ring is done: the
    /// square root is correctly rounded, hence monotonic, so that is the smallest of the
    /// segments' distances to the bit.
    pub fn distance(&self, p: Point) -> f64 {
        if self.first.is_empty() {
            return distance_to_polyline(p, &self.points);
        }
        let (pc, pr) = self.cell_of(p);
        let mut best2 = f64::INFINITY;
        for ring in 0..=self.columns.max(self.rows) {
            let (c0, c1) = (pc.saturating_sub(ring), (pc + ring).min(self.columns - 1));
            if ring == 0 {
                best2 = self.cell_distance2(pc, pr, p, best2);
            } else {
                // The cells of the ring within the grid: its top and bottom rows, then the two
                // ends of the rows between.
                if pr >= ring {
                    for c in c0..=c1 {
                        best2 = self.cell_distance2(c, pr - ring, p, best2);
                    }
                }
                if pr + ring < self.rows {
                    for c in c0..=c1 {
                        best2 = self.cell_distance2(c, pr + ring, p, best2);
                    }
                }
                let (r0, r1) = (
                    pr.saturating_sub(ring - 1),
                    (pr + ring - 1).min(self.rows - 1),
                );
                for r in r0..=r1 {
                    if pc >= ring {
                        best2 = self.cell_distance2(pc - ring, r, p, best2);
                    }
                    if pc + ring < self.columns {
                        best2 = self.cell_distance2(pc + ring, r, p, best2);
                    }
                }
            }
            if best2.sqrt() <= ring as f64 * self.cell {
                break;
            }
        }
        best2.sqrt()
    }

    /// The first of `points` farthest from the polyline and its distance, when farther than
    /// `floor`: the same as computing [`PolylineIndex::distance`] of every point in order and
    /// keeping each that is farther than all before (and than `floor`), without computing the
    /// distance of the points that cannot be.
    ///
    /// A distance to a fixed set changes no faster than the point moves, so a point within
    /// `r` of one whose distance is `d` is at most `d + r` away: a first pass over every
    /// [`FARTHEST_STRIDE`]th point gives a distance the farthest reaches, and the second skips
    /// each point whose bound stays below it.
    pub fn farthest(&self, points: &[Point], floor: f64) -> Option<(usize, f64)> {
        let mut reach = floor;
        for p in points.iter().step_by(FARTHEST_STRIDE) {
            reach = reach.max(self.distance(*p));
        }
        let mut best: Option<(usize, f64)> = None;
        let mut last: Option<(Point, f64)> = None;
        for (i, &p) in points.iter().enumerate() {
            if let Some((q, d)) = last
                && d + (p - q).hypot() + FARTHEST_MARGIN < reach
            {
                continue;
            }
            let d = self.distance(p);
            last = Some((p, d));
            if d > best.map_or(floor, |b| b.1) {
                best = Some((i, d));
            }
        }
        best
    }
}

/// The stride of [`PolylineIndex::farthest`]'s first pass.
const FARTHEST_STRIDE: usize = 8;

/// How much closer than the reach a point's bound must be for [`PolylineIndex::farthest`] to
/// skip it: far beyond the rounding of the distances (the bound holds exactly for the real
/// numbers), far below any length that matters.
const FARTHEST_MARGIN: f64 = 1e-9;

/// The squared distance from `p` to a segment: the operations of [`distance_to_polyline`] for
/// one segment (`Point::distance` of a point, `Line::nearest` of a segment) before their square
/// root.
#[inline]
fn segment_distance2(s: &Segment, p: Point) -> f64 {
    let v = p - s.start;
    if s.point {
        return v.hypot2();
    }
    // `Line::nearest`: the projection clamped to the segment, as kurbo clamps it (`max` then
    // `min`, which also maps a NaN to 0 where `clamp` would keep it).
    let t = s.direction.dot(v) / s.length2;
    #[allow(clippy::manual_clamp)]
    let t = t.max(0.0).min(1.0);
    (v - t * s.direction).hypot2()
}

/// Distance from `p` to the polyline `to` (infinite when `to` is empty).
pub fn distance_to_polyline(p: Point, to: &[Point]) -> f64 {
    match to {
        [] => f64::INFINITY,
        [q] => p.distance(*q),
        _ => to
            .windows(2)
            .map(|w| {
                if w[0] == w[1] {
                    p.distance(w[0])
                } else {
                    Line::new(w[0], w[1]).nearest(p, 1e-12).distance_sq.sqrt()
                }
            })
            .fold(f64::INFINITY, f64::min),
    }
}

/// A least-squares fit of `log speed = c − β log curvature` over samples of movements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerLaw {
    /// The exponent β (human movement: about 1/3, the "two-thirds power law" of angular speed).
    pub beta: f64,
    /// The fraction of the variance of log speed explained by the fit.
    pub r_squared: f64,
    /// Samples used.
    pub samples: usize,
}

/// Accumulates (speed, curvature) samples and fits [`PowerLaw`].
#[derive(Clone, Debug, Default)]
pub struct PowerLawFit {
    sums: [f64; 5],
    n: usize,
}

impl PowerLawFit {
    /// Adds the samples of one movement from its velocities and accelerations; steps where the
    /// pen is nearly at rest (speed below `min_speed`) or moves straight (curvature below
    /// `min_curvature`) carry no curvature information and are left out.
    pub fn add(
        &mut self,
        velocities: &[[f64; 2]],
        accelerations: &[[f64; 2]],
        min_speed: f64,
        min_curvature: f64,
    ) {
        for (v, a) in velocities.iter().zip(accelerations) {
            let speed = ductus_maths::hypot(v[0], v[1]);
            if speed.is_nan() || speed <= min_speed {
                continue;
            }
            let curvature = (v[0] * a[1] - v[1] * a[0]).abs() / ductus_maths::powi(speed, 3);
            if !(curvature > min_curvature && curvature.is_finite()) {
                continue;
            }
            let (x, y) = (ductus_maths::ln(curvature), ductus_maths::ln(speed));
            self.sums[0] += x;
            self.sums[1] += y;
            self.sums[2] += x * x;
            self.sums[3] += x * y;
            self.sums[4] += y * y;
            self.n += 1;
        }
    }

    /// The fit, when at least three samples with some spread in curvature were added.
    pub fn fit(&self) -> Option<PowerLaw> {
        let n = self.n as f64;
        if self.n < 3 {
            return None;
        }
        let [sx, sy, sxx, sxy, syy] = self.sums;
        let vx = sxx - sx * sx / n;
        let vy = syy - sy * sy / n;
        let cxy = sxy - sx * sy / n;
        if !(vx > 0.0 && vy > 0.0) {
            return None;
        }
        let slope = cxy / vx;
        Some(PowerLaw {
            beta: -slope,
            r_squared: cxy * cxy / (vx * vy),
            samples: self.n,
        })
    }
}

/// Fraction of a stroke's peak speed a speed peak must stand out by (its prominence) to count
/// as a sub-movement of its own in [`speed_peaks`].
pub const PEAK_PROMINENCE: f64 = 0.2;

/// The times a polyline crosses itself: pairs of non-adjacent segments that cross properly
/// (touching ends do not count). A knot where a path should turn sharply is one.
///
/// ```
/// use kurbo::Point;
/// let loop_ = [(0.0, 0.0), (2.0, 0.0), (1.0, 1.0), (1.0, -1.0)].map(Point::from);
/// assert_eq!(ductus_plan::measure::self_crossings(&loop_), 1);
/// let arc = [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)].map(Point::from);
/// assert_eq!(ductus_plan::measure::self_crossings(&arc), 0);
/// ```
pub fn self_crossings(points: &[Point]) -> usize {
    let cross = |o: Point, a: Point, b: Point| (a - o).cross(b - o);
    let mut count = 0;
    for i in 0..points.len().saturating_sub(1) {
        let (p, q) = (points[i], points[i + 1]);
        for j in i + 2..points.len().saturating_sub(1) {
            let (r, t) = (points[j], points[j + 1]);
            let (d1, d2) = (cross(p, q, r), cross(p, q, t));
            let (d3, d4) = (cross(r, t, p), cross(r, t, q));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                count += 1;
            }
        }
    }
    count
}

/// The speed of a stroke sampled every `dt` from its positions by central differences (one-sided
/// at the ends).
pub fn speeds(positions: &[[f64; 2]], dt: f64) -> Vec<f64> {
    let n = positions.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n.saturating_sub(1)));
            if a == b {
                return 0.0;
            }
            let span = (b - a) as f64 * dt;
            ductus_maths::hypot(
                positions[b][0] - positions[a][0],
                positions[b][1] - positions[a][1],
            ) / span
        })
        .collect()
}

/// The speed peaks of one stroke: local maxima of `speed` whose prominence — the height above
/// the higher of the two lowest points separating them from higher speed on either side (or the
/// stroke's end) — is at least [`PEAK_PROMINENCE`] of the stroke's peak speed. A movement made
/// of `k` sub-movements with one bell of speed each has `k` peaks; a ripple at every target
/// gives many more. A plateau counts once.
pub fn speed_peaks(speed: &[f64]) -> usize {
    let n = speed.len();
    let top = speed.iter().copied().fold(0.0, f64::max);
    if n < 3 || top <= 0.0 {
        return 0;
    }
    let floor = PEAK_PROMINENCE * top;
    let mut count = 0;
    let mut i = 1;
    while i + 1 < n {
        // A maximum, possibly a plateau from i to j.
        let mut j = i;
        while j + 1 < n && speed[j + 1] == speed[i] {
            j += 1;
        }
        let rises = speed[i] > speed[i - 1];
        let falls = j + 1 < n && speed[j + 1] < speed[i];
        if rises && falls {
            let v = speed[i];
            let mut left = v;
            let mut k = i;
            while k > 0 && speed[k - 1] <= v {
                k -= 1;
                left = left.min(speed[k]);
            }
            let mut right = v;
            let mut k = j;
            while k + 1 < n && speed[k + 1] <= v {
                k += 1;
                right = right.min(speed[k]);
            }
            if v - left.max(right) >= floor {
                count += 1;
            }
        }
        i = j + 1;
    }
    count
}

/// Peak speed (em per second) below which a stroke counts as still — a dot, where the pen goes
/// down and up without moving — and gives [`Kinematics`] neither speed peaks nor samples.
pub const STILL_SPEED: f64 = 1e-6;

/// Curvature (per em) below which a sample counts as straight in [`Kinematics`]: a radius of a
/// million em, a line to machine precision, whose `−log κ` is not a finite number to fit.
pub const STRAIGHT_CURVATURE: f64 = 1e-6;

/// The quality of motion of pen-down strokes, accumulated stroke by stroke in any unit of
/// length whose em is given: the speed peaks ([`speed_peaks`] of the speed by central
/// differences of the positions) and the speed–curvature power law ([`PowerLawFit`] over the
/// samples faster than 5 % of their stroke's peak speed, κ = |v × a| / |v|³ from the given
/// velocities and accelerations).
#[derive(Clone, Debug)]
pub struct Kinematics {
    em: f64,
    law: PowerLawFit,
    /// Speed peaks over all strokes.
    pub peaks: usize,
    /// Strokes added (still ones included).
    pub strokes: usize,
    /// The most peaks of one stroke divided by its targets, over the strokes added with
    /// [`Kinematics::add_planned`].
    pub peaks_per_target: f64,
}

impl Kinematics {
    /// An empty accumulator for lengths with `em` units to the em.
    pub fn new(em: f64) -> Self {
        Self {
            em,
            law: PowerLawFit::default(),
            peaks: 0,
            strokes: 0,
            peaks_per_target: 0.0,
        }
    }

    /// Adds one stroke sampled every `dt` seconds; returns its speed peaks.
    pub fn add(
        &mut self,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        accelerations: &[[f64; 2]],
        dt: f64,
    ) -> usize {
        self.strokes += 1;
        let speed = speeds(positions, dt);
        let top = speed.iter().copied().fold(0.0, f64::max);
        // (A NaN speed counts as still.)
        if top.partial_cmp(&(STILL_SPEED * self.em)) != Some(std::cmp::Ordering::Greater) {
            return 0;
        }
        let peaks = speed_peaks(&speed);
        self.peaks += peaks;
        let top = velocities
            .iter()
            .map(|v| ductus_maths::hypot(v[0], v[1]))
            .fold(0.0, f64::max);
        self.law.add(
            velocities,
            accelerations,
            0.05 * top,
            STRAIGHT_CURVATURE / self.em,
        );
        peaks
    }

    /// [`Kinematics::add`] for a stroke planned with `targets` targets: also keeps the largest
    /// ratio of peaks to targets.
    pub fn add_planned(
        &mut self,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        accelerations: &[[f64; 2]],
        dt: f64,
        targets: usize,
    ) -> usize {
        let peaks = self.add(positions, velocities, accelerations, dt);
        if targets > 0 {
            self.peaks_per_target = self.peaks_per_target.max(peaks as f64 / targets as f64);
        }
        peaks
    }

    /// The power law over every sample added, when there are enough.
    pub fn power_law(&self) -> Option<PowerLaw> {
        self.law.fit()
    }
}

/// The symmetric mean closest-point distance between two polylines: the mean over the vertices
/// of each of their distance to the other, averaged over the two directions (infinite when
/// either is empty). The Hausdorff distance ([`hausdorff`]) is the largest of these distances;
/// this is the typical one.
pub fn mean_distance(a: &[Point], b: &[Point]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    let one_way = |from: &[Point], to: &[Point]| {
        let index = PolylineIndex::new(to);
        from.iter().map(|p| index.distance(*p)).sum::<f64>() / from.len() as f64
    };
    0.5 * (one_way(a, b) + one_way(b, a))
}

/// A similarity transform of the plane: `p ↦ scale · R(angle) · p + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity {
    /// Uniform scale.
    pub scale: f64,
    /// Rotation, radians, counter-clockwise.
    pub angle: f64,
    /// Translation, applied after scaling and rotating.
    pub translation: kurbo::Vec2,
}

impl Similarity {
    /// The identity.
    pub const IDENTITY: Similarity = Similarity {
        scale: 1.0,
        angle: 0.0,
        translation: kurbo::Vec2::ZERO,
    };

    /// The image of `p`.
    pub fn apply(&self, p: Point) -> Point {
        let (s, c) = ductus_maths::sin_cos(self.angle);
        Point::new(
            self.scale * (c * p.x - s * p.y) + self.translation.x,
            self.scale * (s * p.x + c * p.y) + self.translation.y,
        )
    }
}

/// Iterations of [`fit_similarity`] at most, from each start.
const SIMILARITY_ITERATIONS: usize = 100;

/// Starting rotations of [`fit_similarity`] (radians): closest-point iterations find the nearest
/// local optimum, and a tilt of a few tenths of a radian is already far for them.
const SIMILARITY_STARTS: [f64; 5] = [-0.5, -0.25, 0.0, 0.25, 0.5];

/// The similarity that best maps the drawing `moving` onto `fixed` (both point samples of a
/// drawing): iterative closest points, each step the least-squares similarity (Umeyama's closed
/// form) between every point and its nearest neighbour in the other set, both ways, started from
/// matching centroids and spreads at a few rotations ([`SIMILARITY_STARTS`]); the best result
/// (least mean squared distance) wins. The symmetric correspondences keep a part of one drawing
/// from collapsing onto a part of the other.
pub fn fit_similarity(moving: &[Point], fixed: &[Point]) -> Similarity {
    if moving.is_empty() || fixed.is_empty() {
        return Similarity::IDENTITY;
    }
    SIMILARITY_STARTS
        .iter()
        .map(|&angle| closest_points(moving, fixed, angle))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(Similarity::IDENTITY, |(t, _)| t)
}

/// Closest-point iterations from rotation `angle`: the similarity and its mean squared distance.
fn closest_points(moving: &[Point], fixed: &[Point], angle: f64) -> (Similarity, f64) {
    let centroid = |ps: &[Point]| {
        let n = ps.len() as f64;
        let (x, y) = ps.iter().fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
        Point::new(x / n, y / n)
    };
    let spread = |ps: &[Point], c: Point| {
        (ps.iter().map(|p| p.distance_squared(c)).sum::<f64>() / ps.len() as f64).sqrt()
    };
    let (cm, cf) = (centroid(moving), centroid(fixed));
    let (sm, sf) = (spread(moving, cm), spread(fixed, cf));
    let scale = if sm > 0.0 && sf > 0.0 { sf / sm } else { 1.0 };
    let turned = Similarity {
        scale,
        angle,
        translation: kurbo::Vec2::ZERO,
    }
    .apply(cm);
    let mut t = Similarity {
        scale,
        angle,
        translation: cf - turned,
    };
    let mut last = f64::INFINITY;
    for _ in 0..SIMILARITY_ITERATIONS {
        let moved: Vec<Point> = moving.iter().map(|&p| t.apply(p)).collect();
        let mut pairs: Vec<(Point, Point)> = Vec::with_capacity(moving.len() + fixed.len());
        let mut error = 0.0;
        for (p, q) in moving.iter().zip(&moved) {
            let (n, d) = nearest(*q, fixed);
            pairs.push((*p, n));
            error += d;
        }
        for f in fixed {
            let (i, d) = nearest_index(*f, &moved);
            pairs.push((moving[i], *f));
            error += d;
        }
        t = umeyama(&pairs).unwrap_or(t);
        if (last - error).abs() <= 1e-12 * last.max(1.0) {
            break;
        }
        last = error;
    }
    let moved: Vec<Point> = moving.iter().map(|&p| t.apply(p)).collect();
    let error = moved.iter().map(|&q| nearest(q, fixed).1).sum::<f64>()
        + fixed
            .iter()
            .map(|&f| nearest_index(f, &moved).1)
            .sum::<f64>();
    (t, error / (moving.len() + fixed.len()) as f64)
}

/// The least-squares similarity mapping the first point of each pair onto the second.
fn umeyama(pairs: &[(Point, Point)]) -> Option<Similarity> {
    let n = pairs.len() as f64;
    if pairs.is_empty() {
        return None;
    }
    let (mut ax, mut ay, mut bx, mut by) = (0.0, 0.0, 0.0, 0.0);
    for (a, b) in pairs {
        ax += a.x;
        ay += a.y;
        bx += b.x;
        by += b.y;
    }
    let (ca, cb) = (Point::new(ax / n, ay / n), Point::new(bx / n, by / n));
    // Σ b'·a' (dot) and Σ a' × b' (cross) give the rotation; Σ |a'|² the scale.
    let (mut dot, mut cross, mut var) = (0.0, 0.0, 0.0);
    for (a, b) in pairs {
        let (a, b) = (*a - ca, *b - cb);
        dot += a.x * b.x + a.y * b.y;
        cross += a.x * b.y - a.y * b.x;
        var += a.hypot2();
    }
    if var <= 0.0 {
        return None;
    }
    let angle = ductus_maths::atan2(cross, dot);
    let scale = ductus_maths::hypot(dot, cross) / var;
    let rotated = Similarity {
        scale,
        angle,
        translation: kurbo::Vec2::ZERO,
    }
    .apply(ca);
    Some(Similarity {
        scale,
        angle,
        translation: cb - rotated,
    })
}

fn nearest(p: Point, to: &[Point]) -> (Point, f64) {
    let (i, d) = nearest_index(p, to);
    (to[i], d)
}

fn nearest_index(p: Point, to: &[Point]) -> (usize, f64) {
    let mut best = (0, f64::INFINITY);
    for (i, q) in to.iter().enumerate() {
        let d = p.distance_squared(*q);
        if d < best.1 {
            best = (i, d);
        }
    }
    best
}

/// The symmetric Hausdorff distance between two point sets (infinite if either is empty).
pub fn point_hausdorff(a: &[Point], b: &[Point]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    let one_way = |from: &[Point], to: &[Point]| {
        from.iter()
            .map(|p| nearest_index(*p, to).1)
            .fold(0.0, f64::max)
            .sqrt()
    };
    one_way(a, b).max(one_way(b, a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hausdorff_of_offset_segments_is_the_offset() {
        let a = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let b = [
            Point::new(0.0, 0.5),
            Point::new(5.0, 0.5),
            Point::new(10.0, 0.5),
        ];
        assert!((hausdorff(&a, &b) - 0.5).abs() < 1e-12);
        // A longer polyline is far from the shorter one at its end.
        let c = [Point::new(0.0, 0.0), Point::new(12.0, 0.0)];
        assert!((hausdorff(&a, &c) - 2.0).abs() < 1e-12);
        assert!((directed(&a, &c)).abs() < 1e-12);
        assert!(hausdorff(&a, &[]).is_infinite());
    }

    /// The grid index gives exactly the brute-force distance, inside and outside the polyline's
    /// box.
    #[test]
    fn index_matches_brute_force() {
        let spiral: Vec<Point> = (0..400)
            .map(|k| {
                let t = k as f64 * 0.05;
                Point::new(
                    (1.0 + 0.1 * t) * ductus_maths::cos(t),
                    (1.0 + 0.1 * t) * ductus_maths::sin(t),
                )
            })
            .collect();
        let index = PolylineIndex::new(&spiral);
        for k in 0..2000 {
            let t = k as f64 * 0.37;
            let p = Point::new(
                6.0 * ductus_maths::sin(t * 1.3) + 0.5 * ductus_maths::cos(t),
                6.0 * ductus_maths::cos(t * 0.7),
            );
            let fast = index.distance(p);
            let slow = distance_to_polyline(p, &spiral);
            assert!((fast - slow).abs() <= 1e-12, "{p:?}: {fast} vs {slow}");
        }
        let far = Point::new(100.0, -50.0);
        assert!((index.distance(far) - distance_to_polyline(far, &spiral)).abs() <= 1e-12);
    }

    /// `farthest` gives what the loop over every point gives — the first point farther than
    /// all before it and than the floor, and its distance, to the bit — for paths that wander
    /// near and far, with floors below, within and above their distances.
    #[test]
    fn farthest_is_the_loop_over_every_point() {
        let curve: Vec<Point> = (0..300)
            .map(|k| {
                let t = k as f64 * 0.02;
                Point::new(t, ductus_maths::sin(2.0 * t) * 0.3)
            })
            .collect();
        let index = PolylineIndex::new(&curve);
        for case in 0..40 {
            let w = 0.5 + case as f64 * 0.17;
            let points: Vec<Point> = (0..(50 + case * 13))
                .map(|k| {
                    let t = k as f64 * 0.011 * w;
                    Point::new(
                        t,
                        ductus_maths::sin(2.0 * t) * 0.3
                            + 0.05 * ductus_maths::powi(ductus_maths::sin(w * 7.0 * t), 3),
                    )
                })
                .collect();
            for floor in [0.0, 0.01, 0.03, 1.0] {
                let mut expected: Option<(usize, f64)> = None;
                for (i, p) in points.iter().enumerate() {
                    let d = index.distance(*p);
                    if d > expected.map_or(floor, |e| e.1) {
                        expected = Some((i, d));
                    }
                }
                let found = index.farthest(&points, floor);
                assert_eq!(
                    found.map(|(i, d)| (i, d.to_bits())),
                    expected.map(|(i, d)| (i, d.to_bits())),
                    "case {case}, floor {floor}"
                );
            }
        }
        assert_eq!(index.farthest(&[], 0.0), None);
    }

    /// The index's distance to one segment is kurbo's to the bit, for segments of every
    /// direction and for a segment that is a point.
    #[test]
    fn segment_distance_is_kurbos() {
        for k in 0..500 {
            let t = k as f64 * 0.61;
            let a = Point::new(ductus_maths::sin(t), ductus_maths::cos(1.7 * t));
            let b = if k % 7 == 0 {
                a
            } else {
                Point::new(ductus_maths::cos(0.3 * t) * 2.0, ductus_maths::sin(2.3 * t))
            };
            let p = Point::new(
                ductus_maths::cos(1.1 * t) * 1.5,
                ductus_maths::sin(0.9 * t) * 1.5,
            );
            let direction = b - a;
            let segment = Segment {
                start: a,
                direction,
                length2: direction.hypot2(),
                point: a == b,
            };
            let fast = segment_distance2(&segment, p).sqrt();
            let slow = distance_to_polyline(p, &[a, b]);
            assert_eq!(fast.to_bits(), slow.to_bits(), "{a:?} {b:?} {p:?}");
        }
    }

    /// An ellipse traced with the harmonic parametrisation obeys the power law with β = 1/3
    /// exactly (Lacquaniti et al. 1983).
    #[test]
    fn harmonic_ellipse_has_beta_one_third() {
        let (a, b, w) = (3.0, 1.0, 2.0);
        let (mut v, mut acc) = (Vec::new(), Vec::new());
        for k in 0..1000 {
            let t = k as f64 * 0.00628;
            v.push([
                -a * w * ductus_maths::sin(w * t),
                b * w * ductus_maths::cos(w * t),
            ]);
            acc.push([
                -a * w * w * ductus_maths::cos(w * t),
                -b * w * w * ductus_maths::sin(w * t),
            ]);
        }
        let mut fit = PowerLawFit::default();
        fit.add(&v, &acc, 1e-9, 1e-9);
        let law = fit.fit().unwrap();
        assert!((law.beta - 1.0 / 3.0).abs() < 1e-9, "{law:?}");
        assert!(law.r_squared > 0.999_999);
        // A circle at constant speed has no curvature spread: no fit.
        let mut flat = PowerLawFit::default();
        flat.add(
            &[[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]],
            &[[0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]],
            0.0,
            0.0,
        );
        assert!(flat.fit().is_none());
    }

    /// A drawing moved by a known similarity is mapped back onto itself: the fit recovers the
    /// transform and leaves no distance.
    #[test]
    fn similarity_fit_recovers_a_known_transform() {
        // An asymmetric drawing: an L with a dot.
        let mut drawing: Vec<Point> = (0..=20).map(|i| Point::new(0.0, i as f64 * 0.05)).collect();
        drawing.extend((1..=10).map(|i| Point::new(i as f64 * 0.05, 0.0)));
        drawing.push(Point::new(0.4, 0.8));
        let truth = Similarity {
            scale: 1.3,
            angle: 0.2,
            translation: kurbo::Vec2::new(0.5, -0.25),
        };
        let moved: Vec<Point> = drawing.iter().map(|&p| truth.apply(p)).collect();
        assert!(point_hausdorff(&drawing, &moved) > 0.3);
        let fit = fit_similarity(&drawing, &moved);
        assert!((fit.scale - 1.3).abs() < 1e-6, "{fit:?}");
        assert!((fit.angle - 0.2).abs() < 1e-6, "{fit:?}");
        let back: Vec<Point> = drawing.iter().map(|&p| fit.apply(p)).collect();
        assert!(point_hausdorff(&back, &moved) < 1e-6);
        assert_eq!(point_hausdorff(&[], &moved), f64::INFINITY);
        assert_eq!(fit_similarity(&[], &moved), Similarity::IDENTITY);
    }
}
