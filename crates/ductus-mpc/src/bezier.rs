//! Mimicking cubic Bézier curves [4.3]: (a) keypoints with the curve's velocities, which an order-2
//! system reproduces exactly [Fig. 6a]; (b) stepwise isotropic Gaussians at the control points,
//! which stay smooth under any displacement of the points [Fig. 7–8].

use crate::error::{Error, Result, check_finite};
use crate::interpolation::{Interpolation, Keypoint};
use crate::minimal_intervention::MinimalIntervention;
use crate::system::LinearSystem;
use crate::target::{GaussianTarget, check_positive};

/// A piecewise cubic Bézier curve in D dimensions: `3k + 1` control points
/// `p₀ c₁ c₂ p₁ c₃ c₄ p₂ …` for `k` segments.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicBezierPath {
    dim: usize,
    points: Vec<f64>,
}

impl CubicBezierPath {
    /// A path from `3k + 1` points of `dim` components each, concatenated.
    pub fn new(dim: usize, points: Vec<f64>) -> Result<Self> {
        if dim == 0
            || !points.len().is_multiple_of(dim)
            || (points.len() / dim) < 4
            || !(points.len() / dim - 1).is_multiple_of(3)
        {
            return Err(Error::DimensionMismatch {
                what: "Bézier control points".into(),
                expected: format!("3k + 1 points (k ≥ 1) of {dim} components"),
                found: format!("{} values", points.len()),
            });
        }
        check_finite(&points, || "Bézier control points".into())?;
        Ok(Self { dim, points })
    }

    /// Number of components per point.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of cubic segments.
    pub fn segments(&self) -> usize {
        (self.points.len() / self.dim - 1) / 3
    }

    /// Number of control points.
    pub fn len(&self) -> usize {
        self.points.len() / self.dim
    }

    /// Whether the path has no points (never true for a constructed path).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Control point `i`.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }

    /// Moves control point `i` to `p`.
    pub fn set_point(&mut self, i: usize, p: &[f64]) {
        self.points[i * self.dim..(i + 1) * self.dim].copy_from_slice(p);
    }

    /// Whether control point `i` lies on the curve (a segment end).
    pub fn is_on_curve(i: usize) -> bool {
        i.is_multiple_of(3)
    }

    /// The point of segment `s` at parameter `tau ∈ [0, 1]`.
    pub fn eval(&self, s: usize, tau: f64) -> Vec<f64> {
        let u = 1.0 - tau;
        let w = [
            u * u * u,
            3.0 * u * u * tau,
            3.0 * u * tau * tau,
            tau * tau * tau,
        ];
        self.combine(s, &w)
    }

    /// The derivative `dB/dτ` of segment `s` at `tau`.
    pub fn derivative(&self, s: usize, tau: f64) -> Vec<f64> {
        let u = 1.0 - tau;
        let w = [
            -3.0 * u * u,
            3.0 * u * u - 6.0 * u * tau,
            6.0 * u * tau - 3.0 * tau * tau,
            3.0 * tau * tau,
        ];
        self.combine(s, &w)
    }

    fn combine(&self, s: usize, w: &[f64; 4]) -> Vec<f64> {
        let mut out = vec![0.0; self.dim];
        for (k, wk) in w.iter().enumerate() {
            for (o, p) in out.iter_mut().zip(self.point(3 * s + k)) {
                *o += wk * p;
            }
        }
        out
    }

    /// Keypoints for method (a): each segment takes `steps_per_segment` steps of `system`; every
    /// segment end is a keypoint with its position and velocity `B'(τ)/T_seg` (where two segments
    /// meet with different tangents the two velocities are averaged). Needs an order ≥ 2 system;
    /// the problem has `segments · steps_per_segment + 1` steps.
    pub fn keypoints(
        &self,
        system: &LinearSystem,
        steps_per_segment: usize,
    ) -> Result<Interpolation> {
        if system.position_dim() != self.dim {
            return Err(Error::DimensionMismatch {
                what: "Bézier path".into(),
                expected: format!("{} dimensions", system.position_dim()),
                found: self.dim.to_string(),
            });
        }
        if system.derivative_blocks().is_none_or(|b| b < 2) {
            return Err(Error::InvalidParameter {
                name: "system",
                reason: "Bézier keypoints carry velocities: the system needs order 2 or more"
                    .into(),
            });
        }
        if steps_per_segment < 2 {
            return Err(Error::InvalidParameter {
                name: "steps per segment",
                reason: format!("must be at least 2, got {steps_per_segment}"),
            });
        }
        let segment_time = steps_per_segment as f64 * system.dt();
        let k = self.segments();
        let keypoints = (0..=k)
            .map(|j| {
                let incoming = (j > 0).then(|| self.derivative(j - 1, 1.0));
                let outgoing = (j < k).then(|| self.derivative(j, 0.0));
                let tangent: Vec<f64> = match (incoming, outgoing) {
                    (Some(a), Some(b)) => a.iter().zip(&b).map(|(a, b)| 0.5 * (a + b)).collect(),
                    (Some(a), None) | (None, Some(a)) => a,
                    (None, None) => unreachable!("a path has at least one segment"),
                };
                let mut values = self.point(3 * j).to_vec();
                values.extend(tangent.iter().map(|v| v / segment_time));
                Keypoint::with_derivatives(j * steps_per_segment, values)
            })
            .collect();
        Ok(Interpolation::new(keypoints))
    }

    /// Method (b): one isotropic Gaussian per control point, with standard deviation `on_curve`
    /// at segment ends and the larger `off_curve` at the inner control points, in stepwise order.
    pub fn gaussians(&self, on_curve: f64, off_curve: f64) -> Result<MinimalIntervention> {
        check_positive(on_curve, "on-curve standard deviation")?;
        check_positive(off_curve, "off-curve standard deviation")?;
        let targets = (0..self.len())
            .map(|i| {
                let std = if Self::is_on_curve(i) {
                    on_curve
                } else {
                    off_curve
                };
                GaussianTarget::isotropic(self.point(i).to_vec(), std * std)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(MinimalIntervention::new(targets))
    }
}
