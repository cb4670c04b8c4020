//! The reader on the hand-written drawings, on broken inputs, and on random input.
//!
//! The expected coordinates are worked out by hand from the fixture sources (see
//! `tests/fonts/drawings/README.md`): transforms applied, x' = x − left + side bearing,
//! y' = baseline − y.

use kurbo::{PathEl, Point};
use proptest::prelude::*;

use super::{glyph_char, read};
use crate::Error;
use crate::test_support::{broken, font_text, mutated, points};

const LAYERS: &str = font_text!("drawings/inkscape-layers.svg");
const IDS: &str = font_text!("drawings/id-named.svg");

/// usvg computes in f32: compare to a tolerance well above its rounding.
const TOLERANCE: f64 = 1e-4;

fn assert_points(actual: &[Point], expected: &[(f64, f64)]) {
    assert_eq!(actual.len(), expected.len(), "{actual:?} vs {expected:?}");
    for (a, (x, y)) in actual.iter().zip(expected) {
        assert!(
            (a.x - x).abs() < TOLERANCE && (a.y - y).abs() < TOLERANCE,
            "{actual:?} vs {expected:?}"
        );
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < TOLERANCE
}

#[test]
fn inkscape_layers_name_the_glyphs() {
    let font = read(LAYERS).unwrap();
    assert_eq!(font.name, "Inkscape-style test alphabet");
    assert_eq!(font.licence.as_deref(), Some("CC0 1.0, public domain"));
    // The hidden layer z is not drawn; the guides layer holds only the baseline.
    assert_eq!(font.glyphs.keys().collect::<String>(), "abi");
    let m = &font.metrics;
    assert_eq!(m.units_per_em, 60.0);
    assert!(close(m.ascender, 20.0) && close(m.descender, 0.0), "{m:?}");
    assert_eq!((m.x_height, m.cap_height), (None, None));

    let a = font.glyph('a').unwrap();
    assert_eq!(a.name.as_deref(), Some("a"));
    assert_eq!(a.paths.len(), 2);
    assert!(close(a.advance, 12.0), "{}", a.advance);
    assert_points(
        &points(&font, 'a', 0),
        &[(9.0, 10.0), (3.0, 10.0), (3.0, 0.0), (9.0, 0.0)],
    );
    assert_points(&points(&font, 'a', 1), &[(9.0, 12.0), (9.0, 0.0)]);

    // One SVG path with two subpaths, under a layer translate and a group scale(2, 1).
    let b = font.glyph('b').unwrap();
    assert_eq!(b.paths.len(), 2);
    assert!(close(b.advance, 12.0), "{}", b.advance);
    assert_points(&points(&font, 'b', 0), &[(3.0, 20.0), (3.0, 0.0)]);
    assert_points(
        &points(&font, 'b', 1),
        &[(3.0, 8.0), (9.0, 8.0), (9.0, 0.0), (3.0, 0.0)],
    );

    // The stem, then the dot: a circle, closed.
    let i = font.glyph('i').unwrap();
    assert_eq!(i.paths.len(), 2);
    assert!(close(i.advance, 8.0), "{}", i.advance);
    assert_points(&points(&font, 'i', 0), &[(4.0, 10.0), (4.0, 0.0)]);
    assert_eq!(i.paths[1].elements().last(), Some(&PathEl::ClosePath));
    let dot = kurbo::Shape::bounding_box(&i.paths[1]);
    assert!(
        close(dot.x0, 3.0) && close(dot.x1, 5.0) && close(dot.y0, 14.0) && close(dot.y1, 16.0),
        "{dot:?}"
    );
}

#[test]
fn ids_name_the_glyphs() {
    let font = read(IDS).unwrap();
    assert_eq!(font.name, "SVG drawing");
    assert_eq!(font.licence, None);
    assert_eq!(font.glyphs.keys().collect::<String>(), "alxy");
    let m = &font.metrics;
    assert_eq!(m.units_per_em, 100.0);
    assert!(
        close(m.ascender, 50.0) && close(m.descender, -10.0),
        "{m:?}"
    );
    assert!(m.x_height.is_some_and(|x| close(x, 20.0)), "{m:?}");

    let x = font.glyph('x').unwrap();
    assert_eq!(x.name.as_deref(), Some("glyph-x"));
    assert!(close(x.advance, 30.0));
    assert_points(&points(&font, 'x', 0), &[(5.0, 20.0), (25.0, 0.0)]);
    assert_points(&points(&font, 'x', 1), &[(25.0, 20.0), (5.0, 0.0)]);

    // Relative commands; the closed subpath keeps its z; data-advance wins.
    let a = font.glyph('a').unwrap();
    assert_eq!(a.name.as_deref(), Some("u0061"));
    assert_eq!(a.advance, 25.0);
    assert_eq!(a.paths.len(), 2);
    assert_eq!(a.paths[0].elements().last(), Some(&PathEl::ClosePath));
    assert_points(
        &points(&font, 'a', 0),
        &[(5.0, 20.0), (15.0, 20.0), (15.0, 0.0), (5.0, 0.0)],
    );
    assert_points(&points(&font, 'a', 1), &[(15.0, 20.0), (15.0, 0.0)]);

    assert_points(&points(&font, 'l', 0), &[(5.0, 50.0), (5.0, 0.0)]);
    assert!(close(font.glyph('l').unwrap().advance, 10.0));

    // A glyph with its own baseline (a second row).
    assert_points(&points(&font, 'y', 0), &[(5.0, 15.0), (15.0, 0.0)]);
    assert_points(&points(&font, 'y', 1), &[(25.0, 15.0), (10.0, -10.0)]);
}

#[test]
fn without_a_baseline_the_flat_letters_set_it() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
        <path id="a" d="M 10 40 L 10 60"/>
        <path id="g" d="M 30 40 L 30 75"/>
    </svg>"#;
    let font = read(svg).unwrap();
    assert_points(&points(&font, 'a', 0), &[(5.0, 20.0), (5.0, 0.0)]);
    assert_points(&points(&font, 'g', 0), &[(5.0, 20.0), (5.0, -15.0)]);
}

