//! Ramer–Douglas–Peucker polyline simplification, iterative.

/// The points of `points` that Ramer–Douglas–Peucker keeps at `tolerance` (mm, or whatever unit
/// the points are in), in order.
///
/// The first and the last point are always kept. A point is dropped only when its distance to
/// the *segment* (not the infinite line) joining the kept points around it is below
/// `tolerance`, so the simplified polyline stays within `tolerance` of every input point, and
/// a pen that turns back on itself keeps its turning point. A `tolerance` of 0 (or negative, or
/// NaN) keeps every point.
///
/// The algorithm runs on an explicit stack: a million points cost no recursion depth. Its time
/// is O(n log n) on curves such as handwriting and O(n²) in the worst case (a zig-zag whose
/// amplitude grows along it). Points are expected finite; NaN coordinates give an unspecified
/// selection of points, never a panic.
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

/// Reusable buffers of [`kept_indices`]: the stack of ranges and the kept indices.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    stack: Vec<(usize, usize)>,
    /// The points' x and y apart, so that distances are computed several at a time.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// The indices kept by the last call, increasing.
    pub(crate) kept: Vec<usize>,
}

/// Fills `scratch.kept` with the indices that RDP keeps, increasing.
pub(crate) fn kept_indices(points: &[[f64; 2]], tolerance: f64, scratch: &mut Scratch) {
    scratch.kept.clear();
    scratch.stack.clear();
    let n = points.len();
    // NaN is not greater than 0 either.
    if n <= 2 || tolerance.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        scratch.kept.extend(0..n);
        return;
    }
    let tolerance2 = tolerance * tolerance;
    scratch.xs.clear();
    scratch.ys.clear();
    scratch.xs.extend(points.iter().map(|p| p[0]));
    scratch.ys.extend(points.iter().map(|p| p[1]));
    scratch.stack.push((0, n - 1));
    // Depth-first, left range before right: ranges are finished in order of their start, so the
    // kept indices come out sorted.
    while let Some((a, b)) = scratch.stack.pop() {
        match farthest(&scratch.xs[a..=b], &scratch.ys[a..=b]) {
            Some((m, d2)) if d2 >= tolerance2 => {
                scratch.stack.push((a + m, b));
                scratch.stack.push((a, a + m));
            }
            _ => scratch.kept.push(a),
        }
    }
    scratch.kept.push(n - 1);
}

/// The interior point of the polyline (`xs`, `ys`) farthest from the segment joining its ends,
/// and its squared distance to it (to the first point when the ends coincide); `None` without
/// interior points or when every distance is NaN. The first such point when several are
/// equally far.
///
/// One pass in four independent lanes over coordinates stored apart, which the compiler turns
/// into vector arithmetic: the simplification is most of a plotter file's writing time.
fn farthest(xs: &[f64], ys: &[f64]) -> Option<(usize, f64)> {
    let n = xs.len().min(ys.len());
    let inner = 1..n.checked_sub(1)?;
    let (ax, ay) = (*xs.first()?, *ys.first()?);
    let (dx, dy) = (xs[n - 1] - ax, ys[n - 1] - ay);
    let len2 = dx * dx + dy * dy;
    // One division per range, not per point.
    let inverse = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
    let distance2 = |x: f64, y: f64| {
        let (px, py) = (x - ax, y - ay);
        // The projection onto the segment, as a fraction of it, clamped to its ends.
        let t = ((px * dx + py * dy) * inverse).clamp(0.0, 1.0);
        let (ex, ey) = (px - t * dx, py - t * dy);
        ex * ex + ey * ey
    };
    let (xs, ys) = (&xs[inner.clone()], &ys[inner]);
    // `if d > m` keeps the lane's value when `d` is NaN, as a single running maximum would;
    // each lane keeps the first index of its maximum.
    const LANES: usize = 4;
    let (mut lanes, mut at) = ([-1.0f64; LANES], [0usize; LANES]);
    let whole = xs.len() / LANES * LANES;
    for base in (0..whole).step_by(LANES) {
        let (x, y) = (&xs[base..base + LANES], &ys[base..base + LANES]);
        for k in 0..LANES {
            let d = distance2(x[k], y[k]);
            let better = d > lanes[k];
            lanes[k] = if better { d } else { lanes[k] };
            at[k] = if better { base + k } else { at[k] };
        }
    }
    for (k, i) in (whole..xs.len()).enumerate() {
        let d = distance2(xs[i], ys[i]);
        if d > lanes[k] {
            lanes[k] = d;
            at[k] = i;
        }
    }
    // The largest lane, the first point on ties.
    let mut best: Option<(usize, f64)> = None;
    for (&d, &i) in lanes.iter().zip(&at) {
        if d >= 0.0 && best.is_none_or(|(j, m)| d > m || (d == m && i < j)) {
            best = Some((i, d));
        }
    }
    best.map(|(i, d)| (i + 1, d))
}
