//! The control weight `R_t` of a formulation: a constant, a matrix, or derived from a maximum
//! displacement [eq. 10].

use std::f64::consts::PI;

use crate::error::{Error, Result};
use crate::matrix::Matrix;
use crate::system::LinearSystem;
use crate::target::check_positive;

/// How a formulation sets `R_t` (the same at every step).
#[derive(Debug, Clone, PartialEq)]
pub enum ControlWeight {
    /// `R = r·I`.
    Constant(f64),
    /// `R = I / (ωⁿ d)²` with `ω = 2π / T_s`, `T_s` the average stroke duration [eq. 10]: a
    /// maximum displacement `d` in position units. Larger `d` gives sharper trajectories; the same
    /// `d` gives about the same tracking at every order.
    MaxDisplacement(f64),
    /// `R` given in full (symmetric positive definite, `D × D`).
    Matrix(Matrix),
}

impl ControlWeight {
    /// The matrix `R` for `system` over a horizon of `steps` states split into `targets` targets.
    pub fn resolve(&self, system: &LinearSystem, steps: usize, targets: usize) -> Result<Matrix> {
        let nu = system.control_dim();
        match self {
            Self::Constant(r) => {
                check_positive(*r, "control weight r")?;
                Ok(Matrix::scaled_identity(nu, *r))
            }
            Self::MaxDisplacement(d) => {
                let order = system.derivative_blocks().ok_or(Error::InvalidParameter {
                    name: "control weight",
                    reason: "a maximum displacement needs a chain-like system with known order"
                        .into(),
                })?;
                let duration = steps.saturating_sub(1) as f64 * system.dt();
                let r = displacement_weight(*d, order, duration, targets)?;
                Ok(Matrix::scaled_identity(nu, r))
            }
            Self::Matrix(m) => {
                m.check_spd(nu, || "control weight R".into())?;
                Ok(m.clone())
            }
        }
    }
}

/// The scalar `r = 1 / (ωⁿ d)²`, `ω = 2π / T_s`, `T_s = duration / (targets − 1)` [eq. 10].
///
/// The paper prints `ω = 2π T/(m−1)`; with a frequency the weight must shrink as strokes get
/// shorter, so we use `2π` over the average stroke duration (one target counts as one stroke).
pub fn displacement_weight(d: f64, order: usize, duration: f64, targets: usize) -> Result<f64> {
    check_positive(d, "maximum displacement d")?;
    check_positive(duration, "movement duration")?;
    if targets == 0 {
        return Err(Error::NoTargets {
            what: "control weight from displacement",
        });
    }
    let stroke = duration / (targets.max(2) - 1) as f64;
    let omega = 2.0 * PI / stroke;
    let r = 1.0 / ductus_maths::powi(ductus_maths::powi(omega, order as i32) * d, 2);
    if r.is_finite() && r > 0.0 {
        Ok(r)
    } else {
        Err(Error::NotFinite {
            what: format!("control weight 1/(ωⁿd)² for ω = {omega}, n = {order}, d = {d}"),
        })
    }
}
