//! Text layout: paragraphs → lines → words placed with the glyphs' advances and kerning, in
//! millimetres.
//!
//! A [`Layout`] turns one paragraph (a line of the input, without its newline) into the lines it
//! wraps to; it holds nothing between paragraphs, so a book streams through in bounded memory.
//! Words are the runs between spaces; the gaps keep as many spaces as the text has (indentation
//! survives) except at a wrap, where they vanish. A word wider than the wrap width gets a line of
//! its own and overflows it, as a writer would.

use crate::model::GlyphSet;
use crate::{Error, Result};

/// How big the writing is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Size {
    /// Height of the lower-case letters, mm.
    XHeight(f64),
    /// Height of the capitals, mm.
    CapHeight(f64),
}

/// Where lines sit between the block's edges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Align {
    /// Flush left.
    #[default]
    Left,
    /// Centred.
    Center,
    /// Flush right.
    Right,
}

/// The knobs of the layout.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutOptions {
    /// Letter size.
    pub size: Size,
    /// Distance between baselines, mm; `None`: [`DEFAULT_LINE_SPACING`] times the set's
    /// ascender-to-descender height.
    pub line_height: Option<f64>,
    /// Wrap width, mm; `None`: lines break only at newlines.
    pub width: Option<f64>,
    /// Alignment of the lines within the block.
    pub align: Align,
    /// Forward lean of the writing, degrees (positive leans right).
    pub slant: f64,
    /// Extra space between the letters of a word, em.
    pub letter_spacing: f64,
    /// Width of a space, as a multiple of the set's space (or of [`FALLBACK_SPACE`] em).
    pub word_spacing: f64,
}

/// Baseline-to-baseline distance as a multiple of the ascender-to-descender height, by default.
pub const DEFAULT_LINE_SPACING: f64 = 1.15;

/// Default x-height: 4 mm, a comfortable hand on a plotter page (school lines are 3–5 mm).
pub const DEFAULT_X_HEIGHT: f64 = 4.0;

/// The space width (em) of a set without a space glyph.
pub const FALLBACK_SPACE: f64 = 0.3;

/// Sizes beyond this (mm) are refused: 1 m letters are a banner, not handwriting, and the SVG
/// coordinates would lose their fixed precision.
pub const MAX_SIZE: f64 = 1000.0;

/// Fraction of the em taken as the x-height of a set that records none.
const FALLBACK_X_HEIGHT: f64 = 0.5;

/// Fraction of the em taken as the cap height of a set that records none.
const FALLBACK_CAP_HEIGHT: f64 = 0.7;

impl Default for LayoutOptions {
    fn default() -> Self {
        Self {
            size: Size::XHeight(DEFAULT_X_HEIGHT),
            line_height: None,
            width: None,
            align: Align::Left,
            slant: 0.0,
            letter_spacing: 0.0,
            word_spacing: 1.0,
        }
    }
}

/// A word placed on its line.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedWord {
    /// Its characters (all in the set).
    pub chars: Vec<char>,
    /// Left edge of its first letter's origin, mm from the line's start.
    pub x: f64,
    /// Its advance, mm.
    pub advance: f64,
}

/// One line of a paragraph.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The words, left to right.
    pub words: Vec<PlacedWord>,
    /// From the line's start to the end of its last word, mm.
    pub width: f64,
}

impl Line {
    /// How far the line starts from the block's left edge for `align` in a block `block` mm wide.
    pub fn offset(&self, align: Align, block: f64) -> f64 {
        match align {
            Align::Left => 0.0,
            Align::Center => 0.5 * (block - self.width).max(0.0),
            Align::Right => (block - self.width).max(0.0),
        }
    }
}

/// A glyph set and layout options, ready to lay out paragraphs.
#[derive(Clone, Debug)]
pub struct Layout<'a> {
    set: &'a GlyphSet,
    options: LayoutOptions,
    /// mm per font unit.
    scale: f64,
    /// Width of one space, font units.
    space: f64,
    /// Extra letter spacing, font units.
    letter_spacing: f64,
}

