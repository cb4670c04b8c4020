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

use ductus_opentype::{Contextual, FontSpec, Glyph, Kern, Metrics, Names};
use ductus_plan::{
    FontJoins, Form, GlyphSet, InkStroke, Layout, LayoutOptions, Variation, WriteOptions, Writer,
};
use ductus_render::brush::{self, Brush, Nib, SpeedBrush};
use kurbo::BezPath;
use rayon::prelude::*;

use crate::{Error, Result};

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

/// The family name used when the default one ("Ductus " + the set's name) would hold a
/// Reserved Font Name of the source's OFL.
pub const FALLBACK_FAMILY: &str = "Ductus Hand";

/// The licence URL of fonts derived from an OFL source.
pub const OFL_URL: &str = "https://openfontlicense.org";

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
    let k = options.alternates;
    if !(1..=MAX_ALTERNATES).contains(&k) {
        return option(
            "alternates",
            format!("must be 1 to {MAX_ALTERNATES}, found {k}"),
        );
    }
    let (light, heavy) = WEIGHT_RANGE;
    if !(options.weight.is_finite() && (light..=heavy).contains(&options.weight)) {
        return option(
            "weight",
            format!(
                "must be between {light} and {heavy}, found {}",
                options.weight
            ),
        );
    }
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

/// The letter pairs a joined font may make ligatures of: the 20 most frequent bigrams of
/// English, most frequent first (P. Norvig, "English Letter Frequency Counts: Mayzner
/// Revisited", 2013, from the Google Books corpus).
pub const LIGATURE_PAIRS: [&str; 20] = [
    "th", "he", "in", "er", "an", "re", "on", "at", "en", "nd", "ti", "es", "or", "te", "of", "ed",
    "is", "it", "al", "ar",
];

/// How far (em, Hausdorff) a pair's joined movement must lie from the concatenation of its
/// two joined forms to become a ligature: 0.04 em, about the width of the brush's mark at the
/// writer's size (0.5 mm of a 14 mm em), beyond which the two paths no longer overlap.
pub const LIGATURE_DEVIATION: f64 = 0.04;

/// Most ligatures in a font: 8, each another `8 × K` glyphs at most.
pub const MAX_LIGATURES: usize = 8;

/// The ligatures of a joined font of `chars`: the pairs of [`LIGATURE_PAIRS`] (most frequent
/// first, at most [`MAX_LIGATURES`]) whose movement as the set writes them deviates from their
/// forms' by more than [`LIGATURE_DEVIATION`] without crossing itself more often
/// ([`FontJoins::pair_movements`]: a join that knots, as into the embedded `e`, stays two forms).
fn ligatures(set: &GlyphSet, joins: &FontJoins, chars: &[char]) -> Result<Vec<(char, char)>> {
    let candidates: Vec<(char, char)> = LIGATURE_PAIRS
        .iter()
        .filter_map(|p| {
            let mut c = p.chars();
            Some((c.next()?, c.next()?))
        })
        .filter(|(a, b)| chars.contains(a) && chars.contains(b))
        .collect();
    Ok(joins
        .pair_movements(set, &candidates)?
        .into_iter()
        .filter(|m| m.deviation > LIGATURE_DEVIATION && m.joined_crossings <= m.form_crossings)
        .map(|m| m.pair)
        .take(MAX_LIGATURES)
        .collect())
}

/// Font units by which the outlines of two joined glyphs overlap: each runs this far past
/// the junction, so that no rasteriser leaves a hairline between them.
pub const JOIN_OVERLAP: f64 = 4.0;

