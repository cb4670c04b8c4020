//! Minimal-intervention trajectories [4.1, eq. 4–5]: a stepwise reference of Gaussian targets.

use crate::control_weight::ControlWeight;
use crate::error::{Error, Result, check_finite, check_len};
use crate::matrix::Matrix;
use crate::problem::{Problem, check_steps};
use crate::system::LinearSystem;
use crate::target::{GaussianTarget, Sensor, check_positive};

/// Default precision on every derivative at the last step, which brings the pen to rest.
///
/// The paper uses 1e15; relative to the precisions of millimetre-sized targets 1e6 already pins
/// the end velocity to zero within 1e-6, and it keeps the batch normal equations factorable.
pub const DEFAULT_END_PRECISION: f64 = 1e6;

/// Default maximum displacement `d` of eq. 10, as a fraction of the diagonal of the targets'
/// bounding box. At 1 % the pen flows through a letter's targets in one smooth movement; near 100 %
/// it tracks each target so tightly that it stops on every one (stop-and-go with ringing).
pub const DEFAULT_DISPLACEMENT_FRACTION: f64 = 0.01;

/// A sequence of Gaussian targets followed one after the other (a "motor plan" of one stroke).
///
/// Step `t` of `N` tracks target `⌊t·m/N⌋` (local isochrony) unless per-target durations are given;
/// `Q_t = Cᵀ Σ⁻¹ C` with the sensor `C`; the last step adds [`DEFAULT_END_PRECISION`] on every
/// derivative. The pen starts at rest on the first target unless an initial state is given.
#[derive(Debug, Clone, PartialEq)]
pub struct MinimalIntervention {
    targets: Vec<GaussianTarget>,
    durations: Option<Vec<f64>>,
    sensor: Sensor,
    control: Option<ControlWeight>,
    end_precision: Option<f64>,
    initial_state: Option<Vec<f64>>,
}

impl MinimalIntervention {
    /// Targets in order, with the defaults: equal durations, position sensor, `R` from a maximum
    /// displacement of [`DEFAULT_DISPLACEMENT_FRACTION`] of the targets' bounding box, rest at the end.
    pub fn new(targets: Vec<GaussianTarget>) -> Self {
        Self {
            targets,
            durations: None,
            sensor: Sensor::position(),
            control: None,
            end_precision: Some(DEFAULT_END_PRECISION),
            initial_state: None,
        }
    }

    /// Relative durations, one per target (positive; normalised to the horizon).
    pub fn durations(mut self, durations: Vec<f64>) -> Self {
        self.durations = Some(durations);
        self
    }

    /// The sensor: which derivatives the targets constrain.
    pub fn sensor(mut self, sensor: Sensor) -> Self {
        self.sensor = sensor;
        self
    }

    /// The control weight.
    pub fn control(mut self, control: ControlWeight) -> Self {
        self.control = Some(control);
        self
    }

    /// The precision added on every derivative at the last step; `None` lets the pen end moving.
    pub fn end_precision(mut self, precision: Option<f64>) -> Self {
        self.end_precision = precision;
        self
    }

    /// A given initial state instead of rest on the first target.
    pub fn initial_state(mut self, state: Vec<f64>) -> Self {
        self.initial_state = Some(state);
        self
    }

    /// The targets.
    pub fn targets(&self) -> &[GaussianTarget] {
        &self.targets
    }

