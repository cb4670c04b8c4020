//! What every reader produces: a [`GlyphSource`].

use std::collections::BTreeMap;

use kurbo::BezPath;

use crate::{Error, Result, jhf, svg_drawing, svg_font, ttf};

/// Largest source file the readers accept, in bytes: the largest fonts in common use (CJK
/// collections) are below 64 MiB; anything bigger is more likely a mistake than a font.
pub const MAX_SOURCE_BYTES: usize = 64 << 20;

/// Most glyphs read from one source: a full Unicode BMP font has fewer than 65 536.
pub const MAX_GLYPHS: usize = 65_536;

/// Vertical metrics in font units, y up, baseline at 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// Units per em: the size the other numbers are relative to.
    pub units_per_em: f64,
    /// Top of the tallest letters (positive).
    pub ascender: f64,
    /// Bottom of the descenders (negative).
    pub descender: f64,
    /// Height of lower-case letters such as x, where known.
    pub x_height: Option<f64>,
    /// Height of capitals such as H, where known.
    pub cap_height: Option<f64>,
}

/// One glyph as read: its advance and its pen paths.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceGlyph {
    /// The glyph's name in the source (glyph name, element id, layer label), if it has one.
    pub name: Option<String>,
    /// Horizontal advance in font units.
    pub advance: f64,
    /// Pen paths in font units, y up: each one subpath, open, or closed with `ClosePath` when the
    /// pen returns to its start. Single-line fonts stored as filled outlines (double-line contours)
    /// are already reduced to one pass of the pen by the reader.
    pub paths: Vec<BezPath>,
}

/// A glyph source after reading: metadata, metrics, glyphs by character, kerning.
#[derive(Clone, Debug, PartialEq)]
pub struct GlyphSource {
    /// Family or file name as the source gives it.
    pub name: String,
    /// The format it was read from.
    pub format: SourceFormat,
    /// Copyright / licence text found in the source (name table, metadata), if any.
    pub licence: Option<String>,
    /// Vertical metrics.
    pub metrics: Metrics,
    /// Glyphs by the character they map from.
    pub glyphs: BTreeMap<char, SourceGlyph>,
    /// Pair kerning in font units (added to the first glyph's advance), where the source has it.
    pub kerning: BTreeMap<(char, char), f64>,
    /// Whether the glyphs' paths are the outlines of filled shapes (a filled TrueType/OpenType
    /// font) rather than pen paths: their pen paths are then the centerlines of the filled
    /// regions.
    pub filled: bool,
}

impl GlyphSource {
    /// The glyph of `c`, if the source maps it.
    pub fn glyph(&self, c: char) -> Option<&SourceGlyph> {
        self.glyphs.get(&c)
    }

    /// Kerning between `left` and `right` in font units (0 where the source has none).
    pub fn kerning(&self, left: char, right: char) -> f64 {
        self.kerning.get(&(left, right)).copied().unwrap_or(0.0)
    }

    /// The characters of `text` that the source does not map, each once, in order of appearance.
    pub fn missing(&self, text: &str) -> Vec<char> {
        missing_chars(text, |c| self.glyphs.contains_key(&c))
    }
}

/// The characters of `text` for which `has` is false, each once, in order of appearance: the
/// list an error message about missing glyphs shows.
pub fn missing_chars(text: &str, has: impl Fn(char) -> bool) -> Vec<char> {
    let mut missing = Vec::new();
    for c in text.chars() {
        if !has(c) && !missing.contains(&c) {
            missing.push(c);
        }
    }
    missing
}

/// The kinds of source ductus reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SourceFormat {
    /// TrueType / OpenType font or collection (`.ttf`, `.otf`, `.ttc`, `.otc`).
    OpenType,
    /// SVG 1.1 font (`<font>` element).
    SvgFont,
    /// SVG drawing (paths as strokes).
    SvgDrawing,
    /// Hershey `.jhf`.
    Jhf,
}

impl SourceFormat {
    /// Tells the format from a file extension and the first bytes of the file.
    ///
    /// `.svg` files are SVG fonts when they contain a `<font` element, drawings otherwise.
    pub fn detect(extension: Option<&str>, data: &[u8]) -> Result<Self> {
        let ext = extension.map(str::to_ascii_lowercase);
        let magic = data.get(..4).unwrap_or(data);
        let is_sfnt = matches!(magic, [0, 1, 0, 0] | b"OTTO" | b"true" | b"ttcf");
        match ext.as_deref() {
            Some("ttf" | "otf" | "ttc" | "otc") => Ok(Self::OpenType),
            Some("jhf") => Ok(Self::Jhf),
            Some("svg") => Ok(if is_svg_font(data) {
                Self::SvgFont
            } else {
                Self::SvgDrawing
            }),
            _ if is_sfnt => Ok(Self::OpenType),
            _ if looks_like_xml(data) => Ok(if is_svg_font(data) {
                Self::SvgFont
            } else {
                Self::SvgDrawing
            }),
            other => Err(Error::UnknownFormat {
                reason: format!(
                    "extension {} is not .ttf, .otf, .ttc, .svg or .jhf and the content is \
                     neither a font nor XML",
                    other.map_or_else(|| "(none)".to_owned(), |e| format!("`.{e}`"))
                ),
            }),
        }
    }
}

fn looks_like_xml(data: &[u8]) -> bool {
    let start = data
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(data.len());
    data[start..].starts_with(b"<")
}

fn is_svg_font(data: &[u8]) -> bool {
    data.windows(5).any(|w| w == b"<font") || data.windows(10).any(|w| w == b"<svg:font ")
}

/// Reads a source of the given format with default options (first face, default instance).
pub fn read(data: &[u8], format: SourceFormat) -> Result<GlyphSource> {
    if data.len() > MAX_SOURCE_BYTES {
        return Err(Error::TooLarge {
            what: format!("a {} byte source", data.len()),
            limit: MAX_SOURCE_BYTES,
        });
    }
    let text = || {
        std::str::from_utf8(data).map_err(|e| Error::UnknownFormat {
            reason: format!("the file is not UTF-8 text ({e})"),
        })
    };
    match format {
        SourceFormat::OpenType => ttf::read(data, &ttf::Options::default()),
        SourceFormat::SvgFont => svg_font::read(text()?),
        SourceFormat::SvgDrawing => svg_drawing::read(text()?),
        SourceFormat::Jhf => jhf::read(text()?),
    }
}
