//! The timing of a plan optimised: the duration of every segment and the scale of the ellipses,
//! by Levenberg–Marquardt on their logarithms (so that they stay positive), with the means
//! solved afresh for every timing tried (variable projection).
//!
//! The cost adds three things. The shape: the distance of the path's stations to the movement
//! and of the movement (at [`PROBES`] equally spaced times) to the path, in every scenario, in
//! units of the tolerance — time-free, so that the pen may keep its own pace. Isochrony: each
//! duration's log ratio to the model's. Minimum time: the total time over the model's.

use std::rc::Rc;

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
            .map(|d| d.max(MIN_SEGMENT_TIME).ln())
            .chain([self.along.ln(), self.across.ln()])
            .collect()
    }

    fn from_params(params: &[f64]) -> Self {
        let n = params.len() - 2;
        Self {
            durations: params[..n].iter().map(|l| l.exp()).collect(),
            along: params[n].exp(),
            across: params[n + 1].exp(),
        }
    }
}

/// The optimiser's Jacobian where it stopped: the derivatives of the residuals in the
/// parameters (log durations, then the two log factors), row-major, kept up to date by
/// Broyden's updates. Carried to the optimisation of a plan with one target fewer
/// ([`Jacobian::merged`]), it saves the forward differences — one solve per parameter, about
/// two fifths of the fit's solves.
#[derive(Clone, Debug)]
pub(crate) struct Jacobian {
    rows: usize,
    params: usize,
    values: Vec<f64>,
}

impl Jacobian {
    /// An estimate of the Jacobian of the plan whose segments `i - 1` and `i` are one (the
    /// target between them, salient point `i`, removed): the merged segment's column is the sum of the two (scaling
    /// its duration scales both halves), and the second segment's isochrony row goes.
    pub(crate) fn merged(&self, i: usize) -> Option<Self> {
        let segments = self.params.checked_sub(2)?;
        if i == 0 || i >= segments || self.rows < self.params + 1 {
            return None;
        }
        // The rows after the shape's: one isochrony row per segment, one per factor, the time.
        let removed_row = self.rows - self.params - 1 + i;
        let params = self.params - 1;
        let mut values = Vec::with_capacity((self.rows - 1) * params);
        for (r, row) in self.values.chunks_exact(self.params).enumerate() {
            if r == removed_row {
                continue;
            }
            for (j, v) in row.iter().enumerate() {
                match j {
                    _ if j == i => {}
                    _ if j == i - 1 => values.push(v + row[i]),
                    _ => values.push(*v),
                }
            }
        }
        Some(Self {
            rows: self.rows - 1,
            params,
            values,
        })
    }
}

impl Path {
    /// The residuals of the optimiser at `params`, the parameters of `timing`, or `None` when
    /// the plan cannot be solved. The movement is the path's remembered one when the path has
    /// solved this plan before.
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
            total += l.exp();
            model += p.exp();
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
    /// Levenberg–Marquardt iterations): the Jacobian by forward differences once (or `guess`,
    /// when its shape fits), then Broyden's rank-one updates from every step tried — one solve
    /// per step instead of one per parameter. The candidate carries the Jacobian where it
    /// stopped.
    pub(crate) fn optimise(
        &self,
        points: &[f64],
        start: &Timing,
        guess: Option<&Jacobian>,
        iterations: usize,
        options: &FitOptions,
    ) -> Option<Candidate> {
        let prior: Vec<f64> = self
            .model_durations(points, options)
            .iter()
            .map(|d| d.max(MIN_SEGMENT_TIME).ln())
            .collect();
        let segments = prior.len();
        let mut logs = start.params();
        let p = logs.len();
        let mut r = self.residuals(points, start, &logs, &prior, options)?;
        if iterations == 0 {
            return self.candidate(points, start, options);
        }
        // The timing of `logs`, as solved.
        let mut at = start.clone();
        let mut cost = dot(&r, &r);
        let rows = r.len();
        let mut jac = match guess {
            Some(g) if g.rows == rows && g.params == p => g.values.clone(),
            _ => self.differences(points, &logs, &r, &prior, options)?,
        };
        let floor = super::optimise::MIN_SEGMENT_TIME.ln();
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
        let mut c = self.candidate(points, &at, options)?;
        c.jacobian = Some(Rc::new(Jacobian {
            rows,
            params: p,
            values: jac,
        }));
        Some(c)
    }

