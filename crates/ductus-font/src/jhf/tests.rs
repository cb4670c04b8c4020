//! The reader on the vendored Hershey files, on broken inputs, and on random input.
//!
//! Expected numbers come from an independent Python parse of the same files (read by vertex
//! count, y' = 9 − y, x' = x − left margin), run once while writing these tests.

use kurbo::{PathEl, Point};
use proptest::prelude::*;

use super::read;
use crate::test_support::{broken, font_text, mutated, points};
use crate::{Error, GlyphSource};

const FUTURAL: &str = font_text!("hershey/futural.jhf");
const SCRIPTS: &str = font_text!("hershey/scripts.jhf");
const FILES: [(&str, &str); 6] = [
    ("cursive.jhf", font_text!("hershey/cursive.jhf")),
    ("cyrillic.jhf", font_text!("hershey/cyrillic.jhf")),
    ("futural.jhf", FUTURAL),
    ("greek.jhf", font_text!("hershey/greek.jhf")),
    ("rowmans.jhf", font_text!("hershey/rowmans.jhf")),
    ("scripts.jhf", SCRIPTS),
];

#[test]
fn every_file_maps_the_95_printable_ascii_characters() {
    for (name, text) in FILES {
        let font = read(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(font.glyphs.len(), 95, "{name}");
        assert_eq!(font.glyphs.keys().next(), Some(&' '), "{name}");
        assert_eq!(font.glyphs.keys().last(), Some(&'~'), "{name}");
        assert_eq!(font.name, "Hershey");
        assert_eq!(font.metrics.units_per_em, 32.0);
        assert!(font.glyph(' ').unwrap().paths.is_empty(), "{name}");
        assert_eq!(font.glyph(' ').unwrap().advance, 16.0, "{name}");
    }
}

/// Reads `text` and checks its ascender and descender, x-height, cap height, and the advance and
/// path count of some glyphs.
fn read_checked(
    text: &str,
    (ascender, descender): (f64, f64),
    x_height: f64,
    cap_height: f64,
    glyphs: [(char, f64, usize); 4],
) -> GlyphSource {
    let font = read(text).unwrap();
    let m = &font.metrics;
    assert_eq!((m.ascender, m.descender), (ascender, descender));
    assert_eq!(m.x_height, Some(x_height));
    assert_eq!(m.cap_height, Some(cap_height));
    for (c, advance, paths) in glyphs {
        let g = font.glyph(c).unwrap();
        assert_eq!((g.advance, g.paths.len()), (advance, paths), "{c}");
    }
    font
}

#[test]
fn futural_metrics_and_glyphs() {
    let glyphs = [
        ('a', 19.0, 2),
        ('i', 8.0, 2),
        ('H', 22.0, 3),
        ('A', 18.0, 3),
    ];
    let font = read_checked(FUTURAL, (22.0, -7.0), 14.0, 21.0, glyphs);
    // The left stem of H: from the cap height down to the baseline at x = 4.
    assert_eq!(
        points(&font, 'H', 0),
        [Point::new(4.0, 21.0), Point::new(4.0, 0.0)]
    );
    // Pen paths are open polylines: no ClosePath in a JHF glyph.
    assert!(font.glyphs.values().all(|g| {
        g.paths
            .iter()
            .all(|p| !p.elements().contains(&PathEl::ClosePath))
    }));
}

#[test]
fn scripts_metrics_and_glyphs() {
    let glyphs = [
        ('a', 16.0, 1),
        ('i', 7.0, 2),
        ('H', 24.0, 2),
        ('o', 14.0, 1),
    ];
    let font = read_checked(SCRIPTS, (21.0, -12.0), 9.0, 21.0, glyphs);
    let h = points(&font, 'H', 0);
    assert_eq!(h.len(), 17);
    assert_eq!(h.first(), Some(&Point::new(7.0, 14.0)));
    assert_eq!(h.last(), Some(&Point::new(1.0, 3.0)));
}

#[test]
fn files_wrapped_at_72_columns_read_the_same() {
    for (name, text) in FILES {
        let wrapped: String = text
            .lines()
            .flat_map(|line| {
                let bytes = line.as_bytes();
                bytes
                    .chunks(72)
                    .map(|chunk| format!("{}\n", String::from_utf8_lossy(chunk)))
                    .collect::<Vec<_>>()
            })
            .collect();
        assert!(wrapped.lines().count() > text.lines().count(), "{name}");
        assert_eq!(read(&wrapped).unwrap(), read(text).unwrap(), "{name}");
    }
}

#[test]
fn broken_files_give_the_documented_errors() {
    for (name, line) in [
        ("jhf-bad-count.jhf", 2),
        ("jhf-truncated.jhf", 3),
        ("jhf-non-ascii.jhf", 2),
    ] {
        match read(&broken(name)) {
            Err(Error::Jhf { line: l, .. }) => assert_eq!(l, line, "{name}"),
            other => panic!("{name}: {other:?}"),
        }
    }
    assert!(matches!(
        read(&broken("jhf-empty.jhf")),
        Err(Error::NoGlyphs { .. })
    ));
}

proptest! {
    #[test]
    fn random_text_does_not_panic(text in "\\PC{0,200}") {
        let _ = read(&text);
    }

    #[test]
    fn random_records_do_not_panic(text in "([0-9 ]{5}[0-9 ]{3}[ -~]{0,40}\n){0,5}") {
        let _ = read(&text);
    }

    #[test]
    fn mutated_files_do_not_panic(
        at in 0..FUTURAL.len(),
        byte in any::<u8>(),
        cut in 0..FUTURAL.len(),
    ) {
        let _ = read(&mutated(FUTURAL, at, byte, cut));
    }
}
