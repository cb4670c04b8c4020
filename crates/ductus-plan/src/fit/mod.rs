//! Stroke → plan fitting: the paper's Fig. 10 done automatically.
//!
//! 1. The stroke is flattened and resampled by arclength; its curvature is smoothed so that the
//!    corners of polyline fonts count as bends.
//! 2. Targets go to the salient points ([`salient`]): the ends, curvature extrema, inflections,
//!    no two closer than [`salient::MIN_SALIENT_GAP`] and no gap longer than
//!    [`salient::MAX_SEGMENT`] — about one per ballistic sub-movement.
//! 3. Timing ([`timing`]): each segment between salient points gets a duration by local
//!    isochrony (`T ∝ ℓ^ISOCHRONY_EXPONENT`: longer sub-movements are faster, not longer in
//!    proportion); within a segment the pen slows where the path bends (speed ∝ κ^-⅓) and it
//!    starts and ends at rest. This gives the time at which the pen should pass each point.
//! 4. Covariances are ellipses along the path's tangent at each target.
//! 5. With covariances and timing fixed, the mean movement is affine in the target means
//!    ([`ductus_mpc::Riccati::response`]): the means are the linear least-squares fit of the
//!    movement to the timed stroke, lightly pulled towards the salient points.
//! 6. While the regenerated mean is further from the stroke (Hausdorff) than the tolerance the
//!    `fidelity` asks for, a target is added where it is furthest, and the means are refitted.

mod polyline;
mod salient;
mod timing;

use ductus_font::{GlyphSource, PenStroke, StrokeKind};
use ductus_mpc::{Matrix, Riccati};
use kurbo::Point;

use crate::measure::{PolylineIndex, hausdorff};
use crate::model::{Anchor, Dynamics, Ellipse, GlyphPlan, GlyphSet, Metrics, StrokePlan, Target};
use crate::solve::{Motion, position_precision, stroke_problem};
use crate::{Error, FORMAT, Result, VERSION};

use polyline::{Polyline, curvature, tangent};

/// Sample spacing along strokes, em.
const SPACING: f64 = 0.0025;

/// Standard deviation of the curvature smoothing, em.
const CURVATURE_SMOOTHING: f64 = 0.01;

/// Longest stroke the fit takes, em: twenty ems is a line of handwriting, far beyond any glyph;
/// the fit's memory grows with the length (samples, steps and targets).
pub const MAX_STROKE_LENGTH: f64 = 20.0;

/// Strokes shorter than this (em) are dots: one target, held for [`DOT_TIME`].
const DOT_LENGTH: f64 = 0.01;

/// How long the pen stays on a dot, seconds.
const DOT_TIME: f64 = 0.06;

/// Weight of the pull of each mean towards its point on the stroke, relative to the data term of
/// one target's share of the steps. Without it, means that barely move the pen drift far off the
/// letter (up to 44 % of the em in EMS Allure at 10⁻³), which makes the Gaussians meaningless as
/// targets; at 0.03 they stay near the letter (9–15 % of the em at most, for the long ellipses
/// between bends, which may slide along the path) while sharp corners are still reached (a
/// stronger pull, 0.3, cost EMS Allure's `®` 2.5 % em instead of 1.2 % with a softer pen).
const MEAN_PULL: f64 = 0.03;

/// Weight of the last step in the fit, relative to all steps together: the pen lifts there.
const END_WEIGHT: f64 = 0.25;

/// Most targets added per refinement pass.
const REFINE_BATCH: usize = 6;

/// Closest that a target added for fidelity may be to another, em.
const MIN_REFINE_GAP: f64 = 0.01;

/// Options of the fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// 0 to 1: how close the regenerated mean must be to the stroke. The Hausdorff tolerance is
    /// `0.1 · 0.03^fidelity` em: 10 % of the em at 0 (salient points only, in practice), 1.7 % at
    /// 0.5, 0.86 % at the default 0.7, 0.3 % at 1. Higher fidelity costs more targets. The
    /// tolerance is a goal: refinement stops at `max_targets`, or when the segment to split is
    /// shorter than twice `MIN_REFINE_GAP`, and the closest fit found is kept.
    pub fidelity: f64,
    /// Most targets per stroke that refinement adds up to (the salient points of a long stroke
    /// alone may be more).
    pub max_targets: usize,
    /// The pen's dynamics, with the lengths in em (scaled by each set's units per em).
    pub dynamics: Dynamics,
    /// Standard deviation along the path of targets at the ends and in bends, em.
    pub sigma_along: f64,
    /// Standard deviation along the path of the other targets (on straight or gently curved
    /// stretches), em: long, so that the pen passes them without slowing down — only the error
    /// across the path matters there (the minimal intervention principle).
    pub sigma_along_straight: f64,
    /// Standard deviation of targets across the path, em.
    pub sigma_across: f64,
    /// Duration of a sub-movement [`timing::REFERENCE_LENGTH`] long, seconds.
    pub segment_time: f64,
}

