//! Stroke → plan fitting: the paper's Fig. 10 done automatically, with sparse plans.
//!
//! 1. The stroke is flattened, resampled by arclength and smoothed ([`polyline::smooth_points`]):
//!    coarse polyline sources (the integer grid of the Hershey fonts) are noisy samples of a
//!    smooth intent, and the fit follows the intent.
//! 2. Targets go to the salient points ([`salient`]): discrete curve evolution keeps the ends,
//!    cusps and big turns of the letter, and loops get a target on their way round.
//! 3. Timing ([`timing`], [`sparse`]): each segment between salient points is one sub-movement;
//!    its duration starts at the model's (local isochrony) and is optimised by
//!    Levenberg–Marquardt on the log durations, for shape, time and isochrony together.
//! 4. With covariances and timing fixed the mean movement is affine in the target means: they are
//!    the linear least-squares fit of the movement to the path ([`means`]).
//! 5. Selection: while the regenerated mean is further from the stroke (Hausdorff) than the
//!    tolerance, a target is added where it misses most; then targets are removed while the fit
//!    stays within it. The smallest plan within the tolerance is kept.

mod means;
pub(crate) use means::tun;
mod polyline;
mod salient;
mod set;
mod sparse;
mod timing;

pub use set::{SetFit, assemble, fit_char, fit_source, wanted_chars};

use ductus_font::{PenStroke, StrokeKind};
use kurbo::Point;

use crate::measure::hausdorff;
use crate::model::{Anchor, Dynamics, Ellipse, GlyphPlan, StrokePlan, Target};
use crate::solve::{Motion, stroke_problem};
use crate::{Error, Result};

use polyline::Polyline;
use sparse::Path;

/// Longest stroke the fit takes, em: twenty ems is a line of handwriting, far beyond any glyph;
/// the fit's memory grows with the length (samples, steps and targets).
pub const MAX_STROKE_LENGTH: f64 = 20.0;

/// Strokes that fit in a box this wide (its diagonal, em) are dots: one target at their
/// centre, held for [`DOT_TIME`] — a writer dabs an i's dot, whatever tiny loop the font draws.
const DOT_SIZE: f64 = 0.05;

/// How long the pen stays on a dot, seconds.
const DOT_TIME: f64 = 0.06;

/// Options of the fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// 0 to 1: how close the regenerated mean must be to the stroke. The Hausdorff tolerance is
    /// `0.1 · 0.03^fidelity` em: 10 % of the em at 0, 2.5 % at the default 0.4, 0.86 % at 0.7,
    /// 0.3 % at 1. Higher fidelity costs more targets. The tolerance is a goal: refinement stops
    /// at `max_targets`, or when the segment to split is too short, and the closest fit found is
    /// kept.
    pub fidelity: f64,
    /// Most targets per stroke that refinement adds up to.
    pub max_targets: usize,
    /// The pen's dynamics, with the lengths in em (scaled by each set's units per em).
    pub dynamics: Dynamics,
    /// Standard deviation along the path of the targets at the ends of a stroke, em.
    pub sigma_along: f64,
    /// Standard deviation along the path of the other targets, em.
    pub sigma_along_straight: f64,
    /// Standard deviation of targets across the path, em.
    pub sigma_across: f64,
    /// Duration the model gives a sub-movement [`timing::REFERENCE_LENGTH`] long, seconds: the
    /// tempo of the fitted plans before their timing is optimised.
    pub segment_time: f64,
    /// Standard deviation of the smoothing of the path before fitting, em; `None` chooses it
    /// from the source (coarse polylines more, smooth curves hardly at all).
    pub smoothing: Option<f64>,
    /// Relevance threshold of the salient points (discrete curve evolution), em.
    pub relevance: f64,
    /// Weight of the joined scenario in the fit, relative to the glyph alone (0: fit for the
    /// glyph alone). A sparse plan's movement depends on what comes before and after it: with
    /// a weight, the means are chosen for both the glyph on its own and between two neighbours.
    pub context: f64,
    /// How the pen paths of a filled font are traced (resolution, spur pruning, the per-glyph
    /// time limit): [`ductus_font::default_centerline_options`].
    pub centerline: ductus_font::CenterlineOptions,
}

