//! The output formats: one [`Document`] per file, fed variant by variant and word by word in
//! writing order.
//!
//! Every format streams: a document holds at most one variant's guides and, for PNG, the SVG it
//! draws (pixels need the whole page).

use std::io::Write;
use std::path::Path;

use ductus_plan::{InkStroke, WordSlot};
use ductus_render::animate::{AnimatedSvgWriter, AnimationOptions};
use ductus_render::brush::{Brush, Nib, SpeedBrush};
use ductus_render::ink;
use ductus_render::svg::{Page, SvgOptions, SvgWriter};
use ductus_render::timed::{InkOptions, Pressure, TimedInkWriter};
use ductus_render::{CsvInkWriter, InkmlWriter, JsonInkWriter};

use crate::{Error, Result};

/// The Gaussians of the guide layer are drawn at this many standard deviations.
pub const GUIDE_SDS: f64 = 1.0;

/// The output formats (`ductus write --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Plotter SVG, by [`SvgWriter`]: one single-line path per stroke in writing order, a layer
    /// per variant.
    Plotter,
    /// Brush SVG, by [`SvgWriter::fill`]: each word's [`ductus_render::brush::outline`] with the
    /// speed brush of [`OutputOptions::brush`], wide where the pen is slow and thin where it is
    /// fast, tapered at both ends.
    Brush,
    /// Broad-nib SVG, by [`SvgWriter::fill`]: the outlines of the italic nib of
    /// [`OutputOptions::nib`].
    Nib,
    /// Animated SVG, by [`AnimatedSvgWriter`]: every stroke drawn at the pen's speed, with the
    /// pauses of its lifts (SMIL: browsers play it, other viewers show the finished writing).
    Animated,
    /// InkML (W3C), by [`InkmlWriter`]: channels X, Y (mm), T (ms), and F with
    /// [`OutputOptions::pressure`]; a trace group per variant and per word.
    Inkml,
    /// The "ductus-ink" JSON, by [`JsonInkWriter`]: every sample's time, position, velocity and
    /// acceleration.
    Json,
    /// CSV, by [`CsvInkWriter`]: a row per sample and a pen-up row after each stroke.
    Csv,
    /// PNG, drawn by resvg from the plotter (or brush, [`OutputOptions::pen`]) SVG at
    /// [`OutputOptions::dpi`]; the variants of one file side by side in a contact sheet.
    Png,
}

impl Format {
    /// The file extension of the format.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Plotter | Format::Brush | Format::Nib | Format::Animated => "svg",
            Format::Png => "png",
            Format::Inkml => "inkml",
            Format::Json => "json",
            Format::Csv => "csv",
        }
    }

    /// The format an output file's extension asks for, if it names one.
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "svg" => Format::Plotter,
            "png" => Format::Png,
            "inkml" => Format::Inkml,
            "json" => Format::Json,
            "csv" => Format::Csv,
            _ => return None,
        })
    }

    /// The format of an output: `asked` when given, else the one the extension of `path`
    /// names ([`Format::of_path`]), else [`Format::Plotter`].
    pub fn of_output(asked: Option<Format>, path: Option<&Path>) -> Format {
        asked
            .or_else(|| path.and_then(Format::of_path))
            .unwrap_or(Format::Plotter)
    }

    /// Whether the format can carry the guide layer.
    pub fn has_guides(self) -> bool {
        matches!(self, Format::Plotter | Format::Brush | Format::Nib)
    }

    /// Every format, in the order of the command line's list.
    pub const ALL: [Format; 8] = [
        Format::Plotter,
        Format::Brush,
        Format::Nib,
        Format::Animated,
        Format::Inkml,
        Format::Json,
        Format::Csv,
        Format::Png,
    ];

    /// The format's name (`--format NAME`).
    pub fn name(self) -> &'static str {
        match self {
            Format::Plotter => "plotter",
            Format::Brush => "brush",
            Format::Nib => "nib",
            Format::Animated => "animated",
            Format::Inkml => "inkml",
            Format::Json => "json",
            Format::Csv => "csv",
            Format::Png => "png",
        }
    }

    /// The format called `name`.
    pub fn from_name(name: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Whether the format is timed ink (InkML, JSON, CSV), which can carry pressure.
    pub fn is_timed_ink(self) -> bool {
        matches!(self, Format::Inkml | Format::Json | Format::Csv)
    }
}

