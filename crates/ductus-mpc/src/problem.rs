//! Linear-quadratic tracking problems [3.2, eq. 3], validated on construction.

use std::collections::HashMap;
use std::fmt;
use std::ops::Range;
use std::sync::OnceLock;

use crate::error::{Error, Result, check_finite, check_len};
use crate::matrix::{Matrix, dot};
use crate::system::LinearSystem;
use crate::trajectory::Trajectory;

/// The most steps a problem may have.
///
/// The iterative solver keeps one gain matrix per step: at order 4 in the plane that is 22 numbers,
/// so a million steps (2.8 hours of writing at 100 Hz) take about 180 MB. Nothing in handwriting
/// comes near it; the limit stops a unit mix-up from exhausting memory.
pub const MAX_STEPS: usize = 1_000_000;

/// The tracking cost of one step, `(ξ̂ − ξ)ᵀ Q (ξ̂ − ξ)`, possibly the sum of several terms.
///
/// Kept in expanded form `ξᵀQξ − 2qᵀξ + c` (with `q = Qξ̂`, `c = ξ̂ᵀQξ̂`) for the solvers, and as the
/// list of its terms for evaluating the cost directly.
#[derive(Clone)]
pub struct StageCost {
    pub(crate) precision: Matrix,
    pub(crate) linear: Vec<f64>,
    pub(crate) constant: f64,
    /// The rows of [`StageCost::sqrt_rows`], computed on first use: only the square-root form of
    /// the batch solver needs them, and their eigendecomposition would otherwise be a sizeable
    /// part of building a small problem.
    sqrt_rows: OnceLock<Vec<(Vec<f64>, f64)>>,
    terms: Vec<u32>,
}

/// The stored fields; the rows of the square-root form are a function of them, computed or not.
impl PartialEq for StageCost {
    fn eq(&self, other: &Self) -> bool {
        self.precision == other.precision
            && self.linear == other.linear
            && self.constant == other.constant
            && self.terms == other.terms
    }
}

impl fmt::Debug for StageCost {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StageCost")
            .field("precision", &self.precision)
            .field("linear", &self.linear)
            .field("constant", &self.constant)
            .field("terms", &self.terms)
            .finish_non_exhaustive()
    }
}

impl StageCost {
    /// Rows `wᵢ = √λᵢ vᵢ` with `Q = Σ wᵢwᵢᵀ` and `bᵢ = wᵢᵀ ξ̂` (for the square-root form of the
    /// batch solver), from the eigendecomposition `Q = V Λ Vᵀ` on first use.
    pub(crate) fn sqrt_rows(&self) -> &[(Vec<f64>, f64)] {
        self.sqrt_rows
            .get_or_init(|| square_root_rows(&self.precision, &self.linear))
    }

    /// The total precision `Q_t`.
    pub fn precision(&self) -> &Matrix {
        &self.precision
    }

    /// `Q_t ξ̂_t` summed over the terms.
    pub fn linear(&self) -> &[f64] {
        &self.linear
    }
}

/// A tracking term as given: reference `ξ̂` and precision `Q`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingTerm {
    /// The desired state `ξ̂`.
    pub reference: Vec<f64>,
    /// The precision (weight) `Q`, symmetric positive semidefinite.
    pub precision: Matrix,
}

/// A discrete linear-quadratic tracking problem over `N` steps:
///
/// minimise `J = Σ_{t<N} (ξ̂_t − ξ_t)ᵀ Q_t (ξ̂_t − ξ_t) + Σ_{t<N−1} u_tᵀ R_t u_t`
/// subject to `ξ_{t+1} = A ξ_t + B u_t` and the fixed initial state `ξ_0`.
///
/// Most steps may carry no tracking term (interpolation [4.2]); steps that share a term (a stepwise
/// reference [4.1]) share its storage.
#[derive(Debug, Clone)]
pub struct Problem {
    system: LinearSystem,
    steps: usize,
    initial_state: Vec<f64>,
    terms: Vec<TrackingTerm>,
    stages: Vec<StageCost>,
    stage_of_step: Vec<Option<u32>>,
    control_weights: Vec<Matrix>,
    weight_of_step: Vec<u32>,
}

