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

/// Shortest time the pen takes for a join, in steps of the set's `dt`.
const MIN_JOIN_STEPS: f64 = 3.0;

/// Which strokes of a word are joined into one pen-down movement.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Join {
    /// Join consecutive main strokes whose exit and entry are within [`JOIN_DISTANCE`], within a
    /// letter or between letters (alphabetic characters).
    #[default]
    Auto,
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
/// A join appends the next stroke's targets to the current one; the first target of the next
/// stroke (its start, where a lone stroke would rest) becomes the target the pen heads for
/// during the join, for a time by local isochrony from the set's sub-movement time:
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
        Join::Auto => {
            let (last, first) = (
                current.letters.last().copied().unwrap_or(0),
                next.letters[0],
            );
            let letters = last == first
                || (word.get(last).is_some_and(|c| c.is_alphabetic())
                    && word.get(first).is_some_and(|c| c.is_alphabetic()));
            letters
                && distance(current.plan.exit.point, next.plan.entry.point) <= JOIN_DISTANCE * em
        }
    }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// `next` appended to `current`, its first target timed for the travel from `current`'s exit.
fn append(current: &mut WordStroke, next: WordStroke, set: &GlyphSet) {
    let gap = distance(current.plan.exit.point, next.plan.entry.point) / set.units_per_em;
    let time =
        (set.dynamics.segment_time * (gap / 0.25).sqrt()).max(MIN_JOIN_STEPS * set.dynamics.dt);
    let mut targets = next.plan.targets;
    if let Some(first) = targets.first_mut() {
        first.duration = time;
    }
    current.plan.targets.extend(targets);
    current.target_letters.extend(next.target_letters);
    current.plan.exit = next.plan.exit;
    for letter in next.letters {
        if !current.letters.contains(&letter) {
            current.letters.push(letter);
        }
    }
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
    }
}
