//! The reference problem of `ductus bench` and of the benchmarks: fixed so that timings and end
//! points can be compared across machines, versions and implementations (the NumPy baseline solves
//! the very same problem).
//!
//! Order n, D = 2, N steps, dt = 0.01, exact zero-order hold; targets μ_i = (i, i mod 2) for
//! i = 0‥3 with Σ_i = 0.01·I; step t follows target ⌊4t/N⌋ with Q_t = Σ⁻¹ on the position block;
//! at t = N − 1 add 1e6·I on every derivative (reference 0); R_t = 1e-6·I; the initial state is the
//! origin at rest.

use std::hint::black_box;

use crate::batch::Batch;
use crate::distribution::TrajectoryDistribution;
use crate::error::{Error, Result};
use crate::iterative::Riccati;
use crate::matrix::Matrix;
use crate::problem::{Problem, check_steps};
use crate::rng::seeded_rng;
use crate::sampling::{EigenSampler, ExactSampler};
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

/// The most steps of a reference problem whose batch cases [`cases`] can solve (the batch
/// solver's limit of [`crate::batch::MAX_BATCH_UNKNOWNS`] unknowns, two per step).
pub fn batch_max_steps() -> usize {
    crate::batch::MAX_BATCH_UNKNOWNS / 2 + 1
}

/// Checks `order` and `steps` as [`reference_problem`] and [`cases`] (with the batch cases
/// when `batch`) would, without building anything: a run of many cases can refuse a bad one
/// before the work, and in a few microseconds where building it takes seconds.
pub fn check(order: usize, steps: usize, batch: bool) -> Result<()> {
    check_steps(steps)?;
    if !(1..=crate::system::MAX_ORDER).contains(&order) {
        // The system's own error, naming the order.
        LinearSystem::integrator_chain(order, 2, DT, Discretization::ZeroOrderHold)?;
    }
    if batch && steps > batch_max_steps() {
        return Err(Error::TooManySteps {
            steps,
            limit: batch_max_steps(),
            solver: "batch",
        });
    }
    Ok(())
}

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

/// Eigenpairs of the `eigen-sample` case (the paper uses 5–9).
pub const EIGENPAIRS: usize = 9;

/// One solver or sampler case on the reference problem, ready to run again and again (to be
/// timed: the clock is the caller's).
pub struct Case {
    /// `iterative`, `exact-sample`, `batch` or `eigen-sample`.
    pub name: &'static str,
    /// The position at the last step of its result (the mean, or the first sample of a seeded
    /// generator), to compare across versions and implementations.
    pub end: [f64; 2],
    work: Box<dyn FnMut()>,
}

impl Case {
    /// Does the case's work once (its result goes through [`black_box`]).
    pub fn run(&mut self) {
        (self.work)()
    }
}

impl std::fmt::Debug for Case {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Case")
            .field("name", &self.name)
            .field("end", &self.end)
            .finish_non_exhaustive()
    }
}

/// The cases of `ductus bench` on the reference problem of `order` over `steps` states, in
/// order:
/// - `iterative`: the Riccati backward pass and the rollout of the mean;
/// - `exact-sample`: one O(N) sample after the shared backward pass;
/// - with `batch`: `batch`, the least-squares solution with its distribution (O(N³)), and
///   `eigen-sample`, one sample from the top [`EIGENPAIRS`] eigenpairs of its position
///   covariance. A covariance without well-separated top eigenpairs (nearly white) has none
///   to give: the case is left out and the second value says why.
///
/// A problem the solvers refuse, or a result that does not end at finite numbers, is an error.
pub fn cases(order: usize, steps: usize, batch: bool) -> Result<(Vec<Case>, Option<Error>)> {
    check(order, steps, batch)?;
    let problem = reference_problem(order, steps)?;
    let last = |p: &[f64]| [p[0], p[1]];
    let riccati = Riccati::new(&problem)?;
    let mut cases = vec![Case {
        name: "iterative",
        end: last(riccati.rollout().position(steps - 1)),
        work: Box::new({
            let problem = problem.clone();
            move || {
                let _ = black_box(Riccati::new(black_box(&problem)).map(|r| r.rollout()));
            }
        }),
    }];
    let sampler = ExactSampler::from_riccati(riccati, 1.0)?;
    let mut sample = sampler.mean().clone();
    let mut rng = seeded_rng(0, &[order as u64, steps as u64]);
    sampler.sample_into(&mut rng, &mut sample);
    cases.push(Case {
        name: "exact-sample",
        end: last(sample.position(steps - 1)),
        work: Box::new(move || sampler.sample_into(&mut rng, black_box(&mut sample))),
    });
    let mut left_out = None;
    if batch {
        let solved = Batch::new(&problem)?;
        let end = last(solved.solution().trajectory.position(steps - 1));
        let distribution = TrajectoryDistribution::new(solved, 1.0)?;
        cases.push(Case {
            name: "batch",
            end,
            work: Box::new({
                let problem = problem.clone();
                move || {
                    let solved = Batch::new(black_box(&problem));
                    let _ = black_box(solved.and_then(|b| TrajectoryDistribution::new(b, 1.0)));
                }
            }),
        });
        match EigenSampler::new(&distribution, EIGENPAIRS.min(2 * steps)) {
            Ok(eigen) => {
                let mut positions = eigen.mean().to_vec();
                let mut rng = seeded_rng(1, &[order as u64, steps as u64]);
                eigen.sample_into(&mut rng, &mut positions);
                cases.push(Case {
                    name: "eigen-sample",
                    end: [
                        positions[positions.len() - 2],
                        positions[positions.len() - 1],
                    ],
                    work: Box::new(move || eigen.sample_into(&mut rng, black_box(&mut positions))),
                });
            }
            Err(e) => left_out = Some(e),
        }
    }
    if let Some(case) = cases.iter().find(|c| !c.end.iter().all(|v| v.is_finite())) {
        return Err(Error::NotFinite {
            what: format!(
                "the end point of {} on the reference problem of order {order}, {steps} steps",
                case.name
            ),
        });
    }
    Ok((cases, left_out))
}
