//! Interpolation through sparse keypoints [4.2, eq. 6–7].

use crate::error::{Error, Result, check_finite, check_len};
use crate::matrix::Matrix;
use crate::problem::{Problem, check_steps};
use crate::system::LinearSystem;
use crate::target::check_positive;

/// Default dimensionless regularisation λ (see [`Interpolation::regularization`]): the paper's
/// 1e-15, which makes the path pass through the keypoints to about √λ ≈ 3e-8 of its size.
pub const DEFAULT_REGULARIZATION: f64 = 1e-15;

/// A state to pass through at a given step: the position, then optionally the first derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Keypoint {
    /// The step at which the keypoint is reached.
    pub step: usize,
    /// `D·(k+1)` values: position, velocity, … up to the k-th derivative.
    pub values: Vec<f64>,
}

impl Keypoint {
    /// A position to pass through at `step`.
    pub fn position(step: usize, position: Vec<f64>) -> Self {
        Self {
            step,
            values: position,
        }
    }

    /// A position and its derivatives (`[x, ẋ, ẍ, …]` concatenated) at `step`.
    pub fn with_derivatives(step: usize, values: Vec<f64>) -> Self {
        Self { step, values }
    }
}

/// Keypoints reached at given steps with a minimal control effort: with an order-3 system this is
/// the discrete minimum-jerk trajectory through via-points.
///
/// `Q_t = CᵀC` at each keypoint (the Euclidean distance to its given components), `Q = I` on the
/// whole state at the last step (the pen ends at rest, on the last keypoint if there is one there),
/// `R_t = λ · T^{2n−1} · dt · I` with `T` the duration and `n` the order — the paper's tiny `λI`
/// [4.2] made independent of the time step, the duration and the length unit. A keypoint at step 0
/// is the initial state (derivatives not given are zero).
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolation {
    keypoints: Vec<Keypoint>,
    regularization: f64,
    rest_at_end: bool,
    initial_state: Option<Vec<f64>>,
}

impl Interpolation {
    /// Interpolation through `keypoints` with the default regularisation, ending at rest.
    pub fn new(keypoints: Vec<Keypoint>) -> Self {
        Self {
            keypoints,
            regularization: DEFAULT_REGULARIZATION,
            rest_at_end: true,
            initial_state: None,
        }
    }

    /// The dimensionless regularisation λ.
    pub fn regularization(mut self, lambda: f64) -> Self {
        self.regularization = lambda;
        self
    }

    /// Whether the last step carries `Q = I` on the whole state (default true).
    pub fn rest_at_end(mut self, rest: bool) -> Self {
        self.rest_at_end = rest;
        self
    }

    /// The initial state, when no keypoint sits at step 0.
    pub fn initial_state(mut self, state: Vec<f64>) -> Self {
        self.initial_state = Some(state);
        self
    }

    /// The keypoints.
    pub fn keypoints(&self) -> &[Keypoint] {
        &self.keypoints
    }

    /// The LQT problem over `steps` states of `system`.
    pub fn problem(&self, system: &LinearSystem, steps: usize) -> Result<Problem> {
        if self.keypoints.is_empty() {
            return Err(Error::NoTargets {
                what: "interpolation",
            });
        }
        check_positive(self.regularization, "regularization λ")?;
        let (nx, d) = (system.state_dim(), system.position_dim());
        let order = system.derivative_blocks().ok_or(Error::InvalidParameter {
            name: "system",
            reason: "interpolation needs a state laid out as [x, ẋ, …]".into(),
        })?;
        check_steps(steps)?;
        let mut initial = self.initial_state.clone();
        let mut end_values: Option<&[f64]> = None;
        let mut builder = Problem::builder(system.clone(), steps);
        for (i, key) in self.keypoints.iter().enumerate() {
            let given = key.values.len();
            if given == 0 || given % d != 0 || given > nx {
                return Err(Error::DimensionMismatch {
                    what: format!("values of keypoint {i}"),
                    expected: format!("a multiple of {d} up to {nx}"),
                    found: given.to_string(),
                });
            }
            check_finite(&key.values, || format!("values of keypoint {i}"))?;
            if key.step >= steps {
                return Err(Error::StepOutOfRange {
                    what: format!("keypoint {i}"),
                    step: key.step,
                    steps,
                });
            }
            let mut reference = vec![0.0; nx];
            reference[..given].copy_from_slice(&key.values);
            if key.step == 0 {
                if initial.is_some() {
                    return Err(Error::InvalidParameter {
                        name: "initial state",
                        reason: "given both as a keypoint at step 0 and explicitly".into(),
                    });
                }
                initial = Some(reference);
                continue;
            }
            if key.step == steps - 1 && self.rest_at_end {
                end_values = Some(&key.values);
                continue;
            }
            let diagonal: Vec<f64> = (0..nx).map(|j| if j < given { 1.0 } else { 0.0 }).collect();
            builder = builder.track(key.step, reference, Matrix::diagonal(&diagonal));
        }
        if self.rest_at_end {
            let mut reference = vec![0.0; nx];
            if let Some(values) = end_values {
                reference[..values.len()].copy_from_slice(values);
            } else {
                // No keypoint at the end: only the derivatives are pinned (to rest).
                let diagonal: Vec<f64> = (0..nx).map(|j| if j < d { 0.0 } else { 1.0 }).collect();
                builder = builder.track(steps - 1, reference.clone(), Matrix::diagonal(&diagonal));
                reference.clear();
            }
            if !reference.is_empty() {
                builder = builder.track(steps - 1, reference, Matrix::identity(nx));
            }
        }
        let initial = initial.ok_or(Error::InvalidParameter {
            name: "initial state",
            reason: "interpolation needs a keypoint at step 0 or an explicit initial state".into(),
        })?;
        check_len(initial.len(), nx, || "initial state".into())?;
        let duration = (steps - 1) as f64 * system.dt();
        let r =
            self.regularization * ductus_maths::powi(duration, 2 * order as i32 - 1) * system.dt();
        builder
            .control_weight(Matrix::scaled_identity(system.control_dim(), r))
            .initial_state(initial)
            .build()
    }
}
