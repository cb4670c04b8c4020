//! The reader on the vendored SVG fonts, on broken inputs, and on random input.
//!
//! Expected numbers come from an independent parse with Python's `xml.etree.ElementTree` (glyphs
//! with a one-character `unicode`, first of duplicates kept; subpaths counted as `M` commands;
//! extents from the coordinates of glyphs drawn with `M`/`L` only), run once while writing
//! these tests.

use kurbo::{PathEl, Point, Shape};
use proptest::prelude::*;

use super::read;
use crate::test_support::{broken, font_text, mutated};
use crate::{Error, GlyphSource};

const ALLURE: &str = font_text!("svg-fonts/EMSAllure.svg");
const READABILITY: &str = font_text!("svg-fonts/EMSReadability.svg");
const SANS: &str = font_text!("svg-fonts/HersheySans1.svg");
const SCRIPT: &str = font_text!("svg-fonts/HersheyScript1.svg");

fn first_point(font: &GlyphSource, c: char) -> Option<Point> {
    font.glyph(c)?
        .paths
        .first()?
        .elements()
        .first()?
        .end_point()
}

#[test]
fn the_four_fonts_read_with_their_counts() {
    // (file, family, glyphs, advance of 'a', paths of 'a', 'i', 'H')
    for (text, family, count, a_advance, paths) in [
        (ALLURE, "EMS Allure", 206, 526.0, [1, 2, 4]),
        (READABILITY, "EMS Readability", 206, 520.0, [1, 2, 1]),
        (SANS, "Hershey Sans 1-stroke", 206, 598.0, [2, 2, 3]),
        (SCRIPT, "Hershey Script 1-stroke", 206, 504.0, [1, 2, 2]),
    ] {
        let font = read(text).unwrap_or_else(|e| panic!("{family}: {e}"));
        assert_eq!(font.name, family);
        assert_eq!(font.glyphs.len(), count, "{family}");
        assert_eq!(font.metrics.units_per_em, 1000.0, "{family}");
        assert_eq!(font.metrics.ascender, 800.0, "{family}");
        assert_eq!(font.metrics.descender, -200.0, "{family}");
        assert_eq!(font.glyph('a').unwrap().advance, a_advance, "{family}");
        let counts = ['a', 'i', 'H'].map(|c| font.glyph(c).unwrap().paths.len());
        assert_eq!(counts, paths, "{family}");
        assert!(
            font.licence.as_deref().unwrap().contains("Font name"),
            "{family}"
        );
        // The space has no paths and the font's default advance.
        assert!(font.glyph(' ').unwrap().paths.is_empty());
        assert_eq!(font.glyph(' ').unwrap().advance, 378.0);
        // Every path is one subpath that draws something.
        for (c, g) in &font.glyphs {
            for p in &g.paths {
                let moves = p
                    .elements()
                    .iter()
                    .filter(|e| matches!(e, PathEl::MoveTo(_)))
                    .count();
                assert_eq!(moves, 1, "{family} {c:?}");
                assert!(p.elements().len() > 1, "{family} {c:?}");
            }
        }
    }
}

#[test]
fn glyphs_are_y_up_from_the_baseline() {
    let sans = read(SANS).unwrap();
    // Hershey Sans 'l' is the line M 220 662 L 220 0: baseline to the ascender region.
    let l = sans.glyph('l').unwrap();
    assert_eq!(l.paths.len(), 1);
    let bbox = l.paths[0].bounding_box();
    assert_eq!((bbox.y0, bbox.y1), (0.0, 662.0));
    assert_eq!(first_point(&sans, 'l'), Some(Point::new(220.0, 662.0)));
    assert_eq!(sans.glyph('l').unwrap().name.as_deref(), Some("l"));
    // Measured x-height and cap height (the file declares 300 and 500).
    assert_eq!(sans.metrics.x_height, Some(441.0));
    assert_eq!(sans.metrics.cap_height, Some(662.0));

    let allure = read(ALLURE).unwrap();
    let bbox = allure.glyph('l').unwrap().paths[0].bounding_box();
    assert_eq!((bbox.y0, bbox.y1), (18.9, 718.0));
    assert_eq!(allure.metrics.x_height, Some(346.0));
    assert_eq!(allure.metrics.cap_height, Some(699.0));
}

#[test]
fn the_first_of_two_glyphs_for_one_character_wins() {
    // Hershey Script 1 has two '£' glyphs; the first starts at M 110 205.
    let script = read(SCRIPT).unwrap();
    assert_eq!(first_point(&script, '£'), Some(Point::new(110.0, 205.0)));
}