    /// The Jacobian of the residuals `r` at `logs` by forward differences: one solve per
    /// parameter.
    fn differences(
        &self,
        points: &[f64],
        logs: &[f64],
        r: &[f64],
        prior: &[f64],
        options: &FitOptions,
    ) -> Option<Vec<f64>> {
        let p = logs.len();
        let mut jac = vec![0.0; r.len() * p];
        for j in 0..p {
            let mut moved = logs.to_vec();
            moved[j] += DIFFERENCE_STEP;
            let rj =
                self.residuals(points, &Timing::from_params(&moved), &moved, prior, options)?;
            for (i, (a, b)) in rj.iter().zip(r).enumerate() {
                jac[i * p + j] = (a - b) / DIFFERENCE_STEP;
            }
        }
        Some(jac)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::super::polyline::Polyline;
    use super::*;

    /// A Jacobian whose entries are their own index: 3 segments and the 2 factors, 2 shape rows.
    fn numbered() -> Jacobian {
        Jacobian {
            rows: 2 + 3 + 2 + 1,
            params: 5,
            values: (0..40).map(f64::from).collect(),
        }
    }

    #[test]
    fn a_merged_jacobian_sums_the_two_columns_and_drops_one_isochrony_row() {
        let m = numbered().merged(1).unwrap();
        assert_eq!((m.rows, m.params), (7, 4));
        let rows: Vec<&[f64]> = m.values.chunks_exact(4).collect();
        // Row r of the original is r·5 … r·5 + 4; columns 0 and 1 become one.
        assert_eq!(rows[0], &[0.0 + 1.0, 2.0, 3.0, 4.0]);
        // The shape rows, then the isochrony rows of segments 0 and 2 (row 3, segment 1's, goes).
        assert_eq!(rows[2], &[10.0 + 11.0, 12.0, 13.0, 14.0]);
        assert_eq!(rows[3], &[20.0 + 21.0, 22.0, 23.0, 24.0]);
        assert_eq!(rows[6], &[35.0 + 36.0, 37.0, 38.0, 39.0]);
        let last = numbered().merged(2).unwrap();
        assert_eq!(&last.values[..4], &[0.0, 1.0 + 2.0, 3.0, 4.0]);
        // There is no segment before the first, nor a third one to merge with the last.
        assert!(numbered().merged(0).is_none());
        assert!(numbered().merged(3).is_none());
    }

    /// An S of one em, as the fit prepares a stroke.
    fn s_curve() -> Path {
        let mut curve = kurbo::BezPath::new();
        curve.move_to((0.0, 0.0));
        curve.curve_to((0.5, 0.0), (0.5, 0.5), (0.25, 0.5));
        curve.curve_to((0.0, 0.5), (0.0, 1.0), (0.5, 1.0));
        Path::new(&Polyline::from_path(&curve, 1.0), 0.0)
    }

    /// The guess takes the place of the forward differences: given their Jacobian, the optimiser
    /// ends where it ends without one, bit for bit.
    #[test]
    fn a_guess_replaces_the_forward_differences() {
        let (path, options) = (s_curve(), FitOptions::default());
        let points = path.salient(options.relevance);
        assert!(points.len() >= 4, "{points:?}");
        let start = Timing::model(&path, &points, &options);
        let alone = path.optimise(&points, &start, None, 4, &options).unwrap();
        let prior: Vec<f64> = path
            .model_durations(&points, &options)
            .iter()
            .map(|d| d.max(MIN_SEGMENT_TIME).ln())
            .collect();
        let logs = start.params();
        let r = path
            .residuals(&points, &start, &logs, &prior, &options)
            .unwrap();
        let guess = Jacobian {
            rows: r.len(),
            params: logs.len(),
            values: path
                .differences(&points, &logs, &r, &prior, &options)
                .unwrap(),
        };
        let guessed = path
            .optimise(&points, &start, Some(&guess), 4, &options)
            .unwrap();
        assert_eq!(guessed.deviation.to_bits(), alone.deviation.to_bits());
        assert!(same_bits(
            &guessed.timing.durations,
            &alone.timing.durations
        ));
        // A guess of the wrong shape is not used.
        let wrong = guess.merged(1).unwrap();
        let ignored = path
            .optimise(&points, &start, Some(&wrong), 4, &options)
            .unwrap();
        assert_eq!(ignored.deviation.to_bits(), alone.deviation.to_bits());
    }

    /// With a target removed, the optimisation from the merged Jacobian comes as close to the
    /// path as the one from fresh forward differences (within a tenth), in fewer solves.
    #[test]
    fn a_merged_jacobian_optimises_the_smaller_plan_as_well() {
        let (path, options) = (s_curve(), FitOptions::default());
        let points = path.salient(options.relevance);
        let start = Timing::model(&path, &points, &options);
        let full = path.optimise(&points, &start, None, 4, &options).unwrap();
        let i = 1;
        let mut fewer = points.clone();
        fewer.remove(i);
        let mut timing = full.timing.clone();
        let merged = timing.durations[i - 1] + timing.durations[i];
        timing.durations.remove(i);
        timing.durations[i - 1] = 0.85 * merged;
        let carried = full.jacobian.as_ref().unwrap().merged(i).unwrap();
        let fresh = path.optimise(&fewer, &timing, None, 4, &options).unwrap();
        let reused = path
            .optimise(&fewer, &timing, Some(&carried), 4, &options)
            .unwrap();
        assert!(
            reused.deviation <= 1.1 * fresh.deviation,
            "{} em from the merged Jacobian, {} em from differences",
            reused.deviation,
            fresh.deviation
        );
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }
}
