//! The reference problem of `ductus bench` and of the benchmarks: fixed so that timings and end
//! points can be compared across machines, versions and implementations (the NumPy baseline solves
//! the very same problem).
//!
//! Order n, D = 2, N steps, dt = 0.01, exact zero-order hold; targets μ_i = (i, i mod 2) for
//! i = 0‥3 with Σ_i = 0.01·I; step t follows target ⌊4t/N⌋ with Q_t = Σ⁻¹ on the position block;
//! at t = N − 1 add 1e6·I on every derivative (reference 0); R_t = 1e-6·I; the initial state is the
//! origin at rest.

use crate::error::Result;
use crate::matrix::Matrix;
use crate::problem::{Problem, check_steps};
use crate::system::{Discretization, LinearSystem};

/// Time step of the reference problem.
pub const DT: f64 = 0.01;
/// Number of targets.
pub const TARGETS: usize = 4;
/// Variance of every target.
pub const VARIANCE: f64 = 0.01;
/// Precision on the derivatives at the last step.
pub const END_PRECISION: f64 = 1e6;
/// Control weight.
pub const CONTROL_WEIGHT: f64 = 1e-6;

/// The reference problem of order `order` over `steps` states.
pub fn reference_problem(order: usize, steps: usize) -> Result<Problem> {
    let dim = 2;
    check_steps(steps)?;
    let system = LinearSystem::integrator_chain(order, dim, DT, Discretization::ZeroOrderHold)?;
    let nx = system.state_dim();
    let mut position_precision = vec![0.0; nx];
    position_precision[..dim]
        .iter_mut()
        .for_each(|v| *v = 1.0 / VARIANCE);
    let mut builder = Problem::builder(system, steps)
        .initial_state(vec![0.0; nx])
        .control_weight(Matrix::scaled_identity(dim, CONTROL_WEIGHT));
    for i in 0..TARGETS {
        let (start, end) = (
            (i * steps).div_ceil(TARGETS),
            ((i + 1) * steps).div_ceil(TARGETS),
        );
        let mut reference = vec![0.0; nx];
        reference[0] = i as f64;
        reference[1] = (i % 2) as f64;
        builder = builder.track_steps(start..end, reference, Matrix::diagonal(&position_precision));
    }
    let derivatives: Vec<f64> = (0..nx)
        .map(|i| if i < dim { 0.0 } else { END_PRECISION })
        .collect();
    builder
        .track(steps - 1, vec![0.0; nx], Matrix::diagonal(&derivatives))
        .build()
}
