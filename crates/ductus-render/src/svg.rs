//! Plotter SVG, written as it goes.
//!
//! [`SvgWriter`] streams pen-down polylines (millimetres, y down) into an SVG that plotter
//! software (Inkscape with AxiDraw, vpype, …) takes as it is:
//!
//! - real units: `width="210mm"` with `viewBox="0 0 210 297"`, so one user unit is one
//!   millimetre and the coordinates in the file are the coordinates on paper;
//! - single-line strokes: `fill="none"`, round caps and joins, the style given once on the root
//!   element and inherited by every path (files stay small, a layer may still override it);
//! - one Inkscape layer per pen or variant ([`SvgWriter::begin_layer`]), numbered `layer1`,
//!   `layer2`, … in order;
//! - one `<path>` per stroke and per line, in the order of the calls and in the direction of the
//!   points: plotters draw in file order, so writing order and direction are kept;
//! - coordinates with a fixed number of decimals ([`SvgOptions::precision`]) and no `-0.00`,
//!   after dropping the points within [`SvgOptions::simplify`] of the simplified line
//!   ([`simplify`]): the same strokes give the same bytes, and files diff cleanly.

use std::fmt;
use std::io::Write;

use crate::ink::{CURVE_TOLERANCE, InkStroke};
use crate::{Error, Result};

mod number;
pub(crate) mod simplify;

pub(crate) use number::{MAX_NUMBER_LEN, push_fixed, push_polyline, push_rounded, put_fixed};
pub use simplify::simplify;

#[cfg(test)]
mod tests;

/// Most decimals of a coordinate: 6, a nanometre, a thousand times finer than any plotter's
/// step. It also keeps a coordinate times 10⁶ (at most 10¹¹, see [`MAX_COORDINATE`]) an exact
/// integer in `f64`, which the fixed-point formatting relies on.
pub const MAX_PRECISION: usize = 6;

/// Largest page side, mm: 10 m, beyond any plotter or roll of paper. A larger page is a unit
/// mistake (pixels or font units taken for millimetres).
pub const MAX_PAGE_SIZE: f64 = 10_000.0;

/// Largest distance of a coordinate from the origin, mm: 100 m, ten times [`MAX_PAGE_SIZE`].
/// Points off the page are allowed (plotters clip or refuse them), but beyond this they are a
/// unit mistake, and the bound keeps every printed number short.
pub const MAX_COORDINATE: f64 = 100_000.0;

/// Widest stroke, mm: 50 mm, wider than any pen or brush (a unit mistake otherwise).
pub const MAX_STROKE_WIDTH: f64 = 50.0;

/// Longest stroke colour, in bytes: 64, room for any CSS colour name, `#rrggbbaa` or
/// `rgb(…)`/`hsl(…)` function.
pub const MAX_COLOUR_LEN: usize = 64;

/// How strokes are written: number format, simplification and pen.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Decimals of every coordinate (mm), at most [`MAX_PRECISION`]. Default 2, 0.01 mm: ten
    /// times finer than the step of hobby plotters.
    pub precision: usize,
    /// Simplification tolerance, mm ([`simplify`]: every point stays this close to the lines); 0 keeps every point. Default 0.02,
    /// a tenth of the width of a fine pen's line.
    pub simplify: f64,
    /// Line width, mm, positive and at most [`MAX_STROKE_WIDTH`]. Default 0.35, a fine
    /// plotter pen.
    pub stroke_width: f64,
    /// Line colour, a CSS colour (`black`, `#1a2b3c`, `rgb(0,0,128)`), at most
    /// [`MAX_COLOUR_LEN`] bytes of letters, digits, `#(),.%+-` and spaces. Default `black`.
    pub stroke: String,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            precision: 2,
            simplify: 0.02,
            stroke_width: 0.35,
            stroke: "black".to_owned(),
        }
    }
}