impl Problem {
    /// Starts a problem of `steps` states on `system`.
    pub fn builder(system: LinearSystem, steps: usize) -> ProblemBuilder {
        ProblemBuilder {
            system,
            steps,
            initial_state: None,
            terms: Vec::new(),
            covered_by: Vec::new(),
            tracked: Vec::new(),
            weights: Vec::new(),
            weighted: Vec::new(),
        }
    }

    /// The dynamical system.
    pub fn system(&self) -> &LinearSystem {
        &self.system
    }

    /// The number of states `N`.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The fixed initial state `ξ_0`.
    pub fn initial_state(&self) -> &[f64] {
        &self.initial_state
    }

    /// The tracking cost of step `t`, if it has one.
    pub fn stage(&self, t: usize) -> Option<&StageCost> {
        self.stage_of_step[t].map(|i| &self.stages[i as usize])
    }

    /// The linear terms `q_t = Q_t ξ̂_t` of every step (`N × nx`, row-major; zero where a step has
    /// no tracking cost): what [`Riccati::feedforward`](crate::Riccati::feedforward) takes.
    pub fn linear_terms(&self) -> Vec<f64> {
        let nx = self.system.state_dim();
        let mut out = vec![0.0; self.steps() * nx];
        for t in 0..self.steps() {
            if let Some(stage) = self.stage(t) {
                out[t * nx..(t + 1) * nx].copy_from_slice(stage.linear());
            }
        }
        out
    }

    /// The terms that make up the cost of step `t`.
    pub fn terms_at(&self, t: usize) -> impl Iterator<Item = &TrackingTerm> + '_ {
        self.stage(t)
            .into_iter()
            .flat_map(|s| s.terms.iter().map(|&i| &self.terms[i as usize]))
    }

    /// The control weight `R_t` of step `t < N − 1`.
    pub fn control_weight(&self, t: usize) -> &Matrix {
        &self.control_weights[self.weight_of_step[t] as usize]
    }

    /// Evaluates the cost J [eq. 3] of a trajectory directly from the references, precisions and
    /// control weights as given.
    pub fn cost(&self, trajectory: &Trajectory) -> Result<f64> {
        check_len(trajectory.steps(), self.steps, || {
            "trajectory length".into()
        })?;
        check_len(trajectory.state_dim(), self.system.state_dim(), || {
            "trajectory state size".into()
        })?;
        let nx = self.system.state_dim();
        let mut residual = vec![0.0; nx];
        let mut total = 0.0;
        for t in 0..self.steps {
            for term in self.terms_at(t) {
                for (r, (a, b)) in residual
                    .iter_mut()
                    .zip(term.reference.iter().zip(trajectory.state(t)))
                {
                    *r = a - b;
                }
                total += dot(&residual, &term.precision.mul_vec(&residual));
            }
        }
        for t in 0..self.steps - 1 {
            let u = trajectory.control(t);
            total += dot(u, &self.control_weight(t).mul_vec(u));
        }
        Ok(total)
    }

    /// The largest absolute value among the references and the initial state, used to scale the
    /// batch problem [B.1].
    pub(crate) fn reference_scale(&self) -> f64 {
        let refs = self.terms.iter().flat_map(|t| t.reference.iter());
        refs.chain(&self.initial_state)
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    }
}

/// Collects the parts of a [`Problem`]; [`ProblemBuilder::build`] validates them all.
#[derive(Debug, Clone)]
pub struct ProblemBuilder {
    system: LinearSystem,
    steps: usize,
    initial_state: Option<Vec<f64>>,
    terms: Vec<TrackingTerm>,
    /// For each term, the earlier term whose checks cover it ([`ProblemBuilder::track_pieces`]:
    /// the same reference and a fraction of the same precision), if any.
    covered_by: Vec<Option<u32>>,
    tracked: Vec<(Range<usize>, u32)>,
    weights: Vec<Matrix>,
    weighted: Vec<(Range<usize>, u32)>,
}

impl ProblemBuilder {
    /// Sets the fixed initial state `ξ_0` (required).
    pub fn initial_state(mut self, state: Vec<f64>) -> Self {
        self.initial_state = Some(state);
        self
    }

    /// Adds the tracking term `(ξ̂ − ξ_t)ᵀ Q (ξ̂ − ξ_t)` at step `step`. Terms at the same step add.
    pub fn track(self, step: usize, reference: Vec<f64>, precision: Matrix) -> Self {
        self.track_steps(step..step + 1, reference, precision)
    }

