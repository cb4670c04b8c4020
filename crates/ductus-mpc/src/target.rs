//! Gaussian targets [4.1] and the sensor that says which state components they constrain [eq. 5].

use crate::error::{Error, Result, check_finite};
use crate::matrix::Matrix;
use crate::system::LinearSystem;

/// A Gaussian target `N(μ, Σ)` over the sensed components of the state (positions, and optionally
/// derivatives, in sensor order).
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianTarget {
    mean: Vec<f64>,
    covariance: Matrix,
    precision: Matrix,
}

impl GaussianTarget {
    /// A target with mean `mean` and covariance `covariance` (symmetric positive definite).
    pub fn new(mean: Vec<f64>, covariance: Matrix) -> Result<Self> {
        check_finite(&mean, || "target mean".into())?;
        covariance.check_spd(mean.len(), || "target covariance".into())?;
        let precision = covariance
            .spd_inverse()
            .ok_or_else(|| Error::NotPositiveDefinite {
                what: "target covariance".into(),
            })?;
        Ok(Self {
            mean,
            covariance,
            precision,
        })
    }

    /// An isotropic target `N(μ, v·I)`.
    pub fn isotropic(mean: Vec<f64>, variance: f64) -> Result<Self> {
        check_positive(variance, "target variance")?;
        let n = mean.len();
        Self::new(mean, Matrix::scaled_identity(n, variance))
    }

    /// A planar target whose one-standard-deviation ellipse has full axis lengths `a` (major, at
    /// angle `theta` radians from the x axis) and `b` [eq. 8–9]: `Σ = Θ S² Θᵀ`, `S = diag(a/2, b/2)`.
    pub fn ellipse(mean: [f64; 2], theta: f64, a: f64, b: f64) -> Result<Self> {
        Self::new(mean.to_vec(), ellipse_covariance(theta, a, b)?)
    }

    /// The mean μ.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The covariance Σ.
    pub fn covariance(&self) -> &Matrix {
        &self.covariance
    }

    /// The precision Σ⁻¹.
    pub fn precision(&self) -> &Matrix {
        &self.precision
    }
}

/// The covariance `Θ S² Θᵀ` of an ellipse with full axis lengths `a`, `b` and angle `theta`
/// [eq. 8–9]; the semi-axes `a/2`, `b/2` are one standard deviation.
pub fn ellipse_covariance(theta: f64, a: f64, b: f64) -> Result<Matrix> {
    if !theta.is_finite() {
        return Err(Error::NotFinite {
            what: "ellipse angle".into(),
        });
    }
    check_positive(a, "ellipse axis a")?;
    check_positive(b, "ellipse axis b")?;
    let (s, c) = ductus_maths::sin_cos(theta);
    let (va, vb) = (
        ductus_maths::powi(a / 2.0, 2),
        ductus_maths::powi(b / 2.0, 2),
    );
    Matrix::from_rows(&[
        [c * c * va + s * s * vb, c * s * (va - vb)],
        [c * s * (va - vb), s * s * va + c * c * vb],
    ])
}

/// The one-σ ellipse of a 2 × 2 covariance, the inverse of [`ellipse_covariance`]: the angle
/// of the major axis (radians, from +x towards +y, within (−π/2, π/2]) and the standard
/// deviations along the major and minor axes — the square roots of the eigenvalues, a negative
/// one (rounding of a singular matrix) taken as 0. The off-diagonal is the mean of the two
/// entries. The writer's target perturbations and the plan previews use it (ductus-render,
/// which does not depend on this crate, has its own `figure::ellipse_axes` with the same
/// arithmetic).
pub fn covariance_ellipse(covariance: [[f64; 2]; 2]) -> (f64, f64, f64) {
    let [[xx, xy1], [xy2, yy]] = covariance;
    let xy = 0.5 * (xy1 + xy2);
    let theta = 0.5 * ductus_maths::atan2(2.0 * xy, xx - yy);
    let mid = 0.5 * (xx + yy);
    let half = (0.25 * (xx - yy) * (xx - yy) + xy * xy).sqrt();
    (
        theta,
        (mid + half).max(0.0).sqrt(),
        (mid - half).max(0.0).sqrt(),
    )
}

pub(crate) fn check_positive(value: f64, name: &'static str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            reason: format!("must be positive and finite, got {value}"),
        })
    }
}

/// Which derivative orders of the state a target constrains: the sensor matrix `C` [eq. 5].
///
/// `Sensor::position()` is `C = [I, 0, …, 0]`; `Sensor::orders(&[0, 1])` senses position and
/// velocity (Bézier mimicking [4.3]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sensor {
    orders: Vec<usize>,
}

impl Default for Sensor {
    fn default() -> Self {
        Self::position()
    }
}

impl Sensor {
    /// Position only.
    pub fn position() -> Self {
        Self { orders: vec![0] }
    }