impl SvgOptions {
    /// Checks every field; [`SvgWriter::new`] does, so a caller only needs this to fail early.
    pub fn validate(&self) -> Result<()> {
        let option = |name, reason: String| Err(Error::Option { name, reason });
        if self.precision > MAX_PRECISION {
            return option(
                "precision",
                format!(
                    "{} decimals, beyond the limit of {MAX_PRECISION} (a nanometre)",
                    self.precision
                ),
            );
        }
        if !(self.simplify.is_finite() && self.simplify >= 0.0) {
            return option(
                "simplify",
                format!(
                    "{} mm; the tolerance must be finite and 0 or more",
                    self.simplify
                ),
            );
        }
        if !(self.stroke_width.is_finite()
            && self.stroke_width > 0.0
            && self.stroke_width <= MAX_STROKE_WIDTH)
        {
            return option(
                "stroke_width",
                format!(
                    "{} mm; a pen's width must be positive and at most {MAX_STROKE_WIDTH} mm",
                    self.stroke_width
                ),
            );
        }
        check_colour(&self.stroke)
    }
}

/// Refuses anything but the characters of CSS colours, so the value can go into an attribute
/// as it is.
fn check_colour(colour: &str) -> Result<()> {
    let reason = if colour.trim().is_empty() {
        "is empty".to_owned()
    } else if colour.len() > MAX_COLOUR_LEN {
        format!("is longer than {MAX_COLOUR_LEN} bytes")
    } else if let Some(c) = colour
        .chars()
        .find(|&c| !(c.is_ascii_alphanumeric() || "#(),.%+- ".contains(c)))
    {
        format!("has the character {c:?}")
    } else {
        return Ok(());
    };
    Err(Error::Option {
        name: "stroke",
        reason: format!(
            "colour {colour:?} {reason}; a colour is a name, #rgb or a function such as rgb(0,0,0)"
        ),
    })
}

/// A page, mm: the size of the SVG and of its `viewBox`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Page {
    /// Width, mm, finite, positive, at most [`MAX_PAGE_SIZE`].
    pub width: f64,
    /// Height, mm, finite, positive, at most [`MAX_PAGE_SIZE`].
    pub height: f64,
}

impl Page {
    /// ISO A4 portrait, 210 × 297 mm.
    pub const A4: Page = Page {
        width: 210.0,
        height: 297.0,
    };
    /// ISO A3 portrait, 297 × 420 mm.
    pub const A3: Page = Page {
        width: 297.0,
        height: 420.0,
    };
    /// US Letter portrait, 215.9 × 279.4 mm.
    pub const LETTER: Page = Page {
        width: 215.9,
        height: 279.4,
    };

    /// ISO A5 portrait, 148 × 210 mm.
    pub const A5: Page = Page {
        width: 148.0,
        height: 210.0,
    };

    /// A page by name — `a3`, `a4`, `a5`, `letter`, in any case — or as `WxH` in mm
    /// (`150x100`); the sides positive and at most [`MAX_PAGE_SIZE`]. The error's reason names
    /// the text given.
    ///
    /// ```
    /// use ductus_render::Page;
    /// assert_eq!(Page::parse("A5")?, Page::A5);
    /// assert_eq!(Page::parse("150x100")?, Page { width: 150.0, height: 100.0 });
    /// assert!(Page::parse("0x10").is_err() && Page::parse("tabloid").is_err());
    /// # Ok::<(), ductus_render::Error>(())
    /// ```
    pub fn parse(text: &str) -> Result<Page> {
        let refuse = |reason: String| Error::Option {
            name: "page",
            reason,
        };
        let page = match text.to_ascii_lowercase().as_str() {
            "a3" => Page::A3,
            "a4" => Page::A4,
            "a5" => Page::A5,
            "letter" => Page::LETTER,
            other => {
                let (w, h) = other.split_once('x').ok_or_else(|| {
                    refuse(format!("`{text}`: give a3, a4, a5, letter or WxH in mm"))
                })?;
                let mm = |v: &str| -> Result<f64> {
                    let v: f64 = v
                        .trim()
                        .parse()
                        .map_err(|e| refuse(format!("`{text}`: {e}")))?;
                    if v.is_finite() && v > 0.0 && v <= MAX_PAGE_SIZE {
                        Ok(v)
                    } else {
                        Err(refuse(format!(
                            "`{text}`: sides must be positive and at most {MAX_PAGE_SIZE} mm"
                        )))
                    }
                };
                Page {
                    width: mm(w)?,
                    height: mm(h)?,
                }
            }
        };
        Ok(page)
    }

