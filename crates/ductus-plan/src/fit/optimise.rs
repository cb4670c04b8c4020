//! The timing of a plan optimised: the duration of every segment and the scale of the ellipses,
//! by Levenberg–Marquardt on their logarithms (so that they stay positive), with the means
//! solved afresh for every timing tried (variable projection).
//!
//! The cost adds three things. The shape: the distance of the path's stations to the movement
//! and of the movement (at [`PROBES`] equally spaced times) to the path, in every scenario, in
//! units of the tolerance — time-free, so that the pen may keep its own pace. Isochrony: each
//! duration's log ratio to the model's. Minimum time: the total time over the model's.

use kurbo::Point;

use super::FitOptions;
use super::path::{Candidate, Path};
use crate::measure::PolylineIndex;

/// Levenberg–Marquardt steps at most per iteration asked for (a step is one solve).
const STEPS_PER_ITERATION: usize = 2;

/// Step of the finite differences of the logarithms.
const DIFFERENCE_STEP: f64 = 0.03;

/// Times at which the movement is compared with the path in the shape residuals.
const PROBES: usize = 48;

/// Stations at most in the shape residuals (evenly chosen among all).
const RESIDUAL_STATIONS: usize = 64;

/// Weight of the isochrony regulariser: the residual per segment is this times the log of its
/// duration over the model's.
const ISOCHRONY_WEIGHT: f64 = 0.3;

/// Weight of the regulariser of the ellipses' scales: the residual is this times the log of
/// each factor.
const COVARIANCE_WEIGHT: f64 = 1.0;

/// Largest change of the ellipses' scales, as a log: a factor of e either way.
const COVARIANCE_RANGE: f64 = 1.0;

/// Weight of the minimum-time term: its residual is `√(w · T / T̂)`.
const TIME_WEIGHT: f64 = 1.5;

/// Shortest segment duration the optimiser may choose, seconds (four steps of the default pen).
pub(crate) const MIN_SEGMENT_TIME: f64 = 0.02;

/// Largest change of a logarithm in one step.
const MAX_STEP: f64 = 0.7;

/// What the optimiser chooses besides the means: the duration of every segment and the scale
/// of the targets' ellipses along and across the path.
#[derive(Clone, Debug)]
pub(crate) struct Timing {
    /// Segment durations, seconds.
    pub(crate) durations: Vec<f64>,
    /// Factor on the standard deviations along the path.
    pub(crate) along: f64,
    /// Factor on the standard deviations across the path.
    pub(crate) across: f64,
}

impl Timing {
    /// The model's timing of `points`, the ellipses as the options give them.
    pub(crate) fn model(path: &Path, points: &[f64], options: &FitOptions) -> Self {
        Self {
            durations: path.model_durations(points, options),
            along: 1.0,
            across: 1.0,
        }
    }

    /// The optimiser's parameters: the logarithms of the durations, then of the two factors.
    fn params(&self) -> Vec<f64> {
        self.durations
            .iter()
            .map(|d| ductus_maths::ln(d.max(MIN_SEGMENT_TIME)))
            .chain([ductus_maths::ln(self.along), ductus_maths::ln(self.across)])
            .collect()
    }

    fn from_params(params: &[f64]) -> Self {
        let n = params.len() - 2;
        Self {
            durations: params[..n].iter().map(|&l| ductus_maths::exp(l)).collect(),
            along: ductus_maths::exp(params[n]),
            across: ductus_maths::exp(params[n + 1]),
        }
    }
}

