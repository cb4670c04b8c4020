//! Plan → LQT problem → mean movement.
//!
//! A stroke becomes a minimal-intervention problem [4.1]: target `i` is followed for its
//! duration (a stepwise reference with precision `Σᵢ⁻¹` on the position, and on the velocity where
//! the target has one), the pen starts at rest at the stroke's entry point, the last target is
//! followed [`SETTLE_TIME`] longer than its duration, and the last step adds
//! [`ductus_mpc::DEFAULT_END_PRECISION`] on every derivative so it ends at rest; `R` is eq. 10 from
//! the set's [`Dynamics`]. Problems are built in em units (lengths divided by `units_per_em`), so
//! the same plan behaves the same at any font size, and motions are returned in font units.

use ductus_mpc::{
    DEFAULT_END_PRECISION, Discretization, LinearSystem, Matrix, Piece, Problem, Riccati,
    Trajectory, displacement_weight, schedule,
};

use crate::model::{Dynamics, StrokePlan, Target};

/// Time the pen takes to come to rest after the last target of a stroke, seconds (at speed 1):
/// the last target is followed this much longer than its duration. A target's duration is the
/// time of its sub-movement as the pen passes through; only the end of a stroke brakes, so the
/// letters of a joined word flow through their joins.
pub const SETTLE_TIME: f64 = 0.05;

/// Precision (em units) of the state a movement ends in at a [`Junction`]: on the position,
/// the velocity and every higher derivative. A standard deviation of 10⁻⁵ em: a hundredth of a
/// font unit at 1000 units to the em, below any rounding of the outline.
pub const JUNCTION_PRECISION: f64 = 1e10;

/// A state the pen passes through where two glyphs of a joined font meet: the position and
/// the velocity, every higher derivative zero (so the movements on either side continue each
/// other smoothly).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Junction {
    /// Position, font units.
    pub point: [f64; 2],
    /// Velocity, font units per second.
    pub velocity: [f64; 2],
}

impl Junction {
    /// The junction moved by `dx` along x.
    pub fn shifted(self, dx: f64) -> Self {
        Self {
            point: [self.point[0] + dx, self.point[1]],
            ..self
        }
    }
}

/// How the movement of a stroke begins and ends. The default starts from rest at the entry
/// point and comes to rest on the last target.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrokeEnds {
    /// The pen's velocity at the entry point, font units per second.
    pub start_velocity: [f64; 2],
    /// The state of the last step: `None` at rest (after [`SETTLE_TIME`]); a junction is
    /// reached within [`JUNCTION_PRECISION`], without settling.
    pub end: Option<Junction>,
}

/// The problem of one stroke and when its targets act.
#[derive(Clone, Debug)]
pub struct StrokeProblem {
    /// The LQT problem, em units.
    pub problem: Problem,
    /// The step nearest to the start of each target, plus the step count at the end (`m + 1`
    /// entries): where each target's period begins, rounded to a step.
    pub boundaries: Vec<usize>,
    /// Font units per problem unit (`units_per_em`).
    pub scale: f64,
    /// Which target acts at which steps, with what weight ([`schedule`]).
    pub(crate) pieces: Vec<Piece>,
    /// The initial velocity, em units per second of the problem.
    start_velocity: [f64; 2],
    /// The linear term `Q ξ̂` of the last step's junction, when the movement ends in one.
    end_linear: Option<Vec<f64>>,
}

/// A solved movement in font units, one entry per time step.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Time step, seconds.
    pub dt: f64,
    /// Pen positions.
    pub positions: Vec<[f64; 2]>,
    /// Pen velocities, font units per second.
    pub velocities: Vec<[f64; 2]>,
    /// Pen accelerations, font units per second² (zero for a first-order system).
    pub accelerations: Vec<[f64; 2]>,
}

impl Dynamics {
    /// The integrator chain of these dynamics in the plane (exact zero-order-hold discretisation).
    pub fn system(&self) -> ductus_mpc::Result<LinearSystem> {
        LinearSystem::integrator_chain(self.order, 2, self.dt, Discretization::ZeroOrderHold)
    }

    /// The scalar control weight `r` of eq. 10 in em units.
    pub fn control_weight(&self, units_per_em: f64) -> ductus_mpc::Result<f64> {
        displacement_weight(
            self.max_displacement / units_per_em,
            self.order,
            self.segment_time,
            2,
        )
    }
}

/// The step nearest to the start of each target and the step count (see
/// [`StrokeProblem::boundaries`]).
fn boundaries(durations: &[f64], dt: f64, steps: usize) -> Vec<usize> {
    let mut bounds = vec![0];
    let mut time = 0.0;
    for d in &durations[..durations.len().saturating_sub(1)] {
        time += d / dt;
        bounds.push((time.round() as usize).min(steps - 1));
    }
    bounds.push(steps);
    bounds
}

