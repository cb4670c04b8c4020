//! Animated SVG: handwriting that writes itself in a browser, at the speed of the movement.
//!
//! [`AnimatedSvgWriter`] streams timed strokes ([`InkStroke`]) into an
//! SVG whose paths are those of the plotter SVG ([`SvgWriter`](crate::SvgWriter)) with SMIL
//! animations added:
//!
//! - each path has `pathLength="1"`, and the root sets `stroke-dasharray="1 2"` for the whole
//!   document (`<set>`): one dash as long as the path, then a gap twice as long, so that a
//!   `stroke-dashoffset` of 1 shows nothing and 0 shows the whole path, whatever length the
//!   viewer computes for it;
//! - an `<animate attributeName="stroke-dashoffset">` runs from 1 to 0 over the stroke's
//!   duration, its `keyTimes` and `values` the stroke's own samples (decimated to
//!   [`AnimationOptions::frame_rate`] per second of playback): the part drawn at time `t` is the
//!   fraction of the trajectory's arc length covered by then, so the pen slows where the
//!   movement slows;
//! - a `<set attributeName="visibility" to="hidden">` hides the stroke from 0 until it starts;
//!   the starts come from an [`ink::Clock`](crate::ink::Clock) (pen lifts between strokes), one
//!   clock per layer: the layers (variants) write at the same time;
//! - dots (strokes that round to one point) have `stroke-dasharray="none"` and appear when they
//!   start;
//! - every time is divided by [`AnimationOptions::speed`].
//!
//! Without SMIL (Inkscape, resvg/usvg, vpype, plotter software) nothing of this applies: no
//! dash, nothing hidden, and the document is the finished drawing, drawn exactly as the
//! plotter SVG of the same strokes. Times are printed in milliseconds, fractions with four
//! decimals, coordinates as [`SvgOptions::precision`] says: the same strokes give the same
//! bytes.

use std::fmt;
use std::io::Write;

use crate::ink::{Clock, InkStroke, PenLift};
use crate::svg::{Page, PathSink, SvgOptions, header, push_fixed};
use crate::{Error, Result};

#[cfg(test)]
mod tests;

/// Slowest playback: a hundredth of real time. Slower is a mistake (a factor taken for its
/// inverse), and a word of two seconds would take over three minutes.
pub const MIN_SPEED: f64 = 0.01;

/// Fastest playback: a hundred times real time, a page of ten minutes in six seconds. Faster,
/// a solver step of 10 ms lasts 0.1 ms on screen, far below any display's frame.
pub const MAX_SPEED: f64 = 100.0;

/// Fewest keyframes per second of playback: 1. Fewer would draw a letter as straight
/// interpolation between a few moments and lose its rhythm.
pub const MIN_FRAME_RATE: f64 = 1.0;

/// Most keyframes per second of playback: 240, the refresh rate of the fastest displays; more
/// add bytes no screen shows.
pub const MAX_FRAME_RATE: f64 = 240.0;

/// Decimals of times, seconds: 3, a millisecond, a sixteenth of a 60 Hz frame.
const TIME_DECIMALS: usize = 3;

/// Decimals of `keyTimes` and of the fraction drawn: 4. A stroke of 100 mm is drawn to within
/// 0.01 mm, and a stroke played for 4 s keys its frames to 0.4 ms.
const FRACTION_DECIMALS: usize = 4;

/// `10^FRACTION_DECIMALS`: the fraction 1 in units of its last decimal.
const FRACTION_ONE: i64 = 10_000;

/// Shortest `dur` written, in milliseconds: 1 ms. SMIL ignores `dur="0s"`, which would leave
/// the stroke static (drawn from the start).
const MIN_DURATION_MS: i64 = 1;

/// How the strokes move: playback speed, pen lifts, keyframe density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationOptions {
    /// Playback speed: 1 is real time, 2 twice as fast; every time (starts, durations, pen
    /// lifts) is divided by it. Between [`MIN_SPEED`] and [`MAX_SPEED`]. Default 1.
    pub speed: f64,
    /// Time in the air between two strokes of a layer, in real time (before `speed`).
    /// Default [`PenLift::default`].
    pub lift: PenLift,
    /// Keyframes per second of playback, between [`MIN_FRAME_RATE`] and [`MAX_FRAME_RATE`]:
    /// the stroke's samples are decimated to this rate (the first and last always kept) and the
    /// viewer interpolates linearly between them. Default 25, the rate of film and video: the
    /// changes of speed within a letter (a few per second) stay visible.
    pub frame_rate: f64,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        AnimationOptions {
            speed: 1.0,
            lift: PenLift::default(),
            frame_rate: 25.0,
        }
    }
}