/// Default fidelity: under 1 % of the em (the tolerance is 0.86 % em).
pub const DEFAULT_FIDELITY: f64 = 0.7;

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            fidelity: DEFAULT_FIDELITY,
            max_targets: 128,
            dynamics: Dynamics {
                order: 4,
                dt: 0.01,
                max_displacement: 0.03,
                segment_time: 0.15,
            },
            sigma_along: 0.03,
            sigma_along_straight: 0.2,
            sigma_across: 0.012,
            segment_time: 0.22,
        }
    }
}

impl FitOptions {
    /// The Hausdorff tolerance in em.
    pub fn tolerance(&self) -> f64 {
        0.1 * 0.03f64.powf(self.fidelity)
    }

    /// Checks every option: fidelity within 0..=1, positive sizes and times, a valid order.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, reason: String| Err(Error::Option { name, reason });
        if !(0.0..=1.0).contains(&self.fidelity) {
            return bad(
                "fidelity",
                format!("must be within 0..=1, found {}", self.fidelity),
            );
        }
        if self.max_targets < 2 {
            return bad(
                "max_targets",
                format!("must be at least 2, found {}", self.max_targets),
            );
        }
        for (name, v) in [
            ("sigma_along", self.sigma_along),
            ("sigma_along_straight", self.sigma_along_straight),
            ("sigma_across", self.sigma_across),
            ("segment_time", self.segment_time),
            ("dynamics.dt", self.dynamics.dt),
            ("dynamics.max_displacement", self.dynamics.max_displacement),
            ("dynamics.segment_time", self.dynamics.segment_time),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, format!("must be positive, found {v}"));
            }
        }
        if !(1..=ductus_mpc::MAX_ORDER).contains(&self.dynamics.order) {
            return bad(
                "dynamics.order",
                format!("must be 1..={}", ductus_mpc::MAX_ORDER),
            );
        }
        Ok(())
    }
}

/// A fitted stroke and how close it came.
#[derive(Clone, Debug)]
pub struct StrokeFit {
    /// The plan, font units.
    pub plan: StrokePlan,
    /// Hausdorff distance between the regenerated mean and the stroke, font units.
    pub deviation: f64,
    /// The regenerated mean, font units.
    pub motion: Motion,
}

/// A fitted glyph.
#[derive(Clone, Debug)]
pub struct GlyphFit {
    /// The plan.
    pub plan: GlyphPlan,
    /// The fits of its strokes, in order.
    pub strokes: Vec<StrokeFit>,
}

impl GlyphFit {
    /// The largest stroke deviation, font units (0 for a glyph without strokes).
    pub fn deviation(&self) -> f64 {
        self.strokes.iter().map(|s| s.deviation).fold(0.0, f64::max)
    }
}

/// Fits one pen stroke (font units) to a stroke plan.
pub fn fit_stroke(
    stroke: &PenStroke,
    units_per_em: f64,
    options: &FitOptions,
) -> Result<StrokeFit> {
    options.validate()?;
    if !(units_per_em.is_finite() && units_per_em > 0.0) {
        return Err(Error::Option {
            name: "units_per_em",
            reason: format!("must be positive and finite, found {units_per_em}"),
        });
    }
    let em = units_per_em;
    let line = Polyline::from_path(&stroke.path, 1.0 / em);
    let anchors = (
        anchor(stroke.entry, stroke.entry_tangent),
        anchor(stroke.exit, stroke.exit_tangent),
    );
    if line.length().is_nan() || line.length() > MAX_STROKE_LENGTH {
        return Err(Error::StrokeTooLong {
            glyph: '\0',
            stroke: 0,
            length: line.length(),
            limit: MAX_STROKE_LENGTH,
        });
    }
    let fit = if line.length() < DOT_LENGTH {
        fit_dot(&line, options)
    } else {
        fit_line(&line, options)
    }
    .map_err(|source| Error::Solver {
        glyph: '\0',
        stroke: 0,
        source,
    })?;
    let plan = StrokePlan {
        kind: stroke.kind,
        entry: anchors.0,
        exit: anchors.1,
        targets: fit.targets.iter().map(|t| t.scaled(em)).collect(),
    };
    Ok(StrokeFit {
        plan,
        deviation: fit.deviation * em,
        motion: fit.motion.scaled(em),
    })
}