/// Default fidelity: a tolerance of 2.5 % of the em.
pub const DEFAULT_FIDELITY: f64 = 0.4;

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            fidelity: DEFAULT_FIDELITY,
            max_targets: 64,
            dynamics: Dynamics {
                order: 4,
                dt: 0.005,
                max_displacement: 0.03,
                segment_time: 0.084,
            },
            sigma_along: 0.02,
            sigma_along_straight: 0.02,
            sigma_across: 0.04,
            segment_time: 0.0315,
            smoothing: None,
            relevance: salient::RELEVANCE,
            context: 1.0,
            centerline: ductus_font::default_centerline_options(),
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
        if let Some(v) = self.smoothing
            && !(v.is_finite() && v >= 0.0)
        {
            return bad("smoothing", format!("must be 0 or more, found {v}"));
        }
        for (name, v) in [
            ("relevance", self.relevance),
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
    /// The pen path the plan was fitted to, font units (a glyph's strokes that a writer joins
    /// are fitted as one: [`fit_glyph`]).
    pub path: kurbo::BezPath,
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
    let fit = if extent(&line.points) < means::tun("DOTSIZE", DOT_SIZE) {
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
        width: stroke
            .width
            .filter(|w| w.is_finite() && *w > 0.0)
            .map(|w| round(w, 1e3)),
    };
    Ok(StrokeFit {
        plan,
        deviation: fit.deviation * em,
        motion: fit.motion.scaled(em),
        path: stroke.path.clone(),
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

/// The diagonal of the bounding box of `points`.
fn extent(points: &[Point]) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    let rect = points
        .iter()
        .fold(kurbo::Rect::from_points(*first, *first), |r, p| {
            r.union_pt(*p)
        });
    rect.width().hypot(rect.height())
}

fn fit_dot(line: &Polyline, options: &FitOptions) -> ductus_mpc::Result<EmFit> {
    let centre = match line.points.first() {
        Some(first) => line
            .points
            .iter()
            .fold(kurbo::Rect::from_points(*first, *first), |r, p| r.union_pt(*p))
            .center(),
        None => Point::ZERO,
    };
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
    let start = line.points.first().copied().unwrap_or(centre);
    let plan = em_plan(start, vec![target.clone()]);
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

/// A plan in em units starting at `start`.
fn em_plan(start: Point, targets: Vec<Target>) -> StrokePlan {
    let a = Anchor {
        point: [start.x, start.y],
        tangent: [1.0, 0.0],
    };
    StrokePlan {
        kind: StrokeKind::Main,
        entry: a,
        exit: a,
        targets,
        width: None,
    }
}

fn fit_line(line: &Polyline, options: &FitOptions) -> ductus_mpc::Result<EmFit> {
    let smoothing = options
        .smoothing
        .unwrap_or_else(|| polyline::source_smoothing(&line.points));
    let mut path = Path::new(line, smoothing);
    path.context = options.context;
    let tolerance = options.tolerance();
    let failed = || ductus_mpc::Error::NoTargets { what: "stroke" };
    if std::env::var("PHASE").is_ok() {
        eprintln!("PHASE start {}", sparse::SOLVES.load(std::sync::atomic::Ordering::Relaxed));
    }
    let mut points = path.salient(options.relevance);
    let mut best = path.model(&points, options).ok_or_else(failed)?;
    // Targets where the movement misses most, while it misses by more than the tolerance: with
    // the model's timing first (cheap, and close to the optimised one), then, where that does not
    // help, with the timing optimised.
    // Where no target helps on its own, the next one may: up to [`LOOKAHEAD`] insertions that
    // do not improve on the best fit are made before giving up, and the best fit is kept.
    let mut current = (points.clone(), best.clone());
    let mut stale = 0;
    let mut optimised = false;
    while best.deviation > tolerance && current.0.len() < options.max_targets {
        let tries = [
            insert_point(&current.0, current.1.worst_at),
            split_segment(&current.0, current.1.worst_at),
            split_neighbour(&current.0, current.1.worst_at),
        ];
        let Some(mut next) = tries
            .into_iter()
            .flatten()
            .filter_map(|more| path.model(&more, options).map(|c| (more, c)))
            .min_by(|a, b| a.1.deviation.total_cmp(&b.1.deviation))
        else {
            if std::env::var("INS_DEBUG").is_ok() { eprintln!("insert: no tries at {} ({:?})", current.1.worst_at, current.0); }
            break;
        };
        if std::env::var("INS_DEBUG").is_ok() { eprintln!("insert: {} -> {:.4} (best {:.4})", next.0.len(), next.1.deviation, best.deviation); }
        if next.1.deviation >= best.deviation
            && means::tun("LMNEXT", 0.0) > 0.0
            && let Some(c) = path.optimise(&next.0, &next.1.timing.clone(), optimise_iterations(), options)
            && c.deviation < next.1.deviation
        {
            next.1 = c;
        }
        if next.1.deviation < best.deviation {
            points = next.0.clone();
            best = next.1.clone();
            stale = 0;
            optimised = false;
        } else {
            // The best plan's own timing may be the problem.
            if !optimised {
                optimised = true;
                if let Some(c) =
                    path.optimise(&points, &best.timing.clone(), optimise_iterations(), options)
                    && c.deviation < best.deviation
                {
                    best = c;
                    current = (points.clone(), best.clone());
                    continue;
                }
            }
            stale += 1;
            if stale > LOOKAHEAD {
                break;
            }
        }
        current = next;
    }
    // The timing optimised.
    if let Some(c) = path.optimise(&points, &best.timing.clone(), optimise_iterations(), options)
        && c.deviation <= best.deviation.max(tolerance)
    {
        best = c;
    }

    // Then the targets the fit can do without, best first: the two segments of a removed target
    // become one, and the timing is optimised again after each round of removals.
    let limit = tolerance.max(best.deviation);
    for _ in 0..REMOVAL_ROUNDS {
        let mut removed = false;
        // The least relevant first.
        let mut order: Vec<(f64, f64)> = points[1..points.len() - 1]
            .iter()
            .enumerate()
            .map(|(j, &p)| (path.relevance(points[j], p, points[j + 2]), p))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, p) in order {
            let Some(i) = points.iter().position(|&q| q == p) else {
                continue;
            };
            if i == 0 || i + 1 >= points.len() {
                continue;
            }
            let mut fewer = points.clone();
            fewer.remove(i);
            let mut timing = best.timing.clone();
            let merged = timing.durations[i - 1] + timing.durations[i];
            timing.durations.remove(i);
            timing.durations[i - 1] = merged * MERGED_SEGMENT;
            let trial = path.candidate(&fewer, &timing, f64::NAN, options);
            let trial = match trial {
                Some(c) if c.deviation > limit
                    && c.deviation < REMOVAL_SLACK * limit
                    && means::tun("REMLM", 1.0) > 0.0 =>
                {
                    path.optimise(&fewer, &c.timing.clone(), optimise_iterations(), options)
                }
                other => other,
            };
            if let Some(c) = trial.filter(|c| c.deviation <= limit)
            {
                points = fewer;
                best = c;
                removed = true;
            }
        }
        if !removed {
            break;
        }
        match path.optimise(&points, &best.timing.clone(), optimise_iterations(), options) {
            Some(c) if c.deviation <= limit => best = c,
            _ => break,
        }
    }

    if std::env::var("SEL_DEBUG").is_ok() {
        eprintln!("  solves so far {}", sparse::SOLVES.load(std::sync::atomic::Ordering::Relaxed));
        eprintln!(
            "  stroke {:.3} em: salient {} -> {} targets, deviation {:.2} %",
            path.length(),
            path.salient(options.relevance).len(),
            points.len(),
            100.0 * best.deviation
        );
    }
    let motion = stroke_problem(
        &em_plan(line.points[0], best.targets.clone()),
        &em_dynamics(options),
        1.0,
        1.0,
    )?
    .mean()?;
    Ok(EmFit {
        targets: best.targets,
        deviation: best.deviation,
        motion,
    })
}

/// Levenberg–Marquardt iterations of the timing of the selected plan.
const OPTIMISE_ITERATIONS: usize = 4;
fn optimise_iterations() -> usize { means::tun("LMIT", OPTIMISE_ITERATIONS as f64) as usize }

/// Insertions that do not improve the fit made before the refinement gives up.
const LOOKAHEAD: usize = 2;

/// How far over the limit a removal may leave the fit for its timing to be optimised before it
/// is given up.
const REMOVAL_SLACK: f64 = 1.25;

/// Rounds of removals, each followed by an optimisation of the timing.
const REMOVAL_ROUNDS: usize = 1;

/// The duration of the segment left by a removed target, relative to the two it replaces.
const MERGED_SEGMENT: f64 = 0.85;

/// The points with the segment that contains `s` split where it is half done.
fn split_segment(points: &[f64], s: f64) -> Option<Vec<f64>> {
    let i = points
        .partition_point(|&p| p < s)
        .clamp(1, points.len() - 1);
    let (lo, hi) = (points[i - 1], points[i]);
    if hi - lo < 2.0 * MIN_REFINE_GAP {
        return None;
    }
    let mut out = points.to_vec();
    out.insert(i, 0.5 * (lo + hi));
    Some(out)
}

/// The points with the longer of the two segments next to the one containing `s` split in the
/// middle: where the worst miss is in a segment too short to split, its neighbour is likely the
/// one the pen cannot follow.
fn split_neighbour(points: &[f64], s: f64) -> Option<Vec<f64>> {
    let i = points
        .partition_point(|&p| p < s)
        .clamp(1, points.len() - 1);
    let length = |j: usize| -> f64 {
        if j >= 1 && j < points.len() {
            points[j] - points[j - 1]
        } else {
            0.0
        }
    };
    let j = if length(i - 1) >= length(i + 1) { i - 1 } else { i + 1 };
    if j == 0 || j >= points.len() {
        return None;
    }
    split_segment(points, 0.5 * (points[j - 1] + points[j]))
}

/// Closest that a target added for fidelity may be to another, em.
const MIN_REFINE_GAP: f64 = 0.02;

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

/// The strokes of a glyph with the consecutive main strokes that a writer joins — the exit of
/// one within [`crate::word::JOIN_DISTANCE`] of the next one's entry, the retrace up a stem in
/// a cursive `m` — made one, the gap drawn straight: a sparse plan's movement depends on what
/// comes before and after it, so the fit must see the movement the words will make.
fn joined_strokes(strokes: &[PenStroke], units_per_em: f64) -> Vec<PenStroke> {
    let mut out: Vec<PenStroke> = Vec::with_capacity(strokes.len());
    for stroke in strokes {
        if let Some(last) = out.last_mut()
            && last.kind == StrokeKind::Main
            && stroke.kind == StrokeKind::Main
            && last.exit.distance(stroke.entry) <= crate::word::JOIN_DISTANCE * units_per_em
        {
            let mut path = open_path(&last.path);
            path.line_to(stroke.entry);
            for el in open_path(&stroke.path).elements().iter().skip(1) {
                path.push(*el);
            }
            last.path = path;
            last.exit = stroke.exit;
            last.exit_tangent = stroke.exit_tangent;
            last.width = last.width.or(stroke.width);
            continue;
        }
        out.push(stroke.clone());
    }
    out
}

/// The first subpath of `path` with a closing segment drawn as a line back to its start.
fn open_path(path: &kurbo::BezPath) -> kurbo::BezPath {
    let mut out = kurbo::BezPath::new();
    let mut start = None;
    for el in path.elements() {
        match *el {
            kurbo::PathEl::MoveTo(p) => {
                if start.is_some() {
                    break;
                }
                start = Some(p);
                out.move_to(p);
            }
            kurbo::PathEl::ClosePath => {
                if let Some(p) = start {
                    out.line_to(p);
                }
            }
            other => out.push(other),
        }
    }
    out
}

/// Fits every stroke of a glyph (strokes already ordered by [`ductus_font::pen_strokes`]);
/// consecutive main strokes that a writer joins are fitted as one.
pub fn fit_glyph(
    c: char,
    strokes: &[PenStroke],
    advance: f64,
    units_per_em: f64,
    options: &FitOptions,
) -> Result<GlyphFit> {
    let strokes = joined_strokes(strokes, units_per_em);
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
