//! The target means by linear least squares: the mean movement is affine in them.
//!
//! With covariances, durations and the control weight fixed, the optimal mean movement is
//! `x_t = Σ_j X_t^{(j)} μ_j` (the initial state is the first mean, and nothing else moves the
//! pen). A [`Scenario`] holds the columns `X^{(j)}` of one plan in one setting — the glyph alone,
//! or between two neighbours as in a joined word — computed together by
//! [`ductus_mpc::Riccati::responses`]; [`solve`] finds the means whose movements, in every
//! scenario at once, come closest to where the clock says the pen should be: across the path at
//! full weight, along it at [`ALONG_WEIGHT`] — the minimal intervention principle applied to the
//! fit itself, since an error along the path is a matter of timing, not of shape.

use std::ops::Range;

use ductus_mpc::{Matrix, Riccati};
use kurbo::{Point, Vec2};

use crate::model::{Dynamics, Target};
use crate::solve::{position_precision, stroke_problem};

/// Weight of the error along the path relative to the error across it (on the residual, not
/// its square).
pub(crate) const ALONG_WEIGHT: f64 = 0.35;

/// Weight of the pull of each mean towards its salient point, relative to one target's share of
/// the stations: enough to keep a mean that barely moves the pen from drifting off, little enough
/// to let the others go where the movement needs them (a virtual target beyond a bend).
const MEAN_PULL: f64 = 0.002;

thread_local! {
    /// The linear terms of [`Scenario::new`]: all zeros between uses.
    static LINEAR: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Where a scenario compares its movement with the path.
pub(crate) struct Stations<'a> {
    /// The time the pen should pass each station, seconds from the scenario's start.
    pub(crate) times: Vec<f64>,
    /// The stations.
    pub(crate) points: &'a [Point],
    /// The path's unit tangent at each.
    pub(crate) tangents: &'a [Vec2],
    /// The weight of each in the fit.
    pub(crate) weights: Vec<f64>,
}

/// The movement of one plan in one setting as an affine function of the free means.
pub(crate) struct Scenario {
    /// Steps of the movement.
    steps: usize,
    /// Unknowns: two per free target.
    unknowns: usize,
    /// Positions per step and unknown, and last on each row those due to the fixed targets:
    /// `responses[(t·2 + c)·(unknowns + 1) + j]`, as [`Riccati::responses`] gives them.
    responses: Vec<f64>,
    /// The same two at the stations (the pen's position when the clock says it passes each).
    station_columns: Vec<f64>,
    station_offsets: Vec<Point>,
    stations: Vec<Point>,
    tangents: Vec<Vec2>,
    weights: Vec<f64>,
    /// The steps that draw the glyph (a joined scenario's neighbours excluded).
    part: Range<usize>,
    /// Time step, seconds.
    dt: f64,
}

impl Scenario {
    /// The scenario of `targets` (their durations and covariances; the means of the free ones
    /// ignored) under `dynamics` (em units), the pen starting at rest at `start`, compared with
    /// the path at `stations`; `fixed` holds for each target its mean when it is not an unknown.
    /// The glyph is drawn from `part.start` to `part.end` seconds.
    pub(crate) fn new(
        targets: &[Target],
        fixed: &[Option<Point>],
        start: Point,
        dynamics: &Dynamics,
        stations: &Stations<'_>,
        part: Range<f64>,
    ) -> ductus_mpc::Result<Self> {
        let sp = stroke_problem(&super::em_plan(start, targets.to_vec()), dynamics, 1.0, 1.0)?;
        let riccati = Riccati::new(&sp.problem)?;
        let (n, nx) = (sp.problem.steps(), sp.problem.system().state_dim());
        // One column per coordinate of a free target, and one last column for everything the
        // fixed targets do (their means are known), the initial state included.
        let free: Vec<usize> = (0..targets.len()).filter(|&i| fixed[i].is_none()).collect();
        let unknowns = 2 * free.len();
        let k = unknowns + 1;
        let mut column_of = vec![usize::MAX; targets.len()];
        for (j, &i) in free.iter().enumerate() {
            column_of[i] = 2 * j;
        }
        let precisions: Vec<[f64; 4]> =
            targets.iter().map(|t| position_precision(t, 1.0)).collect();
        let mut initial = vec![0.0; nx * k];
        initial[unknowns] = start.x;
        initial[k + unknowns] = start.y;
        // The linear terms are a large matrix of zeros with a few entries per step: a buffer of
        // the thread's, all zeros between uses, saves its allocation (and the pages that the
        // allocator would otherwise map anew for it every time).
        let all = LINEAR.with_borrow_mut(|linear| {
            if linear.len() < n * nx * k {
                linear.resize(n * nx * k, 0.0);
            }
            let linear = &mut linear[..n * nx * k];
            let fill = |linear: &mut [f64], keep: bool| {
                for piece in &sp.pieces {
                    let q = precisions[piece.target];
                    match fixed[piece.target] {
                        None => {
                            for d in 0..2 {
                                let column = column_of[piece.target] + d;
                                for t in piece.steps.clone() {
                                    let (x, y) = ((t * nx) * k + column, (t * nx + 1) * k + column);
                                    if keep {
                                        linear[x] += piece.weight * q[d];
                                        linear[y] += piece.weight * q[2 + d];
                                    } else {
                                        (linear[x], linear[y]) = (0.0, 0.0);
                                    }
                                }
                            }
                        }
                        Some(p) => {
                            let (qx, qy) = (q[0] * p.x + q[1] * p.y, q[2] * p.x + q[3] * p.y);
                            for t in piece.steps.clone() {
                                let (x, y) = ((t * nx) * k + unknowns, (t * nx + 1) * k + unknowns);
                                if keep {
                                    linear[x] += piece.weight * qx;
                                    linear[y] += piece.weight * qy;
                                } else {
                                    (linear[x], linear[y]) = (0.0, 0.0);
                                }
                            }
                        }
                    }
                }
            };
            fill(linear, true);
            let all = riccati.responses(k, linear, &initial);
            fill(linear, false);
            all
        })?;
        let dt = dynamics.dt;
        let mut out = Self {
            steps: n,
            unknowns,
            responses: all,
            station_columns: Vec::new(),
            station_offsets: Vec::new(),
            stations: stations.points.to_vec(),
            tangents: stations.tangents.to_vec(),
            weights: stations.weights.clone(),
            part: 0..n,
            dt,
        };
        out.retime(&stations.times);
        let step = |time: f64| ((time / dt).round().max(0.0) as usize).min(n);
        out.part = step(part.start)..step(part.end).max(step(part.start) + 1).min(n);
        Ok(out)
    }