/// The pen a PNG picture is drawn with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PngPen {
    /// Single lines of the SVG options' stroke width, as the plotter SVG.
    #[default]
    Line,
    /// The brush of [`Format::Brush`].
    Brush,
    /// The broad nib of [`Format::Nib`].
    Nib,
}

/// How each format draws.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// The format.
    pub format: Format,
    /// Pen, precision and simplification of the SVG (and of the SVG a PNG is drawn from).
    pub svg: SvgOptions,
    /// Resolution of PNG pictures, dots per inch.
    pub dpi: f64,
    /// The pen of PNG pictures.
    pub pen: PngPen,
    /// The brush of [`Format::Brush`] (and of PNG with [`PngPen::Brush`]).
    pub brush: SpeedBrush,
    /// The broad nib of [`Format::Nib`] (and of PNG with [`PngPen::Nib`]).
    pub nib: Nib,
    /// Playback of animations, and the pen lifts of every timed format.
    pub animation: AnimationOptions,
    /// Pressure of the timed-ink formats, derived from speed (`None`: no pressure channel).
    pub pressure: Option<Pressure>,
    /// A last layer of guides: baselines, x-height lines and every variant's Gaussians at
    /// [`GUIDE_SDS`] standard deviations, labelled "% guides" so that plotter drivers skip it.
    /// Plotter, brush and nib SVG ([`Format::has_guides`]); ignored by the others.
    pub guides: bool,
}

impl Default for OutputOptions {
    /// Plotter SVG at the renderers' defaults, 300 dpi pictures, no pressure, no guides.
    fn default() -> Self {
        Self {
            format: Format::Plotter,
            svg: SvgOptions::default(),
            dpi: 300.0,
            pen: PngPen::Line,
            brush: SpeedBrush::default(),
            nib: Nib::default(),
            animation: AnimationOptions::default(),
            pressure: None,
            guides: false,
        }
    }
}

impl OutputOptions {
    /// The options of `format` at the renderers' defaults, with the pen lifts of writing at
    /// `tempo` ([`ink::PenLift::at_tempo`]: the writer's tempo,
    /// [`WriteOptions::tempo`](ductus_plan::WriteOptions::tempo)), so that the pen's time in
    /// the air keeps pace with its time on paper, as `ductus write --tempo` does.
    pub fn at_tempo(format: Format, tempo: f64) -> Self {
        let mut options = OutputOptions {
            format,
            ..OutputOptions::default()
        };
        options.animation.lift = ink::PenLift::at_tempo(tempo);
        options
    }

    /// The brush the format draws with: `None` for single lines.
    pub fn brush(&self) -> Option<Brush> {
        let pen = match self.format {
            Format::Brush => PngPen::Brush,
            Format::Nib => PngPen::Nib,
            Format::Png => self.pen,
            _ => PngPen::Line,
        };
        match pen {
            PngPen::Line => None,
            PngPen::Brush => Some(Brush::Speed(self.brush)),
            PngPen::Nib => Some(Brush::Nib(self.nib)),
        }
    }

    /// Checks the options the format uses: the SVG's, the brush's, the animation's and the
    /// resolution.
    pub fn validate(&self) -> Result<()> {
        self.svg.validate()?;
        if let Some(brush) = self.brush() {
            brush.validate()?;
        }
        self.animation.validate()?;
        if self.format == Format::Png {
            check_dpi(self.dpi)?;
        }
        Ok(())
    }
}

/// What the guide layer shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuideOptions {
    /// Width of the text block, mm: the length of the baselines.
    pub block: f64,
    /// x-height, mm.
    pub x_height: f64,
}

/// One output file: begin a variant, its words, end it; then finish.
pub struct Document<W: Write> {
    kind: Kind<W>,
    brush: Option<Brush>,
    guides: Option<Guides>,
    /// The contact sheet's layout: cell size and columns (PNG), and the cell being written.
    cells: Cells,
}