impl Path {
    /// The residuals of the optimiser at `params`, the parameters of `timing`, or `None` when
    /// the plan cannot be solved. The movement is the path's remembered one when the path has
    /// solved this plan before (the optimiser's last step, measured as a candidate).
    fn residuals(
        &self,
        points: &[f64],
        timing: &Timing,
        params: &[f64],
        prior: &[f64],
        options: &FitOptions,
    ) -> Option<Vec<f64>> {
        let movement = self.movement(points, timing, options).0?;
        let mut out = Vec::with_capacity(
            movement.scenarios.len() * (RESIDUAL_STATIONS + PROBES + 3) + params.len() + 1,
        );
        for (positions, weight) in &movement.scenarios {
            self.shape_residuals(positions, options.tolerance() / weight.sqrt(), &mut out);
        }
        let segments = timing.durations.len();
        let (mut total, mut model) = (0.0, 0.0);
        for (l, p) in params[..segments].iter().zip(prior) {
            out.push(ISOCHRONY_WEIGHT * (l - p));
            total += ductus_maths::exp(*l);
            model += ductus_maths::exp(*p);
        }
        for l in &params[segments..] {
            out.push(COVARIANCE_WEIGHT * l);
        }
        out.push((TIME_WEIGHT * total / model).sqrt());
        Some(out)
    }

    /// The time-free shape residuals of a movement through `positions` (em), divided by
    /// `scale`: the distance of the stations to the movement, of the movement at [`PROBES`]
    /// equally spaced times to the path, and where the movement ends from the path's end.
    fn shape_residuals(&self, positions: &[Point], scale: f64, out: &mut Vec<f64>) {
        let stations = &self.station_points;
        let stride = stations.len().div_ceil(RESIDUAL_STATIONS).max(1);
        let w = 1.0 / (scale * (stations.len().div_ceil(stride) as f64).sqrt());
        let movement = PolylineIndex::new(positions);
        for p in stations.iter().step_by(stride) {
            out.push(w * movement.distance(*p));
        }
        let w = 1.0 / (scale * (PROBES as f64).sqrt());
        let last = positions.len() - 1;
        for j in 0..PROBES {
            let x = last as f64 * j as f64 / (PROBES - 1) as f64;
            let k = (x.floor() as usize).min(last);
            let p = positions[k].lerp(positions[(k + 1).min(last)], x - k as f64);
            out.push(w * self.path_index.distance(p));
        }
        let end = positions[last] - stations[stations.len() - 1];
        out.push(end.x / scale);
        out.push(end.y / scale);
    }