    /// Adds one tracking term shared by every step in `steps` (a stepwise reference).
    pub fn track_steps(
        mut self,
        steps: Range<usize>,
        reference: Vec<f64>,
        precision: Matrix,
    ) -> Self {
        let index = self.terms.len() as u32;
        self.terms.push(TrackingTerm {
            reference,
            precision,
        });
        self.covered_by.push(None);
        self.tracked.push((steps, index));
        self
    }

    /// Adds the term of `reference` and `precision` over each of `pieces`, a range of steps and
    /// the fraction `w` of the precision there (`w · Q`: a target's steps, the steps it shares
    /// with its neighbours weighted by their share). The same as one [`ProblemBuilder::track_steps`]
    /// per piece with the precision scaled by `w` (not scaled when `w` is 1), checked once:
    /// a positive fraction of a positive semidefinite precision is one.
    pub fn track_pieces(
        mut self,
        reference: Vec<f64>,
        precision: Matrix,
        pieces: impl IntoIterator<Item = (Range<usize>, f64)>,
    ) -> Self {
        let mut first: Option<u32> = None;
        for (steps, w) in pieces {
            let index = self.terms.len() as u32;
            let scaled = if w == 1.0 {
                precision.clone()
            } else {
                precision.scaled(w)
            };
            let fraction = w > 0.0 && w <= 1.0;
            self.terms.push(TrackingTerm {
                reference: reference.clone(),
                precision: scaled,
            });
            self.covered_by.push(first.filter(|_| fraction));
            if first.is_none() && fraction {
                first = Some(index);
            }
            self.tracked.push((steps, index));
        }
        self
    }

    /// Sets `R_t = weight` for every control step.
    pub fn control_weight(self, weight: Matrix) -> Self {
        let all = 0..self.steps.saturating_sub(1);
        self.control_weight_steps(all, weight)
    }

    /// Sets `R_t = weight` for the control steps in `steps` (later calls override earlier ones).
    pub fn control_weight_steps(mut self, steps: Range<usize>, weight: Matrix) -> Self {
        let index = self.weights.len() as u32;
        self.weights.push(weight);
        self.weighted.push((steps, index));
        self
    }

    /// Validates everything and builds the problem.
    pub fn build(self) -> Result<Problem> {
        let Self {
            system,
            steps,
            initial_state,
            terms,
            covered_by,
            tracked,
            weights,
            weighted,
        } = self;
        check_steps(steps)?;
        let (nx, nu) = (system.state_dim(), system.control_dim());
        let initial_state = initial_state.ok_or(Error::InvalidParameter {
            name: "initial state",
            reason: "a problem needs a fixed initial state".into(),
        })?;
        check_len(initial_state.len(), nx, || "initial state".into())?;
        check_finite(&initial_state, || "initial state".into())?;
        let mut buffer = Vec::new();
        for (i, term) in terms.iter().enumerate() {
            if covered_by[i].is_some() {
                continue;
            }
            check_len(term.reference.len(), nx, || {
                format!("reference of tracking term {i}")
            })?;
            check_finite(&term.reference, || {
                format!("reference of tracking term {i}")
            })?;
            term.precision.check_psd(
                nx,
                || format!("precision of tracking term {i}"),
                &mut buffer,
            )?;
        }
        for (i, w) in weights.iter().enumerate() {
            w.check_spd(nu, || format!("control weight {i}"))?;
        }

        // Which terms act at each step, in the order given: step t has
        // `step_terms[first[t]..first[t + 1]]` (one array for all steps, not a list per step).
        let mut first = vec![0usize; steps + 1];
        for (range, index) in &tracked {
            check_range(range, steps, || format!("tracking term {index}"))?;
            first[range.start + 1..range.end + 1]
                .iter_mut()
                .for_each(|c| *c += 1);
        }
        for t in 0..steps {
            first[t + 1] += first[t];
        }
        let mut step_terms = vec![0u32; first[steps]];
        let mut filled = first[..steps].to_vec();
        for (range, index) in &tracked {
            for slot in &mut filled[range.clone()] {
                step_terms[*slot] = *index;
                *slot += 1;
            }
        }
        // Merge the terms of each step into one stage cost, sharing identical combinations. A
        // stepwise reference repeats its list for every step of a target: the step before is
        // compared first, the map only when the list changes.
        let mut stages = Vec::new();
        // At most one combination per piece between the ends of the ranges.
        let mut by_terms: HashMap<&[u32], u32> =
            HashMap::with_capacity((2 * tracked.len() + 1).min(steps));
        let mut q = vec![0.0; nx];
        let mut stage_of_step = Vec::with_capacity(steps);
        let mut previous: Option<(&[u32], u32)> = None;
        for t in 0..steps {
            let list = &step_terms[first[t]..first[t + 1]];
            if list.is_empty() {
                stage_of_step.push(None);
                continue;
            }
            let index = match previous {
                Some((before, index)) if before == list => index,
                _ => match by_terms.get(list) {
                    Some(&index) => index,
                    None => {
                        stages.push(merge(&terms, list, nx, &mut q));
                        let index = (stages.len() - 1) as u32;
                        by_terms.insert(list, index);
                        index
                    }
                },
            };
            previous = Some((list, index));
            stage_of_step.push(Some(index));
        }

        let mut weight_of_step = vec![u32::MAX; steps - 1];
        for (range, index) in &weighted {
            check_range(range, steps - 1, || format!("control weight {index}"))?;
            weight_of_step[range.clone()]
                .iter_mut()
                .for_each(|w| *w = *index);
        }
        if let Some(t) = weight_of_step.iter().position(|&w| w == u32::MAX) {
            return Err(Error::InvalidParameter {
                name: "control weight",
                reason: format!("control step {t} has no weight R_t"),
            });
        }
        Ok(Problem {
            system,
            steps,
            initial_state,
            terms,
            stages,
            stage_of_step,
            control_weights: weights,
            weight_of_step,
        })
    }
}

