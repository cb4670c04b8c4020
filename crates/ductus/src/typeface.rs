//! Handwriting typefaces: every glyph of a set written `K` times by the writer, outlined by a pen,
//! and cycled by OpenType `calt` so that a text never shows the same form twice in a row.
//!
//! [`font_spec`] writes alternate `j` of every character as variant `j` of the writer (its own
//! slant, size and smoothness, like one sitting of a hand) with the character's own random
//! stream, so each form is a natural variant of the letter, not a jitter of one drawing. The
//! pen's outline ([`ductus_render::brush::outline`], unioned, no overlaps) becomes the glyph, in
//! font units (1000 to the em); advances are the plans', kerning the source's (GPOS `kern`, between
//! every form of the two characters). [`write_font`] encodes it as TTF or
//! WOFF2 through [`ductus_opentype`], or writes the pen's centerlines as an SVG font
//! ([`svg_font`]).
//!
//! Names and licence: the family is `--name` or "Ductus " + the set's name; a font derived from
//! an OFL source carries the OFL and may not use the source's Reserved Font Names (a name that
//! does is refused; a default name that would is replaced by [`FALLBACK_FAMILY`]); every source's
//! notice (the Hershey acknowledgement, the OFL copyright lines) goes into the licence record.
//!
//! ```
//! use ductus::typeface::{FontFormat, FontOptions, write_font};
//!
//! # fn main() -> Result<(), ductus::Error> {
//! let set = ductus::glyphs::embedded("scripts")?.set;
//! let options = FontOptions { chars: Some("hello".chars().collect()), ..FontOptions::default() };
//! let font = write_font(&set, &options, FontFormat::Woff2)?;
//! assert_eq!(&font[..4], b"wOF2");
//! // Five forms of each letter, cycled: "llll" shows four different l's.
//! let ttf = write_font(&set, &options, FontFormat::Ttf)?;
//! let glyphs = ductus::opentype::shape(&ttf, "llll", &[])?;
//! let forms: std::collections::BTreeSet<u16> = glyphs.iter().map(|g| g.glyph).collect();
//! assert_eq!(forms.len(), 4);
//! # Ok(())
//! # }
//! ```

use std::collections::BTreeMap;

use ductus_opentype::{FontSpec, Glyph, Kern, Metrics, Names};
use ductus_plan::{
    FontJoins, Form, GlyphSet, InkStroke, Layout, LayoutOptions, Variation, WriteOptions, Writer,
};
use ductus_render::brush::{self, Brush, Nib, SpeedBrush};
use kurbo::BezPath;
use rayon::prelude::*;

use crate::{Error, Result};

mod joined;
mod names;
mod svg;

pub use joined::{JOIN_OVERLAP, LIGATURE_DEVIATION, LIGATURE_PAIRS, MAX_LIGATURES};
pub use names::{FALLBACK_FAMILY, OFL_URL, form_name, glyph_name, reserved_font_names};
pub use svg::{SVG_TOLERANCE, svg_font};

use joined::{Unit, form_outline, joined_rules, ligatures};
use names::names;
use svg::single_line;

/// Alternates per character by default: five forms, as hand-made handwriting fonts offer.
pub const DEFAULT_ALTERNATES: usize = 5;

/// Most alternates per character ([`ductus_opentype::MAX_ALTERNATES`]).
pub const MAX_ALTERNATES: usize = ductus_opentype::MAX_ALTERNATES;

/// Units per em of the fonts written.
pub const UNITS_PER_EM: u16 = 1000;

/// Lightest and heaviest weight factor: a tenth and five times the pen's default widths.
pub const WEIGHT_RANGE: (f64, f64) = (0.1, 5.0);

/// Width of the [`FontPen::Line`] pen at weight 1, mm at the writer's 4 mm x-height: 0.35 mm,
/// a fine-liner.
pub const LINE_WIDTH: f64 = 0.35;

