//! Layout of paragraphs into lines on the committed cursive set.

use super::word::scripts;
use crate::layout::{find_control_character, paragraphs};
use crate::{Align, Layout, LayoutOptions, Size};

fn words(lines: &[crate::Line]) -> Vec<String> {
    lines
        .iter()
        .flat_map(|l| l.words.iter().map(|w| w.chars.iter().collect()))
        .collect()
}

#[test]
fn size_sets_the_x_height_and_the_cap_height() {
    let set = scripts();
    let x = set.metrics.x_height.unwrap();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    assert!((layout.scale() * x - 4.0).abs() < 1e-12);
    assert!((layout.x_height() - 4.0).abs() < 1e-12);
    let caps = Layout::new(
        &set,
        LayoutOptions {
            size: Size::CapHeight(7.0),
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let cap = set.metrics.cap_height.unwrap();
    assert!((caps.scale() * cap - 7.0).abs() < 1e-12);
    // The line height holds the ascenders and the descenders.
    assert!(layout.line_height() > layout.ascent() + layout.descent());
}

#[test]
fn paragraphs_wrap_at_the_width_and_keep_every_word_in_order() {
    let set = scripts();
    let text = "the quick brown fox jumps over the lazy dog and writes it again and again";
    let free = Layout::new(&set, LayoutOptions::default()).unwrap();
    let one = free.paragraph(text);
    assert_eq!(one.len(), 1);
    let full = one[0].width;
    for width in [0.3 * full, 0.5 * full, 0.9 * full] {
        let layout = Layout::new(
            &set,
            LayoutOptions {
                width: Some(width),
                ..LayoutOptions::default()
            },
        )
        .unwrap();
        let lines = layout.paragraph(text);
        assert!(lines.len() >= 2, "width {width}: {} lines", lines.len());
        assert_eq!(words(&lines).join(" "), text);
        for (i, line) in lines.iter().enumerate() {
            assert!(
                line.width <= width + 1e-9,
                "line {i}: {} > {width}",
                line.width
            );
            assert_eq!(line.words[0].x, 0.0);
            // Greedy: the next line's first word did not fit here.
            if let Some(next) = lines.get(i + 1) {
                let space = free.paragraph("a b")[0].words[1].x - free.paragraph("a")[0].width;
                assert!(line.width + space + next.words[0].advance > width);
            }
        }
    }
    // A word longer than the width overflows a line of its own.
    let narrow = Layout::new(
        &set,
        LayoutOptions {
            width: Some(1.0),
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let lines = narrow.paragraph("handwriting is");
    assert_eq!(lines.len(), 2);
    assert!(lines[0].width > 1.0);
}

#[test]
fn spaces_and_spacing_options_move_words_and_letters() {
    let set = scripts();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let one = layout.paragraph("ab cd");
    let two = layout.paragraph("ab  cd");
    let space = set.glyphs[&' '].advance * layout.scale();
    assert!((two[0].words[1].x - one[0].words[1].x - space).abs() < 1e-9);
    // Indentation survives; trailing spaces do not widen the line.
    assert!((layout.paragraph("  ab")[0].words[0].x - 2.0 * space).abs() < 1e-9);
    assert_eq!(
        layout.paragraph("ab  ")[0].width,
        layout.paragraph("ab")[0].width
    );
    let spaced = Layout::new(
        &set,
        LayoutOptions {
            letter_spacing: 0.1,
            word_spacing: 2.0,
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let em = layout.em();
    let ab = |l: &Layout<'_>| l.paragraph("ab")[0].width;
    assert!((ab(&spaced) - ab(&layout) - 0.1 * em).abs() < 1e-9);
    let gap = |l: &Layout<'_>| {
        let line = &l.paragraph("ab cd")[0];
        line.words[1].x - line.words[0].advance
    };
    assert!((gap(&spaced) - 2.0 * gap(&layout)).abs() < 1e-9);
}

#[test]
fn lines_align_within_the_block() {
    let set = scripts();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let line = &layout.paragraph("hello")[0];
    assert_eq!(line.offset(Align::Left, 100.0), 0.0);
    assert!((line.offset(Align::Right, 100.0) + line.width - 100.0).abs() < 1e-9);
    assert!((2.0 * line.offset(Align::Center, 100.0) + line.width - 100.0).abs() < 1e-9);
    // A line wider than the block starts at its left edge.
    assert_eq!(line.offset(Align::Right, 1.0), 0.0);
}

#[test]
fn paragraphs_split_at_newlines_of_either_kind() {
    // Every line break: CRLF as one, a lone CR, Unicode's line and paragraph separators.
    let breaks: Vec<&str> = paragraphs("a\rb\u{2028}c\u{2029}d\r\n\re\r\n").collect();
    assert_eq!(breaks, ["a", "b", "c", "d", "", "e"]);
    assert_eq!(paragraphs("x\u{2029}").collect::<Vec<_>>(), ["x"]);
    let split: Vec<&str> = paragraphs("one\r\ntwo\n\nfour\n").collect();
    assert_eq!(split, ["one", "two", "", "four"]);
    assert_eq!(paragraphs("").count(), 1);
}

#[test]
fn control_characters_are_found_with_their_place() {
    assert_eq!(find_control_character("tab\tand\r\nnewline\n"), None);
    let at = find_control_character("ok\nab\u{7}c").unwrap();
    assert_eq!((at.line, at.column, at.char), (2, 3, '\u{7}'));
    assert!(find_control_character("x\u{0}").is_some());
    assert!(find_control_character("\u{9b}").is_some());
}

#[test]
fn bad_options_are_errors_that_name_them() {
    let set = scripts();
    let bad = [
        LayoutOptions {
            size: Size::XHeight(0.0),
            ..LayoutOptions::default()
        },
        LayoutOptions {
            size: Size::CapHeight(f64::NAN),
            ..LayoutOptions::default()
        },
        LayoutOptions {
            width: Some(-5.0),
            ..LayoutOptions::default()
        },
        LayoutOptions {
            line_height: Some(f64::INFINITY),
            ..LayoutOptions::default()
        },
        LayoutOptions {
            slant: 80.0,
            ..LayoutOptions::default()
        },
        LayoutOptions {
            letter_spacing: f64::NAN,
            ..LayoutOptions::default()
        },
        LayoutOptions {
            word_spacing: -1.0,
            ..LayoutOptions::default()
        },
    ];
    for options in bad {
        let e = Layout::new(&set, options.clone()).unwrap_err().to_string();
        assert!(e.contains("found"), "{options:?}: {e}");
    }
}