/// The outline of `strokes` (form `form`) with `brush`: at a junction
/// the stroke runs on, straight at the junction's velocity, past the brush's taper and
/// smoothing, and is cut [`JOIN_OVERLAP`] past the junction, square to the movement. Both
/// glyphs of a join are then as wide there as the pen at that speed, and overlap.
fn form_outline(
    strokes: &[InkStroke],
    form: Form,
    brush: &Brush,
    tolerance: f64,
    per_mm: f64,
) -> Result<Vec<brush::Contour>> {
    if form.is_plain() {
        return Ok(brush::outline_with_tolerance(strokes, brush, tolerance)?);
    }
    // The taper (mm), the speed smoothing's window (s) and the widest mark (mm).
    let (taper, smoothing, width) = match brush {
        Brush::Speed(b) => (b.taper, b.smoothing, b.full),
        Brush::Nib(n) => (0.0, 0.0, n.width),
    };
    // Half the mark's width across the run-on (the pen at the junction's speed), and the
    // outline's tolerance: the cut takes the run-on and nothing wider, which the neighbour's
    // ink (the same movement, as wide) covers.
    let half_mark = |u: [f64; 2], speed: f64| {
        let mark = match brush {
            Brush::Speed(b) => b.width(speed),
            Brush::Nib(n) => n.mark_width(u).max(n.hairline),
        };
        0.5 * mark + 2.0 * tolerance
    };
    let overlap = JOIN_OVERLAP / per_mm;
    let mut strokes = strokes.to_vec();
    let main: Vec<usize> = (0..strokes.len())
        .filter(|&i| !strokes[i].delayed)
        .collect();
    let mut cuts = Vec::new();
    let mut run_on = |stroke: &mut InkStroke, at_start: bool| {
        let n = stroke.points.len().min(stroke.velocities.len());
        if n == 0 {
            return;
        }
        let i = if at_start { 0 } else { n - 1 };
        let (p, v) = (stroke.points[i], stroke.velocities[i]);
        let speed = v[0].hypot(v[1]);
        if speed <= 0.0 {
            return;
        }
        let sign = if at_start { -1.0 } else { 1.0 };
        let u = [sign * v[0] / speed, sign * v[1] / speed];
        // Past the taper and half the smoothing window, then the cut's margin.
        let length = taper + 0.5 * smoothing * speed + 2.0 * width + overlap;
        let step = speed * stroke.dt;
        let n = (length / step).ceil().min(10_000.0) as usize;
        let extra: Vec<[f64; 2]> = (1..=n)
            .map(|k| [p[0] + u[0] * step * k as f64, p[1] + u[1] * step * k as f64])
            .collect();
        let normal = [-u[1], u[0]];
        let corner = |s: f64, w: f64| {
            [
                p[0] + u[0] * s + normal[0] * w,
                p[1] + u[1] * s + normal[1] * w,
            ]
        };
        let far = step * n as f64 + width;
        let half = half_mark(u, speed);
        cuts.push(vec![
            corner(overlap, -half),
            corner(far, -half),
            corner(far, half),
            corner(overlap, half),
        ]);
        let still = [0.0; 2];
        if at_start {
            let mut points: Vec<[f64; 2]> = extra.into_iter().rev().collect();
            let added = points.len();
            points.append(&mut stroke.points);
            stroke.points = points;
            stroke
                .velocities
                .splice(0..0, std::iter::repeat_n(v, added));
            stroke
                .accelerations
                .splice(0..0, std::iter::repeat_n(still, added));
        } else {
            let added = extra.len();
            stroke.points.extend(extra);
            stroke.velocities.extend(std::iter::repeat_n(v, added));
            stroke
                .accelerations
                .extend(std::iter::repeat_n(still, added));
        }
    };
    if let (Some(&first), Some(_)) = (main.first(), form.entry) {
        run_on(&mut strokes[first], true);
    }
    if let (Some(&last), Some(_)) = (main.last(), form.exit) {
        run_on(&mut strokes[last], false);
    }
    Ok(brush::outline_cut(&strokes, brush, tolerance, &cuts)?)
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

/// A letter, or a ligature's two letters.
type Unit = (char, Option<char>);

/// The `calt` rules that pick each letter's (and ligature's) joined form from its neighbours,
/// in the order they are tried: medial (after a letter leaving at a band the letter can be
/// entered from, before a letter that can be entered from its own band, by the group of that
/// letter), final (after such a letter), initial (before such a letter). The plain form stays
/// elsewhere: after a space, before punctuation, or where the set lifts the pen. A ligature is
/// entered as its first letter and leaves as its second.
fn joined_rules(
    joins: &FontJoins,
    cycles: &BTreeMap<Form, Vec<u16>>,
    of_unit: &BTreeMap<Unit, Vec<u16>>,
) -> Vec<Contextual> {
    let glyphs = |units: &[Unit]| -> Vec<u16> {
        units
            .iter()
            .flat_map(|u| of_unit[u].iter().copied())
            .collect()
    };
    let last = |u: &Unit| u.1.unwrap_or(u.0);
    let exit_band = |u: &Unit| joins.exits.get(&last(u)).copied();
    // The units leaving at band `b`; entered from band `b`, of group `g` when given.
    let leaving = |b: usize| -> Vec<Unit> {
        of_unit
            .keys()
            .filter(|u| exit_band(u) == Some(b))
            .copied()
            .collect()
    };
    let entered = |b: usize, g: Option<usize>| -> Vec<Unit> {
        of_unit
            .keys()
            .filter(|u| {
                joins
                    .entries
                    .get(&u.0)
                    .is_some_and(|e| e.bands.contains(&b) && g.is_none_or(|g| e.group == g))
            })
            .copied()
            .collect()
    };
    // The rule giving each of `units` its form (`entry`, `exit`) between `after` and
    // `before`.
    let rule = |after: Option<&[Unit]>,
                before: Option<&[Unit]>,
                units: &[Unit],
                entry: Option<usize>,
                exit: Option<usize>| {
        let substitutions = units
            .iter()
            .filter_map(|&(letter, next)| {
                let plain = Form {
                    next,
                    ..Form::plain(letter)
                };
                let form = Form {
                    entry,
                    exit,
                    ..plain
                };
                Some((cycles.get(&plain)?[0], cycles.get(&form)?[0]))
            })
            .collect();
        Contextual {
            after: after.map(glyphs),
            before: before.map(glyphs),
            substitutions,
        }
    };
    let bands = 0..joins.junctions.len();
    let groups = 0..joins.groups();
    let mut rules = Vec::new();
    for e in bands.clone() {
        let after = leaving(e);
        for x in bands.clone() {
            let units: Vec<Unit> = entered(e, None)
                .into_iter()
                .filter(|u| exit_band(u) == Some(x))
                .collect();
            for g in groups.clone() {
                let before = entered(x, Some(g));
                rules.push(rule(Some(&after), Some(&before), &units, Some(e), Some(g)));
            }
        }
    }
    for e in bands.clone() {
        rules.push(rule(
            Some(&leaving(e)),
            None,
            &entered(e, None),
            Some(e),
            None,
        ));
    }
    for x in bands {
        for g in groups.clone() {
            let before = entered(x, Some(g));
            rules.push(rule(None, Some(&before), &leaving(x), None, Some(g)));
        }
    }
    rules.retain(|r| {
        !r.substitutions.is_empty()
            && r.after.as_ref().is_none_or(|g| !g.is_empty())
            && r.before.as_ref().is_none_or(|g| !g.is_empty())
    });
    rules
}

/// The path tolerance of the SVG font's centerlines, font units: half a unit.
pub const SVG_TOLERANCE: f64 = 0.5;

/// The single-line font of `set`: an SVG 1.1 font (`<font>`, `<font-face>`, `<glyph>`), the
/// format of Inkscape's Hershey Text extension and the EMS fonts, for plotters and engravers.
///
/// Each glyph's `d` is the pen's centerline (open subpaths, one per pen-down stroke, in font
/// units with y up, within [`SVG_TOLERANCE`]); the pen and weight do not apply. Form 0 of
/// each character carries its `unicode`; the other forms are glyphs named `a.alt1` … without
/// one, which readers that select glyphs by character skip (ours does). The source's kerning is
/// `<hkern>` between the characters; the licence goes into `<metadata>`.
pub fn svg_font(set: &GlyphSet, options: &FontOptions) -> Result<String> {
    use ductus_render::text::{escape_xml, fixed};
    let forms = write_forms(set, options, false)?;
    let m = set_metrics(set, forms.per_unit);
    let names = &forms.names;
    let number = |v: f64| fixed(v, 1);
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\">\n<metadata>\n");
    for text in [&names.copyright, &names.description, &names.licence]
        .into_iter()
        .flatten()
    {
        out.push_str(&escape_xml(text));
        out.push('\n');
    }
    out.push_str("</metadata>\n<defs>\n");
    out.push_str(&format!(
        "<font id=\"{}\" horiz-adv-x=\"{}\">\n<font-face font-family=\"{}\" \
         units-per-em=\"{UNITS_PER_EM}\" ascent=\"{}\" descent=\"{}\" x-height=\"{}\" \
         cap-height=\"{}\"/>\n<missing-glyph horiz-adv-x=\"{}\"/>\n",
        escape_xml(&names.postscript_name()),
        number(forms.space),
        escape_xml(&names.family),
        number(m.ascender),
        number(m.descender),
        number(m.x_height),
        number(m.cap_height),
        number(forms.space),
    ));
    out.push_str(&format!(
        "<glyph unicode=\" \" glyph-name=\"space\" horiz-adv-x=\"{}\"/>\n",
        number(forms.space)
    ));
    for (i, c) in forms.plain() {
        let advance = number(set.glyphs[&c].advance * forms.per_unit);
        for (j, variant) in forms.written.iter().enumerate() {
            let d = centerline(&variant[i], forms.per_mm);
            let unicode = if j == 0 {
                format!("unicode=\"{}\" ", escape_xml(&c.to_string()))
            } else {
                String::new()
            };
            out.push_str(&format!(
                "<glyph {unicode}glyph-name=\"{}\" horiz-adv-x=\"{advance}\" d=\"{d}\"/>\n",
                glyph_name(c, j)
            ));
        }
    }
    // The source's kerning: SVG kerning narrows a pair by `k`.
    let chars: Vec<char> = forms.plain().map(|(_, c)| c).collect();
    for &c in &chars {
        for (next, value) in &set.glyphs[&c].kerning {
            let k = -(value * forms.per_unit);
            if chars.contains(next) && fixed(k, 1) != "0.0" {
                out.push_str(&format!(
                    "<hkern u1=\"{}\" u2=\"{}\" k=\"{}\"/>\n",
                    escape_xml(&c.to_string()),
                    escape_xml(&next.to_string()),
                    number(k)
                ));
            }
        }
    }
    out.push_str("</font>\n</defs>\n</svg>\n");
    Ok(out)
}