/// What draws the glyphs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FontPen {
    /// The speed brush of the brush SVG: wide where the pen is slow, thin where it is fast.
    #[default]
    Brush,
    /// The broad nib of the nib SVG.
    Nib,
    /// A round pen of constant width ([`LINE_WIDTH`]): a monoline font.
    Line,
    /// A single-line font for plotters, cutters and engravers (the Relief SingleLine
    /// convention): each glyph's centerline as open, stroked SVG paths in an OpenType-SVG
    /// table, [`LINE_WIDTH`] wide, and the [`FontPen::Line`] outline in `glyf` for renderers
    /// without SVG support.
    SingleLine,
}

/// How a font is made.
#[derive(Clone, Debug, PartialEq)]
pub struct FontOptions {
    /// Family name; `None`: "Ductus " + the set's name.
    pub family: Option<String>,
    /// Forms per character, 1 to [`MAX_ALTERNATES`].
    pub alternates: usize,
    /// The writer's seed.
    pub seed: u64,
    /// The pen.
    pub pen: FontPen,
    /// Factor on the pen's widths, within [`WEIGHT_RANGE`].
    pub weight: f64,
    /// The characters; `None`: every character of the set.
    pub chars: Option<Vec<char>>,
    /// The writer's variability.
    pub variation: Variation,
    /// The `head` table's time, seconds since 1970 (fixed for reproducible bytes).
    pub timestamp: i64,
    /// Whether a script's letters get joined forms (TTF and WOFF2; see [`FontJoins`]).
    pub join: bool,
}

impl Default for FontOptions {
    fn default() -> Self {
        FontOptions {
            family: None,
            alternates: DEFAULT_ALTERNATES,
            seed: 0,
            pen: FontPen::default(),
            weight: 1.0,
            chars: None,
            variation: Variation::default(),
            timestamp: 0,
            join: true,
        }
    }
}

impl FontOptions {
    /// Checks what can be checked without the set, before any work: the alternates (1 to
    /// [`MAX_ALTERNATES`]), the weight (within [`WEIGHT_RANGE`]) and the family name (not
    /// empty, no control characters). [`Error::FontOption`] names the option (`alternates`,
    /// `weight`, `name`).
    pub fn validate(&self) -> Result<()> {
        let option = |name: &'static str, reason: String| Err(Error::FontOption { name, reason });
        let k = self.alternates;
        if !(1..=MAX_ALTERNATES).contains(&k) {
            return option(
                "alternates",
                format!("must be 1 to {MAX_ALTERNATES}, found {k}"),
            );
        }
        let (light, heavy) = WEIGHT_RANGE;
        if !(self.weight.is_finite() && (light..=heavy).contains(&self.weight)) {
            return option(
                "weight",
                format!("must be between {light} and {heavy}, found {}", self.weight),
            );
        }
        if let Some(family) = &self.family {
            if family.trim().is_empty() {
                return option("name", "is empty: give the family a name".into());
            }
            if family.chars().any(char::is_control) {
                return option("name", "holds a control character".into());
            }
        }
        Ok(())
    }
}

/// The font's file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FontFormat {
    /// TrueType-flavoured OpenType (`.ttf`).
    Ttf,
    /// WOFF2, for the web (`.woff2`).
    Woff2,
    /// A single-line SVG 1.1 font (`.svg`), for plotters: [`svg_font`].
    Svg,
}

impl FontFormat {
    /// The format of a file name's extension (`ttf` or `otf`, `woff2`, `svg`), if it names one.
    pub fn of_path(path: &std::path::Path) -> Option<FontFormat> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "ttf" | "otf" => Some(FontFormat::Ttf),
            "woff2" => Some(FontFormat::Woff2),
            "svg" => Some(FontFormat::Svg),
            _ => None,
        }
    }
}