    pub(crate) fn validate(self) -> Result<()> {
        let reason = if ![self.width, self.height]
            .iter()
            .all(|s| s.is_finite() && *s > 0.0)
        {
            "the sides must be finite and positive".to_owned()
        } else if self.width.max(self.height) > MAX_PAGE_SIZE {
            format!("a side beyond {MAX_PAGE_SIZE} mm (10 m); is the size in millimetres?")
        } else {
            return Ok(());
        };
        Err(Error::Page {
            width: self.width,
            height: self.height,
            reason,
        })
    }
}

/// Streams strokes into a plotter SVG; see the [module documentation](self) for the
/// conventions.
///
/// Calls go to the file in their order: [`new`](Self::new) writes the header, each
/// [`stroke`](Self::stroke) one `<path>` line (inside the open layer, or at the root when no
/// layer is open), [`finish`](Self::finish) closes the document. Each stroke goes to `out` in
/// one `write_all`; wrap a file in a [`std::io::BufWriter`]. Dropping the writer without
/// `finish` leaves an unterminated document.
///
/// ```
/// use ductus_render::svg::{Page, SvgOptions, SvgWriter};
///
/// let mut svg = SvgWriter::new(Vec::new(), Page::A4, &SvgOptions::default(), None, None)?;
/// svg.begin_layer("pen 1")?;
/// svg.stroke(&[[10.0, 20.0], [30.0, 20.0]])?;
/// svg.stroke(&[[40.0, 20.0]])?; // a dot
/// svg.end_layer()?;
/// let text = String::from_utf8(svg.finish()?)?;
/// assert!(text.contains(r#"<path d="M 10.00,20.00 L 30.00,20.00"/>"#));
/// assert!(text.contains(r#"<path d="M 40.00,20.00 l 0.00,0.00"/>"#));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SvgWriter<W: Write> {
    sink: PathSink<W>,
    /// Style groups opened inside the open layer ([`SvgWriter::begin_guide_layer`]).
    guide_groups: usize,
    /// The pen's colour, the fill of [`fill`](Self::fill)ed paths.
    ink: String,
}

impl<W: Write> fmt::Debug for SvgWriter<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.sink.debug(f, "SvgWriter", |_| {})
    }
}

impl<W: Write> SvgWriter<W> {
    /// Checks the page and options, then writes the header: the root `<svg>` with the page
    /// size and the pen's style, then `<title>` and `<desc>` when given (XML-escaped).
    pub fn new(
        out: W,
        page: Page,
        options: &SvgOptions,
        title: Option<&str>,
        description: Option<&str>,
    ) -> Result<Self> {
        let mut sink = PathSink::new(out, page, options)?;
        header(&mut sink.line, page, options, title, description)?;
        sink.flush_line()?;
        Ok(SvgWriter {
            sink,
            guide_groups: 0,
            ink: options.stroke.clone(),
        })
    }

    /// Opens an Inkscape layer: `<g inkscape:groupmode="layer" id="layerN"
    /// inkscape:label="label">`, N counting from 1 in order. Layers do not nest: a layer still
    /// open is an [`Error::Layer`].
    pub fn begin_layer(&mut self, label: &str) -> Result<()> {
        self.sink.begin_layer(label)
    }

    /// Opens a documentation layer: a layer as [`begin_layer`](Self::begin_layer) opens, with
    /// thin, light-blue, unfilled lines, and a label that begins with `%` (a `%` is put in
    /// front of `label` when it has none). Plotter drivers (AxiDraw's Inkscape extensions)
    /// skip layers named so; screen viewers show them.
    pub fn begin_guide_layer(&mut self, label: &str) -> Result<()> {
        let label = if label.starts_with('%') {
            label.to_owned()
        } else {
            format!("% {label}")
        };
        self.begin_layer(&label)?;
        // The style in a group of its own inside the layer, closed with it.
        self.sink.line.clear();
        self.sink.line.extend_from_slice(
            b"<g fill=\"none\" stroke=\"#4f86c6\" stroke-width=\"0.05\" opacity=\"0.7\">\n",
        );
        self.sink.flush_line()?;
        self.guide_groups += 1;
        Ok(())
    }

