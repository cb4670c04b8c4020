//! A text written variant by variant in bounded memory: the scheduler behind `ductus write`.
//!
//! The text is laid out once to size its pages ([`Extent`]); then [`Stream::write`] places its
//! words [`CHUNK_WORDS`] at a time and hands each variant's words, in writing order, to a sink:
//! a book streams through with one chunk's movements in memory. Variants of a short text are
//! written together, in parallel across variants and words and sharing every word's backward
//! passes ([`Writer::write_block`]); those of a long one one after the other.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::writer::{Extent, InkStroke, LEVELS, WordCache, WordSlot, Writer, place};
use crate::{Error, Layout};

/// Largest text accepted, bytes. A long novel is 1–2 MB; every megabyte takes about a minute
/// per variant and writes a few hundred megabytes of SVG, so anything much larger is a mistake
/// (split it, or write it in parts).
pub const MAX_TEXT_BYTES: usize = 8 << 20;

/// Most variants in one run: each is a full copy of the text's pen movement.
pub const MAX_VARIANTS: u64 = 100_000;

/// Most pages of one text: a long novel at A5 is about 400.
pub const MAX_PAGES: u64 = 10_000;

/// Words written per chunk: the unit of streaming. Memory is bounded by one chunk's prepared
/// words (plans, problems and backward passes, about 0.3 MB for a word of six letters) and
/// movements.
pub const CHUNK_WORDS: usize = 400;

/// Most (word, smoothness level) preparations held at once when variants of a short text are
/// written together (about 0.3 MB each): the bound on sharing backward passes across variants.
pub const MAX_PREPARED: u64 = 800;

/// Most word-variants written in one parallel block (their movements are held until written).
pub const MAX_BLOCK_JOBS: u64 = 4_000;

/// [`Error::TooManyVariants`] beyond [`MAX_VARIANTS`].
pub fn check_variants(variants: u64) -> Result<(), Error> {
    if variants > MAX_VARIANTS {
        return Err(Error::TooManyVariants {
            variants,
            limit: MAX_VARIANTS,
        });
    }
    Ok(())
}

/// What a sink of written variants receives, variant by variant in order.
#[derive(Clone, Copy, Debug)]
pub enum Event<'a> {
    /// Variant `v` begins.
    Begin(u64),
    /// A word of variant `v`: its place and strokes, in writing order.
    Word(u64, &'a WordSlot, &'a [InkStroke]),
    /// Variant `v` ends.
    End(u64),
}

/// How the text sits on its pages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pages {
    /// Left and top margin, mm: where the text block begins.
    pub margin: f64,
    /// Lines on a page (`None`: every line on one page).
    pub lines_per_page: Option<u64>,
    /// Pages the text fills.
    pub count: u64,
}

impl Pages {
    /// The text on one page of its own size, at `margin` from its edges.
    pub fn single(margin: f64) -> Self {
        Self {
            margin,
            lines_per_page: None,
            count: 1,
        }
    }

    /// The text measured by `extent` on pages whose text block (inside the margins) is `width`
    /// × `height` mm: [`Error::PageTooSmall`] when a line or a word does not fit,
    /// [`Error::TooManyPages`] beyond [`MAX_PAGES`].
    pub fn fit(
        layout: &Layout<'_>,
        extent: &Extent,
        margin: f64,
        width: f64,
        height: f64,
    ) -> Result<Self, Error> {
        let line = layout.ascent() + layout.descent();
        if line > height {
            return Err(Error::PageTooSmall {
                side: PageSide::Height,
                needed: line,
                available: height,
            });
        }
        if extent.widest > width + 1e-9 {
            return Err(Error::PageTooSmall {
                side: PageSide::Width,
                needed: extent.widest,
                available: width,
            });
        }
        let per_page = Extent::lines_per_page(layout, height);
        let count = extent.lines.div_ceil(per_page).max(1);
        if count > MAX_PAGES {
            return Err(Error::TooManyPages {
                pages: count,
                limit: MAX_PAGES,
            });
        }
        Ok(Self {
            margin,
            lines_per_page: Some(per_page),
            count,
        })
    }
}

/// Which side of a page is too small for a text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PageSide {
    /// A line, ascender to descender, is taller than the page inside its margins.
    Height,
    /// The widest line (a word longer than the page is wide) is wider.
    Width,
}

/// A text written variant by variant: see the [module](self).
#[derive(Clone)]
pub struct Stream<'a> {
    writer: &'a Writer<'a>,
    text: &'a str,
    extent: Extent,
    pages: Pages,
    cancel: Option<&'a AtomicBool>,
    progress: Option<&'a (dyn Fn(u64) + Sync)>,
    /// The prepared words kept from one chunk to the next: a book's common words are
    /// prepared once, not in every chunk (the same bytes either way).
    cache: std::sync::Arc<WordCache>,
}

