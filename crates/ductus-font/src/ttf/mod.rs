//! TrueType / OpenType fonts and collections through ttf-parser.
//!
//! [`read`] takes TrueType (glyf, quadratic), OpenType CFF and CFF2 (cubic) fonts, variable
//! fonts at any instance ([`Options::variations`]) and TrueType collections
//! ([`Options::index`]). Every glyph reachable from a Unicode cmap subtable becomes a
//! [`SourceGlyph`](crate::SourceGlyph) whose paths are the glyph's contours, one
//! [`kurbo::BezPath`] each, in font units with y up.
//!
//! Filled fonts keep their contours closed. Single-line fonts stored as outlines are recognised
//! for the whole font and reduced to pen paths (see [`THIN_CONTOUR_WIDTH_EM`],
//! [`SINGLE_LINE_THIN_FRACTION`] and [`DOUBLE_LINE_TOLERANCE_EM`]).
//!
//! Kerning comes from the GPOS `kern` feature (pair adjustment, formats 1 and 2, also inside
//! extension lookups) or, for fonts without one, from the legacy `kern` table, as a shaper
//! would use them; GPOS values of variable fonts get their variation deltas at the instance read.
//!
//! Glyphs whose outlines have non-finite or absurd coordinates (beyond [`MAX_COORDINATE`]) are
//! left out: their characters are missing from the source, as
//! [`GlyphSource::missing`](crate::GlyphSource::missing) reports.

mod glyph_names;
mod kerning;
mod outline;
mod single_line;

use std::collections::BTreeMap;

use kurbo::BezPath;
use ttf_parser::{Face, GlyphId, name_id};

use crate::{Error, GlyphSource, MAX_GLYPHS, Metrics, Result, SourceFormat, SourceGlyph};

pub use kerning::{KERNING_ALL_CHARACTERS_LIMIT, is_western};
pub use outline::MAX_COORDINATE;
pub use single_line::{
    DOUBLE_LINE_MAX_SEGMENTS, DOUBLE_LINE_TOLERANCE_EM, SINGLE_LINE_THIN_FRACTION,
    THIN_CONTOUR_WIDTH_EM,
};

/// The name used for a font whose name table gives no usable family or full name.
pub const UNNAMED_FONT: &str = "unnamed font";

/// How to read a font file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// Face index in a collection (0 for a single font).
    pub index: u32,
    /// Variation axis values, e.g. `("wght", 700.0)`, for variable fonts.
    pub variations: Vec<(String, f32)>,
}

/// Reads a TrueType/OpenType font or collection.
///
/// # Errors
///
/// [`Error::Font`] for bytes ttf-parser cannot read, [`Error::FaceIndex`] for a face beyond the
/// collection, [`Error::UnknownAxis`] for a variation the font does not have (or a non-finite
/// value), [`Error::TooLarge`] for a font mapping more than [`MAX_GLYPHS`] characters and
/// [`Error::NoGlyphs`] for a font without any usable glyph (no cmap, or only blank glyphs).
///
/// ```no_run
/// let data = std::fs::read("DancingScript-Regular.otf")?;
/// let font = ductus_font::ttf::read(&data, &ductus_font::ttf::Options::default())?;
/// assert_eq!(font.glyph('o').map(|g| g.paths.len()), Some(2));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read(data: &[u8], options: &Options) -> Result<GlyphSource> {
    let mut face = parse_face(data, options.index)?;
    apply_variations(&mut face, &options.variations)?;
    let cmap = character_map(&face)?;
    let (glyphs, filled) = glyphs(&face, &cmap)?;
    let kerning = kerning::kerning(&face, &cmap)
        .into_iter()
        .filter(|((l, r), _)| glyphs.contains_key(l) && glyphs.contains_key(r))
        .collect();
    Ok(GlyphSource {
        name: family_name(&face),
        format: SourceFormat::OpenType,
        licence: licence(&face),
        metrics: metrics(&face),
        glyphs,
        kerning,
        filled,
    })
}

/// The glyph of every mapped character (characters whose outline is refused are left out), and
/// whether they are filled outlines rather than a single-line font's pen paths.
fn glyphs(
    face: &Face<'_>,
    cmap: &BTreeMap<char, GlyphId>,
) -> Result<(BTreeMap<char, SourceGlyph>, bool)> {
    let (paths, single_line) = glyph_paths(face, cmap);
    let names = glyph_names::GlyphNames::new(face);
    let mut glyphs = BTreeMap::new();
    for (&c, &id) in cmap {
        let Some(paths) = paths.get(&id) else {
            continue;
        };
        let glyph = SourceGlyph {
            name: names.get(face, id).map(str::to_owned),
            advance: face.glyph_hor_advance(id).map_or(0.0, f64::from),
            paths: paths.clone(),
        };
        glyphs.insert(c, glyph);
    }
    if glyphs.is_empty() {
        return Err(Error::NoGlyphs {
            reason: "no character of the cmap maps to a readable glyph".to_owned(),
        });
    }
    if glyphs.values().all(|g| g.paths.is_empty()) {
        return Err(Error::NoGlyphs {
            reason: format!(
                "none of the {} mapped glyphs has an outline (no glyf, CFF or CFF2 data?)",
                glyphs.len()
            ),
        });
    }
    Ok((glyphs, !single_line))
}