    /// Writes the ellipse of a Gaussian: centre `mean` (mm) and the `k`-standard-deviation
    /// contour of `covariance` (mm², `[[xx, xy], [xy, yy]]`), as an `<ellipse>` rotated to its
    /// major axis. A covariance that is not symmetric positive semi-definite and finite, or
    /// a `k` that is not positive, is an [`Error::Option`].
    pub fn ellipse(&mut self, mean: [f64; 2], covariance: [[f64; 2]; 2], k: f64) -> Result<()> {
        let [[xx, xy], [yx, yy]] = covariance;
        let finite = [mean[0], mean[1], xx, xy, yy, k]
            .iter()
            .all(|v| v.is_finite());
        if !finite
            || xy != yx
            || xx < 0.0
            || yy < 0.0
            || xx * yy < xy * xy * (1.0 - 1e-9)
            || k <= 0.0
        {
            return Err(Error::Option {
                name: "ellipse",
                reason: format!(
                    "covariance {covariance:?} at k = {k}: it must be finite, symmetric and \
                     positive semi-definite, and k positive"
                ),
            });
        }
        if mean[0].abs().max(mean[1].abs()) > MAX_COORDINATE {
            return Err(Error::Option {
                name: "ellipse",
                reason: format!("centre {mean:?} is beyond MAX_COORDINATE"),
            });
        }
        let half = 0.5 * (xx - yy);
        let root = ductus_maths::hypot(half, xy);
        let mid = 0.5 * (xx + yy);
        let (major, minor) = ((mid + root).max(0.0).sqrt(), (mid - root).max(0.0).sqrt());
        let angle = 0.5 * ductus_maths::atan2(xy, half);
        let scale = self.sink.scale;
        let q =
            |v: f64| (v.clamp(-MAX_COORDINATE, MAX_COORDINATE) * scale).round_ties_even() as i64;
        let (cx, cy) = (q(mean[0]), q(mean[1]));
        let (rx, ry) = (q(k * major), q(k * minor));
        // Tenths of a degree: finer than any plotter or screen shows.
        let degrees = (angle.to_degrees() * 10.0).round_ties_even() as i64;
        let precision = self.sink.precision;
        let line = &mut self.sink.line;
        line.clear();
        line.extend_from_slice(b"<ellipse cx=\"");
        push_fixed(line, cx, precision);
        line.extend_from_slice(b"\" cy=\"");
        push_fixed(line, cy, precision);
        line.extend_from_slice(b"\" rx=\"");
        push_fixed(line, rx, precision);
        line.extend_from_slice(b"\" ry=\"");
        push_fixed(line, ry, precision);
        if degrees != 0 {
            line.extend_from_slice(b"\" transform=\"rotate(");
            push_fixed(line, degrees, 1);
            line.push(b' ');
            push_fixed(line, cx, precision);
            line.push(b' ');
            push_fixed(line, cy, precision);
            line.push(b')');
        }
        line.extend_from_slice(b"\"/>\n");
        self.sink.flush_line()
    }

    /// Writes a timed stroke as the pen's smooth path: its [`InkStroke::curve`] at
    /// [`CURVE_TOLERANCE`] through [`SvgWriter::stroke`] — what
    /// [`AnimatedSvgWriter`](crate::AnimatedSvgWriter) draws too. A stroke that
    /// [`validate`](crate::ink::validate) refuses is an error and nothing is written.
    pub fn timed_stroke(&mut self, stroke: &InkStroke) -> Result<()> {
        crate::ink::validate(stroke, self.sink.strokes)?;
        self.stroke(&stroke.curve_points(CURVE_TOLERANCE))
    }

    /// Writes one pen-down polyline (mm, y down, in drawing order) as one `<path>`.
    ///
    /// The points are simplified ([`SvgOptions::simplify`]) and rounded to
    /// [`SvgOptions::precision`] decimals; points that round to the one before are dropped. A
    /// stroke left with one point is written as a zero-length segment (`M x,y l 0,0`), which
    /// renders as a round dot and makes plotters put the pen down. No points, or a point
    /// that is not finite or beyond [`MAX_COORDINATE`], is an error, and nothing is written.
    pub fn stroke(&mut self, points: &[[f64; 2]]) -> Result<()> {
        let stroke = self.sink.next_stroke();
        check_points(stroke, points)?;
        self.sink.path(points, stroke)?;
        self.sink.line.extend_from_slice(b"\"/>\n");
        self.sink.flush_line()
    }

