//! Stroke → plan fitting: the paper's Fig. 10 done automatically, with sparse plans.
//!
//! 1. The stroke is flattened, resampled by arclength and smoothed ([`polyline::smooth_points`]):
//!    coarse polyline sources (the integer grid of the Hershey fonts) are noisy samples of a
//!    smooth intent, and the fit follows the intent.
//! 2. Targets go to the salient points ([`salient`]): discrete curve evolution keeps the ends,
//!    cusps and big turns of the letter, and loops get a target on their way round.
//! 3. Timing ([`timing`], [`optimise`]): each segment between salient points is one sub-movement;
//!    its duration starts at the model's (local isochrony) and is optimised by
//!    Levenberg–Marquardt on the log durations, for shape, time and isochrony together.
//! 4. With covariances and timing fixed the mean movement is affine in the target means: they are
//!    the linear least-squares fit of the movement to the path ([`means`]).
//! 5. Selection ([`select`]): while the regenerated mean is further from the stroke (Hausdorff)
//!    than the tolerance, a target is added where it misses most; then targets are removed while
//!    the fit stays within it, and a glyph keeps at most its budget of targets. The smallest plan
//!    within the tolerance is kept.
//!
//! The means are fitted in two scenarios at once ([`means::Scenario`]): the glyph alone, from
//! rest to rest, and joined between two neighbours as a word writes it, so that the letters keep
//! their shape in words.

mod means;
mod optimise;
mod path;
mod polyline;
mod salient;
mod select;
mod set;
mod timing;

pub use set::{SetFit, fit_char, fit_source, fit_source_with_progress};

use ductus_font::PenStroke;
use kurbo::Point;

use crate::measure::hausdorff;
use crate::model::{Anchor, Dynamics, Ellipse, GlyphPlan, StrokeKind, StrokePlan, Target};
use crate::solve::{Motion, stroke_problem};
use crate::{Error, Result};

use polyline::Polyline;
use select::Selection;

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
    /// Most targets per glyph, over all its strokes (each keeps at least one): where the fit
    /// within the tolerance needs more, the targets whose removal costs least go. `None`: no
    /// budget.
    pub budget: Option<usize>,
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

/// Default budget of targets per glyph: a letter is a handful of sub-movements.
pub const DEFAULT_BUDGET: usize = 12;

