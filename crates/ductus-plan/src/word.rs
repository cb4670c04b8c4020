//! Words: the glyph plans of consecutive letters placed on a baseline and joined into one plan —
//! the paper's ligatures by concatenation (Fig. 9): the optimal control, not a drawn connector,
//! makes the join.

use crate::model::{Anchor, GlyphSet, StrokeKind, StrokePlan, Target};
use crate::{Error, Result};

/// Consecutive main strokes whose exit and entry are closer than this (em) are joined by
/// [`Join::Auto`]: a writer keeps the pen down for such a gap (the retrace up a stem in a cursive
/// `m`, 0.1 em in Hershey scripts; the connection of two cursive letters, 0 em) and lifts it for a
/// larger one.
pub const JOIN_DISTANCE: f64 = 0.25;

/// Between two letters of a script (a set most of whose lower-case pairs meet within
/// [`JOIN_DISTANCE`]), [`Join::Auto`] keeps the pen down up to this gap (em): the connection
/// from a Hershey `o`'s hook to the next letter is 0.28 em; gaps beyond it (0.66 em into a `d`
/// drawn from its ascender) are lifts.
pub const SCRIPT_JOIN_DISTANCE: f64 = 0.5;

/// Fraction of lower-case pairs meeting within [`JOIN_DISTANCE`] from which a set is a script
/// (84 % for Hershey scripts, 10 % for the print EMS Readability).
const SCRIPT_PAIRS: f64 = 0.5;

/// Gap (em) up to which a join goes straight on to the next stroke's targets: the last target of
/// the stroke before already brings the pen to the junction. Beyond it, the pen heads for the
/// next stroke's entry point first.
pub const MERGE_GAP: f64 = 0.01;

/// Shortest time the pen takes for a join, in steps of the set's `dt`.
const MIN_JOIN_STEPS: f64 = 3.0;

/// Which strokes of a word are joined into one pen-down movement.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Join {
    /// [`Join::Within`] the set's [`auto_join_distance`].
    #[default]
    Auto,
    /// Join consecutive main strokes whose exit and entry are within this many em, within a
    /// letter or between letters (alphabetic characters).
    Within(f64),
    /// Join every main stroke of the word into one.
    Always,
    /// Keep every stroke of every glyph on its own.
    Never,
}

/// A word on the baseline, x from 0 at its first letter's origin, in the set's font units.
#[derive(Clone, Debug, PartialEq)]
pub struct WordPlan {
    /// Pen-down movements in writing order: the joined body strokes, then the delayed strokes
    /// (dots, bars, accents) left to right.
    pub strokes: Vec<WordStroke>,
    /// Sum of the letters' advances and kerning.
    pub advance: f64,
}

/// One pen-down movement of a word.
#[derive(Clone, Debug, PartialEq)]
pub struct WordStroke {
    /// The plan, translated to the word's coordinates.
    pub plan: StrokePlan,
    /// Indices (into the word) of the letters it draws.
    pub letters: Vec<usize>,
    /// The letter (index into the word) each target belongs to, one entry per target of `plan`.
    pub target_letters: Vec<usize>,
}

/// Places the letters of `word` with their advances and kerning, plus `letter_spacing` (font
/// units) after each letter but the last, and joins their main strokes.
///
/// A join appends the next stroke's targets to the current one; where the next stroke starts
/// away from the current one's end, a target at its entry point (where a lone stroke would start
/// at rest) comes first, for a time by local isochrony from the set's sub-movement time:
/// `T_s · (gap / 0.25 em)^½`, at least three steps. Characters the set lacks are an error listing
/// them; glyphs without strokes (space) only advance.
pub fn word_plan(
    set: &GlyphSet,
    word: &[char],
    join: Join,
    letter_spacing: f64,
) -> Result<WordPlan> {
    if !letter_spacing.is_finite() {
        return Err(Error::Option {
            name: "letter spacing",
            reason: format!("must be finite, found {letter_spacing}"),
        });
    }
    let missing = set.missing(&word.iter().collect::<String>());
    if !missing.is_empty() {
        return Err(Error::MissingGlyphs { chars: missing });
    }
    let join = match join {
        Join::Auto => Join::Within(auto_join_distance(set)),
        other => other,
    };
    let em = set.units_per_em;
    let mut body: Vec<WordStroke> = Vec::new();
    let mut delayed: Vec<WordStroke> = Vec::new();
    let mut x = 0.0;
    for (i, c) in word.iter().enumerate() {
        let glyph = &set.glyphs[c];
        for stroke in &glyph.strokes {
            let placed = WordStroke {
                plan: translated(stroke, x),
                letters: vec![i],
                target_letters: vec![i; stroke.targets.len()],
            };
            if stroke.kind == StrokeKind::Delayed {
                delayed.push(placed);
                continue;
            }
            match body.last_mut() {
                Some(current) if joins(join, current, &placed, word, em) => {
                    append(current, placed, set);
                }
                _ => body.push(placed),
            }
        }
        let kerning = word
            .get(i + 1)
            .and_then(|next| glyph.kerning.get(next))
            .copied();
        x += glyph.advance + kerning.unwrap_or(0.0);
        if i + 1 < word.len() {
            x += letter_spacing;
        }
    }
    body.extend(delayed);
    Ok(WordPlan {
        strokes: body,
        advance: x,
    })
}

