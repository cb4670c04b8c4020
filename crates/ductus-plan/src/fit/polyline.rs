//! Pen paths as arclength-parametrised polylines, and their curvature.

use kurbo::{BezPath, PathEl, Point, Vec2};

/// Flattening tolerance relative to the em: far below anything visible.
const FLATTEN_TOLERANCE: f64 = 1e-4;

/// A polyline with its cumulative arclength.
#[derive(Clone, Debug)]
pub(crate) struct Polyline {
    pub(crate) points: Vec<Point>,
    pub(crate) arclength: Vec<f64>,
}

impl Polyline {
    /// Flattens one subpath (scaled by `scale`); a `ClosePath` returns to the start.
    pub(crate) fn from_path(path: &BezPath, scale: f64) -> Self {
        let mut points: Vec<Point> = Vec::new();
        let mut start = None;
        kurbo::flatten(path.iter(), FLATTEN_TOLERANCE / scale, |el| match el {
            PathEl::MoveTo(p) if start.is_none() => {
                start = Some(p);
                points.push(p);
            }
            PathEl::LineTo(p) => points.push(p),
            PathEl::ClosePath => {
                if let Some(s) = start {
                    points.push(s);
                }
            }
            _ => {}
        });
        let points: Vec<Point> = points
            .into_iter()
            .filter(|p| p.x.is_finite() && p.y.is_finite())
            .map(|p| Point::new(p.x * scale, p.y * scale))
            .collect();
        Self::new(points)
    }

    /// A polyline through `points` (consecutive duplicates removed).
    pub(crate) fn new(mut points: Vec<Point>) -> Self {
        points.dedup_by(|a, b| a.distance(*b) < 1e-12);
        let mut arclength = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s += p.distance(points[i - 1]);
            }
            arclength.push(s);
        }
        Self { points, arclength }
    }

    /// Total length.
    pub(crate) fn length(&self) -> f64 {
        self.arclength.last().copied().unwrap_or(0.0)
    }

    /// The point at arclength `s` (clamped to the ends).
    pub(crate) fn at(&self, s: f64) -> Point {
        match self.points.len() {
            0 => Point::ZERO,
            1 => self.points[0],
            n => {
                let i = self.arclength.partition_point(|&a| a <= s).clamp(1, n - 1);
                let (s0, s1) = (self.arclength[i - 1], self.arclength[i]);
                let f = if s1 > s0 {
                    ((s - s0) / (s1 - s0)).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                self.points[i - 1].lerp(self.points[i], f)
            }
        }
    }

    /// `count ≥ 2` points at equal arclength spacing, both ends included.
    pub(crate) fn resample(&self, count: usize) -> Vec<Point> {
        let length = self.length();
        (0..count)
            .map(|k| self.at(length * k as f64 / (count - 1) as f64))
            .collect()
    }
}

/// Signed curvature at equally spaced samples (`spacing` apart): the turning angle at each
/// interior sample over the spacing, smoothed with a Gaussian of standard deviation `smoothing`
/// (arclength), so that the corners of a polyline font become peaks of finite height.
pub(crate) fn curvature(samples: &[Point], spacing: f64, smoothing: f64) -> Vec<f64> {
    let n = samples.len();
    let mut raw = vec![0.0; n];
    for k in 1..n.saturating_sub(1) {
        let (u, v) = (samples[k] - samples[k - 1], samples[k + 1] - samples[k]);
        if u.hypot() > 0.0 && v.hypot() > 0.0 {
            raw[k] = ductus_maths::atan2(u.cross(v), u.dot(v)) / spacing;
        }
    }
    gaussian_smooth(&raw, smoothing / spacing)
}