/// The precision `Σ⁻¹` of a target in em units, row-major 2×2.
pub(crate) fn position_precision(target: &Target, scale: f64) -> [f64; 4] {
    let c = target.covariance_matrix();
    let s2 = scale * scale;
    let (a, b, d) = (c[0][0] / s2, 0.5 * (c[0][1] + c[1][0]) / s2, c[1][1] / s2);
    let det = a * d - b * b;
    [d / det, -b / det, -b / det, a / det]
}

/// Builds the LQT problem of `stroke` under `dynamics`, with durations divided by `speed`.
pub fn stroke_problem(
    stroke: &StrokePlan,
    dynamics: &Dynamics,
    units_per_em: f64,
    speed: f64,
) -> ductus_mpc::Result<StrokeProblem> {
    stroke_problem_with_ends(
        stroke,
        dynamics,
        units_per_em,
        speed,
        &StrokeEnds::default(),
    )
}

/// [`stroke_problem`] with the movement starting and ending as `ends` says.
pub fn stroke_problem_with_ends(
    stroke: &StrokePlan,
    dynamics: &Dynamics,
    units_per_em: f64,
    speed: f64,
    ends: &StrokeEnds,
) -> ductus_mpc::Result<StrokeProblem> {
    let finite = |v: [f64; 2]| v.iter().all(|x| x.is_finite());
    if !(finite(ends.start_velocity)
        && ends
            .end
            .is_none_or(|j| finite(j.point) && finite(j.velocity)))
    {
        return Err(ductus_mpc::Error::InvalidParameter {
            name: "stroke ends",
            reason: format!("must be finite, found {ends:?}"),
        });
    }
    if !(speed.is_finite() && speed > 0.0) {
        return Err(ductus_mpc::Error::InvalidParameter {
            name: "speed",
            reason: format!("must be positive and finite, found {speed}"),
        });
    }
    if stroke.targets.is_empty() {
        return Err(ductus_mpc::Error::NoTargets { what: "stroke" });
    }
    let system = dynamics.system()?;
    let nx = system.state_dim();
    let scale = units_per_em;
    let mut durations: Vec<f64> = stroke.targets.iter().map(|t| t.duration / speed).collect();
    // The pen comes to rest on the last target.
    if let Some(last) = durations.last_mut()
        && ends.end.is_none()
    {
        *last += SETTLE_TIME / speed;
    }
    let (steps, pieces) = schedule(&durations, dynamics.dt);
    let mut builder = Problem::builder(system, steps);
    let terms: Vec<(Vec<f64>, Matrix)> = stroke
        .targets
        .iter()
        .map(|t| tracking_term(t, scale, nx, speed))
        .collect();
    // Each target's pieces (they come one after the other), its precision checked once.
    for group in pieces.chunk_by(|a, b| a.target == b.target) {
        let (reference, precision) = &terms[group[0].target];
        let steps = group.iter().map(|p| (p.steps.clone(), p.weight));
        builder = builder.track_pieces(reference.clone(), precision.clone(), steps);
    }
    let mut end_linear = None;
    builder = match ends.end {
        None => {
            let end: Vec<f64> = (0..nx)
                .map(|k| if k < 2 { 0.0 } else { DEFAULT_END_PRECISION })
                .collect();
            builder.track(steps - 1, vec![0.0; nx], Matrix::diagonal(&end))
        }
        Some(junction) => {
            let v = junction.velocity;
            let state = initial_state(
                nx,
                junction.point,
                [v[0] * speed / scale, v[1] * speed / scale],
                scale,
            );
            end_linear = Some(state.iter().map(|v| v * JUNCTION_PRECISION).collect());
            builder.track(
                steps - 1,
                state,
                Matrix::scaled_identity(nx, JUNCTION_PRECISION),
            )
        }
    };
    let r = dynamics.control_weight(units_per_em)?;
    builder = builder.control_weight(Matrix::scaled_identity(2, r));
    let start_velocity = if nx >= 4 {
        [
            ends.start_velocity[0] * speed / scale,
            ends.start_velocity[1] * speed / scale,
        ]
    } else {
        [0.0; 2]
    };
    let start = initial_state(nx, stroke.entry.point, start_velocity, scale);
    let problem = builder.initial_state(start).build()?;
    Ok(StrokeProblem {
        problem,
        boundaries: boundaries(&durations, dynamics.dt, steps),
        scale,
        pieces,
        start_velocity,
        end_linear,
    })
}