    /// Compares the stations with the movement at `times` (seconds from the start).
    fn retime(&mut self, times: &[f64]) {
        let (n, unknowns) = (self.steps, self.unknowns);
        let last = (n - 1) as f64;
        self.station_columns.clear();
        self.station_columns.reserve(times.len() * 2 * unknowns);
        self.station_offsets.clear();
        self.station_offsets.reserve(times.len());
        for &time in times {
            let x = (time / self.dt).clamp(0.0, last);
            let t0 = (x.floor() as usize).min(n - 1);
            let t1 = (t0 + 1).min(n - 1);
            let f = x - t0 as f64;
            for c in 0..2 {
                let (a, b) = (
                    step_row(&self.responses, unknowns, t0, c),
                    step_row(&self.responses, unknowns, t1, c),
                );
                self.station_columns
                    .extend(a.iter().zip(b).map(|(a, b)| a + f * (b - a)));
            }
            let offset = self.offset(t0).lerp(self.offset(t1), f);
            self.station_offsets.push(offset);
        }
    }

    /// Row `c` (0: x, 1: y) of step `t`: the position due to each unknown.
    fn step_row(&self, t: usize, c: usize) -> &[f64] {
        step_row(&self.responses, self.unknowns, t, c)
    }

    /// The position of step `t` due to the fixed targets.
    fn offset(&self, t: usize) -> Point {
        let k = self.unknowns + 1;
        Point::new(
            self.responses[(t * 2) * k + self.unknowns],
            self.responses[(t * 2 + 1) * k + self.unknowns],
        )
    }

    /// Row `c` (0: x, 1: y) of station `i`.
    fn row(&self, i: usize, c: usize) -> &[f64] {
        let k = self.unknowns;
        &self.station_columns[(i * 2 + c) * k..(i * 2 + c + 1) * k]
    }

    /// The positions of the glyph's part of the movement with the free `means`.
    pub(crate) fn positions(&self, means: &[f64]) -> Vec<Point> {
        self.part
            .clone()
            .map(|t| {
                let dot = |c: usize| {
                    self.step_row(t, c)
                        .iter()
                        .zip(means)
                        .map(|(a, b)| a * b)
                        .sum::<f64>()
                };
                self.offset(t) + Vec2::new(dot(0), dot(1))
            })
            .collect()
    }
}