/// The points smoothed with a Gaussian of `sigma` samples, the ends kept: beyond each end the
/// path continues as its point reflection through the end (`2p₀ − pⱼ`), so that the ends stay
/// where they are and the path keeps its direction there.
pub(crate) fn smooth_points(points: &[Point], sigma: f64) -> Vec<Point> {
    let n = points.len();
    if sigma < 0.5 || n < 3 {
        return points.to_vec();
    }
    let radius = (3.0 * sigma).ceil() as isize;
    let kernel: Vec<f64> = (-radius..=radius)
        .map(|j| ductus_maths::exp(-ductus_maths::powi(j as f64, 2) / (2.0 * sigma * sigma)))
        .collect();
    let total: f64 = kernel.iter().sum();
    let last = n as isize - 1;
    let at = |i: isize| -> Vec2 {
        if i < 0 {
            let j = (-i).min(last) as usize;
            (points[0] + (points[0] - points[j])).to_vec2()
        } else if i > last {
            let j = (2 * last - i).max(0) as usize;
            (points[n - 1] + (points[n - 1] - points[j])).to_vec2()
        } else {
            points[i as usize].to_vec2()
        }
    };
    let mut out: Vec<Point> = (0..n as isize)
        .map(|k| {
            let mut sum = Vec2::ZERO;
            for (j, w) in (-radius..=radius).zip(&kernel) {
                sum += at(k + j) * *w;
            }
            (sum / total).to_point()
        })
        .collect();
    out[0] = points[0];
    out[n - 1] = points[n - 1];
    out
}

/// Smooths with a Gaussian of `sigma` samples, renormalised at the ends.
pub(crate) fn gaussian_smooth(values: &[f64], sigma: f64) -> Vec<f64> {
    if sigma < 0.5 {
        return values.to_vec();
    }
    let radius = (3.0 * sigma).ceil() as isize;
    let kernel: Vec<f64> = (-radius..=radius)
        .map(|j| ductus_maths::exp(-ductus_maths::powi(j as f64, 2) / (2.0 * sigma * sigma)))
        .collect();
    let n = values.len() as isize;
    (0..n)
        .map(|k| {
            let (mut sum, mut weight) = (0.0, 0.0);
            for (j, w) in (-radius..=radius).zip(&kernel) {
                let i = k + j;
                if (0..n).contains(&i) {
                    sum += w * values[i as usize];
                    weight += w;
                }
            }
            sum / weight
        })
        .collect()
}

/// Unit tangent of equally spaced samples at index `k` (central difference, one-sided at the
/// ends); `(1, 0)` where the samples coincide.
pub(crate) fn tangent(samples: &[Point], k: usize) -> Vec2 {
    let n = samples.len();
    if n < 2 {
        return Vec2::new(1.0, 0.0);
    }
    let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
    let d = samples[b] - samples[a];
    if d.hypot() > 0.0 {
        d / d.hypot()
    } else {
        Vec2::new(1.0, 0.0)
    }
}

/// Smoothing of the path of a source, em: half the median length of the segments next to the
/// polyline's moderate corners (3°–60°), clamped to 0.004–0.03 em, where the source is a coarse
/// polyline — a curve drawn as a few straight segments, such as the integer grid of a Hershey
/// glyph, whose corners are not the letter's — and 0.004 em otherwise (a flattened curve turns
/// by much less than 3° at a vertex).
pub(crate) fn source_smoothing(points: &[Point]) -> f64 {
    const LOW: f64 = 0.004;
    const HIGH: f64 = 0.03;
    let mut lengths = Vec::new();
    for w in points.windows(3) {
        let (u, v) = (w[1] - w[0], w[2] - w[1]);
        let (lu, lv) = (u.hypot(), v.hypot());
        if lu == 0.0 || lv == 0.0 {
            continue;
        }
        let turn = ductus_maths::atan2(u.cross(v), u.dot(v)).abs().to_degrees();
        if (3.0..=60.0).contains(&turn) {
            lengths.push(lu);
            lengths.push(lv);
        }
    }
    if lengths.len() < 6 {
        return LOW;
    }
    lengths.sort_by(f64::total_cmp);
    (0.5 * lengths[lengths.len() / 2]).clamp(LOW, HIGH)
}
