//! The joined forms of a script's letters and its ligatures: which frequent pairs a font makes
//! ligatures of ([`LIGATURE_PAIRS`]), the outline of a joined form (run on past its junctions
//! and cut [`JOIN_OVERLAP`] beyond them), and the `calt` rules that pick each letter's form
//! from its neighbours.

use std::collections::BTreeMap;

use ductus_opentype::Contextual;
use ductus_plan::{FontJoins, Form, GlyphSet, InkStroke};
use ductus_render::brush::{self, Brush};

use crate::Result;

/// The letter pairs a joined font may make ligatures of: the 20 most frequent bigrams of
/// English, most frequent first (P. Norvig, "English Letter Frequency Counts: Mayzner
/// Revisited", 2013, from the Google Books corpus).
pub const LIGATURE_PAIRS: [&str; 20] = [
    "th", "he", "in", "er", "an", "re", "on", "at", "en", "nd", "ti", "es", "or", "te", "of", "ed",
    "is", "it", "al", "ar",
];

/// How far (em, Hausdorff) a pair's joined movement must lie from the concatenation of its
/// two joined forms to become a ligature: 0.04 em, about the width of the brush's mark at the
/// writer's size (0.5 mm of a 14 mm em), beyond which the two paths no longer overlap.
pub const LIGATURE_DEVIATION: f64 = 0.04;

/// Most ligatures in a font: 8, each another `8 × K` glyphs at most.
pub const MAX_LIGATURES: usize = 8;

/// The ligatures of a joined font of `chars`: the pairs of [`LIGATURE_PAIRS`] (most frequent
/// first, at most [`MAX_LIGATURES`]) whose movement as the set writes them deviates from their
/// forms' by more than [`LIGATURE_DEVIATION`] without crossing itself more often
/// ([`FontJoins::pair_movements`]: a join that knots, as into the embedded `e`, stays two forms).
pub(super) fn ligatures(
    set: &GlyphSet,
    joins: &FontJoins,
    chars: &[char],
) -> Result<Vec<(char, char)>> {
    let candidates: Vec<(char, char)> = LIGATURE_PAIRS
        .iter()
        .filter_map(|p| {
            let mut c = p.chars();
            Some((c.next()?, c.next()?))
        })
        .filter(|(a, b)| chars.contains(a) && chars.contains(b))
        .collect();
    Ok(joins
        .pair_movements(set, &candidates)?
        .into_iter()
        .filter(|m| m.deviation > LIGATURE_DEVIATION && m.joined_crossings <= m.form_crossings)
        .map(|m| m.pair)
        .take(MAX_LIGATURES)
        .collect())
}

/// Font units by which the outlines of two joined glyphs overlap: each runs this far past
/// the junction, so that no rasteriser leaves a hairline between them.
pub const JOIN_OVERLAP: f64 = 4.0;

/// The outline of `strokes` (form `form`) with `brush`: at a junction
/// the stroke runs on, straight at the junction's velocity, past the brush's taper and
/// smoothing, and is cut [`JOIN_OVERLAP`] past the junction, square to the movement. Both
/// glyphs of a join are then as wide there as the pen at that speed, and overlap.
pub(super) fn form_outline(
    strokes: &[InkStroke],
    form: Form,
    brush: &Brush,
    tolerance: f64,
    per_mm: f64,
) -> Result<Vec<brush::Contour>> {
    if form.is_plain() {
        return Ok(brush::outline_with_tolerance(strokes, brush, tolerance)?);
    }
    // The taper (mm), the speed smoothing's window (s) and the widest mark (mm).
    let (taper, smoothing, width) = match brush {
        Brush::Speed(b) => (b.taper, b.smoothing, b.full),
        Brush::Nib(n) => (0.0, 0.0, n.width),
    };
    // Half the mark's width across the run-on (the pen at the junction's speed), and the
    // outline's tolerance: the cut takes the run-on and nothing wider, which the neighbour's
    // ink (the same movement, as wide) covers.
    let half_mark = |u: [f64; 2], speed: f64| {
        let mark = match brush {
            Brush::Speed(b) => b.width(speed),
            Brush::Nib(n) => n.mark_width(u).max(n.hairline),
        };
        0.5 * mark + 2.0 * tolerance
    };
    let overlap = JOIN_OVERLAP / per_mm;
    let mut strokes = strokes.to_vec();
    let main: Vec<usize> = (0..strokes.len())
        .filter(|&i| !strokes[i].delayed)
        .collect();
    let mut cuts = Vec::new();
    let mut run_on = |stroke: &mut InkStroke, at_start: bool| {
        let n = stroke.points.len().min(stroke.velocities.len());
        if n == 0 {
            return;
        }
        let i = if at_start { 0 } else { n - 1 };
        let (p, v) = (stroke.points[i], stroke.velocities[i]);
        let speed = ductus_maths::hypot(v[0], v[1]);
        if speed <= 0.0 {
            return;
        }
        let sign = if at_start { -1.0 } else { 1.0 };
        let u = [sign * v[0] / speed, sign * v[1] / speed];
        // Past the taper and half the smoothing window, then the cut's margin.
        let length = taper + 0.5 * smoothing * speed + 2.0 * width + overlap;
        let step = speed * stroke.dt;
        let n = (length / step).ceil().min(10_000.0) as usize;
        let extra: Vec<[f64; 2]> = (1..=n)
            .map(|k| [p[0] + u[0] * step * k as f64, p[1] + u[1] * step * k as f64])
            .collect();
        let normal = [-u[1], u[0]];
        let corner = |s: f64, w: f64| {
            [
                p[0] + u[0] * s + normal[0] * w,
                p[1] + u[1] * s + normal[1] * w,
            ]
        };
        let far = step * n as f64 + width;
        let half = half_mark(u, speed);
        cuts.push(vec![
            corner(overlap, -half),
            corner(far, -half),
            corner(far, half),
            corner(overlap, half),
        ]);
        let still = [0.0; 2];
        if at_start {
            let mut points: Vec<[f64; 2]> = extra.into_iter().rev().collect();
            let added = points.len();
            points.append(&mut stroke.points);
            stroke.points = points;
            stroke
                .velocities
                .splice(0..0, std::iter::repeat_n(v, added));
            stroke
                .accelerations
                .splice(0..0, std::iter::repeat_n(still, added));
        } else {
            let added = extra.len();
            stroke.points.extend(extra);
            stroke.velocities.extend(std::iter::repeat_n(v, added));
            stroke
                .accelerations
                .extend(std::iter::repeat_n(still, added));
        }
    };
    if let (Some(&first), Some(_)) = (main.first(), form.entry) {
        run_on(&mut strokes[first], true);
    }
    if let (Some(&last), Some(_)) = (main.last(), form.exit) {
        run_on(&mut strokes[last], false);
    }
    Ok(brush::outline_cut(&strokes, brush, tolerance, &cuts)?)
}

