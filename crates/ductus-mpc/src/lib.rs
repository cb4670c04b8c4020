//! # ductus-mpc
//!
//! The optimal-control core of ductus: the trajectory-generation methods of *Generating
//! Calligraphic Trajectories with Model Predictive Control* (Berio, Calinon, Fol Leymarie, 2017)
//! as a tested library.
//!
//! - [`LinearSystem`]: chains of integrators of any order (exact zero-order hold or forward Euler)
//!   in any number of dimensions, or any `(A, B)` [3.1, App. A].
//! - [`Problem`]: linear-quadratic tracking over N steps with sparse, time-varying references and
//!   precisions [3.2, eq. 3], validated on construction.
//! - Formulations that build problems: [`MinimalIntervention`] (Gaussian targets, [4.1]),
//!   [`Interpolation`] (keypoints, [4.2]), [`CubicBezierPath`] (Bézier mimicking, [4.3]) and
//!   [`ControlWeight`] (R from a maximum displacement, eq. 10).
//! - Solvers: [`solve_iterative`] (backward Riccati with an affine term, O(N)) and
//!   [`solve_batch`] (structured least squares on faer, [B.1]), which agree to rounding.
//! - Distributions [4.1.1, App. C]: [`TrajectoryDistribution`] from the batch solution, the
//!   paper's [`EigenSampler`] (top-k eigenpairs by Lanczos) and the exact O(N) [`ExactSampler`].
//!
//! ```
//! use ductus_mpc::{Discretization, GaussianTarget, LinearSystem, MinimalIntervention, seeded_rng,
//!                  ExactSampler, solve_iterative};
//!
//! let system = LinearSystem::integrator_chain(4, 2, 0.01, Discretization::ZeroOrderHold)?;
//! let targets = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]
//!     .iter()
//!     .map(|m| GaussianTarget::isotropic(m.to_vec(), 1e-3))
//!     .collect::<Result<Vec<_>, _>>()?;
//! let problem = MinimalIntervention::new(targets).problem(&system, 150)?;
//! let mean = solve_iterative(&problem)?.trajectory;
//! assert!(mean.speeds()[149] < 1e-3); // ends at rest
//!
//! let sampler = ExactSampler::new(&problem, 1.0)?;
//! let variant = sampler.sample(&mut seeded_rng(42, &[0]));
//! assert_eq!(variant.steps(), 150);
//! # Ok::<(), ductus_mpc::Error>(())
//! ```
//!
//! The library never panics on input: every bad value is an [`Error`] naming it. All randomness is
//! seeded ([`seeded_rng`]); faer runs sequentially, so results do not depend on the thread count.

mod batch;
mod bezier;
mod control_weight;
mod distribution;
mod error;
mod interpolation;
mod iterative;
mod matrix;
mod minimal_intervention;
mod problem;
pub mod reference;
mod refine;
mod rng;
mod sampling;
mod schedule;
mod system;
mod target;
mod trajectory;

pub use crate::batch::{
    Batch, BatchMethod, MAX_BATCH_UNKNOWNS, NORMAL_EQUATIONS_CONDITION_LIMIT, solve_batch,
};
pub use crate::bezier::CubicBezierPath;
pub use crate::control_weight::{ControlWeight, displacement_weight};
pub use crate::distribution::TrajectoryDistribution;
pub use crate::error::{Error, Result};
pub use crate::interpolation::{DEFAULT_REGULARIZATION, Interpolation, Keypoint};
pub use crate::iterative::{Feedforward, Riccati, solve_iterative};
pub use crate::matrix::Matrix;
pub use crate::minimal_intervention::{
    DEFAULT_DISPLACEMENT_FRACTION, DEFAULT_END_PRECISION, MinimalIntervention,
};
pub use crate::problem::{MAX_STEPS, Problem, ProblemBuilder, StageCost, TrackingTerm};
pub use crate::rng::{DuctusRng, seeded_rng};
pub use crate::sampling::{EigenSampler, ExactSampler, MAX_LANCZOS_ITERATIONS};
pub use crate::schedule::{Piece, schedule};
pub use crate::system::{Discretization, LinearSystem, MAX_DIMENSION, MAX_ORDER};
pub use crate::target::{GaussianTarget, Sensor, covariance_ellipse, ellipse_covariance};
pub use crate::trajectory::{Solution, Trajectory};

#[cfg(test)]
mod tests;
