//! A text's variants written as documents: the page sized or the text paged, the words
//! streamed ([`ductus_plan::stream`]) into one [`Document`] of every variant, or one per
//! variant and page.

use std::cell::Cell;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use ductus_plan::layout::paragraphs;
use ductus_plan::{Event, Extent, Pages, Stream, Writer};
use ductus_render::svg::Page;

use crate::document::{Document, GuideOptions, Metadata, OutputOptions};
use crate::files::StagedFile;
use crate::shard::Shard;
use crate::{Error, Result};

/// Widest page margin, mm: a metre.
pub const MAX_MARGIN: f64 = 1000.0;

/// Most samples of the pen in one document of every variant ([`Job::write_document`]): a
/// sample is a point of the file, 5–15 bytes in the SVG formats after simplification and 40–70
/// in timed ink, so 100 million make a file of 1–7 GB, more than Inkscape, browsers or vpype
/// open. Such runs go to a file per variant ([`Job::write_to_folder`]). Counted before anything
/// is written, from the plans' durations.
pub const MAX_FILE_SAMPLES: u64 = 100_000_000;

/// Where and how a text is written.
#[derive(Clone, Debug, PartialEq)]
pub struct JobOptions {
    /// How many variants (at most [`ductus_plan::stream::MAX_VARIANTS`]).
    pub variants: u64,
    /// The page: the text wraps at its width inside the margins (give the layout that width)
    /// and flows onto as many pages as it needs. `None`: one page the size of the text.
    pub page: Option<Page>,
    /// Margin around the text, mm.
    pub margin: f64,
    /// The format and how it draws.
    pub output: OutputOptions,
    /// The SVG formats' title (`None`: the text's first line, [`title_of`]).
    pub title: Option<String>,
    /// The SVG formats' description (`None`: "Written by ductus", [`description`]).
    pub description: Option<String>,
}

impl Default for JobOptions {
    /// One variant on a page of its own size, 10 mm margins, plotter SVG.
    fn default() -> Self {
        Self {
            variants: 1,
            page: None,
            margin: 10.0,
            output: OutputOptions::default(),
            title: None,
            description: None,
        }
    }
}

/// A text to write: its variants, the page sized or the text paged, the words streamed
/// ([`ductus_plan::stream`]) into one [`Document`] of every variant, or one per variant and page.
#[derive(Debug)]
pub struct Job<'a> {
    stream: Stream<'a>,
    text: &'a str,
    page: Page,
    variants: u64,
    shard: Shard,
    /// The pen's samples of one variant, about (each glyph's strokes solved on their own).
    samples: u64,
    output: OutputOptions,
    guides: GuideOptions,
    title: String,
    description: String,
}

impl<'a> Job<'a> {
    /// `text` written by `writer` as `options` say: the page sized to the text, or the text
    /// fitted to the page ([`ductus_plan::Error::PageTooSmall`], `TooManyPages`), and every
    /// option checked before anything is written: the margin ([`MAX_MARGIN`]), room inside it
    /// and a layout no wider than that room ([`Error::NoRoom`], [`Error::WiderThanThePage`]),
    /// the output's options.
    pub fn new(writer: &'a Writer<'a>, text: &'a str, options: JobOptions) -> Result<Self> {
        let margin = options.margin;
        if !(margin.is_finite() && (0.0..=MAX_MARGIN).contains(&margin)) {
            return Err(Error::Margin { margin });
        }
        let layout = writer.layout();
        if let Some(page) = options.page {
            if page.width.min(page.height) - 2.0 * margin <= 0.0 {
                return Err(Error::NoRoom { page, margin });
            }
            if layout
                .options()
                .width
                .is_some_and(|w| w > page.width - 2.0 * margin)
            {
                return Err(Error::WiderThanThePage);
            }
        }
        options.output.validate()?;
        let extent = Extent::of(layout, text);
        let (page, pages) = match options.page {
            Some(page) => {
                let room = (page.width - 2.0 * margin, page.height - 2.0 * margin);
                (page, Pages::fit(layout, &extent, margin, room.0, room.1)?)
            }
            None => (page_for(writer, &extent, margin), Pages::single(margin)),
        };
        ductus_plan::stream::check_variants(options.variants)?;
        let stream = Stream::new(writer, text, extent, pages)?;
        let set = layout.set();
        Ok(Self {
            stream,
            text,
            page,
            variants: options.variants.max(1),
            shard: Shard::WHOLE,
            samples: set.steps_of(text, 1.0),
            guides: GuideOptions {
                block: extent.block(layout),
                x_height: layout.x_height(),
            },
            output: options.output,
            title: options.title.unwrap_or_else(|| title_of(text)),
            description: options
                .description
                .unwrap_or_else(|| description(&set.name, writer.options().seed, None)),
        })
    }