/// Checks `2 ≤ steps ≤ MAX_STEPS`: formulations call it before any arithmetic on `steps`.
pub(crate) fn check_steps(steps: usize) -> Result<()> {
    if steps < 2 {
        return Err(Error::TooFewSteps { steps });
    }
    if steps > MAX_STEPS {
        return Err(Error::TooManySteps {
            steps,
            limit: MAX_STEPS,
            solver: "problem",
        });
    }
    Ok(())
}

fn check_range(range: &Range<usize>, steps: usize, what: impl Fn() -> String) -> Result<()> {
    if range.start > range.end || range.end > steps {
        let step = if range.start >= steps {
            range.start
        } else {
            range.end.saturating_sub(1).max(range.start)
        };
        return Err(Error::StepOutOfRange {
            what: what(),
            step,
            steps,
        });
    }
    Ok(())
}

/// Eigenvalues of a precision below this fraction of its largest are rounding of a zero.
const RANK_TOLERANCE: f64 = 1e-13;

/// The stage cost of the terms `list`; `q` (length `nx`) is a buffer.
fn merge(terms: &[TrackingTerm], list: &[u32], nx: usize, q: &mut [f64]) -> StageCost {
    let mut precision = Matrix::zeros(nx, nx);
    let mut linear = vec![0.0; nx];
    let mut constant = 0.0;
    for &i in list {
        let term = &terms[i as usize];
        precision
            .add_assign(&term.precision)
            .expect("sizes checked");
        // q = Q ξ̂, row by row as `Matrix::mul_vec`.
        for (k, q) in q.iter_mut().enumerate() {
            *q = dot(term.precision.row(k), &term.reference);
        }
        constant += dot(q, &term.reference);
        linear.iter_mut().zip(&*q).for_each(|(l, v)| *l += v);
    }
    StageCost {
        precision,
        linear,
        constant,
        sqrt_rows: OnceLock::new(),
        terms: list.to_vec(),
    }
}