/// The font of `set` as `format`: [`font_spec`], then [`ductus_opentype::ttf`] (and
/// [`ductus_opentype::woff2`]); or [`svg_font`].
pub fn write_font(set: &GlyphSet, options: &FontOptions, format: FontFormat) -> Result<Vec<u8>> {
    let ttf = || -> Result<Vec<u8>> { Ok(ductus_opentype::ttf(&font_spec(set, options)?)?) };
    Ok(match format {
        FontFormat::Ttf => ttf()?,
        FontFormat::Woff2 => ductus_opentype::woff2(&ttf()?)?,
        FontFormat::Svg => svg_font(set, options)?.into_bytes(),
    })
}

/// The forms of a font: every form of every character written `K` times, in mm on the page.
struct Forms {
    /// The forms written: each character's plain form (written alone) first, then its joined
    /// forms when the font joins (the space aside).
    forms: Vec<Form>,
    /// `written[j][f]`: alternate `j` of form `f`.
    written: Vec<Vec<Vec<InkStroke>>>,
    /// How the letters join (empty when they do not).
    joins: FontJoins,
    /// The ligatures among the forms.
    ligatures: Vec<(char, char)>,
    /// Font units per mm on the page.
    per_mm: f64,
    /// Font units per unit of the set.
    per_unit: f64,
    /// The space's advance, font units.
    space: f64,
    /// The names and licence.
    names: Names,
}

impl Forms {
    /// The plain forms, with their index in `forms`.
    fn plain(&self) -> impl Iterator<Item = (usize, char)> + '_ {
        self.forms
            .iter()
            .enumerate()
            .filter(|(_, f)| f.is_plain())
            .map(|(i, f)| (i, f.letter))
    }
}

/// Checks `options` and writes the forms of `set`, joined ones too when `joined` and the set
/// is a script.
fn write_forms(set: &GlyphSet, options: &FontOptions, joined: bool) -> Result<Forms> {
    let option = |name: &'static str, reason: String| Err(Error::FontOption { name, reason });
    options.validate()?;
    let k = options.alternates;
    let chars = characters(set, options.chars.as_deref())?;
    let names = names(set, options.family.as_deref())?;
    let joins = if joined && options.join {
        FontJoins::of(set)?
    } else {
        FontJoins::default()
    };
    let mut forms: Vec<Form> = chars
        .iter()
        .filter(|c| **c != ' ')
        .flat_map(|&c| joins.forms(c))
        .collect();
    let ligatures = if joins.is_empty() {
        Vec::new()
    } else {
        ligatures(set, &joins, &chars)?
    };
    forms.extend(
        ligatures
            .iter()
            .flat_map(|&(a, b)| joins.forms_of(a, Some(b))),
    );
    // .notdef, then K forms of each form and of the space, within the 16-bit glyph ids.
    let glyphs = 1 + (forms.len() + 1) * k;
    if glyphs > ductus_opentype::MAX_GLYPHS {
        return option(
            "alternates",
            format!(
                "of {} forms would make {glyphs} glyphs; a font holds at most {}: \
                 fewer --chars or alternates",
                forms.len() + 1,
                ductus_opentype::MAX_GLYPHS
            ),
        );
    }

    let layout = Layout::new(set, LayoutOptions::default())?;
    // The shape varies; the placement (baseline, slant, size, spacing) is the font's.
    let variation = Variation {
        baseline: 0.0,
        drift: 0.0,
        slant: 0.0,
        spacing: 0.0,
        size: 0.0,
        ..options.variation
    };
    let writer = Writer::new(
        layout,
        WriteOptions {
            seed: options.seed,
            variation,
            ..WriteOptions::default()
        },
    )?;
    let layout = writer.layout();
    let written = writer.write_forms(&joins, &forms, 0..k as u64)?;
    let per_unit = f64::from(UNITS_PER_EM) / set.units_per_em;
    Ok(Forms {
        forms,
        written,
        joins,
        ligatures,
        per_mm: f64::from(UNITS_PER_EM) / layout.em(),
        per_unit,
        // The set's space, or the layout's fallback width.
        space: layout.space() * per_unit,
        names,
    })
}