#[test]
fn entities_ligatures_kerning_and_relative_commands() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><font horiz-adv-x="500">
        <glyph unicode="&#x22;" d="m 10 10 l 0 100 m 20 -100 l 0 100"/>
        <glyph unicode="fi" d="M 0 0 L 1 1"/>
        <glyph unicode="o" d="M 0 0 L 100 0 L 100 100 Z L 0 100"/>
        <hkern u1="o" u2="&#x22;" k="30"/>
        </font></svg>"#;
    let font = read(svg).unwrap();
    assert_eq!(font.glyphs.len(), 2);
    let quote = font.glyph('"').unwrap();
    assert_eq!(quote.paths.len(), 2);
    assert_eq!(
        quote.paths[1].elements(),
        [
            PathEl::MoveTo(Point::new(30.0, 10.0)),
            PathEl::LineTo(Point::new(30.0, 110.0))
        ]
    );
    // A subpath closed with z keeps its ClosePath; drawing on after z starts at its start.
    let o = font.glyph('o').unwrap();
    assert_eq!(o.paths.len(), 2);
    assert_eq!(o.paths[0].elements().last(), Some(&PathEl::ClosePath));
    assert_eq!(
        o.paths[1].elements().first(),
        Some(&PathEl::MoveTo(Point::ORIGIN))
    );
    assert_eq!(font.kerning('o', '"'), -30.0);
    assert_eq!(font.metrics.units_per_em, 1000.0);
}

#[test]
fn broken_files_give_the_documented_errors() {
    assert!(matches!(
        read(&broken("svgfont-no-glyphs.svg")),
        Err(Error::NoGlyphs { .. })
    ));
    match read(&broken("svgfont-bad-d.svg")) {
        Err(Error::Path { glyph, .. }) => assert_eq!(glyph, "b"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        read(&broken("svg-malformed.svg")),
        Err(Error::SvgFont { .. })
    ));
    assert!(matches!(
        read(&broken("svg-empty.svg")),
        Err(Error::SvgFont { .. })
    ));
    assert!(matches!(
        read(&broken("svg-no-paths.svg")),
        Err(Error::SvgFont { .. })
    ));
}

#[test]
fn bad_numbers_are_errors() {
    for svg in [
        r#"<svg><font horiz-adv-x="x"><glyph unicode="a" d="M0 0L1 1"/></font></svg>"#,
        r#"<svg><font><glyph unicode="a" d="M0 0L1 1"/></font></svg>"#,
        r#"<svg><font horiz-adv-x="1"><glyph unicode="a" d="M0 0L1e999 1"/></font></svg>"#,
        r#"<svg><font horiz-adv-x="1"><glyph unicode="a" d="M0 0L1 1 #"/></font></svg>"#,
        r#"<svg><font horiz-adv-x="1"><glyph unicode="a" d="L1 1"/></font></svg>"#,
        r#"<svg><font horiz-adv-x="1"><font-face units-per-em="0"/><glyph unicode="a"/></font></svg>"#,
    ] {
        assert!(read(svg).is_err(), "{svg}");
    }
}

proptest! {
    #[test]
    fn random_text_does_not_panic(text in "\\PC{0,200}") {
        let _ = read(&text);
    }

    #[test]
    fn random_path_data_does_not_panic(d in "[MmLlHhVvCcSsQqTtAaZz0-9 .,eE+-]{0,60}") {
        let svg = format!(
            r#"<svg><font horiz-adv-x="1"><glyph unicode="a" d="{d}"/></font></svg>"#
        );
        let _ = read(&svg);
    }

    #[test]
    fn mutated_files_do_not_panic(
        at in 0..SANS.len(),
        byte in 32u8..127,
        cut in 0..SANS.len(),
    ) {
        let _ = read(&mutated(SANS, at, byte, cut));
    }
}

/// Entities that would expand to gigabytes are refused before the parser builds them — a long
/// one referenced often, or nested ones (the "billion laughs") — while the short namespace
/// entities that editors declare read as ever.
#[test]
fn entity_expansion_is_bounded() {
    let font = |dtd: &str, title: &str| {
        format!(
            "<?xml version=\"1.0\"?><!DOCTYPE svg [{dtd}]><svg xmlns=\"http://www.w3.org/2000/svg\">\
             <title>{title}</title><defs><font horiz-adv-x=\"500\"><font-face units-per-em=\"1000\" \
             ascent=\"800\" descent=\"-200\"/><glyph unicode=\"l\" d=\"M0 0 L0 700\"/></font></defs></svg>"
        )
    };
    let long = format!("<!ENTITY e \"{}\">", "x".repeat(50_000));
    let hostile = font(&long, &"&e;".repeat(50_000));
    let started = std::time::Instant::now();
    let e = read(&hostile).unwrap_err();
    assert!(e.to_string().contains("entities expand to"), "{e}");
    assert!(started.elapsed() < std::time::Duration::from_secs(1));
    let mut laughs = String::from("<!ENTITY l0 \"lol\">");
    for i in 1..10 {
        let refs = format!("&l{};", i - 1).repeat(10);
        laughs.push_str(&format!("<!ENTITY l{i} \"{refs}\">"));
    }
    let e = read(&font(&laughs, "&l9;")).unwrap_err();
    assert!(e.to_string().contains("MAX_ENTITY_EXPANSION"), "{e}");
    let illustrator = "<!ENTITY ns_svg \"http://www.w3.org/2000/svg\"><!ENTITY ns_xlink \"http://www.w3.org/1999/xlink\">";
    let fine = read(&font(illustrator, "&ns_svg; &amp; &#65;")).unwrap();
    assert!(fine.glyph('l').is_some());
}