/// Square-root form of a stage: `Q = V Λ Vᵀ`, rows `√λ v` for the eigenvalues above the rank
/// tolerance, and the matching right-hand sides `vᵀq/√λ = √λ vᵀξ̂`.
fn square_root_rows(precision: &Matrix, linear: &[f64]) -> Vec<(Vec<f64>, f64)> {
    let (values, vectors) = precision.symmetric_eigen();
    let largest = values.iter().fold(0.0f64, |m, v| m.max(*v));
    values
        .iter()
        .enumerate()
        .filter(|&(_, &l)| l > RANK_TOLERANCE * largest)
        .map(|(i, &l)| {
            let v = vectors.row(i);
            (
                v.iter().map(|x| x * l.sqrt()).collect(),
                dot(v, linear) / l.sqrt(),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::Discretization;

    fn system() -> LinearSystem {
        LinearSystem::integrator_chain(2, 2, 0.01, Discretization::ZeroOrderHold).unwrap()
    }

    /// A term over pieces is, bit for bit, one term per piece with its precision scaled; it is
    /// checked through its first piece, and a weight that is no fraction is checked on its own.
    #[test]
    fn pieces_are_terms_checked_once() {
        let base = || {
            Problem::builder(system(), 10)
                .initial_state(vec![0.0; 4])
                .control_weight(Matrix::scaled_identity(2, 1e-3))
        };
        let reference = vec![1.0, 2.0, 0.0, 0.0];
        let q = Matrix::from_rows(&[
            &[3.0, 0.5, 0.0, 0.0],
            &[0.5, 2.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 0.0],
        ])
        .unwrap();
        let pieces = [(0..4, 1.0), (4..5, 0.3), (5..6, 0.7), (6..10, 1.0)];
        let mut one_by_one = base();
        for (steps, w) in pieces.clone() {
            let p = if w == 1.0 { q.clone() } else { q.scaled(w) };
            one_by_one = one_by_one.track_steps(steps, reference.clone(), p);
        }
        let one_by_one = one_by_one.build().unwrap();
        let together = base()
            .track_pieces(reference.clone(), q.clone(), pieces.clone())
            .build()
            .unwrap();
        for t in 0..10 {
            let (a, b) = (one_by_one.stage(t).unwrap(), together.stage(t).unwrap());
            assert_eq!(a, b, "step {t}");
        }
        let not_psd = Matrix::scaled_identity(4, -1.0);
        let e = base().track_pieces(reference.clone(), not_psd, pieces.clone());
        assert!(matches!(
            e.build(),
            Err(Error::NotPositiveSemidefinite { .. })
        ));
        // A negative weight is no fraction: the piece is checked, and refused.
        let e = base().track_pieces(reference, q, [(0..4, 1.0), (4..6, -0.5)]);
        assert!(matches!(
            e.build(),
            Err(Error::NotPositiveSemidefinite { .. })
        ));
    }

    #[test]
    fn every_bad_part_is_named() {
        let ok = || {
            Problem::builder(system(), 10)
                .initial_state(vec![0.0; 4])
                .control_weight(Matrix::scaled_identity(2, 1e-3))
        };
        assert!(ok().build().is_ok());
        assert!(matches!(
            Problem::builder(system(), 1)
                .initial_state(vec![0.0; 4])
                .build(),
            Err(Error::TooFewSteps { steps: 1 })
        ));
        assert!(matches!(
            Problem::builder(system(), MAX_STEPS + 1)
                .initial_state(vec![0.0; 4])
                .build(),
            Err(Error::TooManySteps { .. })
        ));
        assert!(matches!(
            ok().initial_state(vec![0.0; 3]).build(),
            Err(Error::DimensionMismatch { .. })
        ));
        assert!(matches!(
            ok().initial_state(vec![f64::NAN; 4]).build(),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            ok().track(3, vec![0.0; 4], Matrix::scaled_identity(4, -1.0))
                .build(),
            Err(Error::NotPositiveSemidefinite { .. })
        ));
        assert!(matches!(
            ok().track(10, vec![0.0; 4], Matrix::identity(4)).build(),
            Err(Error::StepOutOfRange {
                step: 10,
                steps: 10,
                ..
            })
        ));
        assert!(matches!(
            ok().track(3, vec![f64::INFINITY, 0.0, 0.0, 0.0], Matrix::identity(4))
                .build(),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            ok().control_weight(Matrix::zeros(2, 2)).build(),
            Err(Error::NotPositiveDefinite { .. })
        ));
        assert!(matches!(
            Problem::builder(system(), 10)
                .initial_state(vec![0.0; 4])
                .build(),
            Err(Error::InvalidParameter {
                name: "control weight",
                ..
            })
        ));
    }

    #[test]
    fn terms_at_one_step_add_up() {
        let q1 = Matrix::diagonal(&[1.0, 2.0, 0.0, 0.0]);
        let q2 = Matrix::diagonal(&[0.0, 0.0, 3.0, 3.0]);
        let p = Problem::builder(system(), 5)
            .initial_state(vec![0.0; 4])
            .control_weight(Matrix::identity(2))
            .track_steps(0..5, vec![1.0, 1.0, 0.0, 0.0], q1)
            .track(4, vec![0.0, 0.0, 2.0, 0.0], q2)
            .build()
            .unwrap();
        let last = p.stage(4).unwrap();
        assert_eq!(
            last.precision().as_slice()[..6],
            [1.0, 0.0, 0.0, 0.0, 0.0, 2.0]
        );
        assert_eq!(last.linear(), [1.0, 2.0, 6.0, 0.0]);
        assert_eq!(last.constant, 3.0 + 12.0);
        // Steps 0..4 share one stage.
        assert!(std::ptr::eq(p.stage(0).unwrap(), p.stage(3).unwrap()));
        assert_eq!(p.terms_at(4).count(), 2);
    }

    /// Steps with the same list of terms share one stage, whether they follow each other or not;
    /// stages are numbered in the order of their first step.
    #[test]
    fn identical_combinations_share_a_stage() {
        let (qa, qb) = (Matrix::identity(4), Matrix::diagonal(&[2.0, 1.0, 0.0, 0.0]));
        let p = Problem::builder(system(), 12)
            .initial_state(vec![0.0; 4])
            .control_weight(Matrix::identity(2))
            .track_steps(0..10, vec![1.0, 0.0, 0.0, 0.0], qa)
            .track_steps(3..5, vec![0.0, 1.0, 0.0, 0.0], qb.clone())
            .track_steps(7..7, vec![0.0; 4], qb.clone())
            .track(11, vec![0.0; 4], qb)
            .build()
            .unwrap();
        assert_eq!(p.stages.len(), 3);
        assert_eq!(
            p.stage_of_step,
            [0, 0, 0, 1, 1, 0, 0, 0, 0, 0]
                .map(Some)
                .into_iter()
                .chain([None, Some(2)])
                .collect::<Vec<_>>()
        );
        assert_eq!(p.stages[1].terms, [0, 1]);
        assert_eq!(p.terms_at(4).count(), 2);
        assert_eq!(p.terms_at(10).count(), 0);
    }

    /// The square-root rows are left to the batch square-root solver: building and the iterative
    /// solver compute none, and the rows that solver computes factor the precision.
    #[test]
    fn square_root_rows_are_computed_on_first_use() {
        let q = Matrix::from_rows(&[
            [4.0, 1.0, 0.0, 0.0],
            [1.0, 3.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
        ])
        .unwrap();
        let p = Problem::builder(system(), 12)
            .initial_state(vec![0.0; 4])
            .control_weight(Matrix::scaled_identity(2, 1e-2))
            .track_steps(0..6, vec![1.0, -1.0, 0.0, 0.0], q.clone())
            .track_steps(6..12, vec![2.0, 0.5, 0.0, 0.0], Matrix::identity(4))
            .build()
            .unwrap();
        let computed = |p: &Problem| {
            p.stages
                .iter()
                .filter(|s| s.sqrt_rows.get().is_some())
                .count()
        };
        crate::solve_iterative(&p).unwrap();
        crate::Batch::with_method(&p, crate::BatchMethod::NormalEquations).unwrap();
        assert_eq!(computed(&p), 0);
        crate::Batch::with_method(&p, crate::BatchMethod::SquareRoot).unwrap();
        assert_eq!(computed(&p), 2);
        let stage = p.stage(0).unwrap();
        assert_eq!(stage.sqrt_rows().len(), 2, "Q has rank 2");
        for i in 0..4 {
            for j in 0..4 {
                let sum: f64 = stage.sqrt_rows().iter().map(|(w, _)| w[i] * w[j]).sum();
                assert!((sum - q.get(i, j)).abs() < 1e-12);
            }
        }
        for (w, b) in stage.sqrt_rows() {
            assert!((b - dot(w, &[1.0, -1.0, 0.0, 0.0])).abs() < 1e-12);
        }
        // A copy keeps them, and equality does not depend on them.
        let copy = p.clone();
        assert_eq!(computed(&copy), 2);
        let fresh = Problem::builder(system(), 12)
            .initial_state(vec![0.0; 4])
            .control_weight(Matrix::scaled_identity(2, 1e-2))
            .track_steps(0..6, vec![1.0, -1.0, 0.0, 0.0], q)
            .build()
            .unwrap();
        assert_eq!(fresh.stage(0), copy.stage(0));
    }
}