    /// Stops at the next chunk of words with [`ductus_plan::Error::Cancelled`] once `flag` is
    /// raised (Ctrl-C).
    pub fn cancel_on(mut self, flag: &'a AtomicBool) -> Self {
        self.stream = self.stream.cancel_on(flag);
        self
    }

    /// Calls `progress(words)` with the count of word-variants written, block by block.
    pub fn progress(mut self, progress: &'a (dyn Fn(u64) + Sync)) -> Self {
        self.stream = self.stream.progress(progress);
        self
    }

    /// Writes only the variants of part `shard` of the run ([`Shard::variants`]), named and
    /// drawn as the whole run names and draws them: the files of all the parts are the whole
    /// run's, byte for byte. (A document of every variant, [`Job::write_document`], holds the
    /// part's variants only.)
    pub fn sharded(mut self, shard: Shard) -> Self {
        self.shard = shard;
        self
    }

    /// The part of the run this job writes ([`Shard::WHOLE`] unless [`Job::sharded`]).
    pub fn shard(&self) -> Shard {
        self.shard
    }

    /// The variants this job writes, counted from 0: all of them, or its shard's.
    pub fn written_variants(&self) -> std::ops::Range<u64> {
        self.shard.variants(self.variants)
    }

    /// The page of each document.
    pub fn page(&self) -> Page {
        self.page
    }

    /// How many pages the text fills.
    pub fn pages(&self) -> u64 {
        self.stream.pages().count
    }

    /// The text's measure: lines, words, the widest line.
    pub fn extent(&self) -> &Extent {
        self.stream.extent()
    }

    /// The variants of the whole run (its shard writes [`Job::written_variants`]).
    pub fn variants(&self) -> u64 {
        self.variants
    }

    /// The output options.
    pub fn output(&self) -> &OutputOptions {
        &self.output
    }