fn anchor(p: Point, t: kurbo::Vec2) -> Anchor {
    Anchor {
        point: [round(p.x, 1e3), round(p.y, 1e3)],
        tangent: [round(t.x, 1e6), round(t.y, 1e6)],
    }
}

/// `v` rounded to `1 / per_unit`, without negative zeros (files read `0.0`, not `-0.0`).
fn round(v: f64, per_unit: f64) -> f64 {
    (v * per_unit).round() / per_unit + 0.0
}

/// A fit in em units.
struct EmFit {
    targets: Vec<Target>,
    deviation: f64,
    motion: Motion,
}

impl Target {
    /// The target with lengths multiplied by `scale` and rounded for stable files.
    fn scaled(&self, scale: f64) -> Target {
        let p = |v: f64| round(v * scale, 1e3);
        Target {
            mean: [p(self.mean[0]), p(self.mean[1])],
            ellipse: self.ellipse.map(|e| Ellipse {
                theta: round(e.theta, 1e6),
                a: p(e.a),
                b: p(e.b),
            }),
            covariance: self.covariance,
            duration: round(self.duration, 1e6),
            velocity: self.velocity,
        }
    }
}

impl Motion {
    fn scaled(mut self, scale: f64) -> Motion {
        for v in self
            .positions
            .iter_mut()
            .chain(&mut self.velocities)
            .chain(&mut self.accelerations)
        {
            v[0] *= scale;
            v[1] *= scale;
        }
        self
    }
}

fn fit_dot(line: &Polyline, options: &FitOptions) -> ductus_mpc::Result<EmFit> {
    let centre = line.at(line.length() / 2.0);
    let target = Target {
        mean: [centre.x, centre.y],
        ellipse: Some(Ellipse {
            theta: 0.0,
            a: options.sigma_across,
            b: options.sigma_across,
        }),
        covariance: None,
        duration: DOT_TIME,
        velocity: None,
    };
    let plan = em_plan(vec![target.clone()]);
    let motion = stroke_problem(&plan, &em_dynamics(options), 1.0, 1.0)?.mean()?;
    let path: Vec<Point> = motion
        .positions
        .iter()
        .map(|p| Point::new(p[0], p[1]))
        .collect();
    let deviation = hausdorff(&path, &line.points);
    Ok(EmFit {
        targets: vec![target],
        deviation,
        motion,
    })
}

fn em_dynamics(options: &FitOptions) -> Dynamics {
    options.dynamics.clone()
}

fn em_plan(targets: Vec<Target>) -> StrokePlan {
    let a = Anchor {
        point: [0.0, 0.0],
        tangent: [1.0, 0.0],
    };
    StrokePlan {
        kind: StrokeKind::Main,
        entry: a,
        exit: a,
        targets,
    }
}

fn fit_line(line: &Polyline, options: &FitOptions) -> ductus_mpc::Result<EmFit> {
    let count = ((line.length() / SPACING).ceil() as usize + 1).max(8);
    let samples = line.resample(count);
    let spacing = line.length() / (count - 1) as f64;
    let kappa = curvature(&samples, spacing, CURVATURE_SMOOTHING);
    let salient = salient::salient_points(&kappa, spacing);
    let clock = timing::Clock::new(&samples, &kappa, spacing, &salient, options);
    let source = PolylineIndex::new(&line.points);
    let tolerance = options.tolerance();
    let mut points = salient;
    let mut best: Option<EmFit> = None;
    loop {
        let mut fit = fit_means(&samples, spacing, &kappa, &points, &clock, options)?;
        let misses = misses(&fit.motion, &samples, &source, &clock, spacing);
        fit.deviation = misses.iter().copied().fold(0.0, f64::max);
        let done = fit.deviation <= tolerance || points.len() >= options.max_targets;
        let next =
            (!done).then(|| refine(&points, &misses, spacing, tolerance, options.max_targets));
        if best.as_ref().is_none_or(|b| fit.deviation < b.deviation) {
            best = Some(fit);
        }
        match next.flatten() {
            Some(more) => points = more,
            None => break,
        }
    }
    // `best` is set by the first pass of the loop.
    best.ok_or(ductus_mpc::Error::NoTargets { what: "stroke" })
}

