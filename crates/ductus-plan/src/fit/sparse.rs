//! One stroke's sparse plan: targets at salient points, timing optimised, means by least squares.

use kurbo::Point;

use super::means::{Scenario, Stations};
use super::polyline::{Polyline, curvature, smooth_points, tangent};
use super::salient::salient_points;
use super::timing::{Clock, model_durations, slowness};
use super::{FitOptions, em_dynamics};
use crate::measure::PolylineIndex;
use crate::model::{Ellipse, Target};
use crate::solve::stroke_problem;

/// Sample spacing along strokes, em.
pub(crate) const SPACING: f64 = 0.0025;

/// Spacing of the points of the source where a fit's distance to it is measured, em.
const PROBE_SPACING: f64 = 0.005;

/// Spacing of the stations where the fit compares the movement with the path, em.
const STATION_SPACING: f64 = 0.01;
fn station_spacing() -> f64 { super::means::tun("STSP", STATION_SPACING) }

/// Standard deviation of the curvature smoothing (for the timing), em.
const CURVATURE_SMOOTHING: f64 = 0.01;

/// Times at which the movement is compared with the path in the optimiser's residuals.
const PROBES: usize = 48;

/// Stations at most in the optimiser's residuals (evenly chosen among all).
const RESIDUAL_STATIONS: usize = 64;

/// Weight of the residual of the stroke's end.
const END_RESIDUAL: f64 = 1.0;

/// Weight of the stroke's last station in the fit, relative to all stations together: the pen
/// lifts there, so the stroke must end where its source does.
const END_WEIGHT: f64 = 0.25;

/// Length of the neighbours' movements in the joined scenario of the fit, em.
const CONTEXT_LENGTH: f64 = 0.15;

/// Levenberg–Marquardt iterations at most.
const MAX_ITERATIONS: usize = 12;

/// Step of the finite differences of the log durations.
const DIFFERENCE_STEP: f64 = 0.03;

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

/// Shortest segment duration the optimiser may choose, seconds (two steps of the default pen).
const MIN_SEGMENT_TIME: f64 = 0.02;

/// Dev: solves counted.
pub static SOLVES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A stroke prepared for fitting, em units.
pub(crate) struct Path {
    /// Weight of the joined scenario in the fits (0: the glyph alone).
    pub(crate) context: f64,
    /// Equally spaced samples of the smoothed path.
    pub(crate) samples: Vec<Point>,
    /// Their spacing, em.
    pub(crate) spacing: f64,
    /// The slowness of each interval (the clock's shape).
    slowness: Vec<f64>,
    /// Arclengths of the stations.
    stations: Vec<f64>,
    /// The stations on the smoothed path.
    station_points: Vec<Point>,
    /// The path's unit tangent at each station.
    tangents: Vec<kurbo::Vec2>,
    /// The smoothed path, indexed for distances.
    path_index: PolylineIndex,
    /// The absolute turning of the smoothed path up to each sample, radians.
    turning: Vec<f64>,
    /// Points of the source every [`PROBE_SPACING`] and their arclengths: where the movement's
    /// distance to the source is measured.
    probes: Vec<(f64, Point)>,
    /// The source, as given.
    pub(crate) source: Vec<Point>,
    source_index: PolylineIndex,
}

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

/// One candidate plan of a stroke and how it fits.
#[derive(Clone, Debug)]
pub(crate) struct Candidate {
    /// Arclengths of the salient points the targets belong to.
    pub(crate) points: Vec<f64>,
    /// Its timing and covariances.
    pub(crate) timing: Timing,
    /// The targets, em.
    pub(crate) targets: Vec<Target>,
    /// The regenerated mean, em, one position per step.
    pub(crate) positions: Vec<Point>,
    /// The optimiser's cost.
    pub(crate) cost: f64,
    /// Hausdorff distance to the source, em.
    pub(crate) deviation: f64,
    /// Mean closest-point distance to the source (both ways, averaged), em.
    pub(crate) mean_distance: f64,
    /// Per source sample (its arclength) the distance to the movement, for refinement.
    pub(crate) worst_at: f64,
}

