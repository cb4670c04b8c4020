//! When the pen should pass each point of a stroke.
//!
//! Each segment between two salient points is one sub-movement with a duration of its own; the
//! model gives it one by local isochrony ([`model_durations`]) and the fit then optimises it.
//! Within a segment the speed follows the curvature (slower in bends, the power law) and the
//! stroke starts and ends at rest: the [`Clock`] of given segment durations.

/// Length of a sub-movement that takes exactly `FitOptions::segment_time`, em.
pub(crate) const REFERENCE_LENGTH: f64 = 0.25;

/// Exponent of local isochrony: `T ∝ ℓ^0.3`, between perfect isochrony (0, a duration
/// independent of length) and constant speed (1); what the timing optimisation finds on
/// average (0.28 over the lower-case letters of the Hershey scripts).
pub(crate) const ISOCHRONY_EXPONENT: f64 = 0.3;

/// Curvature added to the path's before taking its power (em⁻¹): a straight line is not
/// infinitely fast.
const STRAIGHT_CURVATURE: f64 = 1.0;

/// Exponent of the speed–curvature relation used for timing inside a segment (speed ∝ κ^−⅓,
/// the human value).
const SPEED_CURVATURE_EXPONENT: f64 = 1.0 / 3.0;

/// Shortest movement time of a stroke, seconds: even a short mark is a sub-movement of its own
/// (about the duration of one ballistic stroke of handwriting).
pub(crate) const MIN_STROKE_TIME: f64 = 0.1;

/// Length over which the pen accelerates from rest and brakes to rest, em.
const RAMP_LENGTH: f64 = 0.04;

/// How much longer the first segment of a stroke takes than the model's duration for its length:
/// the pen starts from rest (the factor a join takes away again).
pub(crate) const FIRST_SEGMENT: f64 = 1.4;

/// How much longer the last segment of a stroke takes: the pen slows for the end (the braking
/// itself is the problem's [`crate::SETTLE_TIME`]).
pub(crate) const LAST_SEGMENT: f64 = 1.2;

/// The model's duration of each segment between consecutive `salient` points (arclengths, em),
/// seconds: `segment_time · (ℓ / REFERENCE_LENGTH)^ISOCHRONY_EXPONENT`, the first and last
/// segments longer ([`FIRST_SEGMENT`], [`LAST_SEGMENT`]), stretched so that the stroke takes at
/// least [`MIN_STROKE_TIME`]. The factors are about what the timing optimisation finds on
/// average over the lower-case letters of the Hershey scripts, so that it starts close to its
/// optimum.
pub(crate) fn model_durations(salient: &[f64], segment_time: f64) -> Vec<f64> {
    let n = salient.len().saturating_sub(1);
    let mut out: Vec<f64> = salient
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let d = segment_time
                * ductus_maths::powf(
                    (w[1] - w[0]).max(0.0) / REFERENCE_LENGTH,
                    ISOCHRONY_EXPONENT,
                );
            // The last segment slows for the end, the first starts from rest; a segment that
            // does both takes the longer of the two.
            if i + 1 == n {
                d * LAST_SEGMENT
            } else if i == 0 {
                d * FIRST_SEGMENT
            } else {
                d
            }
        })
        .collect();
    let total: f64 = out.iter().sum();
    if total > 0.0 && total < MIN_STROKE_TIME {
        let k = MIN_STROKE_TIME / total;
        out.iter_mut().for_each(|d| *d *= k);
    }
    out
}

/// Time along a stroke sampled at equal arclength.
#[derive(Clone, Debug)]
pub(crate) struct Clock {
    /// Time at each sample, seconds from the start.
    times: Vec<f64>,
    spacing: f64,
}

/// The slowness (1/speed, unnormalised) of each interval between samples `spacing` apart with
/// curvature `kappa`: the power law, and the acceleration from rest and the braking to rest at
/// the stroke's ends. It depends on the path only, so a stroke computes it once.
pub(crate) fn slowness(kappa: &[f64], spacing: f64) -> Vec<f64> {
    let n = kappa.len();
    let length = spacing * (n - 1) as f64;
    let ramp = RAMP_LENGTH.min(length / 3.0);
    (0..n - 1)
        .map(|k| {
            let s = (k as f64 + 0.5) * spacing;
            let bend = 0.5 * (kappa[k].abs() + kappa[k + 1].abs()) + STRAIGHT_CURVATURE;
            let envelope = ((s / ramp).min(1.0) * ((length - s) / ramp).min(1.0)).sqrt();
            ductus_maths::powf(bend, SPEED_CURVATURE_EXPONENT) / envelope.max(1e-3)
        })
        .collect()
}

impl Clock {
    /// The clock of a stroke with samples `spacing` apart whose intervals have the given
    /// `slowness`, salient points at the arclengths `salient` (ends included) and segment
    /// `durations` (one per gap between salient points, seconds).
    pub(crate) fn new(slowness: &[f64], spacing: f64, salient: &[f64], durations: &[f64]) -> Self {
        let segments = salient.len().saturating_sub(1).max(1);
        // Each interval belongs to the segment containing its midpoint.
        let segment_of = |k: usize| {
            let s = (k as f64 + 0.5) * spacing;
            salient.partition_point(|&p| p <= s).clamp(1, segments) - 1
        };
        let mut weight = vec![0.0; segments];
        for (k, w) in slowness.iter().enumerate() {
            weight[segment_of(k)] += w;
        }
        let mut times = Vec::with_capacity(slowness.len() + 1);
        times.push(0.0);
        for (k, w) in slowness.iter().enumerate() {
            let i = segment_of(k);
            let d = durations.get(i).copied().unwrap_or(0.0);
            let dt = if weight[i] > 0.0 {
                d * w / weight[i]
            } else {
                0.0
            };
            times.push(times[k] + dt);
        }
        Self { times, spacing }
    }

    /// The time the pen passes arclength `s`.
    pub(crate) fn time_at(&self, s: f64) -> f64 {
        let x = (s / self.spacing).clamp(0.0, (self.times.len() - 1) as f64);
        let k = (x.floor() as usize).min(self.times.len().saturating_sub(2));
        let f = x - k as f64;
        self.times[k] + f * (self.times[(k + 1).min(self.times.len() - 1)] - self.times[k])
    }
}