#[test]
fn coordinates_are_user_units_whatever_the_viewport() {
    for viewport in [
        "",
        r#"width="100" height="50""#,
        r#"width="100" height="50" preserveAspectRatio="none""#,
        r#"width="30mm" height="80mm" preserveAspectRatio="xMaxYMin slice""#,
    ] {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="-5 -5 20 20" {viewport}
                data-baseline="10" data-side-bearing="1">
                <path id="l" d="M 2 0 L 2 10"/>
                <path id="hidden" visibility="hidden" d="M 0 0 L 1 1"/>
                <path id="invisible" fill="none" d="M 0 0 L 1 1"/>
            </svg>"#
        );
        let font = read(&svg).unwrap_or_else(|e| panic!("{viewport}: {e}"));
        assert_eq!(font.glyphs.len(), 1, "{viewport}");
        assert_points(&points(&font, 'l', 0), &[(1.0, 10.0), (1.0, 0.0)]);
        assert!(close(font.glyph('l').unwrap().advance, 2.0), "{viewport}");
        assert_eq!(font.metrics.units_per_em, 20.0);
    }
}

#[test]
fn glyph_names() {
    for (name, c) in [
        ("a", Some('a')),
        ("é", Some('é')),
        ("glyph-b", Some('b')),
        ("glyph-", None),
        ("u0061", Some('a')),
        ("u1F600", Some('😀')),
        ("uD800", None),
        ("u61", None),
        ("path12", None),
        ("Layer 1", None),
    ] {
        assert_eq!(glyph_char(name), c, "{name}");
    }
}

#[test]
fn broken_files_give_the_documented_errors() {
    for name in [
        "svg-no-paths.svg",
        "svg-malformed.svg",
        "svg-empty.svg",
        "svg-not-svg.svg",
    ] {
        assert!(
            matches!(read(&broken(name)), Err(Error::Svg { .. })),
            "{name}"
        );
    }
    match read(&broken("svg-unnamed.svg")) {
        Err(Error::Svg { reason }) => {
            assert!(reason.starts_with("2 path(s)"), "{reason}");
            assert!(
                reason.contains("`path2`") && reason.contains("`path3`"),
                "{reason}"
            );
            assert!(!reason.contains("`path1`"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

proptest! {
    #[test]
    fn random_text_does_not_panic(text in "\\PC{0,200}") {
        let _ = read(&text);
    }

    #[test]
    fn random_paths_do_not_panic(
        d in "[MmLlHhVvCcSsQqTtAaZz0-9 .,eE+-]{0,60}",
        transform in "(translate|scale|rotate|matrix|skewX)\\([0-9 .,e-]{0,20}\\)",
    ) {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><g id="a" transform="{transform}"><path d="{d}"/></g></svg>"#
        );
        let _ = read(&svg);
    }

    #[test]
    fn mutated_files_do_not_panic(
        at in 0..LAYERS.len(),
        byte in 32u8..127,
        cut in 0..LAYERS.len(),
    ) {
        let _ = read(&mutated(LAYERS, at, byte, cut));
    }
}