/// A letter, or a ligature's two letters.
pub(super) type Unit = (char, Option<char>);

/// The `calt` rules that pick each letter's (and ligature's) joined form from its neighbours,
/// in the order they are tried: medial (after a letter leaving at a band the letter can be
/// entered from, before a letter that can be entered from its own band, by the group of that
/// letter), final (after such a letter), initial (before such a letter). The plain form stays
/// elsewhere: after a space, before punctuation, or where the set lifts the pen. A ligature is
/// entered as its first letter and leaves as its second.
pub(super) fn joined_rules(
    joins: &FontJoins,
    cycles: &BTreeMap<Form, Vec<u16>>,
    of_unit: &BTreeMap<Unit, Vec<u16>>,
) -> Vec<Contextual> {
    let glyphs = |units: &[Unit]| -> Vec<u16> {
        units
            .iter()
            .flat_map(|u| of_unit[u].iter().copied())
            .collect()
    };
    let last = |u: &Unit| u.1.unwrap_or(u.0);
    let exit_band = |u: &Unit| joins.exits.get(&last(u)).copied();
    // The units leaving at band `b`; entered from band `b`, of group `g` when given.
    let leaving = |b: usize| -> Vec<Unit> {
        of_unit
            .keys()
            .filter(|u| exit_band(u) == Some(b))
            .copied()
            .collect()
    };
    let entered = |b: usize, g: Option<usize>| -> Vec<Unit> {
        of_unit
            .keys()
            .filter(|u| {
                joins
                    .entries
                    .get(&u.0)
                    .is_some_and(|e| e.bands.contains(&b) && g.is_none_or(|g| e.group == g))
            })
            .copied()
            .collect()
    };
    // The rule giving each of `units` its form (`entry`, `exit`) between `after` and
    // `before`.
    let rule = |after: Option<&[Unit]>,
                before: Option<&[Unit]>,
                units: &[Unit],
                entry: Option<usize>,
                exit: Option<usize>| {
        let substitutions = units
            .iter()
            .filter_map(|&(letter, next)| {
                let plain = Form {
                    next,
                    ..Form::plain(letter)
                };
                let form = Form {
                    entry,
                    exit,
                    ..plain
                };
                Some((cycles.get(&plain)?[0], cycles.get(&form)?[0]))
            })
            .collect();
        Contextual {
            after: after.map(glyphs),
            before: before.map(glyphs),
            substitutions,
        }
    };
    let bands = 0..joins.junctions.len();
    let groups = 0..joins.groups();
    let mut rules = Vec::new();
    for e in bands.clone() {
        let after = leaving(e);
        for x in bands.clone() {
            let units: Vec<Unit> = entered(e, None)
                .into_iter()
                .filter(|u| exit_band(u) == Some(x))
                .collect();
            for g in groups.clone() {
                let before = entered(x, Some(g));
                rules.push(rule(Some(&after), Some(&before), &units, Some(e), Some(g)));
            }
        }
    }
    for e in bands.clone() {
        rules.push(rule(
            Some(&leaving(e)),
            None,
            &entered(e, None),
            Some(e),
            None,
        ));
    }
    for x in bands {
        for g in groups.clone() {
            let before = entered(x, Some(g));
            rules.push(rule(None, Some(&before), &leaving(x), None, Some(g)));
        }
    }
    rules.retain(|r| {
        !r.substitutions.is_empty()
            && r.after.as_ref().is_none_or(|g| !g.is_empty())
            && r.before.as_ref().is_none_or(|g| !g.is_empty())
    });
    rules
}
