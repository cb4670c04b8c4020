//! Timed ink as W3C InkML 1.0, written as it goes.
//!
//! [`InkmlWriter`] streams timed strokes into an InkML document (namespace
//! `http://www.w3.org/2003/InkML`) that handwriting recognisers and ink tools read:
//!
//! - one `<traceFormat>` in the `<definitions>`: channels `X` and `Y` in millimetres (x right,
//!   y down: the `+ve` orientation of both), `T` in milliseconds with respect to the
//!   `<timestamp>` `ts0`, and `F` (tip force, a pressure in [0, 1] derived from speed,
//!   [`Pressure`](crate::Pressure)) only when [`InkOptions::pressure`] asks for it;
//! - one `<context>` (`ctx0`) naming that trace format and timestamp;
//! - one `<traceGroup>` per variant (`v1`, `v2`, …) with an `<annotation type="variant">`
//!   holding its label; each variant's time line starts at `ts0` (the variants are
//!   alternative writings of the same text, not one after another);
//! - one `<trace>` per stroke (`v1s1`, `v1s2`, …) in writing order, with its `timeOffset`
//!   and `duration` in milliseconds and its points `x y t[ f]` separated by commas; the pen
//!   is up between traces;
//! - the text, when given, as the document's `<annotation type="truth">` (the label a
//!   recogniser should read).
//!
//! Numbers have fixed decimals ([`crate::timed`]): the same strokes give the same bytes.

use std::io::Write;

use crate::Result;
use crate::ink::InkStroke;
use crate::svg::{escape, push_fixed};
use crate::timed::{InkOptions, InkSink, PRESSURE_DECIMALS};

#[cfg(test)]
mod tests;

/// The InkML namespace.
pub const INKML_NAMESPACE: &str = "http://www.w3.org/2003/InkML";

/// Decimals of a time in milliseconds: 3, the microseconds of [`crate::timed::TIME_DECIMALS`].
const MS_DECIMALS: usize = 3;

/// Streams timed strokes into an InkML document; see the [module documentation](self).
///
/// [`new`](Self::new) writes the header and definitions, each variant a `<traceGroup>`, each
/// stroke one `<trace>` line (one `write_all`; wrap a file in a [`std::io::BufWriter`]),
/// [`finish`](Self::finish) closes the document. Dropping the writer without `finish` leaves
/// an unterminated document.
///
/// ```
/// use ductus_render::ink::InkStroke;
/// use ductus_render::{InkOptions, InkmlWriter};
///
/// let mut ink = InkmlWriter::new(Vec::new(), &InkOptions::default(), Some("i"))?;
/// ink.begin_variant("variant 1")?;
/// ink.stroke(&InkStroke::new(
///     vec![[10.0, 20.0], [10.5, 20.0]],
///     vec![[50.0, 0.0], [50.0, 0.0]],
///     vec![[0.0, 0.0], [0.0, 0.0]],
///     0.01,
/// ))?;
/// let text = String::from_utf8(ink.finish()?)?;
/// assert!(text.contains(r##"<channel name="T" type="decimal" units="ms" respectTo="#ts0"/>"##));
/// assert!(text.contains(">10.000 20.000 0.000,10.500 20.000 10.000</trace>"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct InkmlWriter<W: Write> {
    sink: InkSink<W>,
}