/// The pen's path of `stroke` (mm on the page) in font units, simplified within
/// [`SVG_TOLERANCE`]; y is multiplied by `y` (−1: y up, as SVG fonts have it; 1: y down, as
/// OpenType-SVG).
fn simplified(stroke: &InkStroke, per_mm: f64, y: f64) -> Vec<[f64; 2]> {
    let points: Vec<[f64; 2]> = stroke
        .points
        .iter()
        .map(|&[px, py]| [px * per_mm, y * py * per_mm])
        .collect();
    ductus_render::svg::simplify(&points, SVG_TOLERANCE)
}

/// The pen's centerlines of `strokes` as the SVG font's path data: font units, y up, one
/// decimal, one subpath per stroke.
fn centerline(strokes: &[InkStroke], per_mm: f64) -> String {
    let number = |v: f64| ductus_render::text::fixed(v, 1);
    let mut d = String::new();
    for stroke in strokes {
        for (n, [px, py]) in simplified(stroke, per_mm, -1.0).iter().enumerate() {
            if !d.is_empty() {
                d.push(' ');
            }
            d.push_str(if n == 0 { "M " } else { "L " });
            d.push_str(&format!("{} {}", number(*px), number(*py)));
        }
    }
    d
}

/// The OpenType-SVG drawing of a single-line glyph: its centerlines (within [`SVG_TOLERANCE`],
/// then whole units), stroked in the text's colour with round ends and joins,
/// [`LINE_WIDTH`] × `weight` wide; nothing for a glyph without ink.
fn single_line(strokes: &[InkStroke], per_mm: f64, weight: f64) -> String {
    // Whole units, y down; each subpath's first point absolute, then relative moves between
    // the rounded points (small numbers: half the bytes of absolute ones, and no drift).
    let mut d = String::new();
    for stroke in strokes {
        let mut last: Option<[i64; 2]> = None;
        let mut relative = false;
        for p in simplified(stroke, per_mm, 1.0) {
            let q = [p[0].round() as i64, p[1].round() as i64];
            match last {
                None => {
                    if !d.is_empty() {
                        d.push(' ');
                    }
                    d.push_str(&format!("M{} {}", q[0], q[1]));
                }
                Some(l) if l != q => {
                    let step = [q[0] - l[0], q[1] - l[1]];
                    // Coordinates after a moveto without a command would be absolute.
                    d.push_str(if relative { " " } else { "l" });
                    d.push_str(&format!("{} {}", step[0], step[1]));
                    relative = true;
                }
                Some(_) => {}
            }
            last = Some(q);
        }
    }
    if d.is_empty() {
        return String::new();
    }
    format!(
        "<path d=\"{d}\" fill=\"none\" stroke=\"currentColor\" stroke-width=\"{}\" \
         stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
        ductus_render::text::fixed(LINE_WIDTH * weight * per_mm, 1)
    )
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

/// The glyph name of form `j` of `c`: letters by themselves, digits and the space by their
/// Adobe Glyph List names, others `uniXXXX` (`uXXXXX` beyond the BMP); alternates `.altN`.
pub fn glyph_name(c: char, j: usize) -> String {
    const DIGITS: [&str; 10] = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
    ];
    let base = match c {
        'a'..='z' | 'A'..='Z' => c.to_string(),
        '0'..='9' => DIGITS[(c as u8 - b'0') as usize].to_owned(),
        ' ' => "space".to_owned(),
        c if u32::from(c) <= 0xFFFF => format!("uni{:04X}", u32::from(c)),
        c => format!("u{:05X}", u32::from(c)),
    };
    if j == 0 {
        base
    } else {
        format!("{base}.alt{j}")
    }
}