/// How far the mean misses the stroke around each stroke sample: the larger of the sample's
/// distance to the mean's path and the distance to the stroke of the pen at the time it should
/// pass the sample. Its maximum is the Hausdorff distance of the two paths.
fn misses(
    motion: &Motion,
    samples: &[Point],
    source: &PolylineIndex,
    clock: &timing::Clock,
    spacing: f64,
) -> Vec<f64> {
    let path: Vec<Point> = motion
        .positions
        .iter()
        .map(|p| Point::new(p[0], p[1]))
        .collect();
    let mean = PolylineIndex::new(&path);
    let mut out: Vec<f64> = samples.iter().map(|&p| mean.distance(p)).collect();
    for (t, &p) in path.iter().enumerate() {
        let s = clock.arclength_at(t as f64 * motion.dt);
        let k = ((s / spacing).round() as usize).min(out.len() - 1);
        out[k] = out[k].max(source.distance(p));
    }
    out
}

/// The salient points with targets added at the worst misses above `tolerance` (local maxima at
/// least [`salient::MIN_SALIENT_GAP`] apart, at most [`REFINE_BATCH`] at a time), or `None` when
/// no target can be added.
fn refine(
    points: &[f64],
    misses: &[f64],
    spacing: f64,
    tolerance: f64,
    max_targets: usize,
) -> Option<Vec<f64>> {
    let mut peaks: Vec<(f64, f64)> = (0..misses.len())
        .filter(|&k| {
            misses[k] > tolerance
                && (k == 0 || misses[k] >= misses[k - 1])
                && (k + 1 == misses.len() || misses[k] >= misses[k + 1])
        })
        .map(|k| (misses[k], k as f64 * spacing))
        .collect();
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = points.to_vec();
    let mut added: Vec<f64> = Vec::new();
    for (_, s) in peaks {
        if added.len() >= REFINE_BATCH || out.len() >= max_targets {
            break;
        }
        if added
            .iter()
            .any(|a| (a - s).abs() < salient::MIN_SALIENT_GAP)
        {
            continue;
        }
        if let Some(next) = insert_point(&out, s) {
            added.push(s);
            out = next;
        }
    }
    (!added.is_empty()).then_some(out)
}

/// Adds `s` to the sorted salient points, or the middle of its segment when `s` is too close to
/// a point; `None` when the segment is already too short to split.
fn insert_point(points: &[f64], s: f64) -> Option<Vec<f64>> {
    let i = points
        .partition_point(|&p| p < s)
        .clamp(1, points.len() - 1);
    let (lo, hi) = (points[i - 1], points[i]);
    let at = if s - lo >= MIN_REFINE_GAP && hi - s >= MIN_REFINE_GAP {
        s
    } else if hi - lo >= 2.0 * MIN_REFINE_GAP {
        0.5 * (lo + hi)
    } else {
        return None;
    };
    let mut out = points.to_vec();
    out.insert(i, at);
    Some(out)
}