/// The paths of every mapped glyph that could be read, each glyph once: its contours as they
/// are in a filled font, its pen paths in a single-line font; and whether the font is a
/// single-line one.
fn glyph_paths(
    face: &Face<'_>,
    cmap: &BTreeMap<char, GlyphId>,
) -> (BTreeMap<GlyphId, Vec<BezPath>>, bool) {
    let units_per_em = f64::from(face.units_per_em());
    let mut outlines = BTreeMap::new();
    for &id in cmap.values() {
        if let std::collections::btree_map::Entry::Vacant(entry) = outlines.entry(id)
            && let Ok(contours) = outline::contours(face, id)
        {
            entry.insert(contours);
        }
    }
    let single_line = is_single_line(&outlines, units_per_em);
    if single_line {
        for contours in outlines.values_mut() {
            for contour in contours.iter_mut() {
                *contour = single_line::pen_path(contour, units_per_em);
            }
        }
    }
    (outlines, single_line)
}

/// Parses face `index` of a font or collection.
fn parse_face(data: &[u8], index: u32) -> Result<Face<'_>> {
    check_collection_header(data)?;
    let count = ttf_parser::fonts_in_collection(data).unwrap_or(1);
    if index >= count {
        return Err(Error::FaceIndex { index, count });
    }
    Face::parse(data, index).map_err(|e| Error::Font {
        reason: e.to_string(),
    })
}

/// Refuses a collection whose table of face offsets is longer than the file.
///
/// ttf-parser would refuse it too, but a face count near 2³² trips a debug assertion of its
/// stream reader first (debug builds only), so the header is checked here.
fn check_collection_header(data: &[u8]) -> Result<()> {
    const HEADER: usize = 12;
    if !data.starts_with(b"ttcf") {
        return Ok(());
    }
    let end = data
        .get(8..HEADER)
        .and_then(|b| b.try_into().ok())
        .map(u32::from_be_bytes)
        .and_then(|n| usize::try_from(n).ok())
        .and_then(|n| n.checked_mul(4))
        .and_then(|len| len.checked_add(HEADER));
    match end {
        Some(end) if end <= data.len() => Ok(()),
        _ => Err(Error::Font {
            reason: "the collection header lists more faces than the file holds".to_owned(),
        }),
    }
}

/// Sets the variation axes; unknown tags and non-finite values are errors.
fn apply_variations(face: &mut Face<'_>, variations: &[(String, f32)]) -> Result<()> {
    for (tag, value) in variations {
        let axis = face
            .variation_axes()
            .into_iter()
            .find(|axis| axis.tag.to_bytes() == tag.as_bytes());
        let unknown = |face: &Face<'_>| Error::UnknownAxis {
            tag: tag.clone(),
            available: available_axes(face),
        };
        let Some(axis) = axis else {
            return Err(unknown(face));
        };
        if !value.is_finite() {
            return Err(Error::Font {
                reason: format!("the value of axis `{tag}` is {value}, not a finite number"),
            });
        }
        if face.set_variation(axis.tag, *value).is_none() {
            return Err(unknown(face));
        }
    }
    Ok(())
}

/// The axes of a variable font with their ranges, comma separated, or "none".
fn available_axes(face: &Face<'_>) -> String {
    let axes: Vec<String> = face
        .variation_axes()
        .into_iter()
        .map(|axis| format!("{} {}..{}", axis.tag, axis.min_value, axis.max_value))
        .collect();
    if axes.is_empty() {
        "none".to_owned()
    } else {
        axes.join(", ")
    }
}

/// Unicode planes searched for characters beyond the BMP: 1–3 (supplementary multilingual,
/// ideographic, tertiary ideographic) and 14 (supplementary special-purpose). Planes 4–13 have
/// no characters assigned, and 15–16 are private use, which ductus does not write.
const SUPPLEMENTARY_PLANES: [u32; 4] = [1, 2, 3, 14];