    /// The writer.
    pub(crate) fn stream_writer(&self) -> &Writer<'_> {
        self.stream.writer()
    }

    /// The text.
    pub(crate) fn text(&self) -> &str {
        self.text
    }

    /// The SVG title and description.
    pub(crate) fn titles(&self) -> (&str, &str) {
        (&self.title, &self.description)
    }

    /// What the job writes, for messages: "2 variants of 5 words on 1 line (80 × 30 mm)",
    /// with " and 3 pages" after the lines of a text of several pages (the page's size in
    /// whole millimetres).
    pub fn summary(&self) -> String {
        let extent = self.extent();
        let pages = self.pages();
        let written = self.written_variants();
        let variants = if self.shard.is_whole() {
            crate::counted(self.variants, "variant")
        } else {
            format!(
                "{} of {} (shard {})",
                crate::counted(written.end - written.start, "variant"),
                self.variants,
                self.shard
            )
        };
        format!(
            "{} of {} on {}{} ({:.0} × {:.0} mm)",
            variants,
            crate::counted(extent.words, "word"),
            crate::counted(extent.lines, "line"),
            if pages > 1 {
                format!(" and {pages} pages")
            } else {
                String::new()
            },
            self.page.width,
            self.page.height
        )
    }

    /// A document for `variants` variants, writing to `out`.
    pub fn document<W: Write>(&self, out: W, variants: u64) -> Result<Document<W>> {
        Document::new(
            out,
            self.page,
            variants,
            &self.output,
            self.guides,
            &Metadata {
                title: &self.title,
                description: &self.description,
                text: self.text,
            },
        )
    }

    /// Every variant in one document (a layer, a trace group or a contact-sheet cell each),
    /// written to `out`, which is given back. One page only: a text of several pages goes to
    /// [`Job::write_each`].
    ///
    /// A document of more samples than [`MAX_FILE_SAMPLES`] is refused before anything is
    /// written ([`Error::FileTooLarge`]).
    pub fn write_document<W: Write>(&self, out: W) -> Result<W> {
        let written = self.written_variants();
        let samples = self.samples.saturating_mul(written.end - written.start);
        if samples > MAX_FILE_SAMPLES {
            return Err(Error::FileTooLarge {
                samples,
                limit: MAX_FILE_SAMPLES,
            });
        }
        let mut document = self.document(out, written.end - written.start)?;
        self.stream
            .write(written, |event| layer_event(&mut document, event))?;
        document.finish()
    }

    /// Every variant and page in a document of its own: `open(variant, page)` gives each its
    /// output as its first word comes, `close(variant, page, out)` takes it back complete. The
    /// callbacks' error type is the caller's (an application's error, which can hold the
    /// library's).
    pub fn write_each<W: Write, E: From<Error> + From<ductus_plan::Error>>(
        &self,
        mut open: impl FnMut(u64, u64) -> Result<W, E>,
        mut close: impl FnMut(u64, u64, W) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut current: Option<(u64, u64, Document<W>)> = None;
        let mut finish = |current: &mut Option<(u64, u64, Document<W>)>| -> Result<(), E> {
            if let Some((v, page, mut document)) = current.take() {
                document.end()?;
                close(v, page, document.finish()?)?;
            }
            Ok(())
        };
        self.stream
            .write(self.written_variants(), |event| match event {
                Event::Begin(_) => Ok(()),
                Event::Word(v, slot, strokes) => {
                    if current
                        .as_ref()
                        .is_none_or(|(w, p, _)| (*w, *p) != (v, slot.page))
                    {
                        finish(&mut current)?;
                        let mut document = self.document(open(v, slot.page)?, 1)?;
                        document.begin(&variant_label(v))?;
                        current = Some((v, slot.page, document));
                    }
                    if let Some((_, _, document)) = current.as_mut() {
                        document.word(slot, strokes)?;
                    }
                    Ok(())
                }
                Event::End(_) => finish(&mut current),
            })
    }
}

impl Job<'_> {
    /// Every variant and page to its own file, named by `names`, each moved into place as
    /// soon as it is complete (a [`StagedFile`]: an error or an interruption leaves no file
    /// under an output's name). An error of the drawing names the file it was writing; one of
    /// the writing itself (a glyph that cannot be solved) names what it is about instead.
    ///
    /// Interrupted ([`Job::cancel_on`]), it stops with [`Error::Interrupted`], which counts the
    /// files already complete: they stay, as they are.
    pub fn write_files(&self, names: &OutputFiles) -> Result<()> {
        let at = Cell::new(None);
        let complete = Cell::new(0);
        let result = self.write_each(
            |v, page| {
                at.set(Some((v, page)));
                StagedFile::create(&names.name(v, page))
            },
            |_, _, file: StagedFile| {
                file.commit()?;
                complete.set(complete.get() + 1);
                Ok(())
            },
        );
        result.map_err(|e| match (e, at.get()) {
            (Error::Plan(ductus_plan::Error::Cancelled), _) => Error::Interrupted {
                files: complete.get(),
            },
            (e @ (Error::File { .. } | Error::Plan(_)), _) | (e, None) => e,
            (e, Some((v, page))) => e.at(names.name(v, page).display().to_string()),
        })
    }
}

/// The names of the files of a job written one per variant and page ([`Job::write_files`]),
/// as `ductus write` names them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputFiles {
    kind: Naming,
    ext: String,
    variant_digits: usize,
    page_digits: usize,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Naming {
    /// `DIR/variant-1.svg`, `DIR/variant-1-page-1.svg`.
    Folder { dir: PathBuf, pages: bool },
    /// `DIR/STEM-page-1.EXT` beside a path `DIR/STEM.EXT`.
    Pages { dir: PathBuf, stem: String },
}