impl Path {
    /// The path of `line` smoothed with a Gaussian of `smoothing` em.
    pub(crate) fn new(line: &Polyline, smoothing: f64) -> Self {
        let count = ((line.length() / SPACING).ceil() as usize + 1).max(8);
        let raw = line.resample(count);
        let spacing = line.length() / (count - 1) as f64;
        let samples = smooth_points(&raw, smoothing / spacing);
        let kappa = curvature(&samples, spacing, CURVATURE_SMOOTHING);
        let path_index = PolylineIndex::new(&samples);
        let turning = super::salient::cumulative_turning(&samples);
        let slowness = slowness(&kappa, spacing);
        let length = line.length();
        let stations_count = ((length / station_spacing()).ceil() as usize).max(8);
        let stations: Vec<f64> = (0..=stations_count)
            .map(|i| length * i as f64 / stations_count as f64)
            .collect();
        // Stations index the samples by arclength along the source, as the clock does.
        let station_points: Vec<Point> = stations
            .iter()
            .map(|&s| {
                let x = (s / spacing).clamp(0.0, (samples.len() - 1) as f64);
                let k = (x.floor() as usize).min(samples.len() - 2);
                samples[k].lerp(samples[k + 1], x - k as f64)
            })
            .collect();
        let tangents = stations
            .iter()
            .map(|&s| {
                let k = ((s / spacing).round() as usize).min(samples.len() - 1);
                tangent(&samples, k)
            })
            .collect();
        Self {
            context: 0.0,
            samples,
            spacing,
            slowness,
            stations,
            station_points,
            tangents,
            path_index,
            turning,
            probes: {
                let count = ((length / PROBE_SPACING).ceil() as usize).max(2);
                (0..=count)
                    .map(|i| {
                        let s = length * i as f64 / count as f64;
                        (s, line.at(s))
                    })
                    .collect()
            },
            source: line.points.clone(),
            source_index: PolylineIndex::new(&line.points),
        }
    }

    /// Total length, em.
    pub(crate) fn length(&self) -> f64 {
        self.spacing * (self.samples.len() - 1) as f64
    }

    /// The salient points for a removal threshold `relevance`.
    pub(crate) fn salient(&self, relevance: f64) -> Vec<f64> {
        salient_points(&self.samples, self.spacing, relevance)
    }

    /// The model's segment durations of salient points `points`.
    pub(crate) fn model_durations(&self, points: &[f64], options: &FitOptions) -> Vec<f64> {
        model_durations(points, &[], options.segment_time)
    }

    /// The relevance of the salient point at `s` between those at `before` and `after`: its
    /// turning angle times the harmonic length of its two segments (chords of the smoothed
    /// path), as in the discrete curve evolution.
    pub(crate) fn relevance(&self, before: f64, s: f64, after: f64) -> f64 {
        let (a, b, c) = (self.at(before).0, self.at(s).0, self.at(after).0);
        let (u, v) = (b - a, c - b);
        let (l1, l2) = (u.hypot(), v.hypot());
        if l1 == 0.0 || l2 == 0.0 {
            return 0.0;
        }
        u.cross(v).atan2(u.dot(v)).abs() * l1 * l2 / (l1 + l2)
    }

    fn at(&self, s: f64) -> (Point, kurbo::Vec2) {
        let k = ((s / self.spacing).round() as usize).min(self.samples.len() - 1);
        (self.samples[k], tangent(&self.samples, k))
    }

