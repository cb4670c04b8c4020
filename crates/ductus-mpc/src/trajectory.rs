//! Time-stamped state sequences: what every solver and sampler returns.

/// A trajectory of `N` states and `N − 1` controls of a [`LinearSystem`](crate::LinearSystem).
///
/// State `t` is reached at time `t·dt`; control `t` acts between states `t` and `t + 1`. For an
/// integrator chain the state is `[x, ẋ, …, x⁽ⁿ⁻¹⁾]`, so [`Trajectory::position`] and
/// [`Trajectory::velocity`] are slices of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub(crate) state_dim: usize,
    pub(crate) control_dim: usize,
    pub(crate) position_dim: usize,
    pub(crate) dt: f64,
    pub(crate) states: Vec<f64>,
    pub(crate) controls: Vec<f64>,
}

impl Trajectory {
    /// A zero trajectory of `steps` states, to be filled by a sampler's `sample_into`.
    pub(crate) fn zeros(
        steps: usize,
        state_dim: usize,
        control_dim: usize,
        position_dim: usize,
        dt: f64,
    ) -> Self {
        Self {
            state_dim,
            control_dim,
            position_dim,
            dt,
            states: vec![0.0; steps * state_dim],
            controls: vec![0.0; steps.saturating_sub(1) * control_dim],
        }
    }

    /// Number of states `N`.
    pub fn steps(&self) -> usize {
        self.states.len() / self.state_dim
    }

    /// The time step in seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of state `t` in seconds.
    pub fn time(&self, t: usize) -> f64 {
        t as f64 * self.dt
    }

    /// Size of one state.
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// Size of one control.
    pub fn control_dim(&self) -> usize {
        self.control_dim
    }

    /// Number of position components (D).
    pub fn position_dim(&self) -> usize {
        self.position_dim
    }

    /// State `t`.
    pub fn state(&self, t: usize) -> &[f64] {
        &self.states[t * self.state_dim..(t + 1) * self.state_dim]
    }

    /// Position at step `t` (the first D components of the state).
    pub fn position(&self, t: usize) -> &[f64] {
        &self.state(t)[..self.position_dim]
    }

    /// Velocity at step `t` when the state holds one (an integrator chain of order ≥ 2).
    pub fn velocity(&self, t: usize) -> Option<&[f64]> {
        let d = self.position_dim;
        (self.state_dim >= 2 * d).then(|| &self.state(t)[d..2 * d])
    }

    /// Control `t`, for `t < N − 1`.
    pub fn control(&self, t: usize) -> &[f64] {
        &self.controls[t * self.control_dim..(t + 1) * self.control_dim]
    }

    /// All states, row after row.
    pub fn states(&self) -> &[f64] {
        &self.states
    }

    /// All controls, row after row.
    pub fn controls(&self) -> &[f64] {
        &self.controls
    }

    /// The positions, one slice per step.
    pub fn positions(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        (0..self.steps()).map(|t| self.position(t))
    }

    /// Pen speed at each step: the norm of the velocity block when the state has one, otherwise
    /// the finite difference of positions (forward, and backward at the last step).
    pub fn speeds(&self) -> Vec<f64> {
        let n = self.steps();
        (0..n)
            .map(|t| match self.velocity(t) {
                Some(v) => norm(v),
                None if n < 2 => 0.0,
                None => {
                    let (a, b) = if t + 1 < n { (t, t + 1) } else { (t - 1, t) };
                    distance(self.position(a), self.position(b)) / self.dt
                }
            })
            .collect()
    }

    /// The diagonal of the bounding box of the positions: the size tolerances are relative to.
    pub fn extent(&self) -> f64 {
        let d = self.position_dim;
        let mut lo = vec![f64::INFINITY; d];
        let mut hi = vec![f64::NEG_INFINITY; d];
        for p in self.positions() {
            for k in 0..d {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let diagonal: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| b - a).collect();
        norm(&diagonal)
    }

    /// The largest distance between the positions of two trajectories of the same length.
    ///
    /// # Panics
    /// If the trajectories have different lengths or dimensions.
    pub fn max_position_gap(&self, other: &Self) -> f64 {
        assert_eq!(
            self.steps(),
            other.steps(),
            "trajectories of different lengths"
        );
        assert_eq!(
            self.position_dim, other.position_dim,
            "trajectories of different dimensions"
        );
        self.positions()
            .zip(other.positions())
            .map(|(a, b)| distance(a, b))
            .fold(0.0, f64::max)
    }
}

/// A solver's answer: the optimal trajectory and the optimal cost J* [eq. 3].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The optimal states and controls.
    pub trajectory: Trajectory,
    /// The optimal cost, as the solver computed it (value function or least-squares residual).
    pub cost: f64,
}

pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}
