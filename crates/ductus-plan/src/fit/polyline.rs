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
            raw[k] = u.cross(v).atan2(u.dot(v)) / spacing;
        }
    }
    gaussian_smooth(&raw, smoothing / spacing)
}

/// Smooths with a Gaussian of `sigma` samples, renormalised at the ends.
pub(crate) fn gaussian_smooth(values: &[f64], sigma: f64) -> Vec<f64> {
    if sigma < 0.5 {
        return values.to_vec();
    }
    let radius = (3.0 * sigma).ceil() as isize;
    let kernel: Vec<f64> = (-radius..=radius)
        .map(|j| (-(j as f64).powi(2) / (2.0 * sigma * sigma)).exp())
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
