//! Measures of a regenerated movement: distance to its source and the speed–curvature law.

use kurbo::{Line, ParamCurveNearest, Point};

/// The symmetric Hausdorff distance between two polylines (every vertex of each to the segments
/// of the other). Empty polylines are infinitely far from anything; a single point is a polyline
/// of one vertex.
pub fn hausdorff(a: &[Point], b: &[Point]) -> f64 {
    directed(a, b).max(directed(b, a))
}

/// The largest distance from a vertex of `from` to the polyline `to`.
pub fn directed(from: &[Point], to: &[Point]) -> f64 {
    from.iter()
        .map(|&p| distance_to_polyline(p, to))
        .fold(0.0, f64::max)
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
            let speed = v[0].hypot(v[1]);
            if !(speed > min_speed) {
                continue;
            }
            let curvature = (v[0] * a[1] - v[1] * a[0]).abs() / speed.powi(3);
            if !(curvature > min_curvature && curvature.is_finite()) {
                continue;
            }
            let (x, y) = (curvature.ln(), speed.ln());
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

    /// An ellipse traced with the harmonic parametrisation obeys the power law with β = 1/3
    /// exactly (Lacquaniti et al. 1983).
    #[test]
    fn harmonic_ellipse_has_beta_one_third() {
        let (a, b, w) = (3.0, 1.0, 2.0);
        let (mut v, mut acc) = (Vec::new(), Vec::new());
        for k in 0..1000 {
            let t = k as f64 * 0.00628;
            v.push([-a * w * (w * t).sin(), b * w * (w * t).cos()]);
            acc.push([-a * w * w * (w * t).cos(), -b * w * w * (w * t).sin()]);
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
}