enum Kind<W: Write> {
    Svg(SvgWriter<W>),
    Animated(AnimatedSvgWriter<W>),
    Inkml(InkmlWriter<W>),
    Json(JsonInkWriter<W>),
    Csv(CsvInkWriter<W>),
    Png {
        svg: SvgWriter<Vec<u8>>,
        out: W,
        dpi: f64,
    },
}

/// Guides gathered for the variant being written, drawn when it ends.
struct Guides {
    options: GuideOptions,
    /// Baselines: start and end, one per line.
    lines: Vec<[[f64; 2]; 2]>,
    /// The last (page, line) seen.
    line: Option<(u64, u64)>,
    targets: Vec<ductus_plan::PageTarget>,
}

#[derive(Clone, Copy)]
struct Cells {
    page: Page,
    columns: u64,
    /// The cell of the variant being written (the count of variants begun, less one).
    current: u64,
    begun: u64,
}

impl Cells {
    fn offset(&self) -> [f64; 2] {
        let (row, column) = (self.current / self.columns, self.current % self.columns);
        [
            column as f64 * self.page.width,
            row as f64 * self.page.height,
        ]
    }
}

impl<W: Write> std::fmt::Debug for Document<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Document").finish_non_exhaustive()
    }
}

impl<W: Write> Document<W> {
    /// A document writing to `out` pages of `page`, room for `variants` variants (PNG draws
    /// them side by side), with the guides of `guides` when the options ask for them. `title`
    /// and `description` go into the SVG formats' metadata, `text` into timed ink's.
    pub fn new(
        out: W,
        page: Page,
        variants: u64,
        options: &OutputOptions,
        guides: GuideOptions,
        meta: &Metadata<'_>,
    ) -> Result<Self> {
        let Metadata {
            title,
            description,
            text,
        } = *meta;
        let ink = InkOptions {
            lift: options.animation.lift,
            pressure: options.pressure,
            ..InkOptions::default()
        };
        let variants = variants.max(1);
        let columns = match options.format {
            Format::Png => (variants as f64).sqrt().ceil() as u64,
            _ => 1,
        };
        let cells = Cells {
            page,
            columns,
            current: 0,
            begun: 0,
        };
        let kind = match options.format {
            Format::Plotter | Format::Brush | Format::Nib => Kind::Svg(SvgWriter::new(
                out,
                page,
                &options.svg,
                Some(title),
                Some(description),
            )?),
            Format::Animated => Kind::Animated(AnimatedSvgWriter::new(
                out,
                page,
                &options.svg,
                &options.animation,
                Some(title),
                Some(description),
            )?),
            Format::Inkml => Kind::Inkml(InkmlWriter::new(out, &ink, Some(text))?),
            Format::Json => Kind::Json(JsonInkWriter::new(out, &ink, Some(text))?),
            Format::Csv => Kind::Csv(CsvInkWriter::new(out, &ink, Some(text))?),
            Format::Png => {
                let rows = variants.div_ceil(columns);
                let sheet = Page {
                    width: page.width * columns as f64,
                    height: page.height * rows as f64,
                };
                check_pixels(sheet, options.dpi)?;
                let svg = SvgWriter::new(
                    Vec::new(),
                    sheet,
                    &options.svg,
                    Some(title),
                    Some(description),
                )?;
                Kind::Png {
                    svg,
                    out,
                    dpi: options.dpi,
                }
            }
        };
        let guides = (options.guides && options.format.has_guides())
            .then_some(guides)
            .map(|options| Guides {
                options,
                lines: Vec::new(),
                line: None,
                targets: Vec::new(),
            });
        Ok(Document {
            kind,
            brush: options.brush(),
            guides,
            cells,
        })
    }

