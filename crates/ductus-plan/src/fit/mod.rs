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

mod means;
mod polyline;
mod refine;
mod salient;
mod set;
mod timing;

pub use set::{SetFit, assemble, fit_char, fit_source, wanted_chars};

use ductus_font::{PenStroke, StrokeKind};
use kurbo::Point;

use crate::measure::{PolylineIndex, hausdorff};
use crate::model::{Anchor, Dynamics, Ellipse, GlyphPlan, StrokePlan, Target};
use crate::solve::{Motion, stroke_problem};
use crate::{Error, Result};

use means::fit_means;
use polyline::{Polyline, curvature};
use refine::{misses, refine};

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
    /// How the pen paths of a filled font are traced (resolution, spur pruning, the per-glyph
    /// time limit): [`ductus_font::default_centerline_options`].
    pub centerline: ductus_font::CenterlineOptions,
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
        width: stroke
            .width
            .filter(|w| w.is_finite() && *w > 0.0)
            .map(|w| round(w, 1e3)),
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
        width: None,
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