    /// Writes closed contours (mm, y down; such as [`crate::brush::outline`]'s) as one filled
    /// `<path>`: `M x,y L … Z` per contour, in the pen's colour ([`SvgOptions::stroke`]) with
    /// `stroke="none"` and `fill-rule="nonzero"`, which override the root's single-line style,
    /// so that brush outlines keep the page, layers and title of the plotter document.
    ///
    /// Points are rounded to [`SvgOptions::precision`] decimals (not simplified: outlines come
    /// simplified); points that round to the one before, and a last point equal to the first,
    /// are dropped, and a contour left with fewer than three points is skipped. No contours
    /// (or none left) write nothing. A point that is not finite or beyond [`MAX_COORDINATE`]
    /// is an [`Error::Contour`], and nothing is written. The path counts as a stroke in the
    /// numbering of errors.
    ///
    /// ```
    /// use ductus_render::svg::{Page, SvgOptions, SvgWriter};
    ///
    /// let mut svg = SvgWriter::new(Vec::new(), Page::A4, &SvgOptions::default(), None, None)?;
    /// svg.fill(&[vec![[10.0, 10.0], [20.0, 10.0], [20.0, 15.0], [10.0, 15.0]]])?;
    /// let text = String::from_utf8(svg.finish()?)?;
    /// assert!(text.contains(
    ///     r#"<path d="M 10.00,10.00 L 20.00,10.00 20.00,15.00 10.00,15.00 Z" fill="black" stroke="none" fill-rule="nonzero"/>"#
    /// ));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn fill<C: AsRef<[[f64; 2]]>>(&mut self, contours: &[C]) -> Result<()> {
        let path = self.sink.next_stroke();
        for (contour, points) in contours.iter().enumerate() {
            for (point, &[x, y]) in points.as_ref().iter().enumerate() {
                if let Some(reason) = unwritable(x, y) {
                    return Err(Error::Contour {
                        path,
                        contour,
                        point,
                        reason,
                    });
                }
            }
        }
        let sink = &mut self.sink;
        let (precision, scale) = (sink.precision, sink.scale);
        let line = &mut sink.line;
        line.clear();
        line.extend_from_slice(b"<path d=\"");
        for points in contours {
            let fixed = &mut sink.fixed;
            fixed.clear();
            push_rounded(fixed, points.as_ref().iter().copied(), scale);
            if fixed.len() > 1 && fixed.first() == fixed.last() {
                fixed.pop();
            }
            if fixed.len() < 3 {
                continue;
            }
            if line.len() > 9 {
                line.push(b' ');
            }
            push_polyline(line, fixed, precision);
            line.extend_from_slice(b" Z");
        }
        if line.len() == 9 {
            line.clear();
            return Ok(());
        }
        line.extend_from_slice(b"\" fill=\"");
        line.extend_from_slice(self.ink.as_bytes());
        line.extend_from_slice(b"\" stroke=\"none\" fill-rule=\"nonzero\"/>\n");
        sink.flush_line()
    }

    /// Closes the open layer (`</g>`); no layer open is an [`Error::Layer`].
    pub fn end_layer(&mut self) -> Result<()> {
        self.sink.end_layer(std::mem::take(&mut self.guide_groups))
    }

    /// Closes the open layer if any and the document, flushes, and gives the writer back.
    pub fn finish(self) -> Result<W> {
        self.sink.finish(self.guide_groups)
    }
}

/// What the plotter and the animated writers share: the output, the number format, the layers,
/// the count of strokes, and the element being built with its points.
pub(crate) struct PathSink<W: Write> {
    out: W,
    precision: usize,
    /// 10^precision.
    scale: f64,
    simplify: f64,
    /// Layers begun so far (the id of the last one).
    layers: usize,
    in_layer: bool,
    /// Strokes asked for so far, failed ones included (the index of the next one).
    strokes: usize,
    /// The element being written.
    pub(crate) line: Vec<u8>,
    scratch: simplify::Scratch,
    /// The kept points of the stroke being written, in units of the last decimal.
    fixed: Vec<[i64; 2]>,
}