impl OutputFiles {
    /// Each variant (and page) of `job` in `dir`: `variant-1.svg` … `variant-9.svg`, numbers
    /// padded to the width of the count (`variant-01.svg` … for 10 to 99 variants), and
    /// `variant-1-page-1.svg` … for a text of several pages; the extension is the format's.
    pub fn folder(dir: &Path, job: &Job<'_>) -> Self {
        Self::in_folder(
            dir,
            job.output().format.extension(),
            job.variants(),
            job.pages(),
        )
    }

    /// [`OutputFiles::folder`] of a run of `variants` variants of `pages` pages, with the
    /// extension `ext`.
    pub(crate) fn in_folder(dir: &Path, ext: &str, variants: u64, pages: u64) -> Self {
        Self {
            kind: Naming::Folder {
                dir: dir.to_owned(),
                pages: pages > 1,
            },
            ext: ext.to_owned(),
            variant_digits: digits(variants),
            page_digits: digits(pages),
        }
    }

    /// The pages of one variant of `job`, named after `path`: `name.svg` gives `name-page-1.svg`
    /// … beside it (pages padded to the width of their count), the extension `path`'s (or the
    /// format's, when it has none).
    pub fn pages(path: &Path, job: &Job<'_>) -> Self {
        let stem = path
            .file_stem()
            .map_or_else(|| "page".into(), |s| s.to_string_lossy().into_owned());
        let ext = path.extension().map_or_else(
            || job.output().format.extension().into(),
            |s| s.to_string_lossy().into_owned(),
        );
        Self {
            kind: Naming::Pages {
                dir: path.parent().unwrap_or(Path::new("")).to_owned(),
                stem,
            },
            ext,
            variant_digits: digits(job.variants()),
            page_digits: digits(job.pages()),
        }
    }

    /// The file of `variant` and `page` (both counted from 0).
    pub fn name(&self, variant: u64, page: u64) -> PathBuf {
        let (ext, vd, pd) = (&self.ext, self.variant_digits, self.page_digits);
        let (v, p) = (variant + 1, page + 1);
        match &self.kind {
            Naming::Folder { dir, pages: true } => {
                dir.join(format!("variant-{v:0vd$}-page-{p:0pd$}.{ext}"))
            }
            Naming::Folder { dir, pages: false } => dir.join(format!("variant-{v:0vd$}.{ext}")),
            Naming::Pages { dir, stem } => dir.join(format!("{stem}-page-{p:0pd$}.{ext}")),
        }
    }
}

/// Decimal digits of `n`.
fn digits(n: u64) -> usize {
    n.to_string().len()
}

fn layer_event<W: Write>(document: &mut Document<W>, event: Event<'_>) -> Result<()> {
    match event {
        Event::Begin(v) => document.begin(&variant_label(v)),
        Event::Word(_, slot, strokes) => document.word(slot, strokes),
        Event::End(_) => document.end(),
    }
}

/// The label of variant `v` (counted from 0): "variant 1", …
fn variant_label(v: u64) -> String {
    format!("variant {}", v + 1)
}

/// The width lines wrap at on `page` inside `margin`, mm (give it the layout,
/// [`LayoutOptions::width`](ductus_plan::LayoutOptions::width), for a text that flows onto
/// pages): `None` without a page or when the margins leave no room, which [`Job::new`] refuses.
pub fn wrap_width(page: Option<Page>, margin: f64) -> Option<f64> {
    page.map(|p| p.width - 2.0 * margin).filter(|w| *w > 0.0)
}