/// The glyph name of alternate `j` of `form`: [`glyph_name`] with the form's suffix before
/// the alternate's — `.init.G` (word-initial, leaving into a letter of group G), `.fina.B`
/// (final, entered from band B), `.medi.B.G` (medial), counted from 1: `a.medi.1.3.alt2`; a
/// ligature's letters joined by `_`, as the Adobe Glyph List names them (`t_h.init.2`).
pub fn form_name(form: Form, j: usize) -> String {
    let base = match form.next {
        None => glyph_name(form.letter, 0),
        Some(b) => format!("{}_{}", glyph_name(form.letter, 0), glyph_name(b, 0)),
    };
    let suffix = match (form.entry, form.exit) {
        (None, None) if form.next.is_none() => return glyph_name(form.letter, j),
        (None, None) => String::new(),
        (None, Some(g)) => format!(".init.{}", g + 1),
        (Some(b), None) => format!(".fina.{}", b + 1),
        (Some(b), Some(g)) => format!(".medi.{}.{}", b + 1, g + 1),
    };
    if j == 0 {
        format!("{base}{suffix}")
    } else {
        format!("{base}{suffix}.alt{j}")
    }
}

/// The names and licence of the font of `set`, named `family` (or by default).
fn names(set: &GlyphSet, family: Option<&str>) -> Result<Names> {
    let reserved = reserved_font_names(&set.licence);
    let holds_reserved = |name: &str| {
        let lower = name.to_lowercase();
        reserved
            .iter()
            .find(|r| lower.contains(&r.to_lowercase()))
            .cloned()
    };
    let family = match family {
        Some(name) => {
            if let Some(r) = holds_reserved(name) {
                return Err(Error::ReservedFontName {
                    name: name.to_owned(),
                    reserved: r,
                });
            }
            name.trim().to_owned()
        }
        None => {
            let default = format!("Ductus {}", set.name);
            if holds_reserved(&default).is_some() {
                FALLBACK_FAMILY.to_owned()
            } else {
                default
            }
        }
    };
    let mut names = Names::new(&family, "1.000");
    let ofl = is_ofl(&set.licence);
    // Line breaks as newlines; no other control character belongs in a name record.
    let notice: String = set
        .licence
        .replace("\r\n", "\n")
        .replace('\r', "\n")
        .chars()
        .filter(|c| !c.is_control() || *c == '\n' || *c == '\t')
        .collect();
    let notice = notice.trim();
    let derived = if set.source.is_empty() || set.source == set.name {
        format!("Handwriting generated by ductus from {}.", set.name)
    } else {
        format!(
            "Handwriting generated by ductus from {} ({}).",
            set.name, set.source
        )
    };
    names.description = Some(derived);
    names.copyright = copyright_lines(notice);
    names.licence = Some(if ofl {
        format!(
            "This Font Software is licensed under the SIL Open Font License, Version 1.1. \
             This license is available with a FAQ at: {OFL_URL}\n\nThe source's notice:\n{notice}"
        )
    } else if notice.is_empty() {
        "The licence of the source glyph set applies (it records none).".to_owned()
    } else {
        format!("The licence of the source applies. The source's notice:\n{notice}")
    });
    if ofl {
        names.licence_url = Some(OFL_URL.to_owned());
    }
    Ok(names)
}