    /// Begins variant `label`.
    pub fn begin(&mut self, label: &str) -> Result<()> {
        self.cells.current = self.cells.begun;
        self.cells.begun += 1;
        match &mut self.kind {
            Kind::Svg(svg) => svg.begin_layer(label)?,
            Kind::Animated(svg) => svg.begin_layer(label)?,
            Kind::Png { svg, .. } => svg.begin_layer(label)?,
            Kind::Inkml(ink) => ink.begin_variant(label)?,
            Kind::Json(ink) => ink.begin_variant(label)?,
            Kind::Csv(ink) => ink.begin_variant(label)?,
        }
        Ok(())
    }

    /// The strokes of the word at `slot`, in writing order.
    pub fn word(&mut self, slot: &WordSlot, strokes: &[InkStroke]) -> Result<()> {
        if let Some(guides) = &mut self.guides {
            // The baselines are the same in every variant: drawn once.
            if self.cells.begun == 1 && guides.line != Some((slot.page, slot.line)) {
                guides.line = Some((slot.page, slot.line));
                let (x, y) = (slot.line_start, slot.baseline);
                guides.lines.push([[x, y], [x + guides.options.block, y]]);
            }
            for stroke in strokes {
                guides.targets.extend_from_slice(&stroke.targets);
            }
        }
        if let Some(brush) = &self.brush {
            // One union per word: its strokes overlap one another, never another word's.
            let [dx, dy] = self.cells.offset();
            let mut contours = ductus_render::brush::outline(strokes, brush)?;
            if dx != 0.0 || dy != 0.0 {
                for p in contours.iter_mut().flatten() {
                    *p = [p[0] + dx, p[1] + dy];
                }
            }
            match &mut self.kind {
                Kind::Svg(svg) => svg.fill(&contours)?,
                Kind::Png { svg, .. } => svg.fill(&contours)?,
                // Only the SVG formats and PNG have brushes (`OutputOptions::brush`).
                _ => {}
            }
            return Ok(());
        }
        match &mut self.kind {
            Kind::Svg(svg) => strokes.iter().try_for_each(|s| svg.timed_stroke(s))?,
            Kind::Animated(svg) => strokes.iter().try_for_each(|s| svg.stroke(s))?,
            Kind::Inkml(ink) => timed_word(ink, slot, strokes)?,
            Kind::Json(ink) => timed_word(ink, slot, strokes)?,
            Kind::Csv(ink) => timed_word(ink, slot, strokes)?,
            Kind::Png { svg, .. } => {
                let [dx, dy] = self.cells.offset();
                let mut moved = Vec::new();
                for s in strokes {
                    moved.clear();
                    moved.extend(
                        s.curve_points(ink::CURVE_TOLERANCE)
                            .iter()
                            .map(|p| [p[0] + dx, p[1] + dy]),
                    );
                    svg.stroke(&moved)?;
                }
            }
        }
        Ok(())
    }

    /// Ends the variant begun last.
    pub fn end(&mut self) -> Result<()> {
        match &mut self.kind {
            Kind::Svg(svg) => svg.end_layer()?,
            Kind::Animated(svg) => svg.end_layer()?,
            Kind::Png { svg, .. } => svg.end_layer()?,
            Kind::Inkml(ink) => ink.end_variant()?,
            Kind::Json(ink) => ink.end_variant()?,
            Kind::Csv(ink) => ink.end_variant()?,
        }
        if let Some(guides) = &mut self.guides {
            guides.line = None;
        }
        Ok(())
    }

    /// Closes the document (and draws the PNG), giving the writer back to be committed. The
    /// guides of every variant go into one last layer.
    pub fn finish(self) -> Result<W> {
        match self.kind {
            Kind::Svg(mut svg) => {
                if let Some(guides) = &self.guides {
                    draw_guides(&mut svg, guides)?;
                }
                Ok(svg.finish()?)
            }
            Kind::Animated(svg) => Ok(svg.finish()?),
            Kind::Inkml(ink) => Ok(ink.finish()?),
            Kind::Json(ink) => Ok(ink.finish()?),
            Kind::Csv(ink) => Ok(ink.finish()?),
            Kind::Png { svg, mut out, dpi } => {
                let text = svg.finish()?;
                let png = ductus_render::svg_to_png(&text, dpi)?;
                out.write_all(&png)?;
                Ok(out)
            }
        }
    }
}

