//! What the timed-ink writers share: their options, the pressure model, and the time line.
//!
//! The three writers ([`InkmlWriter`](crate::InkmlWriter), [`JsonInkWriter`](crate::JsonInkWriter)
//! and [`CsvInkWriter`](crate::CsvInkWriter)) take the same calls in the same order —
//! `new`, then for each variant `begin_variant`, one `stroke` per [`InkStroke`], `end_variant`,
//! and `finish` — and implement [`TimedInkWriter`], so a caller can drive any of them. Each
//! variant has its own time line ([`Clock`]): its first stroke starts at 0 and the pen is in
//! the air between strokes for as long as [`PenLift`] says.
//!
//! Every number is printed with a fixed number of decimals, so the same strokes give the same
//! bytes and files diff cleanly: lengths (mm, mm/s, mm/s²) with [`InkOptions::precision`]
//! decimals, times to the microsecond ([`TIME_DECIMALS`] decimals of a second), time steps
//! to the nanosecond ([`DT_DECIMALS`]), pressure with [`PRESSURE_DECIMALS`].

use crate::ink::{Clock, InkStroke, PenLift};
use crate::svg::MAX_PRECISION;
use crate::{Error, Result};

#[cfg(test)]
pub(crate) mod tests;

/// Decimals of a time in seconds: 6, a microsecond, a hundredth of the shortest time step
/// ([`crate::ink::MIN_DT`]), so sample times stay strictly increasing once printed.
pub const TIME_DECIMALS: usize = 6;

/// Decimals of a time step in seconds: 9, a nanosecond, so that `start + i·dt` rebuilt from
/// the printed step drifts by at most `i`·0.5 ns: under a microsecond for strokes of up to
/// 2000 samples (20 s at the solver's 10 ms).
pub const DT_DECIMALS: usize = 9;

/// Decimals of a pressure in [0, 1]: 3, finer than the 1024 or 4096 levels of tablets' pens.
pub const PRESSURE_DECIMALS: usize = 3;

/// Default decimals of lengths: 3, a micrometre, a tenth of the finest tablet's resolution.
pub const DEFAULT_PRECISION: usize = 3;

/// Largest velocity (mm/s) or acceleration (mm/s²) written: 10⁹, beyond any pen by many
/// orders of magnitude (a unit mistake otherwise). It keeps the value times 10^6 (the finest
/// precision, [`MAX_PRECISION`]) an exact integer in `f64`, which the printing relies on.
pub const MAX_RATE: f64 = 1e9;

/// Latest time on a variant's time line, seconds: 10⁷ s, about 115 days of writing without a
/// stop, beyond any text (a unit mistake otherwise). It keeps every time in microseconds an
/// exact integer in `f64`.
pub const MAX_TIME: f64 = 1e7;

/// Largest pressure exponent: 10. Beyond it the pressure is a switch (1 below the half speed,
/// 0 above), not a model of ink flow.
pub const MAX_PRESSURE_EXPONENT: f64 = 10.0;

/// Pen pressure derived from speed, like a brush that deposits less ink when it moves fast:
///
/// p(v) = 1 / (1 + (v / v½)^γ)
///
/// with v the pen speed (mm/s), v½ = [`half_speed`](Self::half_speed) and γ =
/// [`exponent`](Self::exponent). It is 1 at rest, ½ at the half speed, and falls as the
/// inverse power (v½ / v)^γ when fast, always within (0, 1]. (The paper's brush renders width
/// as an inverse power of speed, section 5; the `1 +` keeps it finite at rest.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pressure {
    /// Speed at which the pressure is ½, mm/s, finite and positive. Default 60 mm/s, about the
    /// mean pen speed of the embedded cursive at 4 mm x-height: slow turns press, fast
    /// strokes glide.
    pub half_speed: f64,
    /// Exponent γ, positive and at most [`MAX_PRESSURE_EXPONENT`]. Default 1.5.
    pub exponent: f64,
}

impl Default for Pressure {
    fn default() -> Self {
        Pressure {
            half_speed: 60.0,
            exponent: 1.5,
        }
    }
}

impl Pressure {
    /// Checks both fields.
    pub fn validate(&self) -> Result<()> {
        if !(self.half_speed.is_finite() && self.half_speed > 0.0 && self.half_speed <= MAX_RATE) {
            return Err(Error::Option {
                name: "pressure half_speed",
                reason: format!(
                    "{} mm/s; it must be positive and at most {MAX_RATE} mm/s",
                    self.half_speed
                ),
            });
        }
        if !(self.exponent.is_finite()
            && self.exponent > 0.0
            && self.exponent <= MAX_PRESSURE_EXPONENT)
        {
            return Err(Error::Option {
                name: "pressure exponent",
                reason: format!(
                    "{}; it must be positive and at most {MAX_PRESSURE_EXPONENT}",
                    self.exponent
                ),
            });
        }
        Ok(())
    }