/// Default fidelity: a tolerance of 2.5 % of the em.
pub const DEFAULT_FIDELITY: f64 = 0.4;

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            fidelity: DEFAULT_FIDELITY,
            max_targets: 64,
            budget: Some(DEFAULT_BUDGET),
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
        0.1 * ductus_maths::powf(0.03f64, self.fidelity)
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
        if self.budget == Some(0) {
            return bad("budget", "must be at least 1".into());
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

/// Fits one pen stroke (font units) to a stroke plan (within the options' budget).
pub fn fit_stroke(
    stroke: &PenStroke,
    units_per_em: f64,
    options: &FitOptions,
) -> Result<StrokeFit> {
    options.validate()?;
    let mut fits = fit_strokes(std::slice::from_ref(stroke), units_per_em, options)?;
    fits.pop().ok_or(Error::Solver {
        glyph: '\0',
        stroke: 0,
        error: ductus_mpc::Error::NoTargets { what: "stroke" },
    })
}

/// One stroke on its way: a fitted line or a dot.
enum Fitting {
    Line(Box<Selection>),
    Dot(EmFit),
}

/// Fits the strokes of one glyph (font units), the budget kept over all of them; errors name
/// the stroke (the glyph is filled in by the caller).
fn fit_strokes(
    strokes: &[PenStroke],
    units_per_em: f64,
    options: &FitOptions,
) -> Result<Vec<StrokeFit>> {
    if !(units_per_em.is_finite() && units_per_em > 0.0) {
        return Err(Error::Option {
            name: "units_per_em",
            reason: format!("must be positive and finite, found {units_per_em}"),
        });
    }
    let em = units_per_em;
    let failed = |stroke: usize| Error::Solver {
        glyph: '\0',
        stroke,
        error: ductus_mpc::Error::NoTargets { what: "stroke" },
    };
    let mut lines = Vec::with_capacity(strokes.len());
    let mut fittings = Vec::with_capacity(strokes.len());
    for (i, stroke) in strokes.iter().enumerate() {
        let line = Polyline::from_path(&stroke.path, 1.0 / em);
        if line.length().is_nan() || line.length() > MAX_STROKE_LENGTH {
            return Err(Error::StrokeTooLong {
                glyph: '\0',
                stroke: i,
                length: line.length(),
                limit: MAX_STROKE_LENGTH,
            });
        }
        let fitting = if line.points.len() < 2 || extent(&line.points) < DOT_SIZE {
            Fitting::Dot(fit_dot(&line, options).map_err(|error| Error::Solver {
                glyph: '\0',
                stroke: i,
                error,
            })?)
        } else {
            Fitting::Line(Box::new(
                Selection::new(&line, options).ok_or_else(|| failed(i))?,
            ))
        };
        lines.push(line);
        fittings.push(fitting);
    }
    if let Some(budget) = options.budget {
        // Dots have their one target; the lines share the rest.
        let dots = fittings
            .iter()
            .filter(|f| matches!(f, Fitting::Dot(_)))
            .count();
        let mut selections = Vec::new();
        let mut others = Vec::new();
        for f in fittings.drain(..) {
            match f {
                Fitting::Line(s) => selections.push(*s),
                dot => others.push(dot),
            }
        }
        select::keep_within(&mut selections, budget.saturating_sub(dots), options);
        let (mut selections, mut others) = (selections.into_iter(), others.into_iter());
        for line in &lines {
            let dot = line.points.len() < 2 || extent(&line.points) < DOT_SIZE;
            let next = if dot {
                others.next()
            } else {
                selections.next().map(|s| Fitting::Line(Box::new(s)))
            };
            if let Some(f) = next {
                fittings.push(f);
            }
        }
    }
    let dynamics = em_dynamics(options);
    let mut out = Vec::with_capacity(strokes.len());
    for (i, ((stroke, line), fitting)) in strokes.iter().zip(&lines).zip(fittings).enumerate() {
        let solver = |error| Error::Solver {
            glyph: '\0',
            stroke: i,
            error,
        };
        let fit = match fitting {
            Fitting::Dot(d) => d,
            Fitting::Line(s) => {
                let motion = stroke_problem(
                    &em_plan(select::start(line), s.best.targets.clone()),
                    &dynamics,
                    1.0,
                    1.0,
                )
                .and_then(|p| p.mean())
                .map_err(solver)?;
                EmFit {
                    targets: s.best.targets,
                    deviation: s.best.deviation,
                    motion,
                }
            }
        };
        out.push(StrokeFit {
            plan: StrokePlan {
                kind: stroke.kind.into(),
                entry: anchor(stroke.entry, stroke.entry_tangent),
                exit: anchor(stroke.exit, stroke.exit_tangent),
                targets: fit.targets.iter().map(|t| t.scaled(em)).collect(),
                width: stroke
                    .width
                    .filter(|w| w.is_finite() && *w > 0.0)
                    .map(|w| round(w, 1e3)),
            },
            deviation: fit.deviation * em,
            motion: fit.motion.scaled(em),
            path: stroke.path.clone(),
        });
    }
    Ok(out)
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
    ductus_maths::hypot(rect.width(), rect.height())
}

fn fit_dot(line: &Polyline, options: &FitOptions) -> ductus_mpc::Result<EmFit> {
    let centre = match line.points.first() {
        Some(first) => line
            .points
            .iter()
            .fold(kurbo::Rect::from_points(*first, *first), |r, p| {
                r.union_pt(*p)
            })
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
    let deviation = hausdorff(&motion.points(), &line.points);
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

/// The strokes of a glyph with the consecutive main strokes that a writer joins — the exit of
/// one within [`crate::word::JOIN_DISTANCE`] of the next one's entry, the retrace up a stem in
/// a cursive `m` — made one, the gap drawn straight: a sparse plan's movement depends on what
/// comes before and after it, so the fit must see the movement the words will make.
fn joined_strokes(strokes: &[PenStroke], units_per_em: f64) -> Vec<PenStroke> {
    let mut out: Vec<PenStroke> = Vec::with_capacity(strokes.len());
    for stroke in strokes {
        if let Some(last) = out.last_mut()
            && last.kind == ductus_font::StrokeKind::Main
            && stroke.kind == ductus_font::StrokeKind::Main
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
    options.validate()?;
    // A glyph the plan format refuses is refused before it is fitted, wherever it comes from
    // (`ductus plan`, or a font fitted on the fly by `ductus write`).
    let limit = crate::format::MAX_STROKES_PER_GLYPH;
    if strokes.len() > limit {
        return Err(Error::Invalid {
            path: format!("glyph {c:?}"),
            reason: format!("{} strokes exceed {limit}", strokes.len()),
        });
    }
    let strokes = joined_strokes(strokes, units_per_em);
    let fits = fit_strokes(&strokes, units_per_em, options).map_err(|e| match e {
        Error::Solver { error, stroke, .. } => Error::Solver {
            glyph: c,
            stroke,
            error,
        },
        Error::StrokeTooLong {
            length,
            limit,
            stroke,
            ..
        } => Error::StrokeTooLong {
            glyph: c,
            stroke,
            length,
            limit,
        },
        other => other,
    })?;
    Ok(GlyphFit {
        plan: GlyphPlan {
            advance: round(advance, 1e3),
            kerning: Default::default(),
            strokes: fits.iter().map(|f| f.plan.clone()).collect(),
        },
        strokes: fits,
    })
}
