//! OpenType fonts from glyph outlines: the binary a font user installs.
//!
//! A [`FontSpec`] is plain data in font units (y up): glyphs with their outlines and advances,
//! the characters they show, the vertical metrics, the names and licence, and sets of
//! *alternates* — several forms of one character. [`ttf`] writes it as a TrueType-flavoured
//! OpenType font: `glyf` outlines (quadratic, integer points), metrics that contain every
//! glyph, `post` glyph names, and a `GSUB` table whose `calt` feature cycles through the
//! alternates so that repeated letters and repeated words differ (see [`features`]); [`woff2`]
//! compresses it for the web.
//!
//! The crate knows nothing of handwriting: it is the last step of `ductus font`, which writes
//! the glyph variants with the writer and outlines them with the brush.
//!
//! ```
//! use ductus_opentype::{FontSpec, Glyph, Names, ttf};
//! use kurbo::{BezPath, Rect, Shape};
//!
//! let bar = Rect::new(50.0, 0.0, 150.0, 700.0).to_path(0.1);
//! let mut spec = FontSpec::new(Names::new("Bars", "1.000"));
//! spec.glyphs.push(Glyph::new("l", bar.clone(), 200.0));
//! spec.glyphs.push(Glyph::new("l.alt1", bar, 210.0));
//! spec.characters.push(('l', 1));
//! spec.alternates.push(vec![1, 2]);
//! let font = ttf(&spec)?;
//! assert_eq!(&font[..4], &[0, 1, 0, 0]); // a TrueType sfnt
//! # Ok::<(), ductus_opentype::Error>(())
//! ```

use std::collections::BTreeSet;

use kurbo::BezPath;

pub mod features;
mod outline;
pub mod svg;
mod tables;

/// Most glyphs in one font: glyph ids are 16-bit.
pub const MAX_GLYPHS: usize = u16::MAX as usize;

/// Most forms of one character in a cycle of alternates: 64. A text rarely repeats a letter
/// more often within the reach of the eye, and each form is another copy of the outlines.
pub const MAX_ALTERNATES: usize = 64;

/// Most bytes of all the strings of the `name` table together, in UTF-16: its offsets are
/// 16-bit (with room for the records).
pub const MAX_NAME_BYTES: usize = 60_000;

/// Tolerance of the cubic → quadratic conversion, font units (about UPEM / 1000 at the usual
/// 1000 units to the em: below what any screen or printer resolves at text sizes).
pub const QUADRATIC_TOLERANCE: f64 = 1.0;

/// What went wrong writing a font.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A glyph cannot be written: its name and why.
    #[error("glyph '{name}': {reason}")]
    Glyph {
        /// The glyph's name.
        name: String,
        /// Why.
        reason: String,
    },
    /// The specification as a whole is not a font: why.
    #[error("{0}")]
    Spec(String),
    /// A table could not be encoded (a limit of the format): which and why.
    #[error("the {table} table cannot be written: {reason}")]
    Table {
        /// The table's tag.
        table: &'static str,
        /// Why.
        reason: String,
    },
    /// WOFF2 compression failed.
    #[error("WOFF2 compression failed: {0}")]
    Woff2(String),
}

/// A `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The font's names (the `name` table) and its licence.
#[derive(Clone, Debug, PartialEq)]
pub struct Names {
    /// Family name (name ID 1), e.g. "Ductus Scripts".
    pub family: String,
    /// Style (name ID 2). Default "Regular".
    pub style: String,
    /// Version, as `major.minor` with three decimals ("1.000"): name ID 5 and `head`'s
    /// revision.
    pub version: String,
    /// Copyright notice (name ID 0), if any.
    pub copyright: Option<String>,
    /// Licence description (name ID 13), if any.
    pub licence: Option<String>,
    /// Licence URL (name ID 14), if any.
    pub licence_url: Option<String>,
    /// Designer (name ID 9), if any.
    pub designer: Option<String>,
    /// Description (name ID 10), if any.
    pub description: Option<String>,
}

impl Names {
    /// A family in version `version`, style "Regular", nothing else named.
    pub fn new(family: &str, version: &str) -> Self {
        Names {
            family: family.to_owned(),
            style: "Regular".to_owned(),
            version: version.to_owned(),
            copyright: None,
            licence: None,
            licence_url: None,
            designer: None,
            description: None,
        }
    }

    /// The PostScript name (name ID 6): family and style without spaces, joined by a hyphen,
    /// only the printable ASCII characters PostScript allows, at most 63 of them.
    pub fn postscript_name(&self) -> String {
        let clean = |s: &str| -> String {
            s.chars()
                .filter(|c| c.is_ascii_graphic() && !"[](){}<>/%".contains(*c))
                .collect()
        };
        let mut name = format!("{}-{}", clean(&self.family), clean(&self.style));
        name.truncate(63);
        name
    }
}

