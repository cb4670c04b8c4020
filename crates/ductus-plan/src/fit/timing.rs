//! When the pen should pass each point of a stroke.
//!
//! Segments between salient points get durations by local isochrony; within a segment the speed
//! follows the curvature (slower in bends) and the stroke starts and ends at rest.

use kurbo::Point;

use super::FitOptions;

/// Time the pen rests on the first target before it moves, seconds.
pub(crate) const DWELL: f64 = 0.03;

/// Length of a sub-movement that takes exactly `FitOptions::segment_time`, em.
pub(crate) const REFERENCE_LENGTH: f64 = 0.25;

/// Exponent of local isochrony: `T ∝ ℓ^0.5`, between perfect isochrony (0, a duration
/// independent of length) and constant speed (1).
pub(crate) const ISOCHRONY_EXPONENT: f64 = 0.5;

/// Curvature added to the path's before taking its power (em⁻¹): a straight line is not
/// infinitely fast.
const STRAIGHT_CURVATURE: f64 = 1.0;

/// Exponent of the speed–curvature relation used for timing inside a segment (speed ∝ κ^−⅓,
/// the human value).
const SPEED_CURVATURE_EXPONENT: f64 = 1.0 / 3.0;

/// Shortest movement time of a stroke, seconds: even a short mark is a sub-movement of its own
/// (about the duration of one ballistic stroke of handwriting).
pub(crate) const MIN_STROKE_TIME: f64 = 0.15;

/// Length over which the pen accelerates from rest and brakes to rest, em.
const RAMP_LENGTH: f64 = 0.06;

/// Time along a stroke sampled at equal arclength.
#[derive(Clone, Debug)]
pub(crate) struct Clock {
    /// Time at each sample, seconds (the first is [`DWELL`]).
    times: Vec<f64>,
    spacing: f64,
}

impl Clock {
    /// The clock of a stroke with samples `spacing` apart, curvature `kappa` and salient points
    /// at the arclengths `salient` (ends included).
    pub(crate) fn new(
        samples: &[Point],
        kappa: &[f64],
        spacing: f64,
        salient: &[f64],
        options: &FitOptions,
    ) -> Self {
        let n = samples.len();
        let length = spacing * (n - 1) as f64;
        let ramp = RAMP_LENGTH.min(length / 3.0);
        // Slowness (1/speed, unnormalised) of each interval between samples.
        let slowness: Vec<f64> = (0..n - 1)
            .map(|k| {
                let s = (k as f64 + 0.5) * spacing;
                let bend = 0.5 * (kappa[k].abs() + kappa[k + 1].abs()) + STRAIGHT_CURVATURE;
                let envelope = ((s / ramp).min(1.0) * ((length - s) / ramp).min(1.0)).sqrt();
                bend.powf(SPEED_CURVATURE_EXPONENT) / envelope.max(1e-3)
            })
            .collect();
        // Each interval belongs to the segment containing its midpoint.
        let segment_of = |k: usize| {
            let s = (k as f64 + 0.5) * spacing;
            salient
                .partition_point(|&p| p <= s)
                .clamp(1, salient.len() - 1)
                - 1
        };
        let segments = salient.len() - 1;
        let mut weight = vec![0.0; segments];
        for (k, w) in slowness.iter().enumerate() {
            weight[segment_of(k)] += w;
        }
        let duration = |i: usize| {
            let l = salient[i + 1] - salient[i];
            options.segment_time * (l / REFERENCE_LENGTH).powf(ISOCHRONY_EXPONENT)
        };
        let total: f64 = (0..segments).map(duration).sum();
        // Short strokes (marks, dots drawn as tiny loops) take a writer a minimum time too.
        let stretch = (MIN_STROKE_TIME / total).max(1.0);
        let mut times = Vec::with_capacity(n);
        times.push(DWELL);
        for (k, w) in slowness.iter().enumerate() {
            let i = segment_of(k);
            let dt = if weight[i] > 0.0 {
                stretch * duration(i) * w / weight[i]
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

    /// The arclength the pen should have reached at time `t`.
    pub(crate) fn arclength_at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&x| x <= t);
        if i == 0 {
            return 0.0;
        }
        if i >= self.times.len() {
            return self.spacing * (self.times.len() - 1) as f64;
        }
        let (t0, t1) = (self.times[i - 1], self.times[i]);
        let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        self.spacing * ((i - 1) as f64 + f)
    }

    /// Where the pen should be at time `t`.
    pub(crate) fn position_at(&self, t: f64, samples: &[Point], spacing: f64) -> Point {
        let x = (self.arclength_at(t) / spacing).clamp(0.0, (samples.len() - 1) as f64);
        let k = (x.floor() as usize).min(samples.len().saturating_sub(2));
        samples[k].lerp(samples[(k + 1).min(samples.len() - 1)], x - k as f64)
    }
}