impl<W: Write> PathSink<W> {
    /// Checks the page and options; nothing is written yet.
    pub(crate) fn new(out: W, page: Page, options: &SvgOptions) -> Result<Self> {
        page.validate()?;
        options.validate()?;
        Ok(PathSink {
            out,
            precision: options.precision,
            scale: ductus_maths::powi(10f64, options.precision as i32),
            simplify: options.simplify,
            layers: 0,
            in_layer: false,
            strokes: 0,
            line: Vec::with_capacity(4096),
            scratch: simplify::Scratch::default(),
            fixed: Vec::new(),
        })
    }

    /// Opens the next Inkscape layer ([`SvgWriter::begin_layer`]).
    pub(crate) fn begin_layer(&mut self, label: &str) -> Result<()> {
        if self.in_layer {
            return Err(Error::Layer(
                "begin_layer while a layer is open: layers are written one after another, \
                 call end_layer first",
            ));
        }
        layer_start(&mut self.line, self.layers + 1, label)?;
        self.flush_line()?;
        self.layers += 1;
        self.in_layer = true;
        Ok(())
    }

    /// The index of the stroke asked for now, counted whether it is written or not.
    pub(crate) fn next_stroke(&mut self) -> usize {
        self.strokes += 1;
        self.strokes - 1
    }

    /// Puts the start of the `<path>` of stroke number `stroke` in the line (cleared first):
    /// its checked points simplified ([`SvgOptions::simplify`]) and rounded, as
    /// `<path d="M …` ([`push_polyline`]). Returns whether it is a dot.
    pub(crate) fn path(&mut self, points: &[[f64; 2]], stroke: usize) -> Result<bool> {
        simplify::kept_indices(points, self.simplify, &mut self.scratch);
        self.fixed.clear();
        let kept = self.scratch.kept.iter().map(|&i| points[i]);
        push_rounded(&mut self.fixed, kept, self.scale);
        self.line.clear();
        self.line.extend_from_slice(b"<path d=\"");
        // Never empty: the first point is always kept.
        push_polyline(&mut self.line, &self.fixed, self.precision)
            .ok_or(Error::EmptyStroke { stroke })
    }

    /// Closes the open layer and `groups` groups inside it (`</g>` each); no layer open is an
    /// [`Error::Layer`].
    pub(crate) fn end_layer(&mut self, groups: usize) -> Result<()> {
        if !self.in_layer {
            return Err(Error::Layer("end_layer without an open layer"));
        }
        self.in_layer = false;
        for _ in 0..=groups {
            self.out.write_all(b"</g>\n")?;
        }
        Ok(())
    }

    /// Closes the open layer if any (with its `groups`) and the document, flushes, and gives
    /// the writer back.
    pub(crate) fn finish(mut self, groups: usize) -> Result<W> {
        if self.in_layer {
            self.end_layer(groups)?;
        }
        self.out.write_all(b"</svg>\n")?;
        self.out.flush()?;
        Ok(self.out)
    }

    /// Writes the line built.
    pub(crate) fn flush_line(&mut self) -> Result<()> {
        self.out.write_all(&self.line)?;
        Ok(())
    }

    /// Formats a writer's `Debug` as `name`: `precision` and `simplify`, the writer's own fields
    /// (`own` adds them), then `layers`, `in_layer` and `strokes`.
    pub(crate) fn debug(
        &self,
        f: &mut fmt::Formatter<'_>,
        name: &str,
        own: impl FnOnce(&mut fmt::DebugStruct<'_, '_>),
    ) -> fmt::Result {
        let mut debug = f.debug_struct(name);
        debug
            .field("precision", &self.precision)
            .field("simplify", &self.simplify);
        own(&mut debug);
        debug
            .field("layers", &self.layers)
            .field("in_layer", &self.in_layer)
            .field("strokes", &self.strokes)
            .finish_non_exhaustive()
    }
}

