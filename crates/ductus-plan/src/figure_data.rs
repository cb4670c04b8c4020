//! What a figure of a word shows, like the paper's Fig. 2–4: per stroke, the Gaussian targets
//! with the time each is followed, the mean movement, seeded samples of the trajectory
//! distribution (the exact sampler, [4.1.1]) and the speed and command-magnitude profiles of
//! each.
//!
//! Everything is in the set's font units (y up, the word's first letter at x = 0) and seconds;
//! drawing it is the renderer's business.

use ductus_mpc::{ExactSampler, Trajectory, seeded_rng};

use crate::model::{GlyphPlan, GlyphSet, StrokeKind, StrokePlan};
use crate::solve::stroke_problem;
use crate::word::{Join, word_plan};
use crate::{Error, Result};

/// Most samples per stroke: every sample is a full path (and two profiles) in the figure; beyond
/// a thousand the gray is a solid band and the file tens of megabytes.
pub const MAX_FIGURE_SAMPLES: usize = 1000;

/// Largest variability factor on the sampler's spread: the writer's own limit (beyond it the
/// samples are no longer the letter).
pub const MAX_FIGURE_VARIABILITY: f64 = 100.0;

/// What to compute for a figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureOptions {
    /// Which strokes of the word are joined.
    pub join: Join,
    /// Extra space after each letter but the last, font units.
    pub letter_spacing: f64,
    /// Samples of the trajectory distribution per stroke, at most [`MAX_FIGURE_SAMPLES`].
    pub samples: usize,
    /// Factor on the sampler's covariance scale `σ = J*/(D·N)`, 0 to
    /// [`MAX_FIGURE_VARIABILITY`] (0: every sample is the mean).
    pub variability: f64,
    /// The user's seed.
    pub seed: u64,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            join: Join::Auto,
            letter_spacing: 0.0,
            samples: 10,
            variability: 1.0,
            seed: 0,
        }
    }
}

/// The figure of one word: its pen-down strokes in writing order.
#[derive(Clone, Debug, PartialEq)]
pub struct WordFigure {
    /// The strokes (joined bodies, then delayed strokes).
    pub strokes: Vec<StrokeFigure>,
    /// The word's advance, font units.
    pub advance: f64,
}

/// One pen-down stroke of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct StrokeFigure {
    /// Body or delayed stroke.
    pub kind: StrokeKind,
    /// Time step of the motions, seconds.
    pub dt: f64,
    /// The targets, in order.
    pub targets: Vec<TargetFigure>,
    /// The mean movement (the optimum).
    pub mean: Profile,
    /// Samples of the trajectory distribution.
    pub samples: Vec<Profile>,
}

/// A Gaussian target and when it is followed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetFigure {
    /// Mean, font units.
    pub mean: [f64; 2],
    /// Covariance, font units², row-major.
    pub covariance: [[f64; 2]; 2],
    /// Time its tracking starts, seconds from the stroke's start.
    pub start: f64,
    /// Time its tracking ends (the next target's start), seconds.
    pub end: f64,
    /// The letter (index into the word) it belongs to.
    pub letter: usize,
}

/// One movement and its profiles.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Pen positions every `dt`, font units.
    pub positions: Vec<[f64; 2]>,
    /// Pen speed at each position, font units per second.
    pub speeds: Vec<f64>,
    /// Magnitude of the command (the control, the n-th derivative of the position for a chain
    /// of order n) between positions `t` and `t + 1`, font units per secondⁿ: one fewer entry
    /// than `positions`.
    pub commands: Vec<f64>,
}

impl Profile {
    /// The profiles of a trajectory in em units, scaled by `scale` font units per em.
    pub fn from_trajectory(trajectory: &Trajectory, scale: f64) -> Self {
        let d = trajectory.position_dim();
        let positions = trajectory
            .positions()
            .map(|p| [p[0] * scale, p.get(1).copied().unwrap_or(0.0) * scale])
            .collect();
        let speeds = trajectory.speeds().iter().map(|s| s * scale).collect();
        let commands = trajectory
            .controls()
            .chunks_exact(trajectory.control_dim().max(1))
            .map(|u| {
                u[..d.min(u.len())]
                    .iter()
                    .map(|v| v * v)
                    .sum::<f64>()
                    .sqrt()
                    * scale
            })
            .collect();
        Self {
            positions,
            speeds,
            commands,
        }
    }
}

