//! The one error type of the crate: every bad input has its variant.

/// Why a system, problem, formulation or solver refused its input.
///
/// Every variant names the offending value (`what`) so that a caller several layers up can report
/// it without knowing how it was built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A trajectory needs an initial state and at least one controlled step.
    #[error("a trajectory needs at least 2 steps, got {steps}")]
    TooFewSteps {
        /// The number of steps asked for.
        steps: usize,
    },
    /// More steps than a solver accepts; the limit is a named constant with its reason.
    #[error("{steps} steps exceed the {solver} solver's limit of {limit}")]
    TooManySteps {
        /// The number of steps asked for.
        steps: usize,
        /// The limit that was exceeded.
        limit: usize,
        /// Which solver or builder has that limit.
        solver: &'static str,
    },
    /// The order of an integrator chain must lie in `1..=MAX_ORDER`.
    #[error("system order must be between 1 and {max}, got {order}")]
    InvalidOrder {
        /// The order asked for.
        order: usize,
        /// The largest supported order.
        max: usize,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite (NaN or infinity)")]
    NotFinite {
        /// Which value.
        what: String,
    },
    /// A vector or matrix has the wrong size.
    #[error("{what} has the wrong size: expected {expected}, got {found}")]
    DimensionMismatch {
        /// Which value.
        what: String,
        /// The expected size, e.g. `8` or `8×8`.
        expected: String,
        /// The size found.
        found: String,
    },
    /// A matrix that must be symmetric positive definite is not (a covariance, a control weight).
    #[error("{what} is not symmetric positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: String,
    },
    /// A precision matrix must be symmetric positive semidefinite.
    #[error("{what} is not symmetric positive semidefinite")]
    NotPositiveSemidefinite {
        /// Which matrix.
        what: String,
    },
    /// A formulation was given nothing to track.
    #[error("{what} has no targets")]
    NoTargets {
        /// Which formulation.
        what: &'static str,
    },
    /// A step index lies outside the horizon.
    #[error("{what} refers to step {step}, outside 0..{steps}")]
    StepOutOfRange {
        /// Which value.
        what: String,
        /// The step given.
        step: usize,
        /// The number of steps of the problem.
        steps: usize,
    },
    /// A parameter is out of its domain (negative variance, zero duration, …).
    #[error("invalid {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The batch normal equations could not be factored: the problem is too badly conditioned for
    /// the batch solver in double precision (the iterative solver still works).
    #[error(
        "the batch system is numerically singular at pivot {pivot} of {size}; \
         raise the control weight R or use the iterative solver"
    )]
    IllConditioned {
        /// Where the Cholesky factorisation broke down.
        pivot: usize,
        /// The size of the system.
        size: usize,
    },
}

/// The crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that every value is finite, naming `what` otherwise.
pub(crate) fn check_finite(values: &[f64], what: impl FnOnce() -> String) -> Result<()> {
    if all_finite(values) {
        Ok(())
    } else {
        Err(Error::NotFinite { what: what() })
    }
}

/// Whether every value is finite. It runs on every input of every solver, so it has no branch per
/// value (it vectorises) and runs on the best instruction set of the machine.
pub(crate) fn all_finite(values: &[f64]) -> bool {
    struct Op<'a>(&'a [f64]);
    impl pulp::WithSimd for Op<'_> {
        type Output = bool;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> bool {
            // `0·v` is ±0 for a finite `v` and NaN otherwise, and NaN stays in a sum.
            let mut sums = [0.0f64; 16];
            let mut chunks = self.0.chunks_exact(16);
            for chunk in &mut chunks {
                for (s, v) in sums.iter_mut().zip(chunk) {
                    *s += 0.0 * v;
                }
            }
            sums.iter().all(|&s| s == 0.0) && chunks.remainder().iter().all(|v| v.is_finite())
        }
    }
    if values.len() < 16 {
        return values.iter().all(|v| v.is_finite());
    }
    pulp::Arch::new().dispatch(Op(values))
}

/// Checks a length, naming `what` otherwise.
pub(crate) fn check_len(
    found: usize,
    expected: usize,
    what: impl FnOnce() -> String,
) -> Result<()> {
    if found == expected {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            what: what(),
            expected: expected.to_string(),
            found: found.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn all_finite_finds_every_non_finite_value() {
        for len in [0usize, 1, 15, 16, 17, 40, 1000] {
            let values: Vec<f64> = (0..len).map(|i| (i as f64 - 7.5) * 1e300).collect();
            assert!(all_finite(&values), "len {len}");
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN] {
                for at in [0, len / 2, len.saturating_sub(1)]
                    .into_iter()
                    .filter(|&i| i < len)
                {
                    let mut values = values.clone();
                    values[at] = bad;
                    assert!(!all_finite(&values), "len {len}, {bad} at {at}");
                }
            }
        }
        assert!(all_finite(&[-0.0, f64::MAX, f64::MIN, f64::MIN_POSITIVE]));
    }
}