    /// The targets of salient points `points` (the first is the start, where the pen rests, and
    /// has none) with `timing`, means at the points: target `i` is the aim of segment `i`, along
    /// the path's tangent there.
    fn targets(&self, points: &[f64], timing: &Timing, options: &FitOptions) -> Vec<Target> {
        let last = points.len() - 1;
        points
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, &s)| {
                let (p, t) = self.at(s);
                let a = if i == last {
                    options.sigma_along
                } else {
                    options.sigma_along_straight
                };
                let (a, b) = (a * timing.along, options.sigma_across * timing.across);
                Target {
                    mean: [p.x, p.y],
                    ellipse: Some(Ellipse {
                        theta: t.y.atan2(t.x),
                        a,
                        b,
                    }),
                    covariance: None,
                    duration: timing.durations[i - 1],
                    velocity: None,
                }
            })
            .collect()
    }

    /// Solves the means for `points` and `timing`: the targets (means at their anchors), their
    /// means and the scenarios they were fitted in (alone, and joined when [`Path::context`] is
    /// positive).
    fn solve(
        &self,
        points: &[f64],
        timing: &Timing,
        options: &FitOptions,
    ) -> Option<(Vec<Target>, Vec<f64>, Vec<(Scenario, f64)>)> {
        let durations = &timing.durations;
        SOLVES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let clock = Clock::new(&self.slowness, self.spacing, points, durations);
        let targets = self.targets(points, timing, options);
        let dynamics = em_dynamics(options);
        let anchors: Vec<Point> = targets
            .iter()
            .map(|t| Point::new(t.mean[0], t.mean[1]))
            .collect();
        let m = targets.len();
        let total = durations.iter().sum::<f64>();
        let settle = crate::SETTLE_TIME;
        let count = self.station_points.len();
        let times: Vec<f64> = self.stations.iter().map(|&s| clock.time_at(s)).collect();
        let mut weights = vec![1.0; count];
        weights[count - 1] = END_WEIGHT * count as f64;
        let (entry, t_in) = self.at(0.0);
        // Alone: from rest at the entry to rest at the end.
        let mut alone_times = times.clone();
        alone_times[count - 1] = total + settle;
        let alone = Scenario::new(
            &targets,
            &vec![None; m],
            entry,
            &dynamics,
            &Stations {
                times: alone_times,
                points: &self.station_points,
                tangents: &self.tangents,
                weights: weights.clone(),
            },
            0.0..total + settle,
        )
        .ok()?;
        let mut scenarios = vec![(alone, 1.0)];
        if self.context > 0.0 {
            // Joined: a neighbour before, whose last target is the entry (the pen arrives there
            // moving, as in a join), and one after, heading on along the exit.
            let (exit, t_out) = self.at(self.length());
            let lead = CONTEXT_LENGTH;
            let segment = model_durations(&[0.0, lead], &[], options.segment_time)[0];
            let circle = |p: Point, duration: f64| Target {
                mean: [p.x, p.y],
                ellipse: Some(Ellipse {
                    theta: 0.0,
                    a: options.sigma_along,
                    b: options.sigma_along,
                }),
                covariance: None,
                duration,
                velocity: None,
            };
            let before = entry - t_in * lead;
            let after = exit + t_out * lead;
            let mut joined = vec![circle(entry, segment)];
            joined.extend(targets.iter().cloned());
            joined.push(circle(after, segment));
            let mut fixed = vec![None; joined.len()];
            fixed[0] = Some(entry);
            fixed[joined.len() - 1] = Some(after);
            let joined_times: Vec<f64> = times.iter().map(|t| segment + t).collect();
            let mut weights = weights;
            weights[count - 1] = 1.0;
            let scenario = Scenario::new(
                &joined,
                &fixed,
                before,
                &dynamics,
                &Stations {
                    times: joined_times,
                    points: &self.station_points,
                    tangents: &self.tangents,
                    weights,
                },
                segment..segment + total,
            )
            .ok()?;
            scenarios.push((scenario, self.context));
        }
        let refs: Vec<(&Scenario, f64)> = scenarios.iter().map(|(s, w)| (s, *w)).collect();
        let means = super::means::solve(&refs, &anchors)?;
        Some((targets, means, scenarios))
    }

    /// The residuals of the optimiser for log durations `logs`, or `None` when the plan cannot
    /// be solved.
    fn residuals(
        &self,
        points: &[f64],
        params: &[f64],
        prior: &[f64],
        options: &FitOptions,
    ) -> Option<Vec<f64>> {
        let timing = Timing::from_params(params);
        let (_, means, scenarios) = self.solve(points, &timing, options)?;
        let mut out = Vec::with_capacity(2 * (2 * self.stations.len() + PROBES) + params.len() + 3);
        for (scenario, weight) in &scenarios {
            if std::env::var("OBJ").is_ok_and(|v| v == "time") {
                scenario.residuals(&means, options.tolerance(), *weight, &mut out);
            } else {
                let positions = scenario.positions(&means);
                self.shape_residuals(&positions, options.tolerance(), weight.sqrt(), &mut out);
            }
        }
        let segments = timing.durations.len();
        let mut total = 0.0;
        let mut model = 0.0;
        for (l, p) in params[..segments].iter().zip(prior) {
            out.push(super::means::tun("ISOCHRONY_WEIGHT", ISOCHRONY_WEIGHT) * (l - p));
            total += l.exp();
            model += p.exp();
        }
        for l in &params[segments..] {
            out.push(super::means::tun("COVARIANCE_WEIGHT", COVARIANCE_WEIGHT) * l);
        }
        out.push((super::means::tun("TIME_WEIGHT", TIME_WEIGHT) * total / model).sqrt());
        Some(out)
    }

    /// The time-free shape residuals of a movement through `positions` (em), divided by
    /// `scale`: the distance of every station to the movement, of the movement at [`PROBES`]
    /// equally spaced times to the path, and how far the movement ends from the path's end.
    fn shape_residuals(&self, positions: &[Point], scale: f64, weight: f64, out: &mut Vec<f64>) {
        let scale = scale / weight;
        let stride = self.station_points.len().div_ceil(RESIDUAL_STATIONS).max(1);
        let count = self.station_points.len().div_ceil(stride) as f64;
        let w = 1.0 / (scale * count.sqrt());
        let movement = PolylineIndex::new(positions);
        for p in self.station_points.iter().step_by(stride) {
            out.push(w * movement.distance(*p));
        }
        let w = 1.0 / (scale * (PROBES as f64).sqrt());
        let last = (positions.len() - 1) as f64;
        for j in 0..PROBES {
            let x = last * j as f64 / (PROBES - 1) as f64;
            let k = (x.floor() as usize).min(positions.len() - 1);
            let p = positions[k].lerp(positions[(k + 1).min(positions.len() - 1)], x - k as f64);
            out.push(w * self.path_index.distance(p));
        }
        let end = positions[positions.len() - 1] - self.station_points[self.station_points.len() - 1];
        out.push(super::means::tun("END_RESIDUAL", END_RESIDUAL) * end.x / scale);
        out.push(super::means::tun("END_RESIDUAL", END_RESIDUAL) * end.y / scale);
    }

    /// The best timing of targets at `points`, from the model's by Levenberg–Marquardt on the
    /// log durations, and the plan it gives.
    pub(crate) fn optimise(
        &self,
        points: &[f64],
        start: &Timing,
        iterations: usize,
        options: &FitOptions,
    ) -> Option<Candidate> {
        let model = self.model_durations(points, options);
        let prior: Vec<f64> = model
            .iter()
            .map(|d| d.max(MIN_SEGMENT_TIME).ln())
            .collect();
        let mut logs: Vec<f64> = start.params();
        let floor = MIN_SEGMENT_TIME.ln();
        let mut r = self.residuals(points, &logs, &prior, options)?;
        let mut cost = dot(&r, &r);
        let p = logs.len();
        let mut lambda = 1e-2;
        let debug = std::env::var("FIT_DEBUG").is_ok();
        if debug {
            eprintln!("fit {points:?}: start cost {cost:.4} logs {logs:?}");
        }
        let iterations = if std::env::var("NOLM").is_ok() { 0 } else { iterations.min(MAX_ITERATIONS) };
        if iterations == 0 || p == 0 {
            return self.candidate(points, &Timing::from_params(&logs), cost, options);
        }
        // The Jacobian by forward differences once, then Broyden's rank-one updates from every
        // step tried: one solve per step instead of one per duration.
        let rows = r.len();
        let mut jac = vec![0.0; rows * p];
        let free = if super::means::tun("NOCOV", 0.0) > 0.0 { model.len() } else { p };
        for j in 0..free {
            let mut moved = logs.clone();
            moved[j] += DIFFERENCE_STEP;
            let rj = self.residuals(points, &moved, &prior, options)?;
            for (i, (a, b)) in rj.iter().zip(&r).enumerate() {
                jac[i * p + j] = (a - b) / DIFFERENCE_STEP;
            }
        }
        let mut steps = 0;
        while steps < iterations * 2 {
            let mut h = vec![0.0; p * p];
            let mut g = vec![0.0; p];
            for i in 0..rows {
                let row = &jac[i * p..(i + 1) * p];
                for a in 0..p {
                    g[a] += row[a] * r[i];
                    for b in a..p {
                        h[a * p + b] += row[a] * row[b];
                    }
                }
            }
            let mut m = ductus_mpc::Matrix::zeros(p, p);
            for a in 0..p {
                for b in a..p {
                    let mut v = h[a * p + b];
                    if a == b {
                        v += lambda * (h[a * p + a] + 1e-9);
                    }
                    m.set(a, b, v);
                    m.set(b, a, v);
                }
            }
            let Some(step) = solve_spd(&m, &g) else {
                lambda *= 10.0;
                steps += 1;
                continue;
            };
            let trial: Vec<f64> = logs
                .iter()
                .zip(&step)
                .enumerate()
                .map(|(j, (l, s))| {
                    let l = l - s.clamp(-0.7, 0.7);
                    if j < model.len() { l.max(floor) } else { l.clamp(-COVARIANCE_RANGE, COVARIANCE_RANGE) }
                })
                .collect();
            steps += 1;
            let delta: Vec<f64> = trial.iter().zip(&logs).map(|(a, b)| a - b).collect();
            let norm = dot(&delta, &delta);
            if norm < 1e-12 {
                break;
            }
            let Some(rt) = self.residuals(points, &trial, &prior, options) else {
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
                logs = trial;
                r = rt;
                cost = ct;
                lambda = (lambda / 3.0).max(1e-6);
                if debug {
                    eprintln!("  cost {cost:.4}");
                }
                if gain < 1e-3 * cost {
                    break;
                }
            } else {
                lambda *= 4.0;
            }
        }
        let timing = Timing::from_params(&logs);
        self.candidate(points, &timing, cost, options)
    }

    /// The plan of `points` with the model's durations, solved afresh and measured.
    pub(crate) fn model(&self, points: &[f64], options: &FitOptions) -> Option<Candidate> {
        self.candidate(points, &Timing::model(self, points, options), f64::NAN, options)
    }

    /// The plan of `points` with `durations`, solved afresh and measured.
    pub(crate) fn candidate(
        &self,
        points: &[f64],
        timing: &Timing,
        cost: f64,
        options: &FitOptions,
    ) -> Option<Candidate> {
        let (mut targets, means, scenarios) = self.solve(points, timing, options)?;
        for (t, m) in targets.iter_mut().zip(means.chunks(2)) {
            t.mean = [m[0], m[1]];
        }
        // The movement alone is the plan's movement (the same problem, solved by responses).
        let positions = scenarios[0].0.positions(&means);
        let index = PolylineIndex::new(&positions);
        let (mut worst, mut worst_at) = (0.0, 0.0);
        let mut sum_source = 0.0;
        for &(s, p) in &self.probes {
            let d = index.distance(p);
            sum_source += d;
            if d > worst {
                worst = d;
                worst_at = s;
            }
        }
        let mut deviation = worst;
        let mut sum_motion = 0.0;
        let mut worst_step = None;
        for (t, p) in positions.iter().enumerate() {
            let d = self.source_index.distance(*p);
            sum_motion += d;
            deviation = deviation.max(d);
            if d > worst {
                worst = d;
                worst_step = Some(t);
            }
        }
        if let Some(t) = worst_step {
            worst_at = self.nearest_arclength(positions[t]);
        }
        let probes = self.probes.len();
        let mean_distance = 0.5
            * (sum_source / probes.max(1) as f64 + sum_motion / positions.len().max(1) as f64);
        Some(Candidate {
            points: points.to_vec(),
            timing: timing.clone(),
            targets,
            positions,
            cost,
            deviation,
            mean_distance,
            worst_at,
        })
    }

    /// The arclength of the smoothed path's sample nearest to `p`.
    fn nearest_arclength(&self, p: Point) -> f64 {
        let (mut best, mut at) = (f64::INFINITY, 0);
        for (k, q) in self.samples.iter().enumerate() {
            let d = q.distance_squared(p);
            if d < best {
                best = d;
                at = k;
            }
        }
        at as f64 * self.spacing
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solves `a x = b` for a symmetric positive-definite `a`.
fn solve_spd(a: &ductus_mpc::Matrix, b: &[f64]) -> Option<Vec<f64>> {
    let l = a.cholesky()?;
    let n = b.len();
    let mut y = b.to_vec();
    for i in 0..n {
        let s: f64 = (0..i).map(|j| l.get(i, j) * y[j]).sum();
        y[i] = (y[i] - s) / l.get(i, i);
    }
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| l.get(j, i) * y[j]).sum();
        y[i] = (y[i] - s) / l.get(i, i);
    }
    y.iter().all(|v| v.is_finite()).then_some(y)
}