impl<'a> Layout<'a> {
    /// Checks `options` against `set` and prepares the layout.
    pub fn new(set: &'a GlyphSet, options: LayoutOptions) -> Result<Self> {
        let em = set.units_per_em;
        let (mm, height, what) = match options.size {
            Size::XHeight(mm) => (mm, x_height_units(set), "size"),
            Size::CapHeight(mm) => (
                mm,
                set.metrics
                    .cap_height
                    .filter(|h| *h > 0.0)
                    .unwrap_or(FALLBACK_CAP_HEIGHT * em),
                "cap height",
            ),
        };
        positive(what, mm, MAX_SIZE)?;
        if let Some(h) = options.line_height {
            positive("line height", h, MAX_SIZE)?;
        }
        if let Some(w) = options.width {
            positive("width", w, 1000.0 * MAX_SIZE)?;
        }
        if !(options.slant.is_finite() && options.slant.abs() <= 60.0) {
            return Err(option(
                "slant",
                "must be between −60° and 60°",
                options.slant,
            ));
        }
        if !(options.letter_spacing.is_finite() && options.letter_spacing.abs() <= 2.0) {
            return Err(option(
                "letter spacing",
                "must be between −2 and 2 em",
                options.letter_spacing,
            ));
        }
        if !(options.word_spacing.is_finite() && (0.0..=20.0).contains(&options.word_spacing)) {
            return Err(option(
                "word spacing",
                "must be between 0 and 20 spaces",
                options.word_spacing,
            ));
        }
        let space = set
            .glyphs
            .get(&' ')
            .map_or(FALLBACK_SPACE * em, |g| g.advance)
            * options.word_spacing;
        let letter_spacing = options.letter_spacing * em;
        Ok(Self {
            set,
            scale: mm / height,
            space,
            letter_spacing,
            options,
        })
    }

    /// The options.
    pub fn options(&self) -> &LayoutOptions {
        &self.options
    }

    /// The glyph set.
    pub fn set(&self) -> &'a GlyphSet {
        self.set
    }

    /// Millimetres per font unit.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The advance of a space, font units: the set's space (or [`FALLBACK_SPACE`] em) times
    /// the word spacing.
    pub fn space(&self) -> f64 {
        self.space
    }

    /// Extra letter spacing, font units.
    pub fn letter_spacing(&self) -> f64 {
        self.letter_spacing
    }

    /// Baseline-to-baseline distance, mm.
    pub fn line_height(&self) -> f64 {
        self.options.line_height.unwrap_or_else(|| {
            DEFAULT_LINE_SPACING * (self.ascent() + self.descent()).max(self.em())
        })
    }

    /// Height above the baseline of the tallest letters, mm.
    pub fn ascent(&self) -> f64 {
        self.set.metrics.ascender.max(0.0) * self.scale
    }

    /// Depth below the baseline of the descenders, mm (positive).
    pub fn descent(&self) -> f64 {
        (-self.set.metrics.descender).max(0.0) * self.scale
    }

    /// Height of the lower-case letters, mm.
    pub fn x_height(&self) -> f64 {
        x_height_units(self.set) * self.scale
    }

    /// One em, mm.
    pub fn em(&self) -> f64 {
        self.set.units_per_em * self.scale
    }

    /// The advance of `word` in font units: advances, kerning and letter spacing. Characters the
    /// set lacks advance by nothing.
    pub fn word_advance(&self, word: &[char]) -> f64 {
        let mut x = 0.0;
        for (i, c) in word.iter().enumerate() {
            let Some(glyph) = self.set.glyphs.get(c) else {
                continue;
            };
            x += glyph.advance;
            if let Some(next) = word.get(i + 1) {
                x += glyph.kerning.get(next).copied().unwrap_or(0.0) + self.letter_spacing;
            }
        }
        x
    }

    /// The lines of one paragraph (`text` holds no newline; tabs count as one space each).
    pub fn paragraph(&self, text: &str) -> Vec<Line> {
        let width = self.options.width;
        let mut lines = Vec::new();
        let mut current = Line {
            words: Vec::new(),
            width: 0.0,
        };
        // Spaces seen since the last word (or the paragraph's start).
        let mut spaces = 0usize;
        let mut word: Vec<char> = Vec::new();
        let mut flush = |word: &mut Vec<char>, spaces: &mut usize, lines: &mut Vec<Line>| {
            if word.is_empty() {
                return;
            }
            let advance = self.word_advance(word) * self.scale;
            let gap = *spaces as f64 * self.space * self.scale;
            let x = current.width + gap;
            let wraps = !current.words.is_empty() && width.is_some_and(|w| x + advance > w);
            let x = if wraps {
                lines.push(std::mem::replace(
                    &mut current,
                    Line {
                        words: Vec::new(),
                        width: 0.0,
                    },
                ));
                0.0
            } else {
                x
            };
            current.words.push(PlacedWord {
                chars: std::mem::take(word),
                x,
                advance,
            });
            current.width = x + advance;
            *spaces = 0;
        };
        for c in text.chars() {
            // Every space between words: the space, the tab, and the Unicode spaces (no-break,
            // ideographic, thin …), each one space of the set wide.
            if c.is_whitespace() {
                flush(&mut word, &mut spaces, &mut lines);
                spaces += 1;
            } else {
                word.push(c);
            }
        }
        flush(&mut word, &mut spaces, &mut lines);
        lines.push(current);
        lines
    }
}