/// Vertical metrics, font units (y up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// Units per em, 16 to 16 384. Default 1000.
    pub units_per_em: u16,
    /// Height of the ascenders (positive). Default 800.
    pub ascender: f64,
    /// Depth of the descenders (negative). Default −200.
    pub descender: f64,
    /// Height of the lower-case letters. Default 500.
    pub x_height: f64,
    /// Height of the capitals. Default 700.
    pub cap_height: f64,
}

impl Default for Metrics {
    fn default() -> Self {
        Metrics {
            units_per_em: 1000,
            ascender: 800.0,
            descender: -200.0,
            x_height: 500.0,
            cap_height: 700.0,
        }
    }
}

/// One glyph: its name, outline and advance.
#[derive(Clone, Debug, PartialEq)]
pub struct Glyph {
    /// Its `post` name: 1 to 63 characters of `A–Z a–z 0–9 . _`, not starting with a digit
    /// or a period (except `.notdef`), unique in the font.
    pub name: String,
    /// Its outline, font units, y up: closed contours under the non-zero rule, outer ones
    /// clockwise, that do not overlap (lines, quadratics and cubics; cubics are converted).
    pub outline: BezPath,
    /// Advance width, font units, 0 to 65 535.
    pub advance: f64,
    /// Its drawing in the `SVG ` table, if any: SVG elements (a well-formed XML fragment) in
    /// font units with y down, the origin at the glyph's origin on the baseline. See [`svg`].
    pub svg: Option<String>,
}

impl Glyph {
    /// A glyph named `name`, without an SVG drawing.
    pub fn new(name: &str, outline: BezPath, advance: f64) -> Self {
        Glyph {
            name: name.to_owned(),
            outline,
            advance,
            svg: None,
        }
    }
}

/// Everything a font holds, as plain data.
///
/// Glyph 0 is `.notdef`: [`FontSpec::new`] draws one (an empty box, as the OpenType
/// specification recommends); replace it to draw your own.
#[derive(Clone, Debug, PartialEq)]
pub struct FontSpec {
    /// The names and licence.
    pub names: Names,
    /// Vertical metrics.
    pub metrics: Metrics,
    /// Creation and modification time of the `head` table, seconds since 1970-01-01 UTC
    /// (a fixed value makes the bytes reproducible). Default 0.
    pub timestamp: i64,
    /// The glyphs in glyph-id order; glyph 0 is `.notdef`.
    pub glyphs: Vec<Glyph>,
    /// Which glyph each character shows (several characters may share one).
    pub characters: Vec<(char, u16)>,
    /// Cycles of alternates: each lists the glyphs of one character's forms, its default
    /// (the one `characters` maps to) first. Every cycle has the same length, 1 to
    /// [`MAX_ALTERNATES`]; a glyph is in at most one cycle. See [`features`].
    pub alternates: Vec<Vec<u16>>,
    /// How far the index moves on at a cycle's glyphs, by the cycle's default glyph: 1 unless
    /// given (1 to `K − 1`). A word space that steps by `K − 1` (back by one) makes copies of a
    /// word in a row repeat their forms only when the word has 1, `K + 1`, … glyphs.
    pub steps: std::collections::BTreeMap<u16, u16>,
    /// Ligatures (`liga`, applied before `calt`): each sequence of glyphs becomes one.
    pub ligatures: Vec<Ligature>,
    /// Caret positions inside ligature glyphs, font units from the glyph's origin, for the
    /// cursor of a text editor: `GDEF` ligature carets, the glyphs classed as ligatures (every
    /// other glyph as a base glyph). At most [`MAX_CARETS`] a glyph.
    pub carets: std::collections::BTreeMap<u16, Vec<i16>>,
    /// Contextual forms, substituted by `calt` before the cycle of alternates turns: at each
    /// glyph the first rule that matches applies. See [`features`].
    pub contextual: Vec<Contextual>,
    /// Pair kerning (GPOS `kern`): the advance of a glyph of `left` changes by `adjust` units
    /// before a glyph of `right`. Glyphs are kerned as classes (all the forms of a character);
    /// a glyph belongs to one left class and one right class at most.
    pub kerning: Vec<Kern>,
}

/// A ligature: `components` in sequence (2 to [`MAX_LIGATURE_COMPONENTS`] glyphs) become
/// `glyph`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ligature {
    /// The glyphs replaced, in order.
    pub components: Vec<u16>,
    /// The ligature glyph.
    pub glyph: u16,
}

/// Most caret positions in one ligature glyph: one between each two of
/// [`MAX_LIGATURE_COMPONENTS`].
pub const MAX_CARETS: usize = MAX_LIGATURE_COMPONENTS - 1;