impl std::fmt::Debug for Stream<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stream")
            .field("extent", &self.extent)
            .field("pages", &self.pages)
            .finish_non_exhaustive()
    }
}

impl<'a> Stream<'a> {
    /// `text` (measured by `extent`, [`Extent::of`]) written by `writer` on `pages`; the text
    /// is refused beyond [`MAX_TEXT_BYTES`].
    pub fn new(
        writer: &'a Writer<'a>,
        text: &'a str,
        extent: Extent,
        pages: Pages,
    ) -> Result<Self, Error> {
        if text.len() > MAX_TEXT_BYTES {
            return Err(Error::TextTooLong {
                bytes: text.len(),
                limit: MAX_TEXT_BYTES,
            });
        }
        Ok(Self {
            writer,
            text,
            extent,
            pages,
            cancel: None,
            progress: None,
            cache: std::sync::Arc::new(WordCache::for_text()),
        })
    }

    /// Stops at the next chunk with [`Error::Cancelled`] once `flag` is raised (Ctrl-C).
    pub fn cancel_on(mut self, flag: &'a AtomicBool) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Calls `progress(words)` with the count of word-variants each block wrote.
    pub fn progress(mut self, progress: &'a (dyn Fn(u64) + Sync)) -> Self {
        self.progress = Some(progress);
        self
    }

    /// The text's measure.
    pub fn extent(&self) -> &Extent {
        &self.extent
    }

    /// The writer.
    pub fn writer(&self) -> &'a Writer<'a> {
        self.writer
    }

    /// Where the text sits on its pages.
    pub fn pages(&self) -> &Pages {
        &self.pages
    }

    /// How many variants are written together: all of a short text's, one at a time otherwise.
    ///
    /// A group shares each word's preparation at each smoothness level in use (at most
    /// [`LEVELS`]), so it holds about `words × min(group, LEVELS)` of them.
    fn group(&self, variants: u64) -> u64 {
        let words = self.extent.words.max(1);
        if words > CHUNK_WORDS as u64 {
            return 1;
        }
        let group = if words * LEVELS <= MAX_PREPARED {
            MAX_BLOCK_JOBS / words
        } else {
            MAX_PREPARED / words
        };
        group.clamp(1, variants.max(1))
    }

    /// Writes `variants` (at most [`MAX_VARIANTS`] of them), calling `sink` with each
    /// variant's begin, words (in writing order) and end, variants in order. The first error,
    /// the writer's or the sink's, stops it.
    pub fn write<E: From<Error>>(
        &self,
        variants: Range<u64>,
        mut sink: impl FnMut(Event<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        let count = variants.end.saturating_sub(variants.start);
        check_variants(count)?;
        let group = self.group(count);
        let mut first = variants.start;
        while first < variants.end {
            let last = (first + group).min(variants.end);
            let together = first..last;
            if together.end - together.start > 1 {
                // A short text: one chunk, every variant of the group at once.
                let slots: Vec<WordSlot> = self.chunks().flatten().collect();
                let ink = self.write_block(&slots, together.clone())?;
                for (v, words) in together.clone().zip(ink) {
                    sink(Event::Begin(v))?;
                    for (slot, strokes) in slots.iter().zip(&words) {
                        sink(Event::Word(v, slot, strokes))?;
                    }
                    sink(Event::End(v))?;
                }
            } else {
                let v = together.start;
                sink(Event::Begin(v))?;
                for slots in self.chunks() {
                    let ink = self.write_block(&slots, v..v + 1)?;
                    for words in ink {
                        for (slot, strokes) in slots.iter().zip(&words) {
                            sink(Event::Word(v, slot, strokes))?;
                        }
                    }
                }
                sink(Event::End(v))?;
            }
            first = last;
        }
        Ok(())
    }

    fn write_block(
        &self,
        slots: &[WordSlot],
        variants: Range<u64>,
    ) -> Result<Vec<Vec<Vec<InkStroke>>>, Error> {
        if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(Error::Cancelled);
        }
        let count = variants.end - variants.start;
        // The writer's own cache when it has one (an editor's, kept between writings).
        let cache = self.writer.cache().unwrap_or(&self.cache);
        let ink = self.writer.write_block_in(slots, variants, Some(cache))?;
        if let Some(progress) = self.progress {
            progress(slots.len() as u64 * count);
        }
        Ok(ink)
    }

    /// The words of the text on the page, [`CHUNK_WORDS`] at a time, in order.
    fn chunks(&self) -> impl Iterator<Item = Vec<WordSlot>> + '_ {
        let layout = self.writer.layout();
        let block = self.extent.block(layout);
        let margin = self.pages.margin;
        let mut words = place(
            layout,
            self.text,
            margin,
            margin,
            block,
            self.pages.lines_per_page,
        );
        std::iter::from_fn(move || {
            let chunk: Vec<WordSlot> = words.by_ref().take(CHUNK_WORDS).collect();
            (!chunk.is_empty()).then_some(chunk)
        })
    }
}