/// Builds the targets at `points` (arclengths), fits their means, and measures the result.
fn fit_means(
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
            times[i] - times[i - 1]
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

/// Fits every stroke of a glyph (strokes already ordered by [`ductus_font::pen_strokes`]).
pub fn fit_glyph(
    c: char,
    strokes: &[PenStroke],
    advance: f64,
    units_per_em: f64,
    options: &FitOptions,
) -> Result<GlyphFit> {
    let mut fits = Vec::with_capacity(strokes.len());
    for (i, stroke) in strokes.iter().enumerate() {
        let fit = fit_stroke(stroke, units_per_em, options).map_err(|e| match e {
            Error::Solver { source, .. } => Error::Solver {
                glyph: c,
                stroke: i,
                source,
            },
            Error::StrokeTooLong { length, limit, .. } => Error::StrokeTooLong {
                glyph: c,
                stroke: i,
                length,
                limit,
            },
            other => other,
        })?;
        fits.push(fit);
    }
    Ok(GlyphFit {
        plan: GlyphPlan {
            advance: round(advance, 1e3),
            kerning: Default::default(),
            strokes: fits.iter().map(|f| f.plan.clone()).collect(),
        },
        strokes: fits,
    })
}

/// A fitted glyph set with the fit of each glyph.
#[derive(Clone, Debug)]
pub struct SetFit {
    /// The set.
    pub set: GlyphSet,
    /// Per character, its fit (in the set's order).
    pub glyphs: Vec<(char, GlyphFit)>,
}

impl SetFit {
    /// Strokes over all glyphs.
    pub fn stroke_count(&self) -> usize {
        self.glyphs.iter().map(|(_, g)| g.strokes.len()).sum()
    }

    /// Targets over all strokes of all glyphs.
    pub fn target_count(&self) -> usize {
        self.glyphs
            .iter()
            .flat_map(|(_, g)| &g.strokes)
            .map(|s| s.plan.targets.len())
            .sum()
    }

    /// The glyph furthest from its source and its deviation in font units (the first of equals),
    /// or `None` when no glyph has strokes.
    pub fn worst(&self) -> Option<(char, f64)> {
        self.glyphs
            .iter()
            .filter(|(_, g)| !g.strokes.is_empty())
            .map(|(c, g)| (*c, g.deviation()))
            .fold(None, |acc, (c, d)| match acc {
                Some((_, best)) if best >= d => acc,
                _ => Some((c, d)),
            })
    }
}

/// The characters to fit: `chars` without repeats, in order, or every mapped character of the
/// source when `None`. Characters the source lacks are an error listing them.
pub fn wanted_chars(source: &GlyphSource, chars: Option<&[char]>) -> Result<Vec<char>> {
    let wanted: Vec<char> = match chars {
        Some(list) => {
            let mut seen = Vec::with_capacity(list.len());
            for &c in list {
                if !seen.contains(&c) {
                    seen.push(c);
                }
            }
            seen
        }
        None => source.glyphs.keys().copied().collect(),
    };
    let missing: Vec<char> = wanted
        .iter()
        .copied()
        .filter(|c| source.glyph(*c).is_none())
        .collect();
    if missing.is_empty() {
        Ok(wanted)
    } else {
        Err(Error::MissingGlyphs { chars: missing })
    }
}

/// Fits the glyph of `c`: its pen strokes ([`ductus_font::pen_strokes`]), each fitted, and the
/// source's kerning from `c` towards the characters of `planned`.
///
/// Independent per character: [`fit_source`] calls it in order; a caller may call it in
/// parallel and [`assemble`] the results into the same set.
pub fn fit_char(
    source: &GlyphSource,
    c: char,
    planned: &[char],
    options: &FitOptions,
) -> Result<GlyphFit> {
    options.validate()?;
    let glyph = source
        .glyph(c)
        .ok_or(Error::MissingGlyphs { chars: vec![c] })?;
    let strokes = ductus_font::pen_strokes(glyph, &source.metrics);
    let mut fit = fit_glyph(
        c,
        &strokes,
        glyph.advance,
        source.metrics.units_per_em,
        options,
    )?;
    for (&(_, d), &k) in source.kerning.range((c, '\0')..=(c, char::MAX)) {
        if k != 0.0 && planned.contains(&d) {
            fit.plan.kerning.insert(d, round(k, 1e3));
        }
    }
    Ok(fit)
}

/// The set of fitted glyphs, with the source's metadata and the options' dynamics in font units.
pub fn assemble(
    source: &GlyphSource,
    options: &FitOptions,
    glyphs: Vec<(char, GlyphFit)>,
) -> SetFit {
    let em = source.metrics.units_per_em;
    let mut dynamics = options.dynamics.clone();
    dynamics.max_displacement *= em;
    let set = GlyphSet {
        format: FORMAT.into(),
        version: VERSION,
        name: source.name.clone(),
        source: source.name.clone(),
        licence: source.licence.clone().unwrap_or_default(),
        units_per_em: em,
        metrics: Metrics {
            ascender: source.metrics.ascender,
            descender: source.metrics.descender,
            x_height: source.metrics.x_height,
            cap_height: source.metrics.cap_height,
        },
        dynamics,
        glyphs: glyphs.iter().map(|(c, g)| (*c, g.plan.clone())).collect(),
    };
    SetFit { set, glyphs }
}

/// Fits the glyphs of `chars` (every mapped character when `None`) of a source into a set.
///
/// Characters the source lacks are an error listing them. Kerning between fitted characters is
/// carried over.
pub fn fit_source(
    source: &GlyphSource,
    chars: Option<&[char]>,
    options: &FitOptions,
) -> Result<SetFit> {
    options.validate()?;
    let wanted = wanted_chars(source, chars)?;
    let glyphs = wanted
        .iter()
        .map(|&c| Ok((c, fit_char(source, c, &wanted, options)?)))
        .collect::<Result<Vec<_>>>()?;
    Ok(assemble(source, options, glyphs))
}