impl<W: Write> InkmlWriter<W> {
    /// Checks the options, then writes the header: `<ink>`, the text's annotation when given
    /// (XML-escaped; control characters are an error), and the definitions.
    pub fn new(out: W, options: &InkOptions, text: Option<&str>) -> Result<Self> {
        let mut writer = InkmlWriter {
            sink: InkSink::new(out, options)?,
        };
        let line = &mut writer.sink.line;
        line.extend_from_slice(b"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        // `write!` into a `Vec` cannot fail.
        let _ = writeln!(line, "<ink xmlns=\"{INKML_NAMESPACE}\">");
        if let Some(text) = text {
            line.extend_from_slice(b"<annotation type=\"truth\">");
            escape(line, text, "text", false)?;
            line.extend_from_slice(b"</annotation>\n");
        }
        line.extend_from_slice(
            b"<definitions>\n\
              <timestamp xml:id=\"ts0\" time=\"0\"/>\n\
              <traceFormat xml:id=\"tf0\">\n\
              <channel name=\"X\" type=\"decimal\" units=\"mm\" orientation=\"+ve\"/>\n\
              <channel name=\"Y\" type=\"decimal\" units=\"mm\" orientation=\"+ve\"/>\n\
              <channel name=\"T\" type=\"decimal\" units=\"ms\" respectTo=\"#ts0\"/>\n",
        );
        if writer.sink.timeline.has_pressure() {
            line.extend_from_slice(b"<channel name=\"F\" type=\"decimal\" min=\"0\" max=\"1\"/>\n");
        }
        line.extend_from_slice(
            b"</traceFormat>\n\
              <context xml:id=\"ctx0\" traceFormatRef=\"#tf0\" timestampRef=\"#ts0\"/>\n\
              </definitions>\n",
        );
        writer.sink.flush_line()?;
        Ok(writer)
    }

    /// Opens a variant: `<traceGroup xml:id="vN" contextRef="#ctx0">` (N from 1) with an
    /// `<annotation type="variant">` holding `label`. Its time line starts at 0.
    pub fn begin_variant(&mut self, label: &str) -> Result<()> {
        // Check the label before changing any state.
        self.sink.line.clear();
        escape(&mut self.sink.line, label, "variant label", false)?;
        let escaped = std::mem::take(&mut self.sink.line);
        let number = self.sink.timeline.begin()?;
        let _ = write!(
            self.sink.line,
            "<traceGroup xml:id=\"v{number}\" contextRef=\"#ctx0\">\n\
             <annotation type=\"variant\">"
        );
        self.sink.line.extend_from_slice(&escaped);
        self.sink.line.extend_from_slice(b"</annotation>\n");
        self.sink.flush_line()
    }

    /// Writes one stroke as a `<trace>`: `timeOffset` and `duration` in ms, then each sample
    /// as `x y t` (mm, mm, ms) and its pressure `f` when asked for. Errors as
    /// [`TimedInkWriter::stroke`](crate::timed::TimedInkWriter::stroke).
    pub fn stroke(&mut self, stroke: &InkStroke) -> Result<()> {
        let (placed, timeline, line) = self.sink.start_stroke(stroke)?;
        let precision = timeline.options.precision;
        let first = timeline.sample(stroke, placed.start, 0);
        let last = timeline.sample(stroke, placed.start, stroke.points.len() - 1);
        let _ = write!(
            line,
            "<trace xml:id=\"v{}s{}\" timeOffset=\"",
            timeline.variants, placed.number
        );
        push_fixed(line, first.t, MS_DECIMALS);
        line.extend_from_slice(b"\" duration=\"");
        push_fixed(line, last.t - first.t, MS_DECIMALS);
        line.extend_from_slice(b"\">");
        for i in 0..stroke.points.len() {
            let s = timeline.sample(stroke, placed.start, i);
            if i > 0 {
                line.push(b',');
            }
            push_fixed(line, s.values[0], precision);
            line.push(b' ');
            push_fixed(line, s.values[1], precision);
            line.push(b' ');
            push_fixed(line, s.t, MS_DECIMALS);
            if let Some(p) = s.pressure {
                line.push(b' ');
                push_fixed(line, p, PRESSURE_DECIMALS);
            }
        }
        line.extend_from_slice(b"</trace>\n");
        self.sink.flush_line()
    }

    /// Opens a word: a `<traceGroup xml:id="vNwK">` inside the variant's with an
    /// `<annotation type="truth">` holding `text` (XML-escaped; control characters are an
    /// error). Errors as [`TimedInkWriter::begin_word`](crate::timed::TimedInkWriter::begin_word).
    pub fn begin_word(&mut self, text: &str) -> Result<()> {
        self.sink.line.clear();
        escape(&mut self.sink.line, text, "word", false)?;
        let escaped = std::mem::take(&mut self.sink.line);
        let number = self.sink.timeline.begin_word(text)?;
        let _ = write!(
            self.sink.line,
            "<traceGroup xml:id=\"v{}w{number}\">\n<annotation type=\"truth\">",
            self.sink.timeline.variants
        );
        self.sink.line.extend_from_slice(&escaped);
        self.sink.line.extend_from_slice(b"</annotation>\n");
        self.sink.flush_line()
    }

    /// Closes the open word (`</traceGroup>`); none open is an [`crate::Error::Layer`].
    pub fn end_word(&mut self) -> Result<()> {
        self.sink.end_word(b"</traceGroup>\n")
    }

    /// Closes the open variant (`</traceGroup>`); none open is an [`crate::Error::Layer`].
    pub fn end_variant(&mut self) -> Result<()> {
        self.sink.end_variant(b"</traceGroup>\n")
    }

    /// Closes the open word and variant if any and the document, flushes, and gives the writer
    /// back.
    pub fn finish(self) -> Result<W> {
        self.sink
            .finish(b"</traceGroup>\n", b"</traceGroup>\n", b"</ink>\n")
    }
}

crate::timed::timed_ink_writer!(InkmlWriter);
