//! Timed ink: what every renderer takes in.
//!
//! A [`Stroke`] is one pen-down movement on the page as the solver regenerated it: positions,
//! velocities and accelerations every `dt` seconds, in millimetres with y down (the SVG's
//! axes). Strokes come in writing order; between two strokes the pen is in the air, for as
//! long as [`PenLift`] says. [`Clock`] puts the strokes of one writer (a variant) on one
//! time line, so that an animation and a timed-ink file agree on when each stroke starts.

use crate::svg::check_points;
use crate::{Error, Result};

/// Shortest time step, seconds: 0.1 ms, a hundred times finer than the solver's 10 ms. A
/// smaller one is a unit mistake (milliseconds taken for seconds).
pub const MIN_DT: f64 = 1e-4;

/// Longest time step, seconds: 1 s. A coarser sampling is not a movement.
pub const MAX_DT: f64 = 1.0;

/// Most pieces [`Stroke::curve`] cuts one step into: enough for a hundredth of a millimetre at
/// the speeds of handwriting; a bound on the output of accelerations out of scale.
pub const MAX_PIECES: usize = 64;

/// Tolerance of [`Stroke::curve`] the writers use by default, mm: 5 µm, far below a pen's width,
/// and four times finer than the plotter SVG's simplification.
pub const CURVE_TOLERANCE: f64 = 0.005;

/// One pen-down stroke with its derivatives, sampled every `dt` seconds.
///
/// The three slices have the same length, one entry per sample: sample `i` is at time `i·dt`
/// from the stroke's start. Units are mm, mm/s and mm/s², x right and y down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke<'a> {
    /// Pen positions, mm.
    pub points: &'a [[f64; 2]],
    /// Pen velocities, mm/s.
    pub velocities: &'a [[f64; 2]],
    /// Pen accelerations, mm/s².
    pub accelerations: &'a [[f64; 2]],
    /// Time step, seconds, between [`MIN_DT`] and [`MAX_DT`].
    pub dt: f64,
}

impl Stroke<'_> {
    /// Time from the first sample to the last, seconds.
    pub fn duration(&self) -> f64 {
        self.points.len().saturating_sub(1) as f64 * self.dt
    }

    /// The stroke's path between its samples: from each sample to the next, the cubic with their
    /// positions and velocities at its ends (Hermite interpolation of the solver's state), cut
    /// into pieces short enough that no chord strays from it by more than `tolerance` mm — the
    /// pen's smooth movement instead of the polygon of its samples, which shows its corners where
    /// the pen is fast. Each point comes with its time from the stroke's start, seconds. A
    /// `tolerance` that is not positive keeps the samples as they are.
    pub fn curve(&self, tolerance: f64) -> Vec<(f64, [f64; 2])> {
        let n = self.points.len();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            if i > 0 {
                let (p0, p1) = (self.points[i - 1], self.points[i]);
                let (v0, v1) = (self.velocities[i - 1], self.velocities[i]);
                let h = self.dt;
                // A chord of a curve of curvature-scale |x''| ≤ A over time τ strays A τ² / 8.
                let a = self.accelerations[i - 1]
                    .iter()
                    .chain(&self.accelerations[i])
                    .fold(0.0f64, |m, v| m.max(v.abs()))
                    * std::f64::consts::SQRT_2;
                let pieces = if tolerance > 0.0 && a.is_finite() {
                    ((h * (a / (8.0 * tolerance)).sqrt()).ceil() as usize).clamp(1, MAX_PIECES)
                } else {
                    1
                };
                for k in 1..pieces {
                    let u = k as f64 / pieces as f64;
                    let (h00, h10, h01, h11) = (
                        (1.0 + 2.0 * u) * (1.0 - u) * (1.0 - u),
                        u * (1.0 - u) * (1.0 - u),
                        u * u * (3.0 - 2.0 * u),
                        u * u * (u - 1.0),
                    );
                    let at =
                        |c: usize| h00 * p0[c] + h10 * h * v0[c] + h01 * p1[c] + h11 * h * v1[c];
                    out.push(((i as f64 - 1.0 + u) * h, [at(0), at(1)]));
                }
            }
            out.push((i as f64 * self.dt, self.points[i]));
        }
        out
    }

    /// The points of [`Stroke::curve`].
    pub fn curve_points(&self, tolerance: f64) -> Vec<[f64; 2]> {
        self.curve(tolerance).into_iter().map(|(_, p)| p).collect()
    }

    /// Pen speed at sample `i`, mm/s (0 past the end).
    pub fn speed(&self, i: usize) -> f64 {
        self.velocities.get(i).map_or(0.0, |[x, y]| x.hypot(*y))
    }

    /// Checks the stroke, numbered `index` in the errors: at least one sample, the three
    /// slices of one length, every number finite, positions within [`MAX_COORDINATE`], and a
    /// time step between [`MIN_DT`] and [`MAX_DT`].
    pub fn validate(&self, index: usize) -> Result<()> {
        if self.points.is_empty() {
            return Err(Error::EmptyStroke { stroke: index });
        }
        if self.velocities.len() != self.points.len()
            || self.accelerations.len() != self.points.len()
        {
            return Err(Error::Samples {
                stroke: index,
                reason: format!(
                    "{} positions, {} velocities and {} accelerations: one of each per sample",
                    self.points.len(),
                    self.velocities.len(),
                    self.accelerations.len()
                ),
            });
        }
        if !(self.dt.is_finite() && (MIN_DT..=MAX_DT).contains(&self.dt)) {
            return Err(Error::Samples {
                stroke: index,
                reason: format!(
                    "time step {} s; it must be between {MIN_DT} and {MAX_DT} s",
                    self.dt
                ),
            });
        }
        check_points(index, self.points)?;
        let finite = |v: &[[f64; 2]]| v.iter().flatten().all(|x| x.is_finite());
        if !(finite(self.velocities) && finite(self.accelerations)) {
            return Err(Error::Samples {
                stroke: index,
                reason: "a velocity or acceleration is not finite".to_owned(),
            });
        }
        Ok(())
    }
}

