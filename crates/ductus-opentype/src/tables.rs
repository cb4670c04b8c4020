//! The tables of the font: outlines, metrics, names, character map, glyph names.

use write_fonts::FontBuilder;
use write_fonts::tables::cmap::Cmap;
use write_fonts::tables::gasp::{Gasp, GaspRange, GaspRangeBehavior};
use write_fonts::tables::gdef::{CaretValue, Gdef, LigCaretList, LigGlyph};
use write_fonts::tables::glyf::{Bbox, GlyfLocaBuilder, Glyph as TtGlyph};
use write_fonts::tables::head::{Flags, Head, MacStyle};
use write_fonts::tables::hhea::Hhea;
use write_fonts::tables::hmtx::{Hmtx, LongMetric};
use write_fonts::tables::layout::{ClassDef, CoverageTable};
use write_fonts::tables::loca::LocaFormat;
use write_fonts::tables::maxp::Maxp;
use write_fonts::tables::name::{Name, NameRecord};
use write_fonts::tables::os2::{Os2, SelectionFlags};
use write_fonts::tables::post::Post;
use write_fonts::types::{FWord, Fixed, GlyphId, GlyphId16, LongDateTime, NameId, Tag, UfWord};

use crate::{Error, FontSpec, Names, QUADRATIC_TOLERANCE, Result, features, outline};

/// The `prep` program of an unhinted font: smart dropout control at every size (`PUSHW
/// 0x01FF, SCANCTRL, PUSHB 4, SCANTYPE`), so that thin strokes do not break up in rasterisers
/// that honour it (the instructions fontbakery's `smart_dropout` check asks for).
const PREP: [u8; 7] = [0xB8, 0x01, 0xFF, 0x85, 0xB0, 0x04, 0x8D];

/// Seconds from 1904-01-01 (the `head` epoch) to 1970-01-01.
const EPOCH_1904: i64 = 2_082_844_800;

/// The version number of a version string such as "1.000" (name ID 5, `head.fontRevision`).
pub(crate) fn version_number(version: &str) -> Option<f64> {
    let (major, minor) = version.split_once('.')?;
    let ok = |s: &str| !s.is_empty() && s.len() <= 5 && s.bytes().all(|b| b.is_ascii_digit());
    (ok(major) && ok(minor))
        .then(|| version.parse::<f64>().ok())
        .flatten()
        .filter(|v| *v < 32_768.0)
}

/// The strings of the `name` table by name ID, in ID order.
pub(crate) fn name_strings(names: &Names) -> Vec<(u16, String)> {
    let ps = names.postscript_name();
    let full = if names.style == "Regular" {
        names.family.clone()
    } else {
        format!("{} {}", names.family, names.style)
    };
    let mut out = Vec::new();
    if let Some(c) = &names.copyright {
        out.push((0, c.clone()));
    }
    out.push((1, names.family.clone()));
    out.push((2, names.style.clone()));
    out.push((3, format!("{};NONE;{ps}", names.version)));
    out.push((4, full));
    out.push((5, format!("Version {}", names.version)));
    out.push((6, ps));
    for (id, text) in [
        (9, &names.designer),
        (10, &names.description),
        (13, &names.licence),
        (14, &names.licence_url),
    ] {
        if let Some(text) = text {
            out.push((id, text.clone()));
        }
    }
    out
}