/// Every character of the Unicode cmap subtables that maps to a glyph other than `.notdef`,
/// control characters and noncharacters excluded.
///
/// Characters are looked up one by one over the BMP, and over the [`SUPPLEMENTARY_PLANES`] when
/// a subtable can map beyond it (formats 10, 12, 13): enumerating the subtables' own ranges
/// would let a corrupt table with overlapping ranges ask for billions of callbacks, while this
/// is bounded work (327 680 lookups at most; about 10 ms for DejaVu Sans).
fn character_map(face: &Face<'_>) -> Result<BTreeMap<char, GlyphId>> {
    use ttf_parser::cmap::Format;
    let Some(cmap) = face.tables().cmap else {
        return Err(Error::NoGlyphs {
            reason: "the font has no cmap table".to_owned(),
        });
    };
    let subtables: Vec<_> = cmap
        .subtables
        .into_iter()
        .filter(|s| s.is_unicode() && !matches!(s.format, Format::UnicodeVariationSequences(_)))
        .collect();
    let beyond: Vec<&ttf_parser::cmap::Subtable<'_>> = subtables
        .iter()
        .filter(|s| {
            matches!(
                s.format,
                Format::TrimmedArray(_)
                    | Format::SegmentedCoverage(_)
                    | Format::ManyToOneRangeMappings(_)
            )
        })
        .collect();
    let mut planes = vec![0];
    if !beyond.is_empty() {
        planes.extend(SUPPLEMENTARY_PLANES);
    }
    let code_points = planes
        .into_iter()
        .flat_map(|plane| (plane << 16)..((plane + 1) << 16));
    let wanted = |c: &char| !c.is_control() && !is_noncharacter(*c);
    let mut map = BTreeMap::new();
    for c in code_points.filter_map(char::from_u32).filter(wanted) {
        let cp = u32::from(c);
        // BMP-only formats cannot map beyond U+FFFF: skip them there.
        let id = if cp <= 0xFFFF {
            subtables.iter().find_map(|s| s.glyph_index(cp))
        } else {
            beyond.iter().find_map(|s| s.glyph_index(cp))
        };
        if let Some(id) = id.filter(|id| id.0 != 0) {
            if map.len() == MAX_GLYPHS {
                return Err(Error::TooLarge {
                    what: "the characters the font maps".to_owned(),
                    limit: MAX_GLYPHS,
                });
            }
            map.insert(c, id);
        }
    }
    Ok(map)
}

/// Unicode noncharacters (U+FDD0..U+FDEF and the last two code points of every plane): never
/// text, but format 4 subtables often map U+FFFF as the end marker of their last segment.
fn is_noncharacter(c: char) -> bool {
    let c = u32::from(c);
    (0xFDD0..=0xFDEF).contains(&c) || c & 0xFFFE == 0xFFFE
}

/// The font-level single-line decision over all readable contours.
fn is_single_line(outlines: &BTreeMap<GlyphId, Vec<BezPath>>, units_per_em: f64) -> bool {
    let contours = outlines.values().flatten();
    let (mut thin, mut total) = (0, 0);
    for contour in contours {
        total += 1;
        if single_line::is_thin(contour, units_per_em) {
            thin += 1;
        }
    }
    single_line::is_single_line_font(thin, total)
}

/// The first readable name of the given ids, in order of preference; English Windows records
/// are preferred within each id.
fn name(face: &Face<'_>, ids: &[u16]) -> Option<String> {
    const ENGLISH_US: u16 = 0x0409;
    ids.iter().find_map(|&id| {
        let records = || face.names().into_iter().filter(move |n| n.name_id == id);
        records()
            .filter(|n| n.language_id == ENGLISH_US)
            .chain(records())
            .filter_map(|n| n.to_string())
            .map(|s| s.trim().to_owned())
            .find(|s| !s.is_empty())
    })
}

/// Typographic family, else family, else full name, else [`UNNAMED_FONT`].
fn family_name(face: &Face<'_>) -> String {
    name(
        face,
        &[
            name_id::TYPOGRAPHIC_FAMILY,
            name_id::FAMILY,
            name_id::FULL_NAME,
        ],
    )
    .unwrap_or_else(|| UNNAMED_FONT.to_owned())
}

/// Copyright notice, licence description and licence URL, those present, one paragraph each.
fn licence(face: &Face<'_>) -> Option<String> {
    let parts: Vec<String> = [
        name_id::COPYRIGHT_NOTICE,
        name_id::LICENSE,
        name_id::LICENSE_URL,
    ]
    .iter()
    .filter_map(|&id| name(face, &[id]))
    .collect();
    (!parts.is_empty()).then(|| parts.join("\n\n"))
}

/// Metrics from hhea/OS/2; x-height and cap height measured on 'x' and 'H' where OS/2 lacks them.
fn metrics(face: &Face<'_>) -> Metrics {
    let measured = |c: char| {
        let id = face.glyph_index(c)?;
        let mut sink = outline::ContourCollector::default();
        let bbox = face.outline_glyph(id, &mut sink)?;
        (bbox.y_max > 0).then_some(f64::from(bbox.y_max))
    };
    Metrics {
        units_per_em: f64::from(face.units_per_em()),
        ascender: f64::from(face.ascender()),
        descender: f64::from(face.descender()),
        x_height: face
            .x_height()
            .filter(|&h| h > 0)
            .map(f64::from)
            .or_else(|| measured('x')),
        cap_height: face
            .capital_height()
            .filter(|&h| h > 0)
            .map(f64::from)
            .or_else(|| measured('H')),
    }
}

#[cfg(test)]
mod tests;
