//! Timed ink as samples: JSON (`ductus-ink`, version 1) and CSV, written as they go.
//!
//! Both give, for each sample of each stroke of each variant, its time and the pen's
//! position, velocity and acceleration (and its derived pressure when asked for), numbers
//! with fixed decimals ([`crate::timed`]). `docs/formats.md` documents both formats field by
//! field.
//!
//! - [`JsonInkWriter`]: one document; `variants`, each with `label` and `strokes`, each
//!   stroke with `start`, `end`, `dt` and `samples` (`t`, `x`, `y`, `vx`, `vy`, `ax`, `ay`,
//!   and `p` with pressure). The pen is up from one stroke's `end` to the next one's `start`.
//!   One sample per line; nothing is kept in memory beyond the stroke being written.
//! - [`CsvInkWriter`]: RFC 4180 (a header row, comma-separated fields, CRLF line ends, fields
//!   quoted only when they hold a comma, a quote or a line break); columns `variant`,
//!   `stroke`, `pen`, `t`, `x`, `y`, `vx`, `vy`, `ax`, `ay` (and `p` with pressure). Each
//!   sample is a `down` row; after each stroke an `up` row at its last sample's time and
//!   position, with the derivatives empty, marks the lift.

use std::io::Write;

use crate::Result;
use crate::ink::InkStroke;
use crate::svg::push_fixed;
use crate::timed::{DT_DECIMALS, InkOptions, InkSink, PRESSURE_DECIMALS, TIME_DECIMALS, nanos};

#[cfg(test)]
mod tests;

/// The `format` tag of the JSON documents.
pub const JSON_FORMAT: &str = "ductus-ink";

/// The `version` of the JSON documents this crate writes.
pub const JSON_VERSION: u32 = 1;

/// The pressure model as the JSON documents state it.
const PRESSURE_MODEL: &str = "1 / (1 + (speed / half_speed)^exponent)";

/// Streams timed strokes into a `ductus-ink` JSON document; see the
/// [module documentation](self).
///
/// ```
/// use ductus_render::ink::InkStroke;
/// use ductus_render::{InkOptions, JsonInkWriter};
///
/// let mut json = JsonInkWriter::new(Vec::new(), &InkOptions::default(), Some("i"))?;
/// json.begin_variant("variant 1")?;
/// json.stroke(&InkStroke::new(
///     vec![[10.0, 20.0], [10.5, 20.0]],
///     vec![[50.0, 0.0], [50.0, 0.0]],
///     vec![[0.0, 0.0], [0.0, 0.0]],
///     0.01,
/// ))?;
/// let text = String::from_utf8(json.finish()?)?;
/// assert!(text.starts_with(r#"{"format":"ductus-ink","version":1,"#));
/// assert!(text.contains(
///     r#"{"t":0.010000,"x":10.500,"y":20.000,"vx":50.000,"vy":0.000,"ax":0.000,"ay":0.000}"#
/// ));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct JsonInkWriter<W: Write> {
    sink: InkSink<W>,
    /// Strokes written in the open variant.
    strokes: usize,
}

impl<W: Write> JsonInkWriter<W> {
    /// Checks the options, then writes the header: format, version, units, axes, the text
    /// (`null` when not given), the pen lift and the pressure model (`null` without
    /// pressure), and opens `variants`.
    pub fn new(out: W, options: &InkOptions, text: Option<&str>) -> Result<Self> {
        let mut writer = JsonInkWriter {
            sink: InkSink::new(out, options)?,
            strokes: 0,
        };
        let line = &mut writer.sink.line;
        let _ = write!(
            line,
            "{{\"format\":\"{JSON_FORMAT}\",\"version\":{JSON_VERSION},\n\
             \"units\":{{\"t\":\"s\",\"x\":\"mm\",\"y\":\"mm\",\"vx\":\"mm/s\",\"vy\":\"mm/s\",\
             \"ax\":\"mm/s^2\",\"ay\":\"mm/s^2\",\"p\":\"1\"}},\n\
             \"axes\":\"x right, y down\",\n\"text\":"
        );
        match text {
            Some(text) => json_string(line, text),
            None => line.extend_from_slice(b"null"),
        }
        // f64's `Display` is the shortest text that reads back as the same number, never
        // in exponent form: valid JSON, and deterministic.
        let lift = options.lift;
        let _ = write!(
            line,
            ",\n\"pen_lift\":{{\"pause\":{},\"speed\":{}}},\n\"pressure\":",
            lift.pause, lift.speed
        );
        match options.pressure {
            Some(p) => {
                let _ = write!(
                    line,
                    "{{\"model\":\"{PRESSURE_MODEL}\",\"half_speed\":{},\"exponent\":{}}}",
                    p.half_speed, p.exponent
                );
            }
            None => line.extend_from_slice(b"null"),
        }
        line.extend_from_slice(b",\n\"variants\":[");
        writer.sink.flush_line()?;
        Ok(writer)
    }