/// Every table, assembled into the font file.
pub(crate) fn build(spec: &FontSpec) -> Result<Vec<u8>> {
    let table = |table: &'static str| {
        move |e: &dyn std::fmt::Display| Error::Table {
            table,
            reason: e.to_string(),
        }
    };
    // Outlines.
    let mut glyf = GlyfLocaBuilder::new();
    let mut boxes: Vec<Option<Bbox>> = Vec::with_capacity(spec.glyphs.len());
    let (mut max_points, mut max_contours) = (0u16, 0u16);
    for glyph in &spec.glyphs {
        let simple =
            outline::simple_glyph(&glyph.outline, QUADRATIC_TOLERANCE).map_err(|reason| {
                Error::Glyph {
                    name: glyph.name.clone(),
                    reason,
                }
            })?;
        let tt = match simple {
            Some(simple) => {
                let points: usize = simple.contours.iter().map(|c| c.len()).sum();
                let too_many = |what: &str, n: usize| Error::Glyph {
                    name: glyph.name.clone(),
                    reason: format!("{n} {what}; a glyph holds at most 65 535"),
                };
                max_points =
                    max_points.max(u16::try_from(points).map_err(|_| too_many("points", points))?);
                let contours = simple.contours.len();
                max_contours = max_contours
                    .max(u16::try_from(contours).map_err(|_| too_many("contours", contours))?);
                boxes.push(Some(simple.bbox));
                TtGlyph::Simple(simple)
            }
            None => {
                boxes.push(None);
                TtGlyph::Empty
            }
        };
        glyf.add_glyph(&tt).map_err(|e| table("glyf")(&e))?;
    }
    let (glyf, loca, loca_format) = glyf.build();
    let bounds = boxes
        .iter()
        .flatten()
        .copied()
        .reduce(Bbox::union)
        .unwrap_or_default();

    // Horizontal metrics; left side bearings are the outlines' x minima (head flag bit 1).
    let advances: Vec<u16> = spec
        .glyphs
        .iter()
        .map(|g| g.advance.round() as u16)
        .collect();
    let metrics: Vec<LongMetric> = advances
        .iter()
        .zip(&boxes)
        .map(|(&advance, bbox)| LongMetric {
            advance,
            side_bearing: bbox.map_or(0, |b| b.x_min),
        })
        .collect();
    let inked = || {
        metrics
            .iter()
            .zip(&boxes)
            .filter_map(|(m, b)| b.map(|b| (m, b)))
    };
    let min_lsb = inked().map(|(_, b)| b.x_min).min().unwrap_or(0);
    let min_rsb = inked()
        .map(|(m, b)| i32::from(m.advance) - i32::from(b.x_max))
        .min()
        .unwrap_or(0);
    let max_extent = inked().map(|(_, b)| b.x_max).max().unwrap_or(0);
    let advance_max = advances.iter().copied().max().unwrap_or(0);
    let nonzero: Vec<u32> = advances
        .iter()
        .filter(|a| **a > 0)
        .map(|a| u32::from(*a))
        .collect();
    let average = nonzero.iter().sum::<u32>() / (nonzero.len().max(1) as u32);

    // Vertical metrics that contain every glyph (typo = hhea = win, USE_TYPO_METRICS).
    let m = &spec.metrics;
    let em = f64::from(m.units_per_em);
    let clamp16 = |v: f64| v.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
    let ascender = clamp16(m.ascender).max(bounds.y_max).max(0);
    let descender = clamp16(m.descender).min(bounds.y_min).min(0);

    let revision = version_number(&spec.names.version).unwrap_or(1.0);
    let time = LongDateTime::new(spec.timestamp.saturating_add(EPOCH_1904));
    let head = Head {
        font_revision: Fixed::from_f64(revision),
        flags: Flags::BASELINE_AT_Y_0 | Flags::LSB_AT_X_0 | Flags::FORCE_INTEGER_PPEM,
        units_per_em: m.units_per_em,
        created: time,
        modified: time,
        x_min: bounds.x_min,
        y_min: bounds.y_min,
        x_max: bounds.x_max,
        y_max: bounds.y_max,
        mac_style: MacStyle::empty(),
        lowest_rec_ppem: 8,
        index_to_loc_format: match loca_format {
            LocaFormat::Short => 0,
            LocaFormat::Long => 1,
        },
        ..Head::default()
    };
    let glyph_count = spec.glyphs.len() as u16;
    let hhea = Hhea {
        ascender: FWord::new(ascender),
        descender: FWord::new(descender),
        line_gap: FWord::new(0),
        advance_width_max: UfWord::new(advance_max),
        min_left_side_bearing: FWord::new(min_lsb),
        min_right_side_bearing: FWord::new(
            min_rsb.clamp(i32::from(i16::MIN), i32::from(i16::MAX)) as i16
        ),
        x_max_extent: FWord::new(max_extent),
        caret_slope_rise: 1,
        caret_slope_run: 0,
        caret_offset: 0,
        number_of_h_metrics: glyph_count,
    };
    let maxp = Maxp {
        max_points: Some(max_points),
        max_contours: Some(max_contours),
        max_composite_points: Some(0),
        max_composite_contours: Some(0),
        max_zones: Some(2),
        max_twilight_points: Some(0),
        max_storage: Some(0),
        max_function_defs: Some(0),
        max_instruction_defs: Some(0),
        // PREP pushes one value at a time.
        max_stack_elements: Some(1),
        max_size_of_instructions: Some(0),
        max_component_elements: Some(0),
        max_component_depth: Some(0),
        ..Maxp::new(glyph_count)
    };
    let chars: Vec<u32> = spec.characters.iter().map(|(c, _)| u32::from(*c)).collect();
    let first = chars.iter().copied().min().unwrap_or(0).min(0xFFFF) as u16;
    let last = chars.iter().copied().max().unwrap_or(0).min(0xFFFF) as u16;
    let (range_1, range_2) = unicode_ranges(&chars);
    let os2 = Os2 {
        x_avg_char_width: average.min(i16::MAX as u32) as i16,
        us_weight_class: 400,
        us_width_class: 5,
        fs_type: 0,
        y_subscript_x_size: clamp16(0.65 * em),
        y_subscript_y_size: clamp16(0.6 * em),
        y_subscript_x_offset: 0,
        y_subscript_y_offset: clamp16(0.075 * em),
        y_superscript_x_size: clamp16(0.65 * em),
        y_superscript_y_size: clamp16(0.6 * em),
        y_superscript_x_offset: 0,
        y_superscript_y_offset: clamp16(0.35 * em),
        y_strikeout_size: clamp16(0.05 * em),
        y_strikeout_position: clamp16(0.5 * m.x_height.max(0.0)),
        s_family_class: 0,
        panose_10: [0; 10],
        ul_unicode_range_1: range_1,
        ul_unicode_range_2: range_2,
        ul_unicode_range_3: 0,
        ul_unicode_range_4: 0,
        ach_vend_id: Tag::new(b"NONE"),
        fs_selection: SelectionFlags::REGULAR | SelectionFlags::USE_TYPO_METRICS,
        us_first_char_index: first,
        us_last_char_index: last,
        s_typo_ascender: ascender,
        s_typo_descender: descender,
        s_typo_line_gap: 0,
        us_win_ascent: ascender as u16,
        us_win_descent: descender.unsigned_abs(),
        ul_code_page_range_1: Some(if range_1 & 0b11 != 0 { 1 } else { 0 }),
        ul_code_page_range_2: Some(0),
        sx_height: Some(clamp16(m.x_height)),
        s_cap_height: Some(clamp16(m.cap_height)),
        us_default_char: Some(0),
        us_break_char: Some(32),
        us_max_context: Some(features::max_context(spec)),
        ..Os2::default()
    };
    let post = Post {
        italic_angle: Fixed::from_f64(0.0),
        underline_position: FWord::new(clamp16(-0.1 * em)),
        underline_thickness: FWord::new(clamp16(0.05 * em)),
        ..Post::new_v2(spec.glyphs.iter().map(|g| g.name.as_str()))
    };
    let mut records: Vec<NameRecord> = name_strings(&spec.names)
        .into_iter()
        .map(|(id, text)| NameRecord::new(3, 1, 0x409, NameId::new(id), text.into()))
        .collect();
    records.sort_by_key(|r| (r.platform_id, r.encoding_id, r.language_id, r.name_id));
    let name = Name::new(records);
    let cmap = Cmap::from_mappings(
        spec.characters
            .iter()
            .map(|&(c, g)| (c, GlyphId::new(u32::from(g)))),
    )
    .map_err(|e| table("cmap")(&e))?;
    let hmtx = Hmtx::new(metrics, Vec::new());

    let mut font = FontBuilder::new();
    let add = |e: write_fonts::BuilderError| Error::Table {
        table: "sfnt",
        reason: e.to_string(),
    };
    font.add_table(&head).map_err(add)?;
    font.add_table(&hhea).map_err(add)?;
    font.add_table(&maxp).map_err(add)?;
    font.add_table(&os2).map_err(add)?;
    font.add_table(&hmtx).map_err(add)?;
    font.add_table(&cmap).map_err(add)?;
    font.add_table(&loca).map_err(add)?;
    font.add_table(&glyf).map_err(add)?;
    font.add_table(&name).map_err(add)?;
    font.add_table(&post).map_err(add)?;
    font.add_raw(Tag::new(b"prep"), PREP.to_vec());
    // Unhinted outlines: smooth and grid-fit symmetrically at every size.
    let behaviour = GaspRangeBehavior::GASP_GRIDFIT
        | GaspRangeBehavior::GASP_DOGRAY
        | GaspRangeBehavior::GASP_SYMMETRIC_GRIDFIT
        | GaspRangeBehavior::GASP_SYMMETRIC_SMOOTHING;
    let gasp = Gasp::new(1, 1, vec![GaspRange::new(0xFFFF, behaviour)]);
    font.add_table(&gasp).map_err(add)?;
    if let Some(gpos) = features::gpos(&spec.kerning) {
        font.add_table(&gpos).map_err(add)?;
    }
    if let Some(gsub) = features::gsub(
        &spec.alternates,
        &spec.steps,
        &spec.contextual,
        &spec.ligatures,
    ) {
        font.add_table(&gsub).map_err(add)?;
    }
    if let Some(gdef) = gdef(spec) {
        font.add_table(&gdef).map_err(add)?;
    }
    if let Some(svg) = crate::svg::table(&spec.glyphs) {
        font.add_raw(Tag::new(b"SVG "), svg);
    }
    Ok(font.build())
}

