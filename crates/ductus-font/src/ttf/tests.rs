//! Tests of the TrueType/OpenType reader against the fonts of `tests/fonts/outline/`.
//!
//! Expected numbers were read with fontTools 4.61 (`TTFont`, `getGlyphSet()` with a counting
//! pen, the `kern` table and GPOS PairPos lookups of the `kern` feature, `varLib.instancer`),
//! independently of ttf-parser.

use kurbo::{PathEl, PathSeg, Point, Shape};
use proptest::prelude::*;

use super::*;
use crate::test_support::end_points;

const FONTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fonts");

fn load(name: &str) -> Vec<u8> {
    let path = format!("{FONTS}/{name}");
    std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn read_font(name: &str) -> GlyphSource {
    read(&load(name), &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn glyph(font: &GlyphSource, c: char) -> &SourceGlyph {
    font.glyph(c)
        .unwrap_or_else(|| panic!("no glyph for {c:?}"))
}

/// (lines, quadratics, cubics) over all paths of a glyph, closing segments included.
fn segment_kinds(glyph: &SourceGlyph) -> (usize, usize, usize) {
    let mut counts = (0, 0, 0);
    for seg in glyph.paths.iter().flat_map(|p| p.segments()) {
        match seg {
            PathSeg::Line(_) => counts.0 += 1,
            PathSeg::Quad(_) => counts.1 += 1,
            PathSeg::Cubic(_) => counts.2 += 1,
        }
    }
    counts
}

fn is_closed(path: &BezPath) -> bool {
    path.elements().last() == Some(&PathEl::ClosePath)
}

fn ends(path: &BezPath) -> (Point, Point) {
    let points = end_points(path);
    (points[0], points[points.len() - 1])
}

fn same_ends(path: &BezPath, a: (f64, f64), b: (f64, f64)) -> bool {
    let (p, q) = ends(path);
    let (a, b) = (Point::from(a), Point::from(b));
    let close = |u: Point, v: Point| u.distance(v) < 1e-6;
    (close(p, a) && close(q, b)) || (close(p, b) && close(q, a))
}

#[test]
fn ecolier_truetype_quadratic() {
    let font = read_font("outline/Ecolier-court.ttf");
    assert_eq!(font.name, "Ecolier_court");
    assert_eq!(font.format, SourceFormat::OpenType);
    let licence = font.licence.as_deref().unwrap_or_default();
    assert!(licence.contains("Douteau Jean-Marie"), "{licence}");
    // fontTools: head.unitsPerEm 1000, hhea 741/-482; OS/2 version 0 has no sxHeight or
    // sCapHeight, so they are measured: glyf['x'].yMax = 246, glyf['H'].yMax = 744.
    assert_eq!(
        font.metrics,
        Metrics {
            units_per_em: 1000.0,
            ascender: 741.0,
            descender: -482.0,
            x_height: Some(246.0),
            cap_height: Some(744.0),
        }
    );
    // fontTools: 156 cmap entries, none a control character.
    assert_eq!(font.glyphs.len(), 156);
    // fontTools: 'o' has 3 contours (Ecolier overlaps its strokes), 40 quadratic segments.
    let o = glyph(&font, 'o');
    assert_eq!(o.paths.len(), 3);
    assert_eq!(segment_kinds(o).1, 40);
    assert_eq!(segment_kinds(o).2, 0);
    assert_eq!(o.advance, 259.0);
    assert_eq!(o.name.as_deref(), Some("o"));
    assert!(
        font.glyphs.values().flat_map(|g| &g.paths).all(is_closed),
        "filled font: contours stay closed"
    );
    assert_eq!(glyph(&font, 'A').advance, 708.0);
    assert_eq!(glyph(&font, 'A').paths.len(), 5);
    let space = glyph(&font, ' ');
    assert!(space.paths.is_empty());
    assert_eq!(space.advance, 266.0);
}

#[test]
fn ecolier_kern_table() {
    let font = read_font("outline/Ecolier-court.ttf");
    // fontTools: kern table format 0 with 550 pairs, all between mapped glyphs, none zero.
    assert_eq!(font.kerning.len(), 550);
    assert_eq!(font.kerning('A', 'V'), -30.0);
    assert_eq!(font.kerning('T', 'o'), -20.0);
    assert_eq!(font.kerning('V', 'A'), -25.0);
    assert_eq!(font.kerning('T', 'a'), -35.0);
}

#[test]
fn dancing_script_cff_cubic() {
    let font = read_font("outline/DancingScript-Regular.otf");
    assert_eq!(font.name, "Dancing Script");
    let licence = font.licence.as_deref().unwrap_or_default();
    assert!(licence.contains("Copyright (c) 2011 by Pablo Impallari"));
    assert!(licence.contains("SIL Open Font License"));
    // fontTools: OS/2 version 2 gives sxHeight 332 and sCapHeight 720.
    assert_eq!(
        font.metrics,
        Metrics {
            units_per_em: 1000.0,
            ascender: 920.0,
            descender: -280.0,
            x_height: Some(332.0),
            cap_height: Some(720.0),
        }
    );
    assert_eq!(font.glyphs.len(), 222);
    // fontTools: 'o' has 2 contours of 19 cubic segments (and one line), advance 366.
    let o = glyph(&font, 'o');
    assert_eq!(o.paths.len(), 2);
    let (_, quads, cubics) = segment_kinds(o);
    assert_eq!((quads, cubics), (0, 19));
    assert_eq!(o.advance, 366.0);
    assert_eq!(glyph(&font, 'A').advance, 593.0);
    assert_eq!(
        glyph(&font, 'A').name.as_deref(),
        Some("A"),
        "CFF charset name"
    );
    assert_eq!(glyph(&font, 'x').paths.len(), 1);
    assert!(font.glyphs.values().flat_map(|g| &g.paths).all(is_closed));
}

#[test]
fn dancing_script_gpos_kerning() {
    let font = read_font("outline/DancingScript-Regular.otf");
    // fontTools, GPOS lookups of the `kern` feature (first PairPos subtable covering the first
    // glyph, Value1.XAdvance). The font also has a kern table without AV: GPOS wins, as in
    // HarfBuzz.
    assert_eq!(font.kerning('A', 'V'), -16.0);
    assert_eq!(font.kerning('T', 'o'), -86.0);
    assert_eq!(font.kerning('T', 'a'), -86.0);
    assert_eq!(font.kerning('L', 'T'), -9.0);
    assert_eq!(font.kerning('A', 'Y'), -22.0);
    assert_eq!(font.kerning('V', 'A'), 0.0);
    assert!(
        !font.kerning.contains_key(&('V', 'A')),
        "zero pairs are left out"
    );
}

#[test]
fn variable_cff2_weight_changes_stem() {
    let data = load("outline/Stems-VF.otf");
    let at = |wght: f32| {
        let options = Options {
            variations: vec![("wght".to_owned(), wght)],
            ..Options::default()
        };
        read(&data, &options).expect("variable font")
    };
    let stem = |font: &GlyphSource| {
        let l = glyph(font, 'l');
        assert_eq!(l.paths.len(), 1);
        l.paths[0].bounding_box().width()
    };
    // fontTools varLib.instancer: the 'l' bbox is 130..170 at wght 100, 50..250 at wght 800;
    // the 'o' area (AreaPen) is 54 216.8 and 169 783.2.
    let (thin, bold) = (at(100.0), at(800.0));
    assert!((stem(&thin) - 40.0).abs() < 0.5, "{}", stem(&thin));
    assert!((stem(&bold) - 200.0).abs() < 0.5, "{}", stem(&bold));
    let area = |font: &GlyphSource| glyph(font, 'o').paths.iter().map(|p| p.area()).sum::<f64>();
    assert!(
        (area(&thin).abs() - 54_216.8).abs() < 50.0,
        "{}",
        area(&thin)
    );
    assert!(
        (area(&bold).abs() - 169_783.2).abs() < 50.0,
        "{}",
        area(&bold)
    );
    let (_, quads, cubics) = segment_kinds(glyph(&bold, 'o'));
    assert_eq!((quads, cubics), (0, 8), "CFF2 outlines are cubic");
    // Default instance = the wght 100 master.
    assert_eq!(stem(&read_font("outline/Stems-VF.otf")), stem(&thin));
}

#[test]
fn unknown_axes() {
    let options = Options {
        variations: vec![("wdth".to_owned(), 100.0)],
        ..Options::default()
    };
    let err = read(&load("outline/Stems-VF.otf"), &options).expect_err("no wdth axis");
    assert!(
        matches!(&err, Error::UnknownAxis { tag, available } if tag == "wdth" && available == "wght 100..800"),
        "{err}"
    );
    let err = read(&load("outline/Ecolier-court.ttf"), &options).expect_err("static font");
    assert!(
        matches!(&err, Error::UnknownAxis { available, .. } if available == "none"),
        "{err}"
    );
    let nan = Options {
        variations: vec![("wght".to_owned(), f32::NAN)],
        ..Options::default()
    };
    assert!(read(&load("outline/Stems-VF.otf"), &nan).is_err());
}

#[test]
fn double_line_contours_become_one_pass() {
    let font = read_font("outline/SingleLine-Double.ttf");
    assert_eq!(font.name, "SingleLine Double");
    let l = glyph(&font, 'l');
    assert_eq!(l.paths.len(), 1);
    assert!(!is_closed(&l.paths[0]));
    assert!(same_ends(&l.paths[0], (150.0, 0.0), (150.0, 700.0)));
    assert_eq!(l.paths[0].segments().count(), 1);
    let v = glyph(&font, 'v');
    assert_eq!(v.paths.len(), 1);
    assert!(!is_closed(&v.paths[0]));
    assert_eq!(v.paths[0].segments().count(), 2);
    assert!(same_ends(&v.paths[0], (50.0, 500.0), (450.0, 500.0)));
    let c = glyph(&font, 'c');
    assert_eq!(segment_kinds(c), (0, 3, 0));
    assert!(same_ends(&c.paths[0], (420.0, 420.0), (420.0, 80.0)));
    for (ch, strokes) in [('i', 2), ('x', 2), ('t', 2), ('-', 1), ('L', 1)] {
        let g = glyph(&font, ch);
        assert_eq!(g.paths.len(), strokes, "{ch}");
        assert!(g.paths.iter().all(|p| !is_closed(p)), "{ch}");
    }
    // A loop drawn once returns to its start: it stays closed.
    let o = glyph(&font, 'o');
    assert!(is_closed(&o.paths[0]));
    assert_eq!(segment_kinds(o), (0, 4, 0));
}

#[test]
fn open_contours_drop_the_closing_segment() {
    let font = read_font("outline/SingleLine-Open.ttf");
    let v = glyph(&font, 'v');
    assert_eq!(v.paths.len(), 1);
    assert!(!is_closed(&v.paths[0]));
    assert_eq!(segment_kinds(v), (2, 0, 0));
    assert_eq!(
        ends(&v.paths[0]),
        (Point::new(50.0, 500.0), Point::new(450.0, 500.0))
    );
    let big_l = glyph(&font, 'L');
    assert_eq!(segment_kinds(big_l), (2, 0, 0));
    assert_eq!(
        ends(&big_l.paths[0]),
        (Point::new(80.0, 700.0), Point::new(450.0, 0.0))
    );
    let c = glyph(&font, 'c');
    assert!(!is_closed(&c.paths[0]));
    assert_eq!(segment_kinds(c), (0, 3, 0));
    assert_eq!(segment_kinds(glyph(&font, 'l')), (1, 0, 0));
    assert_eq!(glyph(&font, 'x').paths.len(), 2);
    let o = glyph(&font, 'o');
    assert!(is_closed(&o.paths[0]));
    assert_eq!(segment_kinds(o), (0, 4, 0));
}

#[test]
fn collections_pick_a_face() {
    let data = load("outline/SingleLine.ttc");
    let face = |index| {
        read(
            &data,
            &Options {
                index,
                ..Options::default()
            },
        )
    };
    assert_eq!(face(0).expect("face 0").name, "SingleLine Double");
    assert_eq!(face(1).expect("face 1").name, "SingleLine Open");
    assert!(matches!(
        face(2),
        Err(Error::FaceIndex { index: 2, count: 2 })
    ));
    let single = read(
        &load("outline/Ecolier-court.ttf"),
        &Options {
            index: 1,
            ..Options::default()
        },
    );
    assert!(matches!(
        single,
        Err(Error::FaceIndex { index: 1, count: 1 })
    ));
}

#[test]
fn broken_inputs_are_errors() {
    assert!(matches!(
        read(&[], &Options::default()),
        Err(Error::Font { .. })
    ));
    assert!(matches!(
        read(b"OTTO", &Options::default()),
        Err(Error::Font { .. })
    ));
    let data = load("outline/Ecolier-court.ttf");
    for len in [12, 100, 2048] {
        assert!(
            read(&data[..len], &Options::default()).is_err(),
            "{len} bytes"
        );
    }
}

fn assert_no_panic(data: &[u8]) {
    if let Ok(font) = read(data, &Options::default()) {
        assert!(!font.glyphs.is_empty());
        for path in font.glyphs.values().flat_map(|g| &g.paths) {
            assert!(path.is_finite());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_do_not_panic(data in proptest::collection::vec(any::<u8>(), 0..2048)) {
        assert_no_panic(&data);
    }

    #[test]
    fn random_sfnt_headers_do_not_panic(
        magic in prop_oneof![Just(*b"\0\x01\0\0"), Just(*b"OTTO"), Just(*b"ttcf"), Just(*b"true")],
        rest in proptest::collection::vec(any::<u8>(), 0..1024),
    ) {
        let mut data = magic.to_vec();
        data.extend(rest);
        assert_no_panic(&data);
    }

    #[test]
    fn mutated_fonts_do_not_panic(
        font in prop_oneof![
            Just("outline/Ecolier-court.ttf"),
            Just("outline/Stems-VF.otf"),
            Just("outline/SingleLine.ttc"),
            Just("outline/DancingScript-Regular.otf"),
            Just("outline/Inter-roman-subset.var.ttf"),
        ],
        flips in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..8), 1..32),
        cut in any::<prop::sample::Index>(),
        truncate in any::<bool>(),
    ) {
        let mut data = load(font);
        for (at, bit) in flips {
            let i = at.index(data.len());
            data[i] ^= 1 << bit;
        }
        if truncate {
            data.truncate(cut.index(data.len()));
        }
        assert_no_panic(&data);
    }
}

#[test]
fn broken_fixtures_give_the_documented_errors() {
    // Keep in sync with tests/fonts/broken/README.md.
    type Check = fn(&Error) -> bool;
    let cases: [(&str, Check); 7] = [
        ("empty.ttf", |e| matches!(e, Error::Font { .. })),
        ("random-bytes.ttf", |e| matches!(e, Error::Font { .. })),
        ("Ecolier-court-first-2KB.ttf", |e| {
            matches!(e, Error::Font { .. })
        }),
        ("Ecolier-court-bad-table-offsets.ttf", |e| {
            matches!(e, Error::Font { .. })
        }),
        ("Ecolier-court-no-cmap.ttf", |e| {
            matches!(e, Error::NoGlyphs { .. })
        }),
        ("Ecolier-court-glyf-zeroed.ttf", |e| {
            matches!(e, Error::NoGlyphs { .. })
        }),
        ("collection-too-many-faces.ttc", |e| {
            matches!(e, Error::Font { .. })
        }),
    ];
    for (name, expected) in cases {
        let err = read(&load(&format!("broken/{name}")), &Options::default()).expect_err(name);
        assert!(expected(&err), "{name}: {err}");
    }
}

#[test]
fn indexed_glyph_names_match_ttf_parser() {
    for name in [
        "outline/Ecolier-court.ttf",
        "outline/DancingScript-Regular.otf",
    ] {
        let data = load(name);
        let face = Face::parse(&data, 0).expect("font");
        let names = glyph_names::GlyphNames::new(&face);
        let mut named = 0;
        for id in (0..face.number_of_glyphs()).map(GlyphId) {
            assert_eq!(names.get(&face, id), face.glyph_name(id), "{name} {id:?}");
            named += usize::from(face.glyph_name(id).is_some());
        }
        assert!(named > 100, "{name}: {named} names");
    }
}

#[test]
fn variable_truetype_gvar_hvar_and_gpos_deltas() {
    let data = load("outline/Inter-roman-subset.var.ttf");
    let at = |wght: f32| {
        let options = Options {
            variations: vec![("wght".to_owned(), wght)],
            ..Options::default()
        };
        read(&data, &options).expect("variable font")
    };
    // fontTools varLib.instancer at wght 100, 400 (default), 900: 'l' bbox x 272..336,
    // 216..452, 140..692; advances of l 608, 668, 832 and of o 1632, 1680, 1760; GPOS kern
    // AV -192, -192, -296 (a variation delta at 900) and To -224.
    let expected = [
        (100.0, 64.0, 608.0, 1632.0, -192.0),
        (400.0, 236.0, 668.0, 1680.0, -192.0),
        (900.0, 552.0, 832.0, 1760.0, -296.0),
    ];
    for (wght, stem, l_advance, o_advance, av) in expected {
        let font = at(wght);
        let l = glyph(&font, 'l');
        let width = l.paths[0].bounding_box().width();
        assert!((width - stem).abs() < 1.0, "wght {wght}: stem {width}");
        assert_eq!(l.advance, l_advance, "wght {wght}");
        assert_eq!(glyph(&font, 'o').advance, o_advance, "wght {wght}");
        assert!(
            (font.kerning('A', 'V') - av).abs() < 0.5,
            "wght {wght}: {}",
            font.kerning('A', 'V')
        );
        assert!((font.kerning('T', 'o') + 224.0).abs() < 0.5, "wght {wght}");
        assert_eq!(glyph(&font, 'o').paths.len(), 2);
    }
    let font = read_font("outline/Inter-roman-subset.var.ttf");
    assert_eq!(font.name, "Inter");
    // fontTools: unitsPerEm 2816, OS/2 typo 2728/-680 (USE_TYPO_METRICS set), sxHeight 1536,
    // sCapHeight 2048.
    assert_eq!(
        font.metrics,
        Metrics {
            units_per_em: 2816.0,
            ascender: 2728.0,
            descender: -680.0,
            x_height: Some(1536.0),
            cap_height: Some(2048.0),
        }
    );
    assert_eq!(glyph(&font, 'l').advance, 668.0);
    let (_, quads, cubics) = segment_kinds(glyph(&font, 'o'));
    assert!(quads > 0 && cubics == 0, "glyf outlines are quadratic");
}

/// Filled fonts say so (their pen paths are the centerlines of their outlines); single-line fonts
/// stored as outlines do not.
#[test]
fn filled_fonts_are_marked_filled() {
    for (name, filled) in [
        ("outline/DancingScript-Regular.otf", true),
        ("outline/Ecolier-court.ttf", true),
        ("outline/DejaVuSans.ttf", true),
        ("outline/SingleLine-Double.ttf", false),
        ("outline/SingleLine-Open.ttf", false),
    ] {
        assert_eq!(read_font(name).filled, filled, "{name}");
    }
}