    /// Opens a variant: `{"label": label, "strokes": [`. Its time line starts at 0.
    pub fn begin_variant(&mut self, label: &str) -> Result<()> {
        let number = self.sink.timeline.begin()?;
        self.strokes = 0;
        self.sink.line.clear();
        if number > 1 {
            self.sink.line.push(b',');
        }
        self.sink.line.extend_from_slice(b"\n{\"label\":");
        json_string(&mut self.sink.line, label);
        self.sink.line.extend_from_slice(b",\"strokes\":[");
        self.sink.flush_line()
    }

    /// Writes one stroke: `{"start", "end", "dt", "samples": [{t, x, y, vx, vy, ax, ay[, p]},
    /// …]}`, times in seconds. Errors as
    /// [`TimedInkWriter::stroke`](crate::timed::TimedInkWriter::stroke).
    pub fn stroke(&mut self, stroke: &InkStroke) -> Result<()> {
        let (placed, timeline, line) = self.sink.start_stroke(stroke)?;
        let precision = timeline.options.precision;
        if self.strokes > 0 {
            line.push(b',');
        }
        self.strokes += 1;
        let first = timeline.sample(stroke, placed.start, 0);
        let last = timeline.sample(stroke, placed.start, stroke.points.len() - 1);
        line.push(b'\n');
        line.push(b'{');
        if let Some(word) = timeline.word() {
            line.extend_from_slice(b"\"word\":");
            json_string(line, word);
            line.push(b',');
        }
        line.extend_from_slice(b"\"start\":");
        push_fixed(line, first.t, TIME_DECIMALS);
        line.extend_from_slice(b",\"end\":");
        push_fixed(line, last.t, TIME_DECIMALS);
        line.extend_from_slice(b",\"dt\":");
        push_fixed(line, nanos(stroke.dt), DT_DECIMALS);
        line.extend_from_slice(b",\"samples\":[");
        const KEYS: [&[u8]; 6] = [
            b",\"x\":",
            b",\"y\":",
            b",\"vx\":",
            b",\"vy\":",
            b",\"ax\":",
            b",\"ay\":",
        ];
        for i in 0..stroke.points.len() {
            let s = timeline.sample(stroke, placed.start, i);
            line.extend_from_slice(if i > 0 { b",\n{\"t\":" } else { b"\n{\"t\":" });
            push_fixed(line, s.t, TIME_DECIMALS);
            for (key, value) in KEYS.iter().zip(s.values) {
                line.extend_from_slice(key);
                push_fixed(line, value, precision);
            }
            if let Some(p) = s.pressure {
                line.extend_from_slice(b",\"p\":");
                push_fixed(line, p, PRESSURE_DECIMALS);
            }
            line.push(b'}');
        }
        line.extend_from_slice(b"\n]}");
        self.sink.flush_line()
    }

    /// Opens a word: each stroke until [`end_word`](Self::end_word) carries `"word": text`.
    /// Writes nothing by itself. Errors as
    /// [`TimedInkWriter::begin_word`](crate::timed::TimedInkWriter::begin_word).
    pub fn begin_word(&mut self, text: &str) -> Result<()> {
        self.sink.timeline.begin_word(text).map(|_| ())
    }

    /// Closes the open word; none open is an [`crate::Error::Layer`]. Writes nothing.
    pub fn end_word(&mut self) -> Result<()> {
        self.sink.end_word(b"")
    }

    /// Closes the open variant (`]}`); none open is an [`crate::Error::Layer`].
    pub fn end_variant(&mut self) -> Result<()> {
        self.sink.end_variant(b"\n]}")
    }

    /// Closes the open word and variant if any and the document, flushes, and gives the writer
    /// back.
    pub fn finish(self) -> Result<W> {
        self.sink.finish(b"", b"\n]}", b"\n]}\n")
    }
}

crate::timed::timed_ink_writer!(JsonInkWriter);

/// Appends `text` as a JSON string: quotes, backslashes and control characters escaped.
fn json_string(line: &mut Vec<u8>, text: &str) {
    line.push(b'"');
    let mut utf8 = [0u8; 4];
    for c in text.chars() {
        match c {
            '"' => line.extend_from_slice(b"\\\""),
            '\\' => line.extend_from_slice(b"\\\\"),
            '\n' => line.extend_from_slice(b"\\n"),
            '\r' => line.extend_from_slice(b"\\r"),
            '\t' => line.extend_from_slice(b"\\t"),
            c if c < ' ' => {
                let _ = write!(line, "\\u{:04x}", u32::from(c));
            }
            c => line.extend_from_slice(c.encode_utf8(&mut utf8).as_bytes()),
        }
    }
    line.push(b'"');
}