/// The `GDEF` table of the ligature carets (already checked): every glyph but `.notdef` a base
/// glyph (class 1) or, with carets, a ligature (class 2); `None` without carets.
fn gdef(spec: &FontSpec) -> Option<Gdef> {
    if spec.carets.is_empty() {
        return None;
    }
    let classes: ClassDef = (1..spec.glyphs.len() as u16)
        .map(|g| {
            (
                GlyphId16::new(g),
                if spec.carets.contains_key(&g) { 2 } else { 1 },
            )
        })
        .collect();
    let coverage: CoverageTable = spec.carets.keys().map(|&g| GlyphId16::new(g)).collect();
    let glyphs = spec
        .carets
        .values()
        .map(|carets| LigGlyph::new(carets.iter().map(|&x| CaretValue::format_1(x)).collect()))
        .collect();
    Some(Gdef::new(
        Some(classes),
        None,
        Some(LigCaretList::new(coverage, glyphs)),
        None,
    ))
}

/// `OS/2.ulUnicodeRange1` and `2`: the bits of the Unicode blocks the characters fall in (the
/// Latin, punctuation and symbol blocks a handwriting set holds).
fn unicode_ranges(chars: &[u32]) -> (u32, u32) {
    // (first, last, bit)
    const BLOCKS: [(u32, u32, u32); 12] = [
        (0x0000, 0x007F, 0),
        (0x0080, 0x00FF, 1),
        (0x0100, 0x017F, 2),
        (0x0180, 0x024F, 3),
        (0x0250, 0x02AF, 4),
        (0x02B0, 0x02FF, 5),
        (0x0300, 0x036F, 6),
        (0x0370, 0x03FF, 7),
        (0x0400, 0x04FF, 9),
        (0x2000, 0x206F, 31),
        (0x20A0, 0x20CF, 33),
        (0x2100, 0x214F, 34),
    ];
    let (mut one, mut two) = (0u32, 0u32);
    for &c in chars {
        for &(lo, hi, bit) in &BLOCKS {
            if (lo..=hi).contains(&c) {
                if bit < 32 {
                    one |= 1 << bit;
                } else {
                    two |= 1 << (bit - 32);
                }
            }
        }
    }
    (one, two)
}
