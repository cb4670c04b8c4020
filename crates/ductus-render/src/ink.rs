//! Timed ink: what every renderer takes in.
//!
//! An [`InkStroke`] (from `ductus-ink`, the one ink type) is one pen-down movement on the page as the solver regenerated it: positions,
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

pub use ductus_ink::{CURVE_TOLERANCE, InkStroke, MAX_PIECES, PageTarget};

/// Checks `stroke`, numbered `index` in the errors: at least one sample, the three slices of one
/// length, every number finite, positions within [`MAX_COORDINATE`](crate::svg::MAX_COORDINATE),
/// and a time step between [`MIN_DT`] and [`MAX_DT`].
pub fn validate(stroke: &InkStroke, index: usize) -> Result<()> {
    if stroke.points.is_empty() {
        return Err(Error::EmptyStroke { stroke: index });
    }
    if stroke.velocities.len() != stroke.points.len()
        || stroke.accelerations.len() != stroke.points.len()
    {
        return Err(Error::Samples {
            stroke: index,
            reason: format!(
                "{} positions, {} velocities and {} accelerations: one of each per sample",
                stroke.points.len(),
                stroke.velocities.len(),
                stroke.accelerations.len()
            ),
        });
    }
    if !(stroke.dt.is_finite() && (MIN_DT..=MAX_DT).contains(&stroke.dt)) {
        return Err(Error::Samples {
            stroke: index,
            reason: format!(
                "time step {} s; it must be between {MIN_DT} and {MAX_DT} s",
                stroke.dt
            ),
        });
    }
    check_points(index, &stroke.points)?;
    let finite = |v: &[[f64; 2]]| v.iter().flatten().all(|x| x.is_finite());
    if !(finite(&stroke.velocities) && finite(&stroke.accelerations)) {
        return Err(Error::Samples {
            stroke: index,
            reason: "a velocity or acceleration is not finite".to_owned(),
        });
    }
    Ok(())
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

    /// The default lift at writing tempo `tempo` (the writer's, `ductus write --tempo`): the
    /// pause divided by it and the travel in the air as many times faster, so that the pen's
    /// time in the air scales as its time on paper. Check the result with
    /// [`PenLift::validate`] (a tempo of 0 gives an infinite pause).
    pub fn at_tempo(tempo: f64) -> PenLift {
        let lift = PenLift::default();
        PenLift {
            pause: lift.pause / tempo,
            speed: lift.speed * tempo,
        }
    }

    /// Time in the air from `from` to `to`, seconds.
    pub fn time(&self, from: [f64; 2], to: [f64; 2]) -> f64 {
        self.pause + ductus_maths::hypot(to[0] - from[0], to[1] - from[1]) / self.speed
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
    pub fn start_stroke(&mut self, stroke: &InkStroke) -> f64 {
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
        let ok = InkStroke::new(p.to_vec(), v.to_vec(), a.to_vec(), 0.01);
        validate(&ok, 0).unwrap();
        assert!((ok.duration() - 0.02).abs() < 1e-15);
        assert!((ok.speed(1) - 100.0).abs() < 1e-12);
        let short = InkStroke {
            velocities: v[..2].to_vec(),
            ..ok.clone()
        };
        let e = validate(&short, 4).unwrap_err().to_string();
        assert!(e.contains("stroke 4") && e.contains("2 velocities"), "{e}");
        let e = validate(
            &InkStroke {
                dt: 10.0,
                ..ok.clone()
            },
            0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("time step 10"), "{e}");
        let mut bad = p.clone();
        bad[2][1] = f64::NAN;
        let e = validate(&InkStroke { points: bad, ..ok }, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("point 2") && e.contains("not finite"), "{e}");
        let e = validate(&InkStroke::new(vec![], vec![], vec![], 0.01), 0).unwrap_err();
        assert!(matches!(e, Error::EmptyStroke { stroke: 0 }));
    }

    #[test]
    fn clock_adds_lifts_between_strokes() {
        let lift = PenLift::default();
        lift.validate().unwrap();
        assert!(PenLift { speed: 0.0, ..lift }.validate().is_err());
        let mut clock = Clock::new(lift);
        let (p, v, a) = line(11);
        let s = InkStroke::new(p.to_vec(), v.to_vec(), a.to_vec(), 0.01);
        assert_eq!(clock.start_stroke(&s), 0.0);
        // Back from (10, 0) to (0, 0): 10 mm in the air.
        let second = clock.start_stroke(&s);
        // The defaults: 0.1 s to lift and put down, 200 mm/s in the air.
        assert!((second - (0.1 + 0.1 + 10.0 / 200.0)).abs() < 1e-12);
        assert!((clock.now() - (second + 0.1)).abs() < 1e-12);
    }

    /// At twice the tempo the lift pauses half as long and travels twice as fast: the same
    /// lift takes half the time.
    #[test]
    fn lifts_follow_the_tempo() {
        assert_eq!(PenLift::at_tempo(1.0), PenLift::default());
        let fast = PenLift::at_tempo(2.0);
        assert_eq!((fast.pause, fast.speed), (0.05, 400.0));
        let (a, b) = ([0.0, 0.0], [30.0, 40.0]);
        assert!((fast.time(a, b) - PenLift::default().time(a, b) / 2.0).abs() < 1e-12);
        assert!(PenLift::at_tempo(0.0).validate().is_err());
    }
}