/// How long the pen is in the air between two strokes: a fixed `pause` to lift and put it
/// down, plus the straight travel from one stroke's end to the next one's start at `speed`.
///
/// The defaults, 0.1 s and 200 mm/s (about the peak speed of the writing itself at 4 mm
/// x-height), give about 0.12 s between the strokes of a word and 0.15 s between words: an air
/// movement takes about as long as one sub-movement on paper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PenLift {
    /// Time to lift the pen and put it down again, seconds, finite and 0 or more.
    pub pause: f64,
    /// Speed of the travel in the air, mm/s, finite and positive.
    pub speed: f64,
}

impl Default for PenLift {
    fn default() -> Self {
        PenLift {
            pause: 0.1,
            speed: 200.0,
        }
    }
}

impl PenLift {
    /// Checks both fields.
    pub fn validate(&self) -> Result<()> {
        if !(self.pause.is_finite() && self.pause >= 0.0) {
            return Err(Error::Option {
                name: "pen lift pause",
                reason: format!("{} s; it must be finite and 0 or more", self.pause),
            });
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(Error::Option {
                name: "pen lift speed",
                reason: format!("{} mm/s; it must be finite and positive", self.speed),
            });
        }
        Ok(())
    }

    /// Time in the air from `from` to `to`, seconds.
    pub fn time(&self, from: [f64; 2], to: [f64; 2]) -> f64 {
        self.pause + (to[0] - from[0]).hypot(to[1] - from[1]) / self.speed
    }
}

/// The time line of one writer: when each stroke starts, strokes given in writing order.
///
/// The first stroke starts at 0; each next one when the one before ended plus the pen lift
/// to it.
///
/// ```
/// use ductus_render::ink::{Clock, PenLift};
///
/// let mut clock = Clock::new(PenLift { pause: 0.1, speed: 100.0 });
/// assert_eq!(clock.start([0.0, 0.0], [10.0, 0.0], 0.5), 0.0); // 0.5 s, ends at (10, 0)
/// // 0.1 s to lift, 10 mm of travel at 100 mm/s.
/// let t = clock.start([20.0, 0.0], [30.0, 0.0], 1.0);
/// assert!((t - 0.7).abs() < 1e-12);
/// assert!((clock.now() - 1.7).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    lift: PenLift,
    now: f64,
    last: Option<[f64; 2]>,
}

impl Clock {
    /// A clock at 0 with the pen up.
    pub fn new(lift: PenLift) -> Self {
        Clock {
            lift,
            now: 0.0,
            last: None,
        }
    }

    /// The start time of a stroke from `first` to `last` that lasts `duration` seconds, and
    /// the clock moved to its end.
    pub fn start(&mut self, first: [f64; 2], last: [f64; 2], duration: f64) -> f64 {
        let start = match self.last {
            Some(end) => self.now + self.lift.time(end, first),
            None => self.now,
        };
        self.now = start + duration;
        self.last = Some(last);
        start
    }

    /// The start time of `stroke` (see [`Clock::start`]); a stroke with no points starts now
    /// and leaves the clock as it was.
    pub fn start_stroke(&mut self, stroke: &Stroke<'_>) -> f64 {
        match (stroke.points.first(), stroke.points.last()) {
            (Some(&first), Some(&last)) => self.start(first, last, stroke.duration()),
            _ => self.now,
        }
    }