/// Most glyphs one ligature replaces: 8.
pub const MAX_LIGATURE_COMPONENTS: usize = 8;

/// A contextual substitution: a glyph of `substitutions` that follows a glyph of `after`
/// and precedes a glyph of `before` becomes its substitute.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Contextual {
    /// The glyphs one of which must come just before; `None`: whatever comes before, if
    /// anything.
    pub after: Option<Vec<u16>>,
    /// The glyphs one of which must come just after; `None`: whatever comes after.
    pub before: Option<Vec<u16>>,
    /// Each glyph substituted, with its substitute; a glyph at most once.
    pub substitutions: Vec<(u16, u16)>,
}

/// One kerning pair of glyph classes.
#[derive(Clone, Debug, PartialEq)]
pub struct Kern {
    /// The glyphs on the left.
    pub left: Vec<u16>,
    /// The glyphs on the right.
    pub right: Vec<u16>,
    /// The change of the left glyph's advance, font units (negative: closer).
    pub adjust: i16,
}

/// A glyph of a shaped text: its id and its advance, font units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shaped {
    /// The glyph.
    pub glyph: u16,
    /// Its advance, kerning included.
    pub advance: i32,
}

impl FontSpec {
    /// A font named by `names` holding only `.notdef`, with default metrics.
    pub fn new(names: Names) -> Self {
        let metrics = Metrics::default();
        FontSpec {
            names,
            glyphs: vec![notdef(&metrics)],
            metrics,
            timestamp: 0,
            characters: Vec::new(),
            alternates: Vec::new(),
            steps: Default::default(),
            ligatures: Vec::new(),
            carets: Default::default(),
            contextual: Vec::new(),
            kerning: Vec::new(),
        }
    }
}

/// The `.notdef` glyph of the OpenType recommendation: a box outline a tenth of the em thick,
/// from the baseline to the cap height (or 70 % of the em), half an em wide.
pub fn notdef(metrics: &Metrics) -> Glyph {
    let em = f64::from(metrics.units_per_em);
    let height = if metrics.cap_height > 0.0 {
        metrics.cap_height
    } else {
        0.7 * em
    };
    let (width, stroke, side) = (0.5 * em, 0.05 * em, 0.05 * em);
    let mut path = BezPath::new();
    // Outer boundary clockwise (y up), the hole anticlockwise.
    let rect = |path: &mut BezPath, x0: f64, y0: f64, x1: f64, y1: f64, clockwise: bool| {
        path.move_to((x0, y0));
        if clockwise {
            path.line_to((x0, y1));
            path.line_to((x1, y1));
            path.line_to((x1, y0));
        } else {
            path.line_to((x1, y0));
            path.line_to((x1, y1));
            path.line_to((x0, y1));
        }
        path.close_path();
    };
    rect(&mut path, side, 0.0, side + width, height, true);
    rect(
        &mut path,
        side + stroke,
        stroke,
        side + width - stroke,
        height - stroke,
        false,
    );
    Glyph::new(".notdef", path, width + 2.0 * side)
}

/// The font as a TrueType-flavoured OpenType file.
///
/// Checks the specification first (names, glyph names, advances, characters, alternates);
/// nothing is written for a specification that fails.
pub fn ttf(spec: &FontSpec) -> Result<Vec<u8>> {
    check(spec)?;
    tables::build(spec)
}

/// A TrueType font `ttf` (as [`ttf`] writes it) compressed as WOFF2 (Brotli at quality 11,
/// deterministic: one thread, portable floating point).
pub fn woff2(ttf: &[u8]) -> Result<Vec<u8>> {
    // One thread (the default): multi-threaded Brotli output depends on the thread count.
    ttf2woff2::encode(ttf, ttf2woff2::BrotliQuality::default())
        .map_err(|e| Error::Woff2(e.to_string()))
}