    /// The first step of each target, plus `steps` at the end (`m + 1` boundaries).
    pub fn boundaries(&self, steps: usize) -> Result<Vec<usize>> {
        let m = self.targets.len();
        if m == 0 {
            return Err(Error::NoTargets {
                what: "minimal-intervention plan",
            });
        }
        check_steps(steps)?;
        if steps < m {
            return Err(Error::InvalidParameter {
                name: "steps",
                reason: format!("{m} targets need at least {m} steps, got {steps}"),
            });
        }
        let bounds: Vec<usize> = match &self.durations {
            // t belongs to ⌊t·m/N⌋, so target i starts at ⌈i·N/m⌉.
            None => (0..=m).map(|i| (i * steps).div_ceil(m)).collect(),
            Some(durations) => {
                check_len(durations.len(), m, || "target durations".into())?;
                for &d in durations {
                    check_positive(d, "target duration")?;
                }
                let total: f64 = durations.iter().sum();
                let mut acc = 0.0;
                let mut bounds = vec![0];
                for d in &durations[..m - 1] {
                    acc += d;
                    bounds.push(((acc / total) * steps as f64).round() as usize);
                }
                bounds.push(steps);
                bounds
            }
        };
        if let Some(i) = bounds.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::InvalidParameter {
                name: "target durations",
                reason: format!("target {i} gets no step of the {steps}"),
            });
        }
        Ok(bounds)
    }

    /// The target followed at each step.
    pub fn assignment(&self, steps: usize) -> Result<Vec<usize>> {
        let bounds = self.boundaries(steps)?;
        Ok((0..steps)
            .map(|t| bounds.partition_point(|&b| b <= t) - 1)
            .collect())
    }

    /// The LQT problem of this plan over `steps` states of `system`.
    pub fn problem(&self, system: &LinearSystem, steps: usize) -> Result<Problem> {
        self.sensor.check(system)?;
        let (nx, d) = (system.state_dim(), system.position_dim());
        let bounds = self.boundaries(steps)?;
        let sensed = self.sensor.len(d);
        let mut builder = Problem::builder(system.clone(), steps);
        for (i, target) in self.targets.iter().enumerate() {
            check_len(target.mean().len(), sensed, || {
                format!("mean of target {i}")
            })?;
            let (q, reference) = self.sensor.embed(target.precision(), target.mean(), d, nx);
            builder = builder.track_steps(bounds[i]..bounds[i + 1], reference, q);
        }
        if let Some(p) = self.end_precision {
            check_positive(p, "end precision")?;
            let diagonal: Vec<f64> = (0..nx).map(|i| if i < d { 0.0 } else { p }).collect();
            builder = builder.track(steps - 1, vec![0.0; nx], Matrix::diagonal(&diagonal));
        }
        let control = match &self.control {
            Some(c) => c.clone(),
            None => ControlWeight::MaxDisplacement(self.default_displacement()),
        };
        builder = builder.control_weight(control.resolve(system, steps, self.targets.len())?);
        let initial = match &self.initial_state {
            Some(x) => {
                check_finite(x, || "initial state".into())?;
                x.clone()
            }
            None => {
                let mut x = vec![0.0; nx];
                // At rest on the first target's position (the first sensed block is position when
                // the sensor senses it; otherwise start at the origin).
                if self.sensor.sensed_orders()[0] == 0 {
                    x[..d].copy_from_slice(&self.targets[0].mean()[..d]);
                }
                x
            }
        };
        builder.initial_state(initial).build()
    }

    /// The default `d`: a fraction of the diagonal of the targets' bounding box (of 1 if they coincide).
    fn default_displacement(&self) -> f64 {
        let d = self.targets[0].mean().len();
        let mut lo = vec![f64::INFINITY; d];
        let mut hi = vec![f64::NEG_INFINITY; d];
        for t in &self.targets {
            for (k, v) in t.mean().iter().enumerate() {
                lo[k] = lo[k].min(*v);
                hi[k] = hi[k].max(*v);
            }
        }
        let size = lo
            .iter()
            .zip(&hi)
            .map(|(a, b)| (b - a) * (b - a))
            .sum::<f64>()
            .sqrt();
        DEFAULT_DISPLACEMENT_FRACTION * if size > 0.0 { size } else { 1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::Discretization;

    fn targets(m: usize) -> Vec<GaussianTarget> {
        (0..m)
            .map(|i| GaussianTarget::isotropic(vec![i as f64, 0.0], 0.01).unwrap())
            .collect()
    }

    #[test]
    fn stepwise_assignment_is_floor_t_m_over_n() {
        for (m, n) in [(4, 200), (3, 10), (7, 50), (5, 5), (1, 9)] {
            let plan = MinimalIntervention::new(targets(m));
            let assignment = plan.assignment(n).unwrap();
            for (t, &s) in assignment.iter().enumerate() {
                assert_eq!(s, t * m / n, "m = {m}, N = {n}, t = {t}");
            }
        }
        let plan = MinimalIntervention::new(targets(3)).durations(vec![1.0, 2.0, 1.0]);
        assert_eq!(plan.boundaries(100).unwrap(), [0, 25, 75, 100]);
        assert!(
            MinimalIntervention::new(targets(3))
                .durations(vec![1.0, 0.0, 1.0])
                .boundaries(100)
                .is_err()
        );
        assert!(
            MinimalIntervention::new(targets(3))
                .durations(vec![1.0, 1e-9, 1.0])
                .boundaries(100)
                .is_err()
        );
        assert!(MinimalIntervention::new(targets(5)).boundaries(4).is_err());
        assert!(matches!(
            MinimalIntervention::new(vec![]).boundaries(10),
            Err(Error::NoTargets { .. })
        ));
    }

    #[test]
    fn wrong_sizes_are_rejected() {
        let system =
            LinearSystem::integrator_chain(3, 2, 0.01, Discretization::ZeroOrderHold).unwrap();
        let bad = vec![GaussianTarget::isotropic(vec![0.0, 0.0, 0.0], 1.0).unwrap()];
        assert!(matches!(
            MinimalIntervention::new(bad).problem(&system, 10),
            Err(Error::DimensionMismatch { .. })
        ));
        let plan = MinimalIntervention::new(targets(2)).sensor(Sensor::orders(&[0, 3]).unwrap());
        assert!(matches!(
            plan.problem(&system, 10),
            Err(Error::InvalidParameter { name: "sensor", .. })
        ));
        let plan = MinimalIntervention::new(targets(2)).control(ControlWeight::Constant(-1.0));
        assert!(plan.problem(&system, 10).is_err());
    }
}