/// The guide layer: the baselines and x-height lines of the text, and every variant's
/// Gaussians. Its label has no digits, so that tools numbering layers from their labels
/// (vpype) give it a number of its own after the variants'.
fn draw_guides<W: Write>(svg: &mut SvgWriter<W>, guides: &Guides) -> Result<()> {
    svg.begin_guide_layer("% guides")?;
    let x_height = guides.options.x_height;
    for &[a, b] in &guides.lines {
        svg.stroke(&[a, b])?;
        svg.stroke(&[[a[0], a[1] - x_height], [b[0], b[1] - x_height]])?;
    }
    for t in &guides.targets {
        svg.ellipse(t.mean, t.covariance, GUIDE_SDS)?;
    }
    svg.end_layer()?;
    Ok(())
}
/// A word's strokes in timed ink, grouped under the word's text (its truth).
fn timed_word(ink: &mut impl TimedInkWriter, slot: &WordSlot, strokes: &[InkStroke]) -> Result<()> {
    let text: String = slot.chars.iter().collect();
    ink.begin_word(&text)?;
    strokes.iter().try_for_each(|s| ink.stroke(s))?;
    ink.end_word()?;
    Ok(())
}

fn check_dpi(dpi: f64) -> Result<()> {
    if dpi.is_finite() && dpi > 0.0 && dpi <= ductus_render::MAX_DPI {
        Ok(())
    } else {
        Err(Error::Dpi {
            dpi,
            limit: ductus_render::MAX_DPI,
        })
    }
}

/// Refuses a picture beyond the renderer's pixel limit before any of it is written.
fn check_pixels(page: Page, dpi: f64) -> Result<()> {
    check_dpi(dpi)?;
    let side = |mm: f64| (mm / 25.4 * dpi).round().max(1.0) as u64;
    let (columns, rows) = (side(page.width), side(page.height));
    if columns * rows > ductus_render::MAX_PIXELS {
        return Err(Error::TooManyPixels {
            width: page.width,
            height: page.height,
            dpi,
            columns,
            rows,
            limit: ductus_render::MAX_PIXELS,
        });
    }
    Ok(())
}

/// What a document says of itself.
#[derive(Clone, Copy, Debug, Default)]
pub struct Metadata<'a> {
    /// The SVG formats' title.
    pub title: &'a str,
    /// The SVG formats' description.
    pub description: &'a str,
    /// The text written (its truth, in timed ink).
    pub text: &'a str,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The format asked wins; else the extension names it; else plotter SVG.
    #[test]
    fn an_output_has_the_format_asked_or_its_extension_names() {
        let path = |p| Some(Path::new(p));
        assert_eq!(Format::of_output(None, path("a.PNG")), Format::Png);
        assert_eq!(Format::of_output(None, path("a.svg")), Format::Plotter);
        assert_eq!(Format::of_output(None, path("a.txt")), Format::Plotter);
        assert_eq!(Format::of_output(None, None), Format::Plotter);
        let brush = Some(Format::Brush);
        assert_eq!(Format::of_output(brush, path("a.csv")), Format::Brush);
        for format in Format::ALL {
            assert_eq!(Format::from_name(format.name()), Some(format));
        }
    }

    /// At twice the tempo the pen lifts take half the time; nothing else changes.
    #[test]
    fn the_pen_lifts_follow_the_tempo() {
        let fast = OutputOptions::at_tempo(Format::Json, 2.0);
        assert_eq!(
            (fast.animation.lift.pause, fast.animation.lift.speed),
            (0.05, 400.0)
        );
        let normal = OutputOptions::at_tempo(Format::Json, 1.0);
        assert_eq!(normal.animation, AnimationOptions::default());
        assert_eq!(
            OutputOptions {
                animation: normal.animation,
                ..fast.clone()
            },
            normal
        );
        assert_eq!(fast.format, Format::Json);
        assert!(
            OutputOptions::at_tempo(Format::Animated, 0.0)
                .validate()
                .is_err()
        );
    }
}