/// The free means (two coordinates per free target, in order) that bring the movements of all
/// `scenarios` (with their weights) closest to their stations, each pulled towards its anchor.
/// `None` when the normal equations are singular.
///
/// Each entry of the normal equations is a sum over the stations of every scenario, in order.
/// The sums run one row of the Gram matrix at a time and a few of its entries together, in
/// registers, over all the stations ([`gram_entries`]), instead of adding every station to the
/// whole matrix in memory: each entry still adds the same terms in the same order, so the result
/// is the same to the bit.
pub(crate) fn solve(scenarios: &[(&Scenario, f64)], anchors: &[Point]) -> Option<Vec<f64>> {
    let k = scenarios.first()?.0.unknowns;
    let along2 = ALONG_WEIGHT * ALONG_WEIGHT;
    // Per station of every scenario, in order: its rows and W = w (ν νᵀ + a² τ τᵀ), ν the
    // normal and τ the tangent, and the goal.
    let mut stations = Vec::new();
    let mut count = 0.0;
    for &(s, weight) in scenarios {
        debug_assert_eq!(s.unknowns, k);
        for i in 0..s.stations.len() {
            let tan = s.tangents[i];
            let w = weight * s.weights[i];
            stations.push(Station {
                rx: s.row(i, 0),
                ry: s.row(i, 1),
                wxx: w * (tan.y * tan.y + along2 * tan.x * tan.x),
                wxy: w * (along2 - 1.0) * tan.x * tan.y,
                wyy: w * (tan.x * tan.x + along2 * tan.y * tan.y),
                goal: s.stations[i] - s.station_offsets[i],
            });
        }
        count += weight * s.stations.len() as f64;
    }
    let mut gram = vec![0.0; k * k];
    let mut rhs = vec![0.0; k];
    // (W X)_j at every station, as the two components.
    let mut weighted = vec![(0.0, 0.0); stations.len()];
    for j in 0..k {
        let mut b = 0.0;
        for (a, st) in weighted.iter_mut().zip(&stations) {
            let (rx, ry) = (st.rx[j], st.ry[j]);
            *a = (st.wxx * rx + st.wxy * ry, st.wxy * rx + st.wyy * ry);
            let (ax, ay) = *a;
            if ax == 0.0 && ay == 0.0 {
                continue;
            }
            b += ax * st.goal.x + ay * st.goal.y;
        }
        rhs[j] = b;
        let row = &mut gram[j * k..(j + 1) * k];
        let mut l = j;
        while l + 8 <= k {
            gram_entries::<8>(&stations, &weighted, l, &mut row[l..l + 8]);
            l += 8;
        }
        if l + 4 <= k {
            gram_entries::<4>(&stations, &weighted, l, &mut row[l..l + 4]);
            l += 4;
        }
        if l + 2 <= k {
            gram_entries::<2>(&stations, &weighted, l, &mut row[l..l + 2]);
            l += 2;
        }
        if l < k {
            gram_entries::<1>(&stations, &weighted, l, &mut row[l..l + 1]);
        }
    }
    let pull = MEAN_PULL * count / (k / 2).max(1) as f64;
    let mut normal = Matrix::zeros(k, k);
    for j in 0..k {
        for l in j..k {
            normal.set(j, l, gram[j * k + l]);
            normal.set(l, j, gram[j * k + l]);
        }
        let anchor = anchors[j / 2];
        normal.set(j, j, gram[j * k + j] + pull);
        rhs[j] += pull * if j % 2 == 0 { anchor.x } else { anchor.y };
    }
    cholesky_solve(&normal, &rhs)
}

/// One station of the normal equations: the rows of its position (x and y, one entry per
/// unknown), its weight matrix and where the free means must take it.
struct Station<'a> {
    rx: &'a [f64],
    ry: &'a [f64],
    wxx: f64,
    wxy: f64,
    wyy: f64,
    goal: Vec2,
}

/// Entries `l..l + N` of one row of the Gram matrix, `Σ (W X)_j · X_l` over the `stations` with
/// `weighted` their `(W X)_j`: the stations where `(W X)_j` is zero add nothing.
#[inline(always)]
fn gram_entries<const N: usize>(
    stations: &[Station<'_>],
    weighted: &[(f64, f64)],
    l: usize,
    out: &mut [f64],
) {
    let mut acc = [0.0; N];
    for (st, &(ax, ay)) in stations.iter().zip(weighted) {
        if ax == 0.0 && ay == 0.0 {
            continue;
        }
        let (rx, ry) = (&st.rx[l..l + N], &st.ry[l..l + N]);
        for c in 0..N {
            acc[c] += ax * rx[c] + ay * ry[c];
        }
    }
    out.copy_from_slice(&acc);
}

/// Solves `a x = b` for a symmetric positive-definite `a` by its Cholesky factor.
pub(crate) fn cholesky_solve(a: &Matrix, b: &[f64]) -> Option<Vec<f64>> {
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

/// Row `c` (0: x, 1: y) of step `t` of `responses` laid out as [`Scenario::responses`]: the
/// position due to each of the `unknowns`.
fn step_row(responses: &[f64], unknowns: usize, t: usize, c: usize) -> &[f64] {
    let k = unknowns + 1;
    &responses[(t * 2 + c) * k..(t * 2 + c) * k + unknowns]
}