/// Whether `next` continues `current` in one pen-down movement. [`Join::Auto`] joins strokes
/// whose exit and entry are close, within a letter or between two letters (not punctuation,
/// digits or symbols: a writer lifts the pen before a full stop).
fn joins(join: Join, current: &WordStroke, next: &WordStroke, word: &[char], em: f64) -> bool {
    match join {
        Join::Never => false,
        Join::Always => true,
        // Resolved by `word_plan`.
        Join::Auto => false,
        Join::Within(limit) => {
            let (last, first) = (
                current.letters.last().copied().unwrap_or(0),
                next.letters[0],
            );
            let letters = last == first
                || (word.get(last).is_some_and(|c| c.is_alphabetic())
                    && word.get(first).is_some_and(|c| c.is_alphabetic()));
            let limit = if last == first {
                limit.min(JOIN_DISTANCE)
            } else {
                limit
            };
            letters && distance(current.plan.exit.point, next.plan.entry.point) <= limit * em
        }
    }
}

/// The gap (em) up to which [`Join::Auto`] joins two letters of `set`: [`SCRIPT_JOIN_DISTANCE`]
/// for a script, [`JOIN_DISTANCE`] otherwise. A set is a script when at least half of its
/// lower-case pairs (a–z, where present) meet within [`JOIN_DISTANCE`], the exit of the first's
/// last main stroke to the entry of the second's first.
pub fn auto_join_distance(set: &GlyphSet) -> f64 {
    let ends = |c: char| {
        let glyph = set.glyphs.get(&c)?;
        let main = || glyph.strokes.iter().filter(|s| s.kind == StrokeKind::Main);
        Some((
            glyph,
            main().next()?.entry.point,
            main().next_back()?.exit.point,
        ))
    };
    let letters: Vec<_> = ('a'..='z').filter_map(|c| Some((c, ends(c)?))).collect();
    if letters.len() < 2 {
        return JOIN_DISTANCE;
    }
    let em = set.units_per_em;
    let mut close = 0usize;
    for (_, (glyph, _, exit)) in &letters {
        for (b, (_, entry, _)) in &letters {
            let x = glyph.advance + glyph.kerning.get(b).copied().unwrap_or(0.0);
            if distance(*exit, [entry[0] + x, entry[1]]) <= JOIN_DISTANCE * em {
                close += 1;
            }
        }
    }
    let pairs = (letters.len() * letters.len()) as f64;
    if close as f64 >= SCRIPT_PAIRS * pairs {
        SCRIPT_JOIN_DISTANCE
    } else {
        JOIN_DISTANCE
    }
}

pub(crate) fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    ductus_maths::hypot(a[0] - b[0], a[1] - b[1])
}

/// `next` appended to `current`. Where the pen turns back at the junction (by more than a right
/// angle), the last target of `current` keeps the [`crate::SETTLE_TIME`] of a stroke's end: the
/// pen stops at a cusp. Where `next` starts away from `current`'s end (more than
/// [`MERGE_GAP`]), the pen first heads for `next`'s entry point: a target there, as wide as
/// `next`'s first, for a time by local isochrony from the set's sub-movement time.
fn append(current: &mut WordStroke, next: WordStroke, set: &GlyphSet) {
    let em = set.units_per_em;
    let gap = distance(current.plan.exit.point, next.plan.entry.point) / em;
    // Where the pen turns back at the junction (a cusp), it stops there as at a stroke's end.
    let out = if gap > MERGE_GAP {
        let (a, b) = (current.plan.exit.point, next.plan.entry.point);
        [b[0] - a[0], b[1] - a[1]]
    } else {
        next.plan.entry.tangent
    };
    let t = current.plan.exit.tangent;
    if t[0] * out[0] + t[1] * out[1] < 0.0
        && let Some(last) = current.plan.targets.last_mut()
    {
        last.duration += crate::SETTLE_TIME;
    }
    if gap > MERGE_GAP {
        let mut time = join_time(set, gap);
        // Where the next stroke sets off back the way the pen came (a cusp at its entry), the pen
        // stops there first, as a lone stroke starts from rest.
        let t = next.plan.entry.tangent;
        if t[0] * out[0] + t[1] * out[1] < 0.0 {
            time += crate::SETTLE_TIME;
        }
        let like = next.plan.targets.first();
        current.plan.targets.push(Target {
            mean: next.plan.entry.point,
            ellipse: like.and_then(|t| t.ellipse),
            covariance: like.and_then(|t| t.covariance),
            duration: time,
            velocity: None,
        });
        current
            .target_letters
            .push(next.letters.first().copied().unwrap_or(0));
    }
    current.plan.targets.extend(next.plan.targets);
    current.target_letters.extend(next.target_letters);
    current.plan.exit = next.plan.exit;
    for letter in next.letters {
        if !current.letters.contains(&letter) {
            current.letters.push(letter);
        }
    }
}

/// The time of a join across `gap` em, seconds: local isochrony from the set's sub-movement
/// time, `T_s · (gap / 0.25 em)^½`, at least three steps.
pub(crate) fn join_time(set: &GlyphSet, gap: f64) -> f64 {
    (set.dynamics.segment_time * (gap / 0.25).sqrt()).max(MIN_JOIN_STEPS * set.dynamics.dt)
}

fn translated(stroke: &StrokePlan, dx: f64) -> StrokePlan {
    let shift = |a: Anchor| Anchor {
        point: [a.point[0] + dx, a.point[1]],
        tangent: a.tangent,
    };
    StrokePlan {
        kind: stroke.kind,
        entry: shift(stroke.entry),
        exit: shift(stroke.exit),
        targets: stroke
            .targets
            .iter()
            .map(|t| Target {
                mean: [t.mean[0] + dx, t.mean[1]],
                ..t.clone()
            })
            .collect(),
        width: stroke.width,
    }
}