    /// The pressure at pen speed `speed` (mm/s, 0 or more), in (0, 1].
    pub fn at(&self, speed: f64) -> f64 {
        1.0 / (1.0 + ductus_maths::powf(speed.max(0.0) / self.half_speed, self.exponent))
    }
}

/// How timed ink is written: the pen lifts between strokes, the decimals, the pressure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InkOptions {
    /// Time in the air between strokes (the gaps of each variant's time line).
    pub lift: PenLift,
    /// Decimals of positions (mm), velocities (mm/s) and accelerations (mm/s²), at most
    /// [`MAX_PRECISION`]. Default [`DEFAULT_PRECISION`] (a micrometre).
    pub precision: usize,
    /// Pressure derived from speed: the InkML `F` channel and the `p` field of JSON and CSV,
    /// present only when this is `Some`. Default `None`.
    pub pressure: Option<Pressure>,
}

impl Default for InkOptions {
    fn default() -> Self {
        InkOptions {
            lift: PenLift::default(),
            precision: DEFAULT_PRECISION,
            pressure: None,
        }
    }
}

impl InkOptions {
    /// Checks every field; the writers' `new` does, so a caller only needs this to fail early.
    pub fn validate(&self) -> Result<()> {
        self.lift.validate()?;
        if self.precision > MAX_PRECISION {
            return Err(Error::Option {
                name: "precision",
                reason: format!(
                    "{} decimals, beyond the limit of {MAX_PRECISION} (a nanometre)",
                    self.precision
                ),
            });
        }
        if let Some(pressure) = &self.pressure {
            pressure.validate()?;
        }
        Ok(())
    }
}

/// The calls every timed-ink writer takes, so that a caller can drive any of them.
///
/// Calls go in this order: any number of variants, each `begin_variant`, `stroke`s,
/// `end_variant`; then `finish` (which closes a variant still open). A stroke outside a
/// variant, a variant inside a variant, or `end_variant` without one is an [`Error::Layer`].
pub trait TimedInkWriter: Sized {
    /// What [`finish`](Self::finish) gives back (the output).
    type Output;

    /// Opens a variant (one writer's rendering of the text) labelled `label`; its time line
    /// starts at 0.
    fn begin_variant(&mut self, label: &str) -> Result<()>;

    /// Writes one pen-down stroke at its place on the variant's time line. A stroke that
    /// fails [`validate`](crate::ink::validate), or has a velocity or acceleration beyond [`MAX_RATE`], or
    /// would end after [`MAX_TIME`], is an error and nothing is written.
    fn stroke(&mut self, stroke: &InkStroke) -> Result<()>;

    /// Closes the open variant.
    fn end_variant(&mut self) -> Result<()>;

    /// Opens a word of the open variant: the strokes until [`end_word`](Self::end_word) are
    /// its writing, and `text` its truth (the label a recognizer should read). Words do not
    /// nest; a variant cannot end with a word open.
    fn begin_word(&mut self, text: &str) -> Result<()>;

    /// Closes the open word.
    fn end_word(&mut self) -> Result<()>;

    /// Closes what is open, flushes, and gives the output back.
    fn finish(self) -> Result<Self::Output>;
}

/// Implements [`TimedInkWriter`] for a writer through its inherent methods of the same names,
/// and its `Debug`, which shows the time line of its [`InkSink`] (the field `sink`).
macro_rules! timed_ink_writer {
    ($writer:ident) => {
        impl<W: std::io::Write> std::fmt::Debug for $writer<W> {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($writer))
                    .field("timeline", &self.sink.timeline)
                    .finish_non_exhaustive()
            }
        }

        impl<W: std::io::Write> $crate::timed::TimedInkWriter for $writer<W> {
            type Output = W;

            fn begin_variant(&mut self, label: &str) -> $crate::Result<()> {
                $writer::begin_variant(self, label)
            }

            fn stroke(&mut self, stroke: &$crate::ink::InkStroke) -> $crate::Result<()> {
                $writer::stroke(self, stroke)
            }

            fn end_variant(&mut self) -> $crate::Result<()> {
                $writer::end_variant(self)
            }

            fn begin_word(&mut self, text: &str) -> $crate::Result<()> {
                $writer::begin_word(self, text)
            }

            fn end_word(&mut self) -> $crate::Result<()> {
                $writer::end_word(self)
            }

            fn finish(self) -> $crate::Result<W> {
                $writer::finish(self)
            }
        }
    };
}
pub(crate) use timed_ink_writer;