/// The font of `set`, as plain data: `.notdef`, the space (and U+00A0), and every character in
/// `options.alternates` forms, cycled; for a script, the joined forms of its letters, chosen by
/// their neighbours.
pub fn font_spec(set: &GlyphSet, options: &FontOptions) -> Result<FontSpec> {
    let forms = write_forms(set, options, true)?;
    let brush = pen(options.pen, options.weight);
    // Half a font unit, within the brush's range.
    let tolerance = (0.5 / forms.per_mm).clamp(brush::MIN_TOLERANCE, brush::MAX_TOLERANCE);
    let metrics = set_metrics(set, forms.per_unit);
    let mut spec = FontSpec::new(forms.names.clone());
    spec.metrics = metrics;
    spec.glyphs = vec![ductus_opentype::notdef(&metrics)];
    spec.timestamp = options.timestamp;
    // The glyphs of each form, and of each letter or ligature (all its forms).
    let mut cycles: BTreeMap<Form, Vec<u16>> = BTreeMap::new();
    let mut of_unit: BTreeMap<Unit, Vec<u16>> = BTreeMap::new();
    let outlines = forms
        .written
        .iter()
        .map(|variant| {
            variant
                .par_iter()
                .zip(&forms.forms)
                .map(|(strokes, &form)| {
                    form_outline(strokes, form, &brush, tolerance, forms.per_mm)
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    for (f, &form) in forms.forms.iter().enumerate() {
        let glyph = &set.glyphs[&form.letter];
        // A ligature's second letter starts at its caret, after the first's advance and kerning.
        let second = form.next.map(|b| {
            (
                glyph.advance + glyph.kerning.get(&b).copied().unwrap_or(0.0),
                b,
            )
        });
        let caret = second.map(|(x, _)| {
            (x * forms.per_unit)
                .round()
                .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
        });
        let advance =
            second.map_or(glyph.advance, |(x, b)| x + set.glyphs[&b].advance) * forms.per_unit;
        for (j, variant) in outlines.iter().enumerate() {
            let outline = font_outline(&variant[f], forms.per_mm);
            let id = spec.glyphs.len() as u16;
            let mut glyph = Glyph::new(&form_name(form, j), outline, advance);
            if options.pen == FontPen::SingleLine {
                glyph.svg = Some(single_line(
                    &forms.written[j][f],
                    forms.per_mm,
                    options.weight,
                ));
            }
            spec.glyphs.push(glyph);
            if let Some(caret) = caret {
                spec.carets.insert(id, vec![caret]);
            }
            cycles.entry(form).or_default().push(id);
            of_unit
                .entry((form.letter, form.next))
                .or_default()
                .push(id);
        }
    }
    // The space takes part in the cycle.
    let space = Form::plain(' ');
    for j in 0..forms.written.len() {
        let id = spec.glyphs.len() as u16;
        spec.glyphs
            .push(Glyph::new(&glyph_name(' ', j), BezPath::new(), forms.space));
        cycles.entry(space).or_default().push(id);
    }
    // The space steps back by one: a word starts at its predecessor's last index, so that
    // copies of a word in a row repeat their forms only for words of 1, K + 1, … glyphs.
    let k = forms.written.len();
    if k >= 3 {
        spec.steps.insert(cycles[&space][0], (k - 1) as u16);
    }
    for (form, cycle) in &cycles {
        if form.is_plain() && form.next.is_none() {
            spec.characters.push((form.letter, cycle[0]));
        }
    }
    if !set.glyphs.contains_key(&'\u{a0}') {
        spec.characters.push(('\u{a0}', cycles[&space][0]));
    }
    spec.ligatures = forms
        .ligatures
        .iter()
        .map(|&(a, b)| ductus_opentype::Ligature {
            components: vec![cycles[&Form::plain(a)][0], cycles[&Form::plain(b)][0]],
            glyph: cycles[&Form {
                next: Some(b),
                ..Form::plain(a)
            }][0],
        })
        .collect();
    spec.contextual = joined_rules(&forms.joins, &cycles, &of_unit);
    // The source's kerning (font units of the set, added to the left glyph's advance, as the
    // layout applies it), between every form of the two characters (ligatures aside).
    for (&(c, next), left) in &of_unit {
        if next.is_some() {
            continue;
        }
        for (next, value) in &set.glyphs[&c].kerning {
            let adjust = (value * forms.per_unit).round();
            if let Some(right) = of_unit.get(&(*next, None))
                && adjust != 0.0
                && adjust.abs() <= f64::from(i16::MAX)
            {
                spec.kerning.push(Kern {
                    left: left.clone(),
                    right: right.clone(),
                    adjust: adjust as i16,
                });
            }
        }
    }
    spec.alternates = cycles.into_values().collect();
    Ok(spec)
}

/// The characters of the font: those asked for (each in the set) or all of the set's, the
/// space always; control characters never.
fn characters(set: &GlyphSet, asked: Option<&[char]>) -> Result<Vec<char>> {
    let mut chars: Vec<char> = match asked {
        Some(asked) => {
            let missing: Vec<char> = asked
                .iter()
                .copied()
                .filter(|c| *c != ' ' && !set.glyphs.contains_key(c))
                .collect();
            if !missing.is_empty() {
                return Err(Error::FontMissing {
                    chars: crate::labels(&missing),
                });
            }
            asked.to_vec()
        }
        None => set.glyphs.keys().copied().collect(),
    };
    chars.retain(|c| !c.is_control());
    chars.push(' ');
    chars.sort_unstable();
    chars.dedup();
    if chars.len() == 1 {
        return Err(Error::FontOption {
            name: "characters",
            reason: "hold nothing to write but the space".into(),
        });
    }
    Ok(chars)
}

/// The pen of `pen` at `weight` times its default widths.
fn pen(pen: FontPen, weight: f64) -> Brush {
    match pen {
        FontPen::Brush => {
            let b = SpeedBrush::default();
            Brush::Speed(SpeedBrush {
                full: b.full * weight,
                thin: b.thin * weight,
                ..b
            })
        }
        FontPen::Nib => {
            let n = Nib::default();
            Brush::Nib(Nib {
                width: n.width * weight,
                hairline: n.hairline * weight,
                ..n
            })
        }
        FontPen::Line | FontPen::SingleLine => Brush::Speed(SpeedBrush {
            full: LINE_WIDTH * weight,
            thin: LINE_WIDTH * weight,
            taper: 0.0,
            ..SpeedBrush::default()
        }),
    }
}

/// Contours in mm on the page (y down, baseline at 0) as an outline in font units (y up).
/// Flipping y keeps the brush's orientation on paper: outer boundaries clockwise.
fn font_outline(contours: &[brush::Contour], per_mm: f64) -> BezPath {
    let mut path = BezPath::new();
    for contour in contours {
        let mut points = contour.iter().map(|&[x, y]| (x * per_mm, -y * per_mm));
        if let Some(first) = points.next() {
            path.move_to(first);
            for p in points {
                path.line_to(p);
            }
            path.close_path();
        }
    }
    path
}

/// The set's vertical metrics in the font's units.
fn set_metrics(set: &GlyphSet, per_unit: f64) -> Metrics {
    let m = &set.metrics;
    let em = f64::from(UNITS_PER_EM);
    Metrics {
        units_per_em: UNITS_PER_EM,
        ascender: m.ascender * per_unit,
        descender: m.descender * per_unit,
        x_height: m.x_height.map_or(0.5 * em, |h| h * per_unit),
        cap_height: m.cap_height.map_or(0.7 * em, |h| h * per_unit),
    }
}

#[cfg(test)]
mod tests;