impl AnimationOptions {
    /// Checks every field; [`AnimatedSvgWriter::new`] does, so a caller only needs this to fail
    /// early.
    pub fn validate(&self) -> Result<()> {
        if !(self.speed.is_finite() && (MIN_SPEED..=MAX_SPEED).contains(&self.speed)) {
            return Err(Error::Option {
                name: "speed",
                reason: format!(
                    "{}; the playback speed must be between {MIN_SPEED} (a hundredth of real \
                     time) and {MAX_SPEED}",
                    self.speed
                ),
            });
        }
        if !(self.frame_rate.is_finite()
            && (MIN_FRAME_RATE..=MAX_FRAME_RATE).contains(&self.frame_rate))
        {
            return Err(Error::Option {
                name: "frame_rate",
                reason: format!(
                    "{} keyframes per second; it must be between {MIN_FRAME_RATE} and \
                     {MAX_FRAME_RATE}",
                    self.frame_rate
                ),
            });
        }
        self.lift.validate()
    }
}

/// Streams timed strokes into an animated SVG; see the [module documentation](self).
///
/// The calls are those of [`SvgWriter`](crate::SvgWriter): [`new`](Self::new) writes the
/// header, [`begin_layer`](Self::begin_layer) opens a layer (and restarts the clock: each
/// layer is one writer), [`stroke`](Self::stroke) writes one `<path>` with its animation,
/// [`finish`](Self::finish) closes the document.
///
/// ```
/// use ductus_render::animate::{AnimatedSvgWriter, AnimationOptions};
/// use ductus_render::ink::InkStroke;
/// use ductus_render::{Page, SvgOptions};
///
/// let options = AnimationOptions { speed: 2.0, ..AnimationOptions::default() };
/// let mut svg =
///     AnimatedSvgWriter::new(Vec::new(), Page::A4, &SvgOptions::default(), &options, None, None)?;
/// // 10 mm in 0.5 s at constant speed: 51 samples 10 ms apart.
/// let points: Vec<[f64; 2]> = (0..=50).map(|i| [20.0 + 0.2 * f64::from(i), 100.0]).collect();
/// let velocities = vec![[20.0, 0.0]; points.len()];
/// let accelerations = vec![[0.0, 0.0]; points.len()];
/// let stroke = InkStroke::new(points.to_vec(), velocities.to_vec(), accelerations.to_vec(), 0.01);
/// svg.stroke(&stroke)?;
/// assert_eq!(svg.duration(), 0.25); // twice as fast
/// let text = String::from_utf8(svg.finish()?)?;
/// assert!(text.contains(r#"<path d="M 20.00,100.00 L 30.00,100.00" pathLength="1">"#));
/// assert!(text.contains(r#"begin="0.000s" dur="0.250s""#));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct AnimatedSvgWriter<W: Write> {
    sink: PathSink<W>,
    options: AnimationOptions,
    /// The time line of the open layer (or of the root), real time.
    clock: Clock,
    /// The end of the last stroke of any layer, seconds of playback.
    end: f64,
    /// Cumulative arc length of the stroke being written at each sample, mm.
    arc: Vec<f64>,
    /// The smooth path of the stroke being written ([`InkStroke::curve`]).
    curve: Vec<[f64; 2]>,
}

impl<W: Write> fmt::Debug for AnimatedSvgWriter<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.sink.debug(f, "AnimatedSvgWriter", |debug| {
            debug
                .field("options", &self.options)
                .field("end", &self.end);
        })
    }
}

impl<W: Write> AnimatedSvgWriter<W> {
    /// Checks the page and options, then writes the header: the root `<svg>` as
    /// [`SvgWriter::new`](crate::SvgWriter::new) writes it, `<title>` and `<desc>` when given,
    /// and the document's dash pattern (`<set>`, seen only by SMIL viewers).
    pub fn new(
        out: W,
        page: Page,
        svg: &SvgOptions,
        options: &AnimationOptions,
        title: Option<&str>,
        description: Option<&str>,
    ) -> Result<Self> {
        let mut sink = PathSink::new(out, page, svg)?;
        options.validate()?;
        // The plotter's root, attribute for attribute: the static drawing is the plotter's.
        header(&mut sink.line, page, svg, title, description)?;
        // Inherited by every path, whose `pathLength="1"` makes the dash as long as the path.
        sink.line
            .extend_from_slice(b"<set attributeName=\"stroke-dasharray\" to=\"1 2\"/>\n");
        sink.flush_line()?;
        Ok(AnimatedSvgWriter {
            sink,
            options: *options,
            clock: Clock::new(options.lift),
            end: 0.0,
            arc: Vec::new(),
            curve: Vec::new(),
        })
    }

    /// Opens an Inkscape layer as [`SvgWriter::begin_layer`](crate::SvgWriter::begin_layer)
    /// does, and restarts the clock: the layer's first stroke starts at 0. A layer still open
    /// is an [`Error::Layer`].
    pub fn begin_layer(&mut self, label: &str) -> Result<()> {
        self.sink.begin_layer(label)?;
        self.clock = Clock::new(self.options.lift);
        Ok(())
    }