/// The state at `point` (font units) moving at `velocity` (em units per second), every higher
/// derivative zero.
fn initial_state(nx: usize, point: [f64; 2], velocity: [f64; 2], scale: f64) -> Vec<f64> {
    let mut state = vec![0.0; nx];
    state[0] = point[0] / scale;
    state[1] = point[1] / scale;
    if nx >= 4 {
        state[2] = velocity[0];
        state[3] = velocity[1];
    }
    state
}

/// The reference state and precision of one target (position block, and velocity block when the
/// target has a velocity; velocities scale with `speed`).
fn tracking_term(target: &Target, scale: f64, nx: usize, speed: f64) -> (Vec<f64>, Matrix) {
    let mut reference = vec![0.0; nx];
    reference[0] = target.mean[0] / scale;
    reference[1] = target.mean[1] / scale;
    let mut q = Matrix::zeros(nx, nx);
    let p = position_precision(target, scale);
    q.set(0, 0, p[0]);
    q.set(0, 1, p[1]);
    q.set(1, 0, p[2]);
    q.set(1, 1, p[3]);
    if let Some(v) = target.velocity.filter(|_| nx >= 4) {
        let sd = v.sd * speed / scale;
        reference[2] = v.mean[0] * speed / scale;
        reference[3] = v.mean[1] * speed / scale;
        q.set(2, 2, 1.0 / (sd * sd));
        q.set(3, 3, 1.0 / (sd * sd));
    }
    (reference, q)
}

impl StrokeProblem {
    /// The linear terms `q_t = Q_t ξ̂_t` (em units) and the initial state of this problem with the
    /// targets of `stroke` moved to `means` and the pen starting at `start` (font units, one mean
    /// per target): the precisions, timing and control weights stay, so the problem's backward
    /// pass serves it through [`ductus_mpc::Riccati::feedforward`]. `stroke` and `speed` must be
    /// the ones the problem was built from; the start keeps the problem's initial velocity.
    pub fn moved_references(
        &self,
        stroke: &StrokePlan,
        start: [f64; 2],
        means: &[[f64; 2]],
        speed: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let nx = self.problem.system().state_dim();
        let steps = self.problem.steps();
        let mut linear = vec![0.0; steps * nx];
        let terms: Vec<Vec<f64>> = stroke
            .targets
            .iter()
            .zip(means)
            .map(|(target, mean)| {
                let moved = Target {
                    mean: *mean,
                    ..target.clone()
                };
                let (reference, q) = tracking_term(&moved, self.scale, nx, speed);
                (0..nx)
                    .map(|r| (0..nx).map(|c| q.get(r, c) * reference[c]).sum())
                    .collect()
            })
            .collect();
        for piece in &self.pieces {
            let Some(term) = terms.get(piece.target) else {
                continue;
            };
            for t in piece.steps.clone() {
                for (l, v) in linear[t * nx..(t + 1) * nx].iter_mut().zip(term) {
                    *l += piece.weight * v;
                }
            }
        }
        if let Some(end) = &self.end_linear {
            for (l, v) in linear[(steps - 1) * nx..].iter_mut().zip(end) {
                *l += v;
            }
        }
        (
            linear,
            initial_state(nx, start, self.start_velocity, self.scale),
        )
    }

    /// Solves for the mean movement (the iterative solver), in font units.
    pub fn mean(&self) -> ductus_mpc::Result<Motion> {
        let riccati = Riccati::new(&self.problem)?;
        Ok(Motion::from_trajectory(&riccati.rollout(), self.scale))
    }
}

impl Motion {
    /// A trajectory in em units as a motion in font units.
    pub fn from_trajectory(trajectory: &Trajectory, scale: f64) -> Self {
        let block = |t: usize, k: usize| -> [f64; 2] {
            let s = trajectory.state(t);
            match s.get(2 * k..2 * k + 2) {
                Some(v) => [v[0] * scale, v[1] * scale],
                None => [0.0, 0.0],
            }
        };
        let n = trajectory.steps();
        Self {
            dt: trajectory.dt(),
            positions: (0..n).map(|t| block(t, 0)).collect(),
            velocities: (0..n).map(|t| block(t, 1)).collect(),
            accelerations: (0..n).map(|t| block(t, 2)).collect(),
        }
    }

    /// Number of time steps.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the motion has no step.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The pen positions as points, for the distances of [`crate::measure`].
    pub fn points(&self) -> Vec<kurbo::Point> {
        self.positions
            .iter()
            .map(|p| kurbo::Point::new(p[0], p[1]))
            .collect()
    }
}