/// Streams timed strokes into CSV, one row per sample; see the [module documentation](self).
///
/// ```
/// use ductus_render::ink::InkStroke;
/// use ductus_render::{CsvInkWriter, InkOptions};
///
/// let mut csv = CsvInkWriter::new(Vec::new(), &InkOptions::default(), None)?;
/// csv.begin_variant("variant 1")?;
/// csv.stroke(&InkStroke::new(
///     vec![[10.0, 20.0], [10.5, 20.0]],
///     vec![[50.0, 0.0], [50.0, 0.0]],
///     vec![[0.0, 0.0], [0.0, 0.0]],
///     0.01,
/// ))?;
/// let text = String::from_utf8(csv.finish()?)?;
/// assert_eq!(
///     text,
///     "variant,stroke,pen,t,x,y,vx,vy,ax,ay\r\n\
///      variant 1,1,down,0.000000,10.000,20.000,50.000,0.000,0.000,0.000\r\n\
///      variant 1,1,down,0.010000,10.500,20.000,50.000,0.000,0.000,0.000\r\n\
///      variant 1,1,up,0.010000,10.500,20.000,,,,\r\n"
/// );
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct CsvInkWriter<W: Write> {
    sink: InkSink<W>,
    /// The open variant's label as a CSV field.
    label: Vec<u8>,
}

impl<W: Write> CsvInkWriter<W> {
    /// Checks the options, then writes the header row. CSV has no place for a document's
    /// text: `text` is taken for a signature like the other writers' and not written.
    pub fn new(out: W, options: &InkOptions, text: Option<&str>) -> Result<Self> {
        let _ = text;
        let mut writer = CsvInkWriter {
            sink: InkSink::new(out, options)?,
            label: Vec::new(),
        };
        writer
            .sink
            .line
            .extend_from_slice(b"variant,stroke,pen,t,x,y,vx,vy,ax,ay");
        if writer.sink.timeline.has_pressure() {
            writer.sink.line.extend_from_slice(b",p");
        }
        writer.sink.line.extend_from_slice(b"\r\n");
        writer.sink.flush_line()?;
        Ok(writer)
    }

    /// Opens a variant: its rows carry `label` in the `variant` column. Its time line starts
    /// at 0. Writes nothing by itself.
    pub fn begin_variant(&mut self, label: &str) -> Result<()> {
        self.sink.timeline.begin()?;
        self.label.clear();
        csv_field(&mut self.label, label);
        Ok(())
    }

    /// Writes one stroke: a `down` row per sample, then the `up` row of the lift. Errors as
    /// [`TimedInkWriter::stroke`](crate::timed::TimedInkWriter::stroke).
    pub fn stroke(&mut self, stroke: &InkStroke) -> Result<()> {
        let (placed, timeline, line) = self.sink.start_stroke(stroke)?;
        let precision = timeline.options.precision;
        let mut prefix = self.label.clone();
        let _ = write!(prefix, ",{},", placed.number);
        for i in 0..stroke.points.len() {
            let s = timeline.sample(stroke, placed.start, i);
            line.extend_from_slice(&prefix);
            line.extend_from_slice(b"down,");
            push_fixed(line, s.t, TIME_DECIMALS);
            for value in s.values {
                line.push(b',');
                push_fixed(line, value, precision);
            }
            if let Some(p) = s.pressure {
                line.push(b',');
                push_fixed(line, p, PRESSURE_DECIMALS);
            }
            line.extend_from_slice(b"\r\n");
        }
        let last = timeline.sample(stroke, placed.start, stroke.points.len() - 1);
        line.extend_from_slice(&prefix);
        line.extend_from_slice(b"up,");
        push_fixed(line, last.t, TIME_DECIMALS);
        for &value in &last.values[..2] {
            line.push(b',');
            push_fixed(line, value, precision);
        }
        line.extend_from_slice(if timeline.has_pressure() {
            b",,,,,\r\n"
        } else {
            b",,,,\r\n"
        });
        self.sink.flush_line()
    }

    /// Opens a word. CSV rows have no word column (the JSON and InkML carry the words): this
    /// only keeps the calls in order. Errors as
    /// [`TimedInkWriter::begin_word`](crate::timed::TimedInkWriter::begin_word).
    pub fn begin_word(&mut self, text: &str) -> Result<()> {
        self.sink.timeline.begin_word(text).map(|_| ())
    }

    /// Closes the open word; none open is an [`crate::Error::Layer`]. Writes nothing.
    pub fn end_word(&mut self) -> Result<()> {
        self.sink.end_word(b"")
    }

    /// Closes the open variant; none open is an [`crate::Error::Layer`]. Writes nothing.
    pub fn end_variant(&mut self) -> Result<()> {
        self.sink.end_variant(b"")
    }

    /// Closes the open word and variant if any, flushes, and gives the writer back.
    pub fn finish(self) -> Result<W> {
        self.sink.finish(b"", b"", b"")
    }
}

crate::timed::timed_ink_writer!(CsvInkWriter);

/// Appends `text` as one RFC 4180 field: as it is, or quoted with its quotes doubled when it
/// holds a comma, a quote or a line break (or starts or ends with a space, which some readers
/// trim).
fn csv_field(line: &mut Vec<u8>, text: &str) {
    let quote =
        text.contains([',', '"', '\r', '\n']) || text.starts_with(' ') || text.ends_with(' ');
    if !quote {
        line.extend_from_slice(text.as_bytes());
        return;
    }
    line.push(b'"');
    for &b in text.as_bytes() {
        if b == b'"' {
            line.push(b'"');
        }
        line.push(b);
    }
    line.push(b'"');
}
