//! Glyph forms of a joined font: the junctions of the embedded script, and forms that meet in
//! position and tangent whichever letters and variants meet.

use super::word::scripts;
use crate::{FontJoins, Form, InkStroke, Layout, LayoutOptions, Variation, WriteOptions, Writer};

/// The variation of a font's forms: the shape varies, the placement does not.
fn shape_only() -> Variation {
    Variation {
        baseline: 0.0,
        drift: 0.0,
        slant: 0.0,
        spacing: 0.0,
        size: 0.0,
        ..Variation::default()
    }
}

#[test]
fn the_script_leaves_every_letter_through_one_junction() {
    let set = scripts();
    let joins = FontJoins::of(&set).unwrap();
    eprintln!("{joins:?}");
    assert_eq!(joins.junctions.len(), 1);
}

/// The pen's last position and direction of the last main stroke, and the first of the first.
fn ends(strokes: &[InkStroke]) -> ([f64; 2], [f64; 2], [f64; 2], [f64; 2]) {
    let main: Vec<&InkStroke> = strokes.iter().filter(|s| !s.delayed).collect();
    let (first, last) = (main[0], main[main.len() - 1]);
    (
        first.points[0],
        first.velocities[0],
        *last.points.last().unwrap(),
        *last.velocities.last().unwrap(),
    )
}

#[test]
fn forms_meet_in_position_and_tangent() {
    let set = scripts();
    let joins = FontJoins::of(&set).unwrap();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let writer = Writer::new(
        layout,
        WriteOptions {
            variation: shape_only(),
            seed: 7,
            ..WriteOptions::default()
        },
    )
    .unwrap();
    let scale = writer.layout().scale();
    let letters: Vec<char> = "abcdefghijklmnopqrstuvwxyz".chars().collect();
    let forms: Vec<Form> = letters.iter().flat_map(|&c| joins.forms(c)).collect();
    let written = writer.write_forms(&joins, &forms, 0..3).unwrap();
    let (mut gap, mut turn): (f64, f64) = (0.0, 0.0);
    for variant in &written {
        for (a, fa) in forms.iter().zip(variant) {
            if a.exit.is_none() {
                continue;
            }
            let advance = set.glyphs[&a.letter].advance * scale;
            let (_, _, end, out) = ends(fa);
            for (b, fb) in forms.iter().zip(variant) {
                if b.entry.is_none() {
                    continue;
                }
                let entry = &joins.entries[&b.letter];
                if a.exit != Some(entry.group) || b.entry != Some(joins.exits[&a.letter]) {
                    continue;
                }
                let (start, into, _, _) = ends(fb);
                if ductus_maths::hypot(start[0] + advance - end[0], start[1] - end[1]) > 0.01 {
                    eprintln!("{a:?} {b:?} {start:?} {end:?} {advance}");
                }
                gap = gap.max(ductus_maths::hypot(
                    start[0] + advance - end[0],
                    start[1] - end[1],
                ));
                let angle = ductus_maths::atan2(
                    out[0] * into[1] - out[1] * into[0],
                    out[0] * into[0] + out[1] * into[1],
                );
                turn = turn.max(angle.abs().to_degrees());
            }
        }
    }
    eprintln!("gap {gap} mm, turn {turn}°");
    assert!(gap < 1e-3, "{gap}");
    assert!(turn < 1.0, "{turn}");
}

/// The pairs the embedded script writes as one movement differ from their joined forms side
/// by side by a few hundredths of an em, and a join into the `e` (whose plan starts below the
/// junction) knots in the pair's own movement more than in the forms'.
#[test]
fn pair_movements_differ_from_their_forms() {
    let set = scripts();
    let joins = FontJoins::of(&set).unwrap();
    let pairs = [('t', 'h'), ('h', 'e'), ('i', 'n'), ('a', 'n'), ('n', 'd')];
    let moves = joins.pair_movements(&set, &pairs).unwrap();
    // "nd" is left out: the d is not entered (the pen lifts before it).
    let found: Vec<(char, char)> = moves.iter().map(|m| m.pair).collect();
    assert_eq!(found, [('t', 'h'), ('h', 'e'), ('i', 'n'), ('a', 'n')]);
    for m in &moves {
        assert!((0.01..0.2).contains(&m.deviation), "{m:?}");
    }
    let he = moves[1];
    assert!(he.joined_crossings > he.form_crossings, "{he:?}");
}