/// Why the point `(x, y)` cannot be written (not finite, or beyond [`MAX_COORDINATE`]), or
/// `None` when it can.
fn unwritable(x: f64, y: f64) -> Option<&'static str> {
    if !(x.is_finite() && y.is_finite()) {
        Some("is not finite")
    } else if x.abs().max(y.abs()) > MAX_COORDINATE {
        Some("is beyond 100 m from the origin (MAX_COORDINATE); is it in millimetres?")
    } else {
        None
    }
}

/// Checks the points of stroke number `stroke`: at least one, each finite and within
/// [`MAX_COORDINATE`] of the origin (an [`Error::EmptyStroke`] or an [`Error::Point`] naming
/// the first that is not). Every renderer takes its points through this.
pub(crate) fn check_points(stroke: usize, points: &[[f64; 2]]) -> Result<()> {
    if points.is_empty() {
        return Err(Error::EmptyStroke { stroke });
    }
    for (point, &[x, y]) in points.iter().enumerate() {
        if let Some(reason) = unwritable(x, y) {
            return Err(Error::Point {
                stroke,
                point,
                x,
                y,
                reason,
            });
        }
    }
    Ok(())
}

/// Puts the start of a plotter document in `line` (cleared first): the XML declaration, the
/// root `<svg>` with the page size and the pen's style, then `<title>` and `<desc>` when given
/// (XML-escaped). The animated writer starts its documents with the same lines, so that its
/// static drawing is the plotter's.
pub(crate) fn header(
    line: &mut Vec<u8>,
    page: Page,
    options: &SvgOptions,
    title: Option<&str>,
    description: Option<&str>,
) -> Result<()> {
    line.clear();
    line.extend_from_slice(b"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    // `write!` into a `Vec` cannot fail.
    let _ = writeln!(
        line,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" \
         xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" \
         width=\"{w}mm\" height=\"{h}mm\" viewBox=\"0 0 {w} {h}\" \
         fill=\"none\" stroke=\"{stroke}\" stroke-width=\"{sw}\" \
         stroke-linecap=\"round\" stroke-linejoin=\"round\">",
        w = page.width,
        h = page.height,
        stroke = options.stroke,
        sw = options.stroke_width,
    );
    for (tag, name, text) in [
        ("title", "title", title),
        ("desc", "description", description),
    ] {
        if let Some(text) = text {
            let _ = write!(line, "<{tag}>");
            escape(line, text, name, false)?;
            let _ = writeln!(line, "</{tag}>");
        }
    }
    Ok(())
}

/// Puts the opening tag of Inkscape layer number `index` (from 1) labelled `label` in `line`
/// (cleared first).
pub(crate) fn layer_start(line: &mut Vec<u8>, index: usize, label: &str) -> Result<()> {
    line.clear();
    let _ = write!(
        line,
        "<g inkscape:groupmode=\"layer\" id=\"layer{index}\" inkscape:label=\""
    );
    escape(line, label, "layer label", true)?;
    line.extend_from_slice(b"\">\n");
    Ok(())
}

/// Appends `text` XML-escaped (`&<>"'`, and in attributes the whitespace that parsers would
/// normalise away). Control characters cannot be written in XML 1.0 at all: they are an
/// [`Error::Option`] naming `what`.
pub(crate) fn escape(
    line: &mut Vec<u8>,
    text: &str,
    what: &'static str,
    attribute: bool,
) -> Result<()> {
    let mut utf8 = [0u8; 4];
    for c in text.chars() {
        let escaped: &[u8] = match c {
            '&' => b"&amp;",
            '<' => b"&lt;",
            '>' => b"&gt;",
            '"' => b"&quot;",
            '\'' => b"&apos;",
            '\r' => b"&#13;",
            '\t' if attribute => b"&#9;",
            '\n' if attribute => b"&#10;",
            '\t' | '\n' => c.encode_utf8(&mut utf8).as_bytes(),
            c if c < ' ' || c == '\u{FFFE}' || c == '\u{FFFF}' => {
                return Err(Error::Option {
                    name: what,
                    reason: format!(
                        "{text:?} has the character U+{:04X}, which XML cannot hold",
                        u32::from(c)
                    ),
                });
            }
            c => c.encode_utf8(&mut utf8).as_bytes(),
        };
        line.extend_from_slice(escaped);
    }
    Ok(())
}
