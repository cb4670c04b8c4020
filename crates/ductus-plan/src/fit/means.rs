//! The target means by linear least squares: the mean movement is affine in them.

use ductus_mpc::{Matrix, Riccati};
use kurbo::Point;

use super::polyline::tangent;
use super::{EmFit, FitOptions, em_dynamics, em_plan, salient, timing};
use crate::model::{Ellipse, Target};
use crate::solve::{position_precision, stroke_problem};

/// Weight of the pull of each mean towards its point on the stroke, relative to the data term of
/// one target's share of the steps. Without it, means that barely move the pen drift far off the
/// letter (up to 44 % of the em in EMS Allure at 10⁻³), which makes the Gaussians meaningless as
/// targets; at 0.03 they stay near the letter (9–15 % of the em at most, for the long ellipses
/// between bends, which may slide along the path) while sharp corners are still reached (a
/// stronger pull, 0.3, cost EMS Allure's `®` 2.5 % em instead of 1.2 % with a softer pen).
const MEAN_PULL: f64 = 0.03;

/// Weight of the last step in the fit, relative to all steps together: the pen lifts there.
const END_WEIGHT: f64 = 0.25;

/// Shortest target duration, in time steps. The plan format rounds durations to whole steps and
/// refuses those that round to none (under half a step); 0.6 keeps the written, rounded value
/// clear of that edge. Long strokes with many salient points (the double-struck capitals of
/// DejaVu Sans) otherwise give targets of 0.45 steps.
const MIN_DURATION_STEPS: f64 = 0.6;

/// Builds the targets at `points` (arclengths), fits their means, and measures the result.
pub(super) fn fit_means(
    samples: &[Point],
    spacing: f64,
    kappa: &[f64],
    points: &[f64],
    clock: &timing::Clock,
    options: &FitOptions,
) -> ductus_mpc::Result<EmFit> {
    let at = |s: f64| {
        let k = ((s / spacing).round() as usize).min(samples.len() - 1);
        (samples[k], tangent(samples, k))
    };
    // Target 0 holds the start for the dwell; target i > 0 is approached over segment i.
    let times: Vec<f64> = points.iter().map(|&s| clock.time_at(s)).collect();
    let mut targets = Vec::with_capacity(points.len());
    for (i, &s) in points.iter().enumerate() {
        let (p, t) = at(s);
        let k = ((s / spacing).round() as usize).min(samples.len() - 1);
        let bend = kappa[k].abs() >= salient::MIN_SALIENT_CURVATURE;
        let last = i + 1 == points.len();
        // Ends and bends are where the pen must arrive; elsewhere only the distance across the
        // path matters, and a long ellipse lets the pen pass without slowing down.
        let along = if bend || i == 0 || last {
            options.sigma_along
        } else {
            options.sigma_along_straight
        };
        let duration = if i == 0 {
            timing::DWELL
        } else {
            (times[i] - times[i - 1]).max(MIN_DURATION_STEPS * options.dynamics.dt)
        };
        targets.push(Target {
            mean: [p.x, p.y],
            ellipse: Some(Ellipse {
                theta: t.y.atan2(t.x),
                a: along,
                b: options.sigma_across,
            }),
            covariance: None,
            duration,
            velocity: None,
        });
    }
    let dynamics = em_dynamics(options);
    let sp = stroke_problem(&em_plan(targets.clone()), &dynamics, 1.0, 1.0)?;
    let riccati = Riccati::new(&sp.problem)?;
    let (n, nx) = (sp.problem.steps(), sp.problem.system().state_dim());
    let m = targets.len();
    // Response of the positions to each mean coordinate: the columns of the design matrix,
    // computed together (column 2i + d is coordinate d of target i).
    let k = 2 * m;
    let mut linear = vec![0.0; n * nx * k];
    let mut start = vec![0.0; nx * k];
    for (i, target) in targets.iter().enumerate() {
        let q = position_precision(target, 1.0);
        let end = if i + 1 == m { n } else { sp.boundaries[i + 1] };
        for d in 0..2 {
            let column = 2 * i + d;
            for t in sp.boundaries[i]..end {
                linear[(t * nx) * k + column] = q[d];
                linear[(t * nx + 1) * k + column] = q[2 + d];
            }
            if i == 0 {
                start[d * k + column] = 1.0;
            }
        }
    }
    let design = riccati.responses(k, &linear, &start)?;
    // Where the pen should be at each step.
    let wanted: Vec<Point> = (0..n)
        .map(|t| clock.position_at(t as f64 * dynamics.dt, samples, spacing))
        .collect();
    // Weighted normal equations; the end of the stroke is where the pen lifts: it must be
    // reached, not averaged away.
    let mut gram = vec![0.0; k * k];
    let mut rhs = vec![0.0; k];
    for t in 0..n {
        let w = if t + 1 == n {
            END_WEIGHT * n as f64
        } else {
            1.0
        };
        for (c, goal) in [wanted[t].x, wanted[t].y].into_iter().enumerate() {
            let row = &design[(t * 2 + c) * k..(t * 2 + c + 1) * k];
            for j in 0..k {
                let wj = w * row[j];
                if wj == 0.0 {
                    continue;
                }
                rhs[j] += wj * goal;
                for (g, r) in gram[j * k + j..(j + 1) * k].iter_mut().zip(&row[j..]) {
                    *g += wj * r;
                }
            }
        }
    }
    let pull = MEAN_PULL * n as f64 / m as f64;
    // The first mean is the start of the stroke, where the pen goes down at rest: it stays
    // there (its two unknowns are eliminated), so that strokes start exactly where they should.
    let first = targets[0].mean;
    let mut normal = Matrix::zeros(k, k);
    for j in 0..k {
        for l in j..k {
            let g = if j < 2 || l < 2 {
                f64::from(u8::from(j == l))
            } else {
                gram[j * k + l]
            };
            normal.set(j, l, g);
            normal.set(l, j, g);
        }
        if j < 2 {
            rhs[j] = first[j];
        } else {
            normal.set(j, j, gram[j * k + j] + pull);
            let fixed = gram[j] * first[0] + gram[k + j] * first[1];
            rhs[j] += pull * targets[j / 2].mean[j % 2] - fixed;
        }
    }
    let means = cholesky_solve(&normal, &rhs).ok_or(ductus_mpc::Error::NotPositiveDefinite {
        what: "the normal equations of the target means".into(),
    })?;
    for (i, target) in targets.iter_mut().enumerate() {
        target.mean = [means[2 * i], means[2 * i + 1]];
    }
    // The movement of the fitted means, solved afresh (not from the design), as a user gets it.
    let motion = stroke_problem(&em_plan(targets.clone()), &dynamics, 1.0, 1.0)?.mean()?;
    // The caller measures the deviation against the source.
    Ok(EmFit {
        targets,
        deviation: f64::INFINITY,
        motion,
    })
}

/// Solves `a x = b` for a symmetric positive-definite `a` by its Cholesky factor.
fn cholesky_solve(a: &Matrix, b: &[f64]) -> Option<Vec<f64>> {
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