    /// The plan of `points` with its timing optimised from `start` (up to `iterations`
    /// Levenberg–Marquardt iterations): the Jacobian by forward differences once, then
    /// Broyden's rank-one updates from every step tried — one solve per step instead of one per
    /// parameter.
    pub(crate) fn optimise(
        &self,
        points: &[f64],
        start: &Timing,
        iterations: usize,
        options: &FitOptions,
    ) -> Option<Candidate> {
        let prior: Vec<f64> = self
            .model_durations(points, options)
            .iter()
            .map(|d| ductus_maths::ln(d.max(MIN_SEGMENT_TIME)))
            .collect();
        let segments = prior.len();
        let mut logs = start.params();
        let p = logs.len();
        // The timing of `logs`, as solved (the round trip through the logarithms may change
        // the last bit of a duration: the plan's are those of its parameters).
        let mut at = Timing::from_params(&logs);
        let mut r = self.residuals(points, &at, &logs, &prior, options)?;
        if iterations == 0 {
            return self.candidate(points, &at, options);
        }
        let mut cost = dot(&r, &r);
        let rows = r.len();
        let mut jac = vec![0.0; rows * p];
        for j in 0..p {
            let mut moved = logs.clone();
            moved[j] += DIFFERENCE_STEP;
            let rj = self.residuals(
                points,
                &Timing::from_params(&moved),
                &moved,
                &prior,
                options,
            )?;
            for (i, (a, b)) in rj.iter().zip(&r).enumerate() {
                jac[i * p + j] = (a - b) / DIFFERENCE_STEP;
            }
        }
        let floor = ductus_maths::ln(super::optimise::MIN_SEGMENT_TIME);
        let mut lambda = 1e-2;
        for _ in 0..iterations * STEPS_PER_ITERATION {
            let mut normal = ductus_mpc::Matrix::zeros(p, p);
            let mut g = vec![0.0; p];
            for i in 0..rows {
                let row = &jac[i * p..(i + 1) * p];
                for a in 0..p {
                    g[a] += row[a] * r[i];
                    for b in a..p {
                        let v = normal.get(a, b) + row[a] * row[b];
                        normal.set(a, b, v);
                    }
                }
            }
            for a in 0..p {
                for b in a..p {
                    let mut v = normal.get(a, b);
                    if a == b {
                        v += lambda * (v + 1e-9);
                    }
                    normal.set(a, b, v);
                    normal.set(b, a, v);
                }
            }
            let Some(step) = super::means::cholesky_solve(&normal, &g) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = logs
                .iter()
                .zip(&step)
                .enumerate()
                .map(|(j, (l, s))| {
                    let l = l - s.clamp(-MAX_STEP, MAX_STEP);
                    if j < segments {
                        l.max(floor)
                    } else {
                        l.clamp(-COVARIANCE_RANGE, COVARIANCE_RANGE)
                    }
                })
                .collect();
            let delta: Vec<f64> = trial.iter().zip(&logs).map(|(a, b)| a - b).collect();
            let norm = dot(&delta, &delta);
            if norm < 1e-12 {
                break;
            }
            let tried = Timing::from_params(&trial);
            let Some(rt) = self.residuals(points, &tried, &trial, &prior, options) else {
                lambda *= 4.0;
                continue;
            };
            // Broyden: J += (Δr − J δ) δᵀ / δᵀδ.
            for i in 0..rows {
                let row = &mut jac[i * p..(i + 1) * p];
                let predicted: f64 = row.iter().zip(&delta).map(|(a, b)| a * b).sum();
                let miss = (rt[i] - r[i] - predicted) / norm;
                for (v, d) in row.iter_mut().zip(&delta) {
                    *v += miss * d;
                }
            }
            let ct = dot(&rt, &rt);
            if ct < cost {
                let gain = cost - ct;
                (logs, r, cost, at) = (trial, rt, ct, tried);
                lambda = (lambda / 3.0).max(1e-6);
                if gain < 1e-3 * cost {
                    break;
                }
            } else {
                lambda *= 4.0;
            }
        }
        self.candidate(points, &at, options)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::super::polyline::Polyline;
    use super::*;

    /// An S of one em, prepared for fitting as a stroke is.
    fn s_curve() -> Path {
        let mut curve = kurbo::BezPath::new();
        curve.move_to((0.0, 0.0));
        curve.curve_to((0.5, 0.0), (0.5, 0.5), (0.25, 0.5));
        curve.curve_to((0.0, 0.5), (0.0, 1.0), (0.5, 1.0));
        Path::new(&Polyline::from_path(&curve, 1.0), 0.0)
    }

    /// The optimised candidate comes from the path's remembered solves: it is, bit for bit,
    /// what a path that never solved anything makes of the same plan and timing.
    #[test]
    fn the_optimised_candidate_is_its_timings_own() {
        let options = FitOptions::default();
        let path = s_curve();
        let points = path.salient(options.relevance);
        assert!(points.len() >= 4, "{points:?}");
        let start = Timing::model(&path, &points, &options);
        let optimised = path.optimise(&points, &start, 4, &options).unwrap();
        let fresh = s_curve()
            .candidate(&points, &optimised.timing, &options)
            .unwrap();
        assert_eq!(optimised.deviation.to_bits(), fresh.deviation.to_bits());
        assert_eq!(optimised.worst_at.to_bits(), fresh.worst_at.to_bits());
        let means = |c: &Candidate| -> Vec<u64> {
            c.targets
                .iter()
                .flat_map(|t| t.mean)
                .map(f64::to_bits)
                .collect()
        };
        assert_eq!(means(&optimised), means(&fresh));
        // And the optimisation did something: the timing moved from the model's.
        assert_ne!(optimised.timing.durations, start.durations);
    }
}
