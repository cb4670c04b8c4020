//! Fractional schedules: which of a sequence of targets, each held for a duration, acts on which
//! steps of a problem and with what weight ([`ProblemBuilder::track_steps`] takes the pieces).
//!
//! [`ProblemBuilder::track_steps`]: crate::ProblemBuilder::track_steps

use std::ops::Range;

/// A run of steps over which one target acts with one weight: the whole of each step of a run
/// inside the target's period (weight 1), or the share of a step its period covers.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The target's index.
    pub target: usize,
    /// The steps.
    pub steps: Range<usize>,
    /// The share of each step's time the target covers, in (0, 1].
    pub weight: f64,
}

/// Step count and schedule of targets with the given durations (seconds) at `dt`.
///
/// Target `i` acts from `τᵢ₋₁` to `τᵢ = d₀ + … + dᵢ` (the first from the start, the last until the
/// end); step `k` stands for the time `[(k − ½) dt, (k + ½) dt)`, and each target weighs on a step
/// by the share of that time its period covers. The weights of a step add up to 1, and the
/// problem changes continuously with the durations — a target that starts a fraction of a step
/// later loses that fraction of its first step to the target before — so that timing can be
/// optimised, and so that a plan means the same at any `dt`. The last step is at `τ_{m−1}`,
/// rounded (at least one step after the start).
pub fn schedule(durations: &[f64], dt: f64) -> (usize, Vec<Piece>) {
    let m = durations.len();
    let mut ends = Vec::with_capacity(m);
    let mut time = 0.0;
    for d in durations {
        time += d / dt;
        ends.push(time);
    }
    let steps = (time.round() as usize + 1).max(2);
    let mut pieces: Vec<Piece> = Vec::with_capacity(3 * m);
    let mut push = |target: usize, step: usize, weight: f64| {
        if weight <= 0.0 {
            return;
        }
        if let Some(last) = pieces.last_mut()
            && last.target == target
            && last.weight == weight
            && last.steps.end == step
        {
            last.steps.end += 1;
            return;
        }
        pieces.push(Piece {
            target,
            steps: step..step + 1,
            weight,
        });
    };
    let mut target = 0;
    for k in 0..steps {
        let (lo, hi) = (k as f64 - 0.5, k as f64 + 0.5);
        // Targets whose period overlaps the step's cell, in order.
        let mut from = lo;
        while from < hi {
            let end = if target + 1 >= m {
                f64::INFINITY
            } else {
                ends[target]
            };
            let to = end.min(hi);
            push(target, k, to - from);
            if end >= hi {
                break;
            }
            from = to;
            target += 1;
        }
    }
    (steps, pieces)
}