/// The page of a text measured by `extent`: the text block, room for the slant and the
/// margins, in whole tenths of a millimetre (rounded up), a size that reads well in any tool.
pub fn page_for(writer: &Writer<'_>, extent: &Extent, margin: f64) -> Page {
    let layout = writer.layout();
    let block = extent.block(layout);
    let lean = layout.ascent() * ductus_maths::tan(layout.options().slant.to_radians()).abs();
    let height = extent.height(layout);
    let tenths = |mm: f64| (mm * 10.0).ceil() / 10.0;
    Page {
        width: tenths(block + lean + 2.0 * margin),
        height: tenths(height + 2.0 * margin),
    }
}

/// The SVG title of a text: its first non-empty line, shortened to 60 characters.
pub fn title_of(text: &str) -> String {
    let first = paragraphs(text)
        .find(|p| !p.trim().is_empty())
        .unwrap_or("");
    let mut title: String = first.trim().chars().take(60).collect();
    if first.trim().chars().count() > 60 {
        title.push('…');
    }
    title
}

/// The SVG description of writing with the set `set`, `seed` and (when given) `neatness`:
/// "Written by ductus VERSION with SET, seed S, neatness N".
pub fn description(set: &str, seed: u64, neatness: Option<f64>) -> String {
    let mut out = format!(
        "Written by ductus {} with {set}, seed {seed}",
        env!("CARGO_PKG_VERSION")
    );
    if let Some(neatness) = neatness {
        out.push_str(&format!(", neatness {neatness}"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{scripts, wrapping_writer};

    /// Lines wrap at the page's width inside its margins, when there is room.
    #[test]
    fn lines_wrap_inside_the_margins() {
        let a5 = Page {
            width: 148.0,
            height: 210.0,
        };
        assert_eq!(wrap_width(Some(a5), 10.0), Some(128.0));
        assert_eq!(wrap_width(Some(a5), 74.0), None);
        assert_eq!(wrap_width(None, 10.0), None);
    }

    /// One document of more samples than [`MAX_FILE_SAMPLES`] is refused before a byte is
    /// written; the count is close to the samples a variant really has.
    #[test]
    fn a_document_of_gigabytes_is_refused_before_writing() {
        let set = scripts();
        let writer = wrapping_writer(&set);
        let csv = OutputOptions {
            format: crate::Format::Csv,
            ..OutputOptions::default()
        };
        let options = |variants| JobOptions {
            variants,
            output: csv.clone(),
            ..JobOptions::default()
        };
        let text = "minimum ".repeat(4);
        let job = Job::new(&writer, &text, options(100_000)).unwrap();
        let mut out = Vec::new();
        match job.write_document(&mut out) {
            Err(Error::FileTooLarge { samples, limit }) => {
                assert!(samples > limit && limit == MAX_FILE_SAMPLES, "{samples}");
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
        assert!(out.is_empty());
        let one = Job::new(&writer, &text, options(1)).unwrap();
        let rows = String::from_utf8(one.write_document(Vec::new()).unwrap()).unwrap();
        let down = rows.lines().filter(|l| l.contains(",down,")).count() as f64;
        let ratio = down / one.samples as f64;
        assert!(
            (0.7..=1.05).contains(&ratio),
            "{down} samples against {}",
            one.samples
        );
    }

    /// The summary counts variants, words, lines and pages, and gives the page in whole mm.
    #[test]
    fn a_job_says_what_it_writes() {
        let set = scripts();
        let writer = wrapping_writer(&set);
        let job = Job::new(&writer, "ink", JobOptions::default()).unwrap();
        let page = job.page();
        assert_eq!(
            job.summary(),
            format!(
                "1 variant of 1 word on 1 line ({:.0} × {:.0} mm)",
                page.width, page.height
            )
        );
        assert!(page.width > 20.0 && page.height > 20.0, "{page:?}");
        let options = JobOptions {
            variants: 3,
            page: Some(Page {
                width: 120.0,
                height: 50.0,
            }),
            margin: 5.0,
            ..JobOptions::default()
        };
        let text = "the quick brown fox\njumps over the lazy dog";
        let job = Job::new(&writer, text, options).unwrap();
        assert_eq!(
            job.summary(),
            "3 variants of 9 words on 4 lines and 2 pages (120 × 50 mm)"
        );
    }
}
