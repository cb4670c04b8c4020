//! Pair kerning from GPOS (`kern` feature, PairPos) or, where GPOS has none, the `kern` table.

use std::collections::{BTreeMap, BTreeSet};

use ttf_parser::gpos::{Device, PairAdjustment, PairSet, PositioningSubtable, ValueRecord};
use ttf_parser::opentype_layout::{ClassDefinition, Lookup};
use ttf_parser::{Face, GlyphId, Tag};

/// Fonts mapping more characters than this get kerning only among [`is_western`] characters.
///
/// Kerning is looked up pair by pair (PairPos format 1 offers no iteration over the second
/// glyphs, class kerning defines values for all pairs of classes), so the work grows with the
/// square of the characters: 1 024² is about a million lookups per subtable, some tens of
/// milliseconds. Pan-Unicode fonts (DejaVu Sans maps 5 918 characters) would need 35 million;
/// they get the pairs of printable ASCII and Latin-1, which is what the text ductus writes uses.
pub const KERNING_ALL_CHARACTERS_LIMIT: usize = 1024;

/// Printable ASCII and Latin-1: the characters kerned in fonts beyond
/// [`KERNING_ALL_CHARACTERS_LIMIT`].
pub fn is_western(c: char) -> bool {
    matches!(c, '\u{20}'..='\u{7e}' | '\u{a0}'..='\u{ff}')
}

/// Kerning in font units between the mapped characters, pairs with a zero value left out.
pub(crate) fn kerning(
    face: &Face<'_>,
    cmap: &BTreeMap<char, GlyphId>,
) -> BTreeMap<(char, char), f64> {
    let restrict = cmap.len() > KERNING_ALL_CHARACTERS_LIMIT;
    let mut chars_of: BTreeMap<GlyphId, Vec<char>> = BTreeMap::new();
    for (&c, &g) in cmap {
        if !restrict || is_western(c) {
            chars_of.entry(g).or_default().push(c);
        }
    }
    let glyphs: Vec<GlyphId> = chars_of.keys().copied().collect();
    let by_glyph = gpos_kerning(face, &glyphs).unwrap_or_else(|| kern_table(face, &glyphs));
    let mut pairs = BTreeMap::new();
    for ((g1, g2), value) in by_glyph {
        if value == 0.0 {
            continue;
        }
        let (Some(left), Some(right)) = (chars_of.get(&g1), chars_of.get(&g2)) else {
            continue;
        };
        for &l in left {
            for &r in right {
                pairs.insert((l, r), value);
            }
        }
    }
    pairs
}

/// Kerning from the GPOS lookups of the `kern` feature (any script and language), or `None`
/// when the font has no such lookup. Values of several lookups add up, as in a shaper; within
/// one lookup the first subtable that applies to a pair gives its value. In variable fonts the
/// values' variation deltas (GDEF item variation store) are applied at the current instance.
fn gpos_kerning(face: &Face<'_>, glyphs: &[GlyphId]) -> Option<BTreeMap<(GlyphId, GlyphId), f64>> {
    let gpos = face.tables().gpos?;
    let kern = Tag::from_bytes(b"kern");
    let indices: BTreeSet<u16> = gpos
        .features
        .into_iter()
        .filter(|f| f.tag == kern)
        .flat_map(|f| f.lookup_indices.into_iter())
        .collect();
    if indices.is_empty() {
        return None;
    }
    let mut values = BTreeMap::new();
    for lookup in indices.into_iter().filter_map(|i| gpos.lookups.get(i)) {
        let subtables = pair_subtables(&lookup);
        if subtables.is_empty() {
            continue;
        }
        for &first in glyphs {
            let prepared: Vec<Prepared<'_>> = subtables
                .iter()
                .filter_map(|s| Prepared::new(s, first))
                .collect();
            if prepared.is_empty() {
                continue;
            }
            for &second in glyphs {
                if let Some(record) = prepared.iter().find_map(|p| p.value(second)) {
                    *values.entry((first, second)).or_insert(0.0) += x_advance(face, &record);
                }
            }
        }
    }
    Some(values)
}

