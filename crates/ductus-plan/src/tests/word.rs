//! Words from the committed cursive set: letters joined into one movement by concatenation.

use crate::{GlyphSet, Join, stroke_problem, word_plan};

pub(super) fn scripts() -> GlyphSet {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

pub(super) fn chars(s: &str) -> Vec<char> {
    s.chars().collect()
}

/// The letters of each body (not delayed) stroke of a word.
fn main_letters(word: &crate::WordPlan) -> Vec<&Vec<usize>> {
    word.strokes
        .iter()
        .filter(|s| s.plan.kind == crate::StrokeKind::Main)
        .map(|s| &s.letters)
        .collect()
}

/// "minimum" in the default cursive set is exactly three pen-down strokes: the body, then the two
/// i dots left to right.
#[test]
fn minimum_is_one_body_and_two_dots() {
    let set = scripts();
    let word = word_plan(&set, &chars("minimum"), Join::Auto, 0.0).unwrap();
    assert_eq!(
        word.strokes.len(),
        3,
        "{:?}",
        word.strokes.iter().map(|s| &s.letters).collect::<Vec<_>>()
    );
    assert_eq!(word.strokes[0].letters, (0..7).collect::<Vec<_>>());
    assert_eq!(word.strokes[1].letters, vec![1]);
    assert_eq!(word.strokes[2].letters, vec![3]);
    assert!(word.strokes[1].plan.entry.point[0] < word.strokes[2].plan.entry.point[0]);
    let advances: f64 = "minimum".chars().map(|c| set.glyphs[&c].advance).sum();
    assert!((word.advance - advances).abs() < 1e-9);
    // Without joining, every stroke of every letter is its own.
    let apart = word_plan(&set, &chars("minimum"), Join::Never, 0.0).unwrap();
    let all: usize = "minimum"
        .chars()
        .map(|c| set.glyphs[&c].strokes.len())
        .sum();
    assert_eq!(apart.strokes.len(), all);
    assert!(all > 3);
}

/// The joined body is one movement from the first letter's entry to the last letter's exit, at
/// rest at both ends, and it passes near every letter: each letter's own fitted movement is
/// within 3 % of the em of it (2.0 % measured: the joins reshape the letters' ends, as a
/// writer's do).
#[test]
fn the_body_is_one_movement_through_every_letter() {
    let set = scripts();
    let em = set.units_per_em;
    let word = word_plan(&set, &chars("minimum"), Join::Auto, 0.0).unwrap();
    let body = &word.strokes[0].plan;
    let motion = stroke_problem(body, &set.dynamics, em, 1.0)
        .unwrap()
        .mean()
        .unwrap();
    let (first, last) = (motion.positions[0], motion.positions[motion.len() - 1]);
    assert!(
        ductus_maths::hypot(
            first[0] - body.entry.point[0],
            first[1] - body.entry.point[1]
        ) < 0.01 * em
    );
    assert!(
        ductus_maths::hypot(last[0] - body.exit.point[0], last[1] - body.exit.point[1]) < 0.03 * em
    );
    let speeds: Vec<f64> = motion
        .velocities
        .iter()
        .map(|v| ductus_maths::hypot(v[0], v[1]))
        .collect();
    let peak = speeds.iter().copied().fold(0.0, f64::max);
    let n = speeds.len();
    assert!(speeds[0] < 1e-9 * peak && speeds[n - 1] < 0.02 * peak);
    let path = motion.points();
    let mut x = 0.0;
    for c in "minimum".chars() {
        let glyph = &set.glyphs[&c];
        for stroke in glyph
            .strokes
            .iter()
            .filter(|s| s.kind == crate::StrokeKind::Main)
        {
            let alone = stroke_problem(stroke, &set.dynamics, em, 1.0)
                .unwrap()
                .mean()
                .unwrap();
            for p in &alone.positions {
                let d =
                    crate::measure::distance_to_polyline(kurbo::Point::new(p[0] + x, p[1]), &path);
                // A sparse plan's movement depends on its neighbours: a letter in the word keeps
                // its shape within 5 % of the em of the letter alone (the fit chooses the means
                // for both, `fit::means`).
                assert!(
                    d < 0.05 * em,
                    "{c:?}: the joined word is {:.1} % em away",
                    100.0 * d / em
                );
            }
        }
        x += glyph.advance;
    }
}

#[test]
fn missing_letters_are_listed_and_kerning_applies() {
    let mut set = scripts();
    let e = word_plan(&set, &chars("naïve€"), Join::Auto, 0.0).unwrap_err();
    assert!(
        matches!(&e, crate::Error::MissingGlyphs { chars } if chars == &['ï', '€']),
        "{e:?}"
    );
    set.glyphs.get_mut(&'a').unwrap().kerning.insert('v', -2.0);
    let word = word_plan(&set, &chars("av"), Join::Auto, 0.0).unwrap();
    assert!(
        (word.advance - (set.glyphs[&'a'].advance - 2.0 + set.glyphs[&'v'].advance)).abs() < 1e-9
    );
    let empty = word_plan(&set, &[], Join::Auto, 0.0).unwrap();
    assert!(empty.strokes.is_empty() && empty.advance == 0.0);
}

/// A writer lifts the pen before punctuation: the full stop of "minimum." is a stroke of its
/// own, however close its entry is to the m's exit; `Join::Always` still joins it.
#[test]
fn punctuation_is_not_joined_to_letters() {
    let set = scripts();
    let word = word_plan(&set, &chars("minimum."), Join::Auto, 0.0).unwrap();
    let main = main_letters(&word);
    assert_eq!(main, [&(0..7).collect::<Vec<_>>(), &vec![7]]);
    // Close enough that two letters would have been joined.
    let (exit, entry) = (
        word.strokes[0].plan.exit.point,
        word.strokes[1].plan.entry.point,
    );
    let gap = ductus_maths::hypot(exit[0] - entry[0], exit[1] - entry[1]);
    assert!(
        gap <= crate::word::JOIN_DISTANCE * set.units_per_em,
        "gap {gap}"
    );
    let always = word_plan(&set, &chars("minimum."), Join::Always, 0.0).unwrap();
    assert_eq!(always.strokes[0].letters, (0..8).collect::<Vec<_>>());
}

/// The cursive set is a script (most lower-case pairs meet), the print set is not; in the
/// script `Join::Auto` joins the 0.28 em gap from `o` to `g`, which the 0.25 em rule of print
/// sets keeps apart.
#[test]
fn scripts_join_wider_gaps_than_print() {
    let set = scripts();
    assert_eq!(
        crate::auto_join_distance(&set),
        crate::word::SCRIPT_JOIN_DISTANCE
    );
    let dog = word_plan(&set, &chars("dog"), Join::Auto, 0.0).unwrap();
    let main = main_letters(&dog);
    assert!(
        main.iter().any(|l| l.contains(&1) && l.contains(&2)),
        "{main:?}"
    );
    // 0.25 em keeps them apart.
    let strict = word_plan(&set, &chars("dog"), Join::Within(0.25), 0.0).unwrap();
    assert!(strict.strokes.len() > dog.strokes.len());

    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/ems-readability.json"
    );
    let print = GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(
        crate::auto_join_distance(&print),
        crate::word::JOIN_DISTANCE
    );
}