/// Whether a licence text is the SIL Open Font License.
fn is_ofl(licence: &str) -> bool {
    let lower = licence.to_lowercase();
    lower.contains("open font license")
        || lower
            .split(|c: char| !c.is_alphanumeric())
            .any(|word| word == "ofl")
}

/// The Reserved Font Names a licence text declares ("with Reserved Font Name X", "Reserved
/// Font Names X and Y"), without the OFL's own template text.
pub fn reserved_font_names(licence: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in licence.lines() {
        // ASCII case folding keeps byte offsets, so `at` indexes `line` too.
        let lower = line.to_ascii_lowercase();
        let Some(at) = lower.find("reserved font name") else {
            continue;
        };
        let rest = &line[at + "reserved font name".len()..];
        let rest = rest.trim_start_matches(['s', 'S']).trim_start();
        // The OFL's definition ("Reserved Font Name" refers to ...) and its template.
        let unquoted = rest.trim_start_matches(['"', '”']).trim_start();
        if rest.starts_with('<') || unquoted.starts_with("refers") {
            continue;
        }
        for name in rest
            .trim_end_matches(['.', ',', ';'])
            .split([',', ';'])
            .flat_map(|s| s.split(" and "))
        {
            let name = name.trim().trim_matches(['"', '“', '”', '\'', '.']);
            if !name.is_empty() {
                out.push(name.to_owned());
            }
        }
    }
    out
}

/// The copyright lines of a notice (those holding "Copyright" or "©"), joined; `None` when
/// there are none.
fn copyright_lines(notice: &str) -> Option<String> {
    let lines: Vec<&str> = notice
        .lines()
        .map(str::trim)
        .filter(|l| {
            let lower = l.to_lowercase();
            lower.contains("copyright") || l.contains('©')
        })
        .collect();
    (!lines.is_empty()).then(|| lines.join("\n"))
}

#[cfg(test)]
mod tests;