    /// Writes one timed stroke as one animated `<path>`: the path of
    /// [`SvgWriter::stroke`](crate::SvgWriter::stroke) (simplified, rounded; one point left
    /// makes a dot), drawn from its start on the layer's clock for its duration, both divided
    /// by the speed. A stroke that [`validate`](crate::ink::validate) refuses is an error, nothing is written
    /// and the clock does not move.
    pub fn stroke(&mut self, stroke: &InkStroke) -> Result<()> {
        let index = self.sink.next_stroke();
        crate::ink::validate(stroke, index)?;
        // The pen's smooth path between the samples, and how far along it each sample is.
        let curve = stroke.curve(crate::ink::CURVE_TOLERANCE);
        self.curve.clear();
        self.arc.clear();
        let mut total = 0.0;
        for (k, &(t, p)) in curve.iter().enumerate() {
            if k > 0 {
                let q = self.curve[k - 1];
                total += ductus_maths::hypot(p[0] - q[0], p[1] - q[1]);
            }
            self.curve.push(p);
            if t == self.arc.len() as f64 * stroke.dt {
                self.arc.push(total);
            }
        }
        let dot = self.sink.path(&self.curve, index)?;
        let start = self.clock.start_stroke(stroke) / self.options.speed;
        let duration = stroke.duration() / self.options.speed;
        self.end = self.end.max(start + duration);
        let start_ms = milliseconds(start);

        let line = &mut self.sink.line;
        line.extend_from_slice(if dot {
            b"\" stroke-dasharray=\"none\""
        } else {
            b"\" pathLength=\"1\""
        });
        if dot && start_ms == 0 {
            line.extend_from_slice(b"/>\n");
            return self.sink.flush_line();
        }
        line.push(b'>');
        if start_ms > 0 {
            line.extend_from_slice(b"<set attributeName=\"visibility\" to=\"hidden\" dur=\"");
            push_fixed(line, start_ms, TIME_DECIMALS);
            line.extend_from_slice(b"s\"/>");
        }
        if !dot {
            line.extend_from_slice(b"<animate attributeName=\"stroke-dashoffset\" begin=\"");
            push_fixed(line, start_ms, TIME_DECIMALS);
            line.extend_from_slice(b"s\" dur=\"");
            push_fixed(
                line,
                milliseconds(duration).max(MIN_DURATION_MS),
                TIME_DECIMALS,
            );
            line.extend_from_slice(b"s\" fill=\"freeze\"");
            push_keyframes(line, &self.arc, stroke, &self.options);
            line.extend_from_slice(b"/>");
        }
        line.extend_from_slice(b"</path>\n");
        self.sink.flush_line()
    }

    /// Closes the open layer (`</g>`); no layer open is an [`Error::Layer`].
    pub fn end_layer(&mut self) -> Result<()> {
        self.sink.end_layer(0)
    }

    /// When the last stroke written so far ends, seconds of playback (after the speed): the
    /// animation's length. 0 before any stroke.
    pub fn duration(&self) -> f64 {
        self.end
    }

    /// Closes the open layer if any and the document, flushes, and gives the writer back.
    pub fn finish(self) -> Result<W> {
        self.sink.finish(0)
    }
}

/// `seconds` in whole milliseconds (finite and 0 or more: strokes are validated, options
/// bounded).
fn milliseconds(seconds: f64) -> i64 {
    (seconds * 1e3).round_ties_even() as i64
}

/// Appends ` keyTimes="…" values="…"`: at samples `stride` apart (the last always), the time
/// as a fraction of the stroke's duration and the dash offset `1 − drawn`, `drawn` the
/// fraction of the trajectory's arc length covered by then. Fractions that round to the
/// previous key are skipped, so the keys increase strictly from 0 to 1.
fn push_keyframes(line: &mut Vec<u8>, arc: &[f64], stroke: &InkStroke, options: &AnimationOptions) {
    let points = &stroke.points;
    let total = arc.last().copied().unwrap_or(0.0);
    // Samples per keyframe: one keyframe every 1/frame_rate s of playback, each sample lasting
    // dt/speed. At least 1; both factors are bounded, so the quotient fits.
    let stride = (options.speed / (options.frame_rate * stroke.dt))
        .round()
        .max(1.0) as usize;
    let last = points.len() - 1;
    // One key per stride and the last sample.
    let mut keys: Vec<(i64, i64)> = Vec::with_capacity(last / stride + 2);
    let fraction = |x: f64| (x * FRACTION_ONE as f64).round_ties_even() as i64;
    for i in (0..last).step_by(stride).chain(std::iter::once(last)) {
        let time = if i == last {
            FRACTION_ONE
        } else {
            fraction(i as f64 / last as f64)
        };
        // A stroke whose pen does not move (it rounds to more than one point only when it
        // moves, but its raw length may be tiny) is drawn in proportion to time.
        let drawn = if i == last {
            FRACTION_ONE
        } else if total > 0.0 {
            fraction(arc[i] / total)
        } else {
            time
        };
        let repeated = keys.last().is_some_and(|&(previous, _)| time <= previous);
        if i == last || !(repeated || time >= FRACTION_ONE) {
            keys.push((time, FRACTION_ONE - drawn));
        }
    }
    for (name, part) in [(" keyTimes=\"", 0), (" values=\"", 1)] {
        line.extend_from_slice(name.as_bytes());
        for (k, key) in keys.iter().enumerate() {
            if k > 0 {
                line.push(b';');
            }
            let value = if part == 0 { key.0 } else { key.1 };
            push_fixed(line, value, FRACTION_DECIMALS);
        }
        line.push(b'"');
    }
}