impl FigureOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        let option = |name, reason: String| Err(Error::Option { name, reason });
        if self.samples > MAX_FIGURE_SAMPLES {
            return option(
                "samples",
                format!(
                    "{} samples, beyond the limit of {MAX_FIGURE_SAMPLES} per stroke",
                    self.samples
                ),
            );
        }
        if !(self.variability.is_finite()
            && (0.0..=MAX_FIGURE_VARIABILITY).contains(&self.variability))
        {
            return option(
                "variability",
                format!(
                    "must be between 0 and {MAX_FIGURE_VARIABILITY}, found {}",
                    self.variability
                ),
            );
        }
        if !self.letter_spacing.is_finite() {
            return option(
                "letter spacing",
                format!("must be finite, found {}", self.letter_spacing),
            );
        }
        Ok(())
    }
}

/// The figure of `word` (all its characters in `set`): the strokes of [`word_plan`], each
/// solved at the set's dynamics, with `options.samples` exact samples per stroke.
///
/// Sample `k` of stroke `s` draws from the stream `seeded_rng(seed, [index, s, k])`: `index`
/// names the word (its place in the text), so the same seed gives the same figure.
pub fn word_figure(
    set: &GlyphSet,
    word: &[char],
    index: u64,
    options: &FigureOptions,
) -> Result<WordFigure> {
    options.validate()?;
    let plan = word_plan(set, word, options.join, options.letter_spacing)?;
    let strokes = plan
        .strokes
        .iter()
        .enumerate()
        .map(|(s, stroke)| {
            let glyph = stroke.letters.first().and_then(|&l| word.get(l));
            let letters = &stroke.target_letters;
            let at = StrokeAt {
                glyph: glyph.copied().unwrap_or('\0'),
                index,
                stroke: s,
            };
            stroke_figure(set, &stroke.plan, letters, at, options)
        })
        .collect::<Result<_>>()?;
    Ok(WordFigure {
        strokes,
        advance: plan.advance,
    })
}

/// The figure of every stroke of `glyph` (the plan of the character `c` of `set`, or an edited
/// one) as it stands, each from its own entry: no neighbours, no joins, one stroke per stroke
/// of the plan and one target per target, so that an editor can map what it draws back onto
/// the plan. The samples' streams are those of a one-letter word at `index`.
pub fn glyph_figure(
    set: &GlyphSet,
    c: char,
    glyph: &GlyphPlan,
    index: u64,
    options: &FigureOptions,
) -> Result<Vec<StrokeFigure>> {
    options.validate()?;
    glyph
        .strokes
        .iter()
        .enumerate()
        .map(|(s, stroke)| {
            let at = StrokeAt {
                glyph: c,
                index,
                stroke: s,
            };
            stroke_figure(set, stroke, &[], at, options)
        })
        .collect()
}

/// Which stroke a figure is of: for errors and for the samples' random streams.
#[derive(Clone, Copy)]
struct StrokeAt {
    glyph: char,
    index: u64,
    stroke: usize,
}

/// One stroke's figure: its targets with their times, the mean and the seeded samples.
fn stroke_figure(
    set: &GlyphSet,
    plan: &StrokePlan,
    target_letters: &[usize],
    at: StrokeAt,
    options: &FigureOptions,
) -> Result<StrokeFigure> {
    let em = set.units_per_em;
    let solver = |error| Error::Solver {
        glyph: at.glyph,
        stroke: at.stroke,
        error,
    };
    let problem = stroke_problem(plan, &set.dynamics, em, 1.0).map_err(solver)?;
    let sampler = ExactSampler::new(&problem.problem, options.variability).map_err(solver)?;
    let dt = problem.problem.system().dt();
    let steps = problem.problem.steps();
    let targets = plan
        .targets
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let end = problem.boundaries.get(i + 1).copied().unwrap_or(steps);
            TargetFigure {
                mean: t.mean,
                covariance: t.covariance_matrix(),
                start: problem.boundaries[i].min(steps) as f64 * dt,
                end: end.min(steps) as f64 * dt,
                letter: target_letters.get(i).copied().unwrap_or(0),
            }
        })
        .collect();
    let samples = (0..options.samples as u64)
        .map(|k| {
            let mut rng = seeded_rng(options.seed, &[at.index, at.stroke as u64, k]);
            Profile::from_trajectory(&sampler.sample(&mut rng), em)
        })
        .collect();
    Ok(StrokeFigure {
        kind: plan.kind,
        dt,
        targets,
        mean: Profile::from_trajectory(sampler.mean(), em),
        samples,
    })
}