/// The set's x-height in font units, or [`FALLBACK_X_HEIGHT`] em where it records none.
pub(crate) fn x_height_units(set: &GlyphSet) -> f64 {
    set.metrics
        .x_height
        .filter(|h| *h > 0.0)
        .unwrap_or(FALLBACK_X_HEIGHT * set.units_per_em)
}

fn positive(name: &'static str, value: f64, max: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 && value <= max {
        Ok(())
    } else {
        Err(option(
            name,
            &format!("must be positive and at most {max} mm"),
            value,
        ))
    }
}

fn option(name: &'static str, rule: &str, value: f64) -> Error {
    Error::Option {
        name,
        reason: format!("{rule}, found {value}"),
    }
}

/// Where the text has a character no layout can place: a control character other than newline,
/// carriage return and tab.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ControlCharacter {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
    /// The character.
    pub char: char,
}

/// The first control character of `text` that is not a line break or a tab, if any.
pub fn find_control_character(text: &str) -> Option<ControlCharacter> {
    let (mut line, mut column) = (1, 0);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        column += 1;
        // A break as `paragraphs` counts them: `\r\n` is one.
        if is_line_break(c) && !(c == '\r' && chars.peek() == Some(&'\n')) {
            line += 1;
            column = 0;
        } else if c.is_control() && c != '\r' && c != '\t' {
            return Some(ControlCharacter {
                line,
                column,
                char: c,
            });
        }
    }
    None
}

/// Whether `c` ends a line: the newline, the carriage return (alone, or before a newline as
/// one break), and Unicode's line and paragraph separators (U+2028, U+2029).
pub fn is_line_break(c: char) -> bool {
    matches!(c, '\n' | '\r' | '\u{2028}' | '\u{2029}')
}

/// The paragraphs of `text`: its lines without their breaks ([`is_line_break`]; `\r\n` is one),
/// a final break not starting an empty paragraph.
pub fn paragraphs(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = Some(strip_break(text, true));
    std::iter::from_fn(move || {
        let text = rest?;
        match text.char_indices().find(|&(_, c)| is_line_break(c)) {
            None => {
                rest = None;
                Some(text)
            }
            Some((i, _)) => {
                rest = Some(strip_break(&text[i..], false));
                Some(&text[..i])
            }
        }
    })
}

/// `text` without one line break, at its end (`at_end`) or at its start.
fn strip_break(text: &str, at_end: bool) -> &str {
    if at_end {
        if let Some(t) = text.strip_suffix("\r\n") {
            return t;
        }
        match text.chars().next_back() {
            Some(c) if is_line_break(c) => &text[..text.len() - c.len_utf8()],
            _ => text,
        }
    } else {
        if let Some(t) = text.strip_prefix("\r\n") {
            return t;
        }
        match text.chars().next() {
            Some(c) if is_line_break(c) => &text[c.len_utf8()..],
            _ => text,
        }
    }
}