    /// The derivative orders `orders` (0 = position), strictly increasing.
    pub fn orders(orders: &[usize]) -> Result<Self> {
        if orders.is_empty() || orders.windows(2).any(|w| w[0] >= w[1]) {
            return Err(Error::InvalidParameter {
                name: "sensor",
                reason: format!(
                    "derivative orders must be non-empty and strictly increasing, got {orders:?}"
                ),
            });
        }
        Ok(Self {
            orders: orders.to_vec(),
        })
    }

    /// The sensed derivative orders.
    pub fn sensed_orders(&self) -> &[usize] {
        &self.orders
    }

    /// Number of sensed components for `dim` position components.
    pub fn len(&self, dim: usize) -> usize {
        self.orders.len() * dim
    }

    /// Checks that `system` has every sensed derivative in its state.
    pub(crate) fn check(&self, system: &LinearSystem) -> Result<usize> {
        let blocks = system
            .derivative_blocks()
            .ok_or_else(|| Error::InvalidParameter {
                name: "system",
                reason:
                    "formulations need a state laid out as [x, ẋ, …] (state size a multiple of D)"
                        .into(),
            })?;
        if let Some(&o) = self.orders.iter().find(|&&o| o >= blocks) {
            return Err(Error::InvalidParameter {
                name: "sensor",
                reason: format!(
                    "derivative order {o} is not in a state of {blocks} derivative blocks"
                ),
            });
        }
        Ok(blocks)
    }

    /// State index of sensed component `i`.
    pub(crate) fn state_index(&self, i: usize, dim: usize) -> usize {
        self.orders[i / dim] * dim + i % dim
    }

    /// `Cᵀ W C` and `Cᵀ m` embedded in a state of size `nx`.
    pub(crate) fn embed(
        &self,
        weight: &Matrix,
        mean: &[f64],
        dim: usize,
        nx: usize,
    ) -> (Matrix, Vec<f64>) {
        let mut q = Matrix::zeros(nx, nx);
        let mut reference = vec![0.0; nx];
        let m = self.len(dim);
        for i in 0..m {
            let si = self.state_index(i, dim);
            reference[si] = mean[i];
            for j in 0..m {
                q.set(si, self.state_index(j, dim), weight.get(i, j));
            }
        }
        (q, reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covariance_ellipse_inverts_ellipse_covariance() {
        for k in 0..200 {
            let theta = -1.5 + 3.0 * k as f64 / 200.0;
            let (a, b) = (0.5 + (k % 7) as f64, 0.25 + (k % 5) as f64 * 0.1);
            let (a, b) = (a.max(b), a.min(b));
            let m = ellipse_covariance(theta, a, b).unwrap();
            let c = [[m.get(0, 0), m.get(0, 1)], [m.get(1, 0), m.get(1, 1)]];
            let (t, major, minor) = covariance_ellipse(c);
            assert!((major - a / 2.0).abs() < 1e-9 && (minor - b / 2.0).abs() < 1e-9);
            if a - b > 1e-6 {
                // The same axis (θ and θ ± π are one), within (−π/2, π/2].
                let d = (t - theta).rem_euclid(std::f64::consts::PI);
                assert!(d.min(std::f64::consts::PI - d) < 1e-9, "{theta} → {t}");
                assert!(t > -std::f64::consts::FRAC_PI_2 - 1e-12);
                assert!(t <= std::f64::consts::FRAC_PI_2 + 1e-12);
            }
        }
        // A singular covariance: the minor deviation is 0, not NaN.
        let (_, major, minor) = covariance_ellipse([[1.0, 1.0], [1.0, 1.0]]);
        assert!((major - 2f64.sqrt()).abs() < 1e-12 && minor == 0.0);
    }

    #[test]
    fn ellipse_axes_are_the_eigenvectors() {
        let theta = 0.6f64;
        let cov = ellipse_covariance(theta, 4.0, 1.0).unwrap();
        let major = [ductus_maths::cos(theta), ductus_maths::sin(theta)];
        let minor = [-ductus_maths::sin(theta), ductus_maths::cos(theta)];
        let along = cov.mul_vec(&major);
        let across = cov.mul_vec(&minor);
        for k in 0..2 {
            assert!(
                (along[k] - 4.0 * major[k]).abs() < 1e-12,
                "variance (a/2)² = 4 along the major axis"
            );
            assert!(
                (across[k] - 0.25 * minor[k]).abs() < 1e-12,
                "variance (b/2)² = 1/4 across it"
            );
        }
        assert!(ellipse_covariance(0.0, 0.0, 1.0).is_err());
        assert!(ellipse_covariance(f64::NAN, 1.0, 1.0).is_err());
        assert!(GaussianTarget::isotropic(vec![0.0, f64::NAN], 1.0).is_err());
        assert!(GaussianTarget::new(vec![0.0; 2], Matrix::identity(3)).is_err());
        assert!(Sensor::orders(&[1, 0]).is_err());
    }
}