/// A stroke placed on the time line: its number in the variant and its start, seconds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Placed {
    /// Number of the stroke within its variant, from 1.
    pub(crate) number: usize,
    /// Start, seconds from the variant's start.
    pub(crate) start: f64,
}

/// One sample in units of the last printed decimal.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Fixed {
    /// Time, µs.
    pub(crate) t: i64,
    /// Position, velocity and acceleration: x, y, vx, vy, ax, ay.
    pub(crate) values: [i64; 6],
    /// Pressure, thousandths, when asked for.
    pub(crate) pressure: Option<i64>,
}

/// The state every writer shares: the options, which calls came, and the variant's clock.
#[derive(Clone, Debug)]
pub(crate) struct Timeline {
    pub(crate) options: InkOptions,
    /// 10^precision.
    scale: f64,
    /// Variants begun so far (the number of the open one).
    pub(crate) variants: usize,
    open: bool,
    /// Strokes asked for so far, failed ones included (the index of the next one in errors).
    calls: usize,
    /// Strokes written in the open variant.
    in_variant: usize,
    clock: Clock,
    /// Words begun in the open variant (the number of the open one).
    words: usize,
    /// The text of the open word, if one is open.
    word: Option<String>,
}

impl Timeline {
    pub(crate) fn new(options: &InkOptions) -> Result<Self> {
        options.validate()?;
        Ok(Timeline {
            options: *options,
            scale: ductus_maths::powi(10f64, options.precision as i32),
            variants: 0,
            open: false,
            calls: 0,
            in_variant: 0,
            clock: Clock::new(options.lift),
            words: 0,
            word: None,
        })
    }

    /// Opens a variant and gives its number, from 1.
    pub(crate) fn begin(&mut self) -> Result<usize> {
        if self.open {
            return Err(Error::Layer(
                "begin_variant while a variant is open: variants are written one after \
                 another, call end_variant first",
            ));
        }
        self.open = true;
        self.variants += 1;
        self.in_variant = 0;
        self.clock = Clock::new(self.options.lift);
        self.words = 0;
        Ok(self.variants)
    }

    pub(crate) fn end(&mut self) -> Result<()> {
        if !self.open {
            return Err(Error::Layer("end_variant without an open variant"));
        }
        if self.word.is_some() {
            return Err(Error::Layer(
                "end_variant while a word is open: call end_word first",
            ));
        }
        self.open = false;
        Ok(())
    }

    /// Opens a word of the open variant and gives its number in the variant, from 1.
    pub(crate) fn begin_word(&mut self, text: &str) -> Result<usize> {
        if !self.open {
            return Err(Error::Layer(
                "begin_word outside a variant: call begin_variant first",
            ));
        }
        if self.word.is_some() {
            return Err(Error::Layer(
                "begin_word while a word is open: words do not nest, call end_word first",
            ));
        }
        self.words += 1;
        self.word = Some(text.to_owned());
        Ok(self.words)
    }

    pub(crate) fn end_word(&mut self) -> Result<()> {
        if self.word.take().is_none() {
            return Err(Error::Layer("end_word without an open word"));
        }
        Ok(())
    }

    /// The text of the open word.
    pub(crate) fn word(&self) -> Option<&str> {
        self.word.as_deref()
    }

    pub(crate) fn is_open(&self) -> bool {
        self.open
    }

    pub(crate) fn has_pressure(&self) -> bool {
        self.options.pressure.is_some()
    }

    /// Checks `stroke` and places it on the clock; on error the clock is unchanged.
    pub(crate) fn place(&mut self, stroke: &InkStroke) -> Result<Placed> {
        let index = self.calls;
        self.calls += 1;
        if !self.open {
            return Err(Error::Layer(
                "stroke outside a variant: timed ink is written variant by variant, call \
                 begin_variant first",
            ));
        }
        crate::ink::validate(stroke, index)?;
        let beyond = |v: &[[f64; 2]]| v.iter().flatten().any(|x| x.abs() > MAX_RATE);
        if beyond(&stroke.velocities) || beyond(&stroke.accelerations) {
            return Err(Error::Samples {
                stroke: index,
                reason: format!(
                    "a velocity or acceleration beyond {MAX_RATE} mm/s or mm/s² (MAX_RATE); \
                     are they in millimetres and seconds?"
                ),
            });
        }
        let mut clock = self.clock;
        let start = clock.start_stroke(stroke);
        if !clock.now().is_finite() || clock.now() > MAX_TIME {
            return Err(Error::Samples {
                stroke: index,
                reason: format!(
                    "it would end {} s after its variant's start, beyond {MAX_TIME} s (MAX_TIME)",
                    clock.now()
                ),
            });
        }
        self.clock = clock;
        self.in_variant += 1;
        Ok(Placed {
            number: self.in_variant,
            start,
        })
    }