    /// The end of the last stroke, seconds.
    pub fn now(&self) -> f64 {
        self.now
    }

    /// The pen lift in use.
    pub fn lift(&self) -> PenLift {
        self.lift
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Samples = Vec<[f64; 2]>;

    fn line(n: usize) -> (Samples, Samples, Samples) {
        let points = (0..n).map(|i| [i as f64, 0.0]).collect();
        (points, vec![[100.0, 0.0]; n], vec![[0.0; 2]; n])
    }

    #[test]
    fn validate_names_the_problem() {
        let (p, v, a) = line(3);
        let ok = Stroke {
            points: &p,
            velocities: &v,
            accelerations: &a,
            dt: 0.01,
        };
        ok.validate(0).unwrap();
        assert!((ok.duration() - 0.02).abs() < 1e-15);
        assert!((ok.speed(1) - 100.0).abs() < 1e-12);
        let short = Stroke {
            velocities: &v[..2],
            ..ok
        };
        let e = short.validate(4).unwrap_err().to_string();
        assert!(e.contains("stroke 4") && e.contains("2 velocities"), "{e}");
        let e = Stroke { dt: 10.0, ..ok }
            .validate(0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("time step 10"), "{e}");
        let mut bad = p.clone();
        bad[2][1] = f64::NAN;
        let e = Stroke { points: &bad, ..ok }
            .validate(1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("point 2") && e.contains("not finite"), "{e}");
        let e = Stroke {
            points: &[],
            velocities: &[],
            accelerations: &[],
            dt: 0.01,
        }
        .validate(0)
        .unwrap_err();
        assert!(matches!(e, Error::EmptyStroke { stroke: 0 }));
    }

    #[test]
    fn clock_adds_lifts_between_strokes() {
        let lift = PenLift::default();
        lift.validate().unwrap();
        assert!(PenLift { speed: 0.0, ..lift }.validate().is_err());
        let mut clock = Clock::new(lift);
        let (p, v, a) = line(11);
        let s = Stroke {
            points: &p,
            velocities: &v,
            accelerations: &a,
            dt: 0.01,
        };
        assert_eq!(clock.start_stroke(&s), 0.0);
        // Back from (10, 0) to (0, 0): 10 mm in the air.
        let second = clock.start_stroke(&s);
        // The defaults: 0.1 s to lift and put down, 200 mm/s in the air.
        assert!((second - (0.1 + 0.1 + 10.0 / 200.0)).abs() < 1e-12);
        assert!((clock.now() - (second + 0.1)).abs() < 1e-12);
    }

    /// A circle sampled coarsely, with its exact velocities and accelerations: the curve keeps
    /// every sample, its times run on, and every point it adds is on the circle within the
    /// tolerance — where the chords of the samples cut it by far more.
    #[test]
    fn the_curve_follows_the_movement_between_its_samples() {
        let (r, omega, dt) = (5.0, 8.0, 0.04);
        let n = 20;
        let at = |t: f64| [r * (omega * t).cos(), r * (omega * t).sin()];
        let points: Vec<[f64; 2]> = (0..n).map(|i| at(i as f64 * dt)).collect();
        let velocities: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                [
                    -r * omega * (omega * t).sin(),
                    r * omega * (omega * t).cos(),
                ]
            })
            .collect();
        let accelerations: Vec<[f64; 2]> = points
            .iter()
            .map(|p| [-omega * omega * p[0], -omega * omega * p[1]])
            .collect();
        let stroke = Stroke {
            points: &points,
            velocities: &velocities,
            accelerations: &accelerations,
            dt,
        };
        let tolerance = 0.005;
        let curve = stroke.curve(tolerance);
        assert!(curve.len() > 2 * n, "{} points", curve.len());
        assert!(curve.windows(2).all(|w| w[1].0 > w[0].0));
        for (i, p) in points.iter().enumerate() {
            assert!(curve.iter().any(|(t, q)| *t == i as f64 * dt && q == p));
        }
        let off = |p: [f64; 2]| (p[0].hypot(p[1]) - r).abs();
        let worst = curve.iter().map(|(_, p)| off(*p)).fold(0.0, f64::max);
        assert!(worst < tolerance, "{worst} mm off the circle");
        // The chords between the samples stray much further.
        let sagitta = r * (1.0 - (0.5 * omega * dt).cos());
        assert!(sagitta > 4.0 * tolerance, "{sagitta}");
        // No tolerance: the samples as they are.
        assert_eq!(stroke.curve_points(0.0), points);
    }
}