/// The pair-adjustment subtables of a lookup (extension lookups are resolved by ttf-parser).
fn pair_subtables<'a>(lookup: &Lookup<'a>) -> Vec<PairAdjustment<'a>> {
    (0..lookup.subtables.len())
        .filter_map(|i| lookup.subtables.get::<PositioningSubtable<'a>>(i))
        .filter_map(|s| match s {
            PositioningSubtable::Pair(p) => Some(p),
            _ => None,
        })
        .collect()
}

/// A pair subtable that covers a given first glyph, ready for second glyphs.
enum Prepared<'a> {
    /// Format 1: the first glyph's pair set; pairs not listed fall through to later subtables.
    Set(PairSet<'a>),
    /// Format 2: the first glyph's class; every second glyph gets a value (class 0 included).
    Class {
        class1: u16,
        classes2: ClassDefinition<'a>,
        matrix: ttf_parser::gpos::ClassMatrix<'a>,
    },
}

impl<'a> Prepared<'a> {
    fn new(subtable: &PairAdjustment<'a>, first: GlyphId) -> Option<Self> {
        match *subtable {
            PairAdjustment::Format1 { coverage, sets } => {
                sets.get(coverage.get(first)?).map(Prepared::Set)
            }
            PairAdjustment::Format2 {
                coverage,
                classes,
                matrix,
            } => {
                coverage.get(first)?;
                Some(Prepared::Class {
                    class1: classes.0.get(first),
                    classes2: classes.1,
                    matrix,
                })
            }
        }
    }

    /// The first glyph's value record, `None` when this subtable does not apply.
    fn value(&self, second: GlyphId) -> Option<ValueRecord<'a>> {
        match self {
            Prepared::Set(set) => set.get(second).map(|(first, _)| first),
            Prepared::Class {
                class1,
                classes2,
                matrix,
            } => Some(
                matrix
                    .get((*class1, classes2.get(second)))
                    .map(|(first, _)| first)
                    .unwrap_or_default(),
            ),
        }
    }
}

/// The x advance adjustment of a value record, with its variation delta where the font is
/// variable and set to a non-default instance (hinting device tables are for pixel sizes and
/// are ignored).
fn x_advance(face: &Face<'_>, record: &ValueRecord<'_>) -> f64 {
    let base = f64::from(record.x_advance);
    let delta = match (record.x_advance_device, face.tables().gdef) {
        (Some(Device::Variation(device)), Some(gdef))
            if face.has_non_default_variation_coordinates() =>
        {
            gdef.glyph_variation_delta(
                device.outer_index,
                device.inner_index,
                face.variation_coordinates(),
            )
        }
        _ => None,
    };
    base + delta.map_or(0.0, f64::from)
}

/// Kerning from the legacy `kern` table: horizontal, non-variable, non-cross-stream subtables
/// (formats 0, 2 and 3); values of several subtables add up.
fn kern_table(face: &Face<'_>, glyphs: &[GlyphId]) -> BTreeMap<(GlyphId, GlyphId), f64> {
    let mut values = BTreeMap::new();
    let Some(kern) = face.tables().kern else {
        return values;
    };
    let wanted: BTreeSet<GlyphId> = glyphs.iter().copied().collect();
    for subtable in kern.subtables {
        if !subtable.horizontal
            || subtable.variable
            || subtable.has_cross_stream
            || subtable.has_state_machine
        {
            continue;
        }
        if let ttf_parser::kern::Format::Format0(ref table) = subtable.format {
            for pair in table.pairs {
                if wanted.contains(&pair.left()) && wanted.contains(&pair.right()) {
                    *values.entry((pair.left(), pair.right())).or_insert(0.0) +=
                        f64::from(pair.value);
                }
            }
            continue;
        }
        for &left in glyphs {
            for &right in glyphs {
                if let Some(v) = subtable.glyphs_kerning(left, right) {
                    *values.entry((left, right)).or_insert(0.0) += f64::from(v);
                }
            }
        }
    }
    values
}