/// The glyphs a shaper gives `text` in `font` (a TrueType font as [`ttf`] writes it), with
/// the default features of HarfBuzz and `features` on top (`"-calt"`, `"salt"`, in HarfBuzz's
/// syntax): what a browser shows, to check a font's substitutions and kerning.
pub fn shape(font: &[u8], text: &str, features: &[&str]) -> Result<Vec<Shaped>> {
    let shaper_font = harfrust::Font::new(font.to_vec(), 0)
        .ok_or_else(|| Error::Spec("not an OpenType font".into()))?;
    let shaper = harfrust::ShaperFont::new(&shaper_font);
    let features = features
        .iter()
        .map(|f| {
            use std::str::FromStr;
            harfrust::Feature::from_str(f)
                .map_err(|_| Error::Spec(format!("`{f}` is not a feature setting")))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut buffer = harfrust::Buffer::new();
    buffer.push_str(text);
    buffer.guess_segment_properties();
    harfrust::shape(
        &shaper,
        &mut buffer,
        harfrust::ShapeOptions::new().features(&features),
    )
    .map_err(|e| Error::Spec(format!("shaping failed: {e}")))?;
    Ok(buffer
        .glyph_infos()
        .iter()
        .zip(buffer.glyph_positions())
        .map(|(g, p)| Shaped {
            glyph: g.glyph_id as u16,
            advance: p.x_advance,
        })
        .collect())
}

/// Whether `name` is a valid `post` glyph name.
fn valid_glyph_name(name: &str) -> bool {
    if name == ".notdef" {
        return true;
    }
    let first_ok = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first_ok
        && name.len() <= 63
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '.' || c == '_')
}

fn check(spec: &FontSpec) -> Result<()> {
    let spec_error = |reason: String| Err(Error::Spec(reason));
    let names = &spec.names;
    if names.family.trim().is_empty() {
        return spec_error("the family name is empty".into());
    }
    for (what, text) in [
        ("family name", Some(&names.family)),
        ("style", Some(&names.style)),
        ("version", Some(&names.version)),
        ("copyright", names.copyright.as_ref()),
        ("licence", names.licence.as_ref()),
        ("licence URL", names.licence_url.as_ref()),
        ("designer", names.designer.as_ref()),
        ("description", names.description.as_ref()),
    ] {
        if let Some(text) = text
            && text
                .chars()
                .any(|c| c.is_control() && c != '\n' && c != '\t')
        {
            return spec_error(format!("the {what} holds control characters"));
        }
    }
    let units: usize = tables::name_strings(names)
        .iter()
        .map(|(_, s)| s.encode_utf16().count())
        .sum();
    if 2 * units > MAX_NAME_BYTES {
        return spec_error(format!(
            "the names and licence take {} bytes in UTF-16; the name table holds at most \
             {MAX_NAME_BYTES}",
            2 * units
        ));
    }
    if tables::version_number(&names.version).is_none() {
        return spec_error(format!(
            "the version must be a number such as 1.000, found {:?}",
            names.version
        ));
    }
    let em = spec.metrics.units_per_em;
    if !(16..=16_384).contains(&em) {
        return spec_error(format!("units per em must be 16 to 16 384, found {em}"));
    }
    if spec.glyphs.is_empty() || spec.glyphs[0].name != ".notdef" {
        return spec_error("glyph 0 must be .notdef".into());
    }
    if spec.glyphs.len() > MAX_GLYPHS {
        return spec_error(format!(
            "{} glyphs; a font holds at most {MAX_GLYPHS}",
            spec.glyphs.len()
        ));
    }
    let mut seen = BTreeSet::new();
    for glyph in &spec.glyphs {
        let glyph_error = |reason: &str| {
            Err(Error::Glyph {
                name: glyph.name.clone(),
                reason: reason.to_owned(),
            })
        };
        if !valid_glyph_name(&glyph.name) {
            return glyph_error(
                "a glyph name is 1 to 63 of A-Z a-z 0-9 . _ and starts with a letter or _",
            );
        }
        if !seen.insert(glyph.name.as_str()) {
            return glyph_error("the name is used twice");
        }
        if !(glyph.advance.is_finite() && (0.0..=65_535.0).contains(&glyph.advance)) {
            return glyph_error("the advance must be 0 to 65 535 units");
        }
    }
    let count = spec.glyphs.len();
    let mut mapped = BTreeSet::new();
    for &(c, glyph) in &spec.characters {
        if usize::from(glyph) >= count {
            return spec_error(format!(
                "U+{:04X} maps to glyph {glyph}, beyond the {count} glyphs",
                u32::from(c)
            ));
        }
        if !mapped.insert(c) {
            return spec_error(format!("U+{:04X} is mapped twice", u32::from(c)));
        }
    }
    svg::check(&spec.glyphs)?;
    features::check(&spec.alternates, count)?;
    features::check_steps(&spec.steps, &spec.alternates)?;
    features::check_contextual(&spec.contextual, count)?;
    features::check_ligatures(&spec.ligatures, count)?;
    for (&glyph, carets) in &spec.carets {
        if glyph == 0 || usize::from(glyph) >= count {
            return spec_error(format!(
                "glyph {glyph} with ligature carets is .notdef or beyond the {count} glyphs"
            ));
        }
        if !(1..=MAX_CARETS).contains(&carets.len()) {
            return spec_error(format!(
                "glyph {glyph} has {} ligature carets, 1 to {MAX_CARETS} are allowed",
                carets.len()
            ));
        }
    }
    features::check_kerning(&spec.kerning, count)
}

#[cfg(test)]
mod tests;