    /// A length (mm, mm/s, mm/s²) in units of its last decimal; exact (see [`MAX_RATE`]).
    pub(crate) fn length(&self, value: f64) -> i64 {
        (value * self.scale).round_ties_even() as i64
    }

    /// Sample `i` of a stroke that starts at `start`, in units of the last decimals.
    pub(crate) fn sample(&self, stroke: &InkStroke, start: f64, i: usize) -> Fixed {
        let [x, y] = stroke.points[i];
        let [vx, vy] = stroke.velocities[i];
        let [ax, ay] = stroke.accelerations[i];
        Fixed {
            t: micros(start + i as f64 * stroke.dt),
            values: [x, y, vx, vy, ax, ay].map(|v| self.length(v)),
            pressure: self.options.pressure.map(|p| {
                (p.at(stroke.speed(i)) * ductus_maths::powi(10f64, PRESSURE_DECIMALS as i32))
                    .round_ties_even() as i64
            }),
        }
    }
}

/// A time in seconds as whole microseconds.
/// The state every timed-ink writer keeps: its output, the time line and the line being
/// built; and what their calls share (closing words and variants, finishing).
pub(crate) struct InkSink<W: std::io::Write> {
    pub(crate) out: W,
    pub(crate) timeline: Timeline,
    /// The text being built before it is written in one call.
    pub(crate) line: Vec<u8>,
}

impl<W: std::io::Write> InkSink<W> {
    /// Checks the options; nothing is written yet.
    pub(crate) fn new(out: W, options: &InkOptions) -> Result<Self> {
        Ok(InkSink {
            out,
            timeline: Timeline::new(options)?,
            line: Vec::with_capacity(16 * 1024),
        })
    }

    /// Writes the line built.
    pub(crate) fn flush_line(&mut self) -> Result<()> {
        self.out.write_all(&self.line)?;
        Ok(())
    }

    /// Places `stroke` on the time line ([`Timeline::place`]) and clears the line for it: the
    /// stroke's place, the time line and the line to build.
    pub(crate) fn start_stroke(
        &mut self,
        stroke: &InkStroke,
    ) -> Result<(Placed, &Timeline, &mut Vec<u8>)> {
        let placed = self.timeline.place(stroke)?;
        self.line.clear();
        Ok((placed, &self.timeline, &mut self.line))
    }

    /// Closes the open word, then writes `tail`; none open is an [`Error::Layer`].
    pub(crate) fn end_word(&mut self, tail: &[u8]) -> Result<()> {
        self.timeline.end_word()?;
        self.out.write_all(tail)?;
        Ok(())
    }

    /// Closes the open variant, then writes `tail`; none open is an [`Error::Layer`].
    pub(crate) fn end_variant(&mut self, tail: &[u8]) -> Result<()> {
        self.timeline.end()?;
        self.out.write_all(tail)?;
        Ok(())
    }

    /// Closes the open word and variant if any (writing `word_tail` and `variant_tail`), writes
    /// `footer`, flushes, and gives the writer back.
    pub(crate) fn finish(
        mut self,
        word_tail: &[u8],
        variant_tail: &[u8],
        footer: &[u8],
    ) -> Result<W> {
        if self.timeline.word().is_some() {
            self.end_word(word_tail)?;
        }
        if self.timeline.is_open() {
            self.end_variant(variant_tail)?;
        }
        self.out.write_all(footer)?;
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: std::io::Write> std::fmt::Debug for InkSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InkSink")
            .field("timeline", &self.timeline)
            .finish_non_exhaustive()
    }
}

pub(crate) fn micros(seconds: f64) -> i64 {
    (seconds * 1e6).round_ties_even() as i64
}

/// A time step in seconds as whole nanoseconds.
pub(crate) fn nanos(seconds: f64) -> i64 {
    (seconds * 1e9).round_ties_even() as i64
}
