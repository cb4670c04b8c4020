//! Glyph forms of a joined font: each letter written on its own, entering and leaving through
//! the *junctions* where a script's letters meet.
//!
//! `ductus write` joins the letters of a word into one movement, which the optimal control
//! shapes across every join. A font cannot: its glyphs are drawn one by one, and only the
//! glyphs next to each other are known (through `calt`). So the joins are made canonical. The
//! letters of a script leave at the right edge of their advance at a few heights (the
//! *classes*: below or above half the x-height); at each, the pen passes through one state, the
//! [`Junction`]: a position and a velocity, taken from how the set's own words move through
//! their joins. A letter's *form* starts from the junction its predecessor leaves through (or
//! from rest, as a word's first letter) and ends in the junction of its class (or at rest, as
//! a word's last). Both sides of a join are then the same state: the glyphs meet with no gap
//! and no turn, and the movement between is still the controller's.

use std::collections::BTreeMap;

use crate::layout::x_height_units;
use crate::model::{Anchor, GlyphSet, StrokeKind, Target};
use crate::solve::{Junction, StrokeEnds, stroke_problem};
use crate::word::{
    JOIN_DISTANCE, Join, MERGE_GAP, SCRIPT_JOIN_DISTANCE, WordStroke, auto_join_distance, distance,
    join_time, word_plan,
};
use crate::writer::{InkStroke, PreparedWord, WordSlot, Writer};
use crate::{Error, Result};

/// Most groups of entered letters: 3. The embedded script needs three (an `e` is entered
/// almost at rest, an `a` or an `l` fast and flat, an `n` or an `m` in between).
pub const MAX_ENTRY_GROUPS: usize = 3;

/// How the letters of a set join in a font.
///
/// A junction depends on both sides: the *band* at which the letter before leaves (below or
/// above half the x-height) and the *group* of the letter entered (letters the set's words
/// enter alike). `junctions[b][g]` is the state between a letter leaving at band `b` and one of
/// group `g`, in the coordinates of the letter entered (x = 0 at its origin).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FontJoins {
    /// `junctions[b][g]`, font units of the set.
    pub junctions: Vec<Vec<Junction>>,
    /// The band each letter leaves at, for the letters that leave: those whose last main
    /// stroke ends within [`JOIN_DISTANCE`] of a band's junction at the right edge of their
    /// advance.
    pub exits: BTreeMap<char, usize>,
    /// The letters that can be entered: each one's group and the bands it can be entered
    /// from (those within [`SCRIPT_JOIN_DISTANCE`] of its first main stroke's entry).
    pub entries: BTreeMap<char, Entry>,
}

/// How a letter is entered.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Its group.
    pub group: usize,
    /// The bands it can be entered from, increasing.
    pub bands: Vec<usize>,
}

/// A pair of letters written as one movement, against its joined forms side by side
/// ([`FontJoins::pair_movements`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairMovement {
    /// The letters.
    pub pair: (char, char),
    /// Hausdorff distance between the two movements, em.
    pub deviation: f64,
    /// Self-crossings of the pair's movement ([`crate::measure::self_crossings`]).
    pub joined_crossings: usize,
    /// Self-crossings of the forms' movements, end to end.
    pub form_crossings: usize,
}

/// One form of a letter, or of a ligature (a pair of letters written as one movement).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Form {
    /// The letter (the first of a ligature's).
    pub letter: char,
    /// A ligature's second letter.
    pub next: Option<char>,
    /// The band of the junction it starts from; `None`: from rest, as written alone.
    pub entry: Option<usize>,
    /// The group of the letter it leaves into; `None`: it ends at rest.
    pub exit: Option<usize>,
}

impl Form {
    /// The form of `letter` written alone, from rest to rest.
    pub fn plain(letter: char) -> Self {
        Self {
            letter,
            next: None,
            entry: None,
            exit: None,
        }
    }

    /// Whether it is written from rest to rest (a letter or a ligature alone).
    pub fn is_plain(&self) -> bool {
        self.entry.is_none() && self.exit.is_none()
    }

    /// Its letters: one, or a ligature's two.
    pub fn letters(&self) -> Vec<char> {
        std::iter::once(self.letter).chain(self.next).collect()
    }

    /// Its last letter, which it leaves from.
    pub fn last(&self) -> char {
        self.next.unwrap_or(self.letter)
    }
}

impl FontJoins {
    /// The joins of `set`: none unless the set is a script (see [`auto_join_distance`]).
    ///
    /// Bands: the lower-case letters that end within [`SCRIPT_JOIN_DISTANCE`] of the right
    /// edge of their advance, below and above half the x-height; a band's junctions lie at the
    /// median height of its letters' exits. The velocity of each pair (a letter of the band,
    /// then each letter entered) is the mean movement's as the set writes the pair, where it
    /// passes the junction; the letters entered are grouped by those velocities (k-means, at
    /// most [`MAX_ENTRY_GROUPS`]), and a junction's velocity is its group's mean.
    pub fn of(set: &GlyphSet) -> Result<Self> {
        if auto_join_distance(set) < SCRIPT_JOIN_DISTANCE {
            return Ok(Self::default());
        }
        let em = set.units_per_em;
        let reach = SCRIPT_JOIN_DISTANCE * em;
        let half = 0.5 * x_height_units(set);
        let main = |c: char| {
            let strokes = &set.glyphs.get(&c)?.strokes;
            let mut main = strokes.iter().filter(|s| s.kind == StrokeKind::Main);
            let first = main.next()?;
            Some((
                first.entry.point,
                main.next_back().unwrap_or(first).exit.point,
            ))
        };
        let letters: Vec<(char, [f64; 2], [f64; 2])> = set
            .glyphs
            .keys()
            .filter(|c| c.is_alphabetic())
            .filter_map(|&c| main(c).map(|(entry, exit)| (c, entry, exit)))
            .collect();
        let mut members: [Vec<(char, f64)>; 2] = [Vec::new(), Vec::new()];
        for &(c, _, exit) in &letters {
            if c.is_lowercase() && (exit[0] - set.glyphs[&c].advance).abs() <= reach {
                members[usize::from(exit[1] >= half)].push((c, exit[1]));
            }
        }
        let bands: Vec<(f64, Vec<char>)> = members
            .iter()
            .filter(|m| !m.is_empty())
            .map(|m| {
                let y = median(m.iter().map(|m| m.1).collect());
                (y, m.iter().map(|m| m.0).collect())
            })
            .collect();
        // Each letter entered from some band: the bands, and its pair velocities from each
        // (the median over the band's letters).
        let mut entered: Vec<(char, Vec<usize>, Vec<[f64; 2]>)> = Vec::new();
        for &(n, entry, _) in &letters {
            let from: Vec<usize> = (0..bands.len())
                .filter(|&b| distance(entry, [0.0, bands[b].0]) <= reach)
                .collect();
            if from.is_empty() {
                continue;
            }
            let mut velocities = vec![[0.0; 2]; bands.len()];
            for &b in &from {
                let (y, band) = &bands[b];
                let (mut vx, mut vy) = (Vec::new(), Vec::new());
                for &c in band {
                    if let Some(v) = join_velocity(set, c, n, *y)? {
                        vx.push(v[0]);
                        vy.push(v[1]);
                    }
                }
                velocities[b] = [median(vx), median(vy)];
            }
            entered.push((n, from, velocities));
        }
        // A letter not entered from a band takes the band's median there, so that it groups
        // by the bands it is entered from.
        let typical: Vec<[f64; 2]> = (0..bands.len())
            .map(|b| {
                let from = entered.iter().filter(|e| e.1.contains(&b));
                let (vx, vy): (Vec<f64>, Vec<f64>) = from.map(|e| (e.2[b][0], e.2[b][1])).unzip();
                [median(vx), median(vy)]
            })
            .collect();
        for (_, from, velocities) in &mut entered {
            for (b, v) in velocities.iter_mut().enumerate() {
                if !from.contains(&b) {
                    *v = typical[b];
                }
            }
        }
        // Each letter's features: per band, the logarithm of the speed and the direction
        // (radians), so that a slow entry and a fast one differ as much as their ratio says.
        let features: Vec<Vec<f64>> = entered
            .iter()
            .map(|(_, _, velocities)| {
                velocities
                    .iter()
                    .flat_map(|v| {
                        [
                            ductus_maths::ln(ductus_maths::hypot(v[0], v[1]).max(1e-9)),
                            ductus_maths::atan2(v[1], v[0]),
                        ]
                    })
                    .collect()
            })
            .collect();
        // Grouped by the lower-case letters (the others join the nearest group).
        let lower: Vec<usize> = (0..entered.len())
            .filter(|&i| entered[i].0.is_lowercase())
            .collect();
        let basis: Vec<usize> = if lower.is_empty() {
            (0..entered.len()).collect()
        } else {
            lower
        };
        let points: Vec<Vec<f64>> = basis.iter().map(|&i| features[i].clone()).collect();
        let centres = k_means(&points, MAX_ENTRY_GROUPS);
        let groups: Vec<usize> = features.iter().map(|f| nearest(f, &centres)).collect();
        let mut joins = Self::default();
        // A junction's velocity: the median of its group's letters' (those grouped).
        for b in 0..bands.len() {
            joins.junctions.push(
                (0..centres.len())
                    .map(|g| {
                        let members = basis.iter().filter(|&&i| groups[i] == g);
                        let (vx, vy): (Vec<f64>, Vec<f64>) = members
                            .map(|&i| (entered[i].2[b][0], entered[i].2[b][1]))
                            .unzip();
                        Junction {
                            point: [0.0, bands[b].0],
                            velocity: [median(vx), median(vy)],
                        }
                    })
                    .collect(),
            );
        }
        for ((n, from, _), group) in entered.into_iter().zip(groups) {
            joins.entries.insert(n, Entry { group, bands: from });
        }
        // Every letter that leaves near a band's junction leaves at the nearest.
        for &(c, _, exit) in &letters {
            let advance = set.glyphs[&c].advance;
            let nearest = (0..bands.len())
                .map(|b| (b, distance(exit, [advance, bands[b].0])))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((b, d)) = nearest
                && d <= JOIN_DISTANCE * em
            {
                joins.exits.insert(c, b);
            }
        }
        Ok(joins)
    }

    /// Whether the set joins nothing.
    pub fn is_empty(&self) -> bool {
        self.junctions.is_empty()
    }

    /// The number of groups of entered letters.
    pub fn groups(&self) -> usize {
        self.junctions.first().map_or(0, Vec::len)
    }

    /// The junction of a form's entry (`entry`: true) or exit, `None` when the form does not
    /// join there or the joins do not hold it.
    pub fn junction(&self, form: Form, entry: bool) -> Option<Junction> {
        if entry {
            let group = self.entries.get(&form.letter)?.group;
            self.junctions.get(form.entry?)?.get(group).copied()
        } else {
            let band = *self.exits.get(&form.last())?;
            self.junctions.get(band)?.get(form.exit?).copied()
        }
    }

    /// The forms of `letter`: written alone first, then from rest into each group (word
    /// initial), from each band it can be entered from to rest (final) and from each such band
    /// into each group (medial), those that apply.
    pub fn forms(&self, letter: char) -> Vec<Form> {
        self.forms_of(letter, None)
    }

    /// The forms of `letter`, or of the ligature of `letter` and `next`, as [`FontJoins::forms`]:
    /// entered as its first letter is, leaving as its last does.
    pub fn forms_of(&self, letter: char, next: Option<char>) -> Vec<Form> {
        let last = next.unwrap_or(letter);
        let exits: Vec<usize> = if self.exits.contains_key(&last) {
            (0..self.groups()).collect()
        } else {
            Vec::new()
        };
        let bands = self.entries.get(&letter).map_or(&[][..], |e| &e.bands);
        let form = |entry, exit| Form {
            letter,
            next,
            entry,
            exit,
        };
        let mut forms = vec![form(None, None)];
        forms.extend(exits.iter().map(|&g| form(None, Some(g))));
        forms.extend(bands.iter().map(|&b| form(Some(b), None)));
        for &b in bands {
            forms.extend(exits.iter().map(|&g| form(Some(b), Some(g))));
        }
        forms
    }

    /// The strokes of `form` with how each starts and ends: its letters' strokes as `set`
    /// writes them in a word (`join`), then the delayed ones; the first main stroke starts from
    /// the entry junction and the last ends in the exit junction.
    ///
    /// From the entry junction the pen heads for the first letter's entry point as it would
    /// from the letter before in a word (a target there, for the time of the join, unless it is
    /// within [`MERGE_GAP`]); after the last target it heads for the exit junction the same way.
    pub fn form_strokes(
        &self,
        set: &GlyphSet,
        join: Join,
        form: Form,
    ) -> Result<Vec<(WordStroke, StrokeEnds)>> {
        let em = set.units_per_em;
        let letters = form.letters();
        let plan = word_plan(set, &letters, join, 0.0)?;
        let advance = plan.advance;
        let mut strokes: Vec<(WordStroke, StrokeEnds)> = plan
            .strokes
            .into_iter()
            .map(|s| (s, StrokeEnds::default()))
            .collect();
        let main: Vec<usize> = (0..strokes.len())
            .filter(|&i| strokes[i].0.plan.kind == StrokeKind::Main)
            .collect();
        let junction = |entry: bool| -> Result<Junction> {
            self.junction(form, entry).ok_or_else(|| Error::Option {
                name: "form",
                reason: format!("{form:?} has no junction to join"),
            })
        };
        if form.entry.is_some() {
            let junction = junction(true)?;
            let &first = main.first().ok_or_else(|| no_stroke(form.letter))?;
            let (stroke, ends) = &mut strokes[first];
            let plan = &mut stroke.plan;
            let gap = distance(junction.point, plan.entry.point) / em;
            if gap > MERGE_GAP {
                let like = plan.targets[0].clone();
                plan.targets.insert(
                    0,
                    Target {
                        mean: plan.entry.point,
                        duration: join_time(set, gap),
                        velocity: None,
                        ..like
                    },
                );
                stroke.target_letters.insert(0, 0);
            }
            plan.entry = Anchor {
                point: junction.point,
                tangent: unit(junction.velocity),
            };
            ends.start_velocity = junction.velocity;
        }
        if form.exit.is_some() {
            let junction = junction(false)?.shifted(advance);
            let &last = main.last().ok_or_else(|| no_stroke(form.letter))?;
            let (stroke, ends) = &mut strokes[last];
            let plan = &mut stroke.plan;
            let end = plan
                .targets
                .last()
                .cloned()
                .ok_or_else(|| no_stroke(form.letter))?;
            let gap = distance(end.mean, junction.point) / em;
            if gap > MERGE_GAP {
                plan.targets.push(Target {
                    mean: junction.point,
                    duration: join_time(set, gap),
                    velocity: None,
                    ..end
                });
                stroke.target_letters.push(letters.len() - 1);
            }
            plan.exit = Anchor {
                point: junction.point,
                tangent: unit(junction.velocity),
            };
            ends.end = Some(junction);
        }
        Ok(strokes)
    }

    /// The movement of each pair of `candidates` as the set writes it (one pen-down stroke
    /// from rest to rest) against the concatenation of the first letter's initial form and the
    /// second's final form: how far apart they lie and how often each crosses itself. Pairs
    /// that are not two letters of the set that join (the first leaving, the second entered
    /// from its band, one stroke in a word) are left out.
    pub fn pair_movements(
        &self,
        set: &GlyphSet,
        candidates: &[(char, char)],
    ) -> Result<Vec<PairMovement>> {
        let em = set.units_per_em;
        let main_motion =
            |stroke: &(WordStroke, StrokeEnds), letter: char| -> Result<Vec<kurbo::Point>> {
                let motion = crate::solve::stroke_problem_with_ends(
                    &stroke.0.plan,
                    &set.dynamics,
                    em,
                    1.0,
                    &stroke.1,
                )
                .and_then(|p| p.mean())
                .map_err(|error| Error::Solver {
                    glyph: letter,
                    stroke: 0,
                    error,
                })?;
                Ok(motion.points())
            };
        let mut out = Vec::new();
        for &(a, b) in candidates {
            let (Some(&band), Some(entry)) = (self.exits.get(&a), self.entries.get(&b)) else {
                continue;
            };
            if !entry.bands.contains(&band) {
                continue;
            }
            let Some(body) = pair_stroke(set, a, b)? else {
                continue;
            };
            let joined = main_motion(&(body, StrokeEnds::default()), a)?;
            let first = Form {
                exit: Some(entry.group),
                ..Form::plain(a)
            };
            let second = Form {
                entry: Some(band),
                ..Form::plain(b)
            };
            let main = |strokes: Vec<(WordStroke, StrokeEnds)>, last: bool| {
                let mut main = strokes
                    .into_iter()
                    .filter(|s| s.0.plan.kind == StrokeKind::Main);
                if last { main.next_back() } else { main.next() }
            };
            let (Some(left), Some(right)) = (
                main(self.form_strokes(set, Join::Auto, first)?, true),
                main(self.form_strokes(set, Join::Auto, second)?, false),
            ) else {
                continue;
            };
            let shift =
                set.glyphs[&a].advance + set.glyphs[&a].kerning.get(&b).copied().unwrap_or(0.0);
            let mut concatenated = main_motion(&left, a)?;
            concatenated.extend(
                main_motion(&right, b)?
                    .into_iter()
                    .map(|p| kurbo::Point::new(p.x + shift, p.y)),
            );
            out.push(PairMovement {
                pair: (a, b),
                deviation: crate::measure::hausdorff(&joined, &concatenated) / em,
                joined_crossings: crate::measure::self_crossings(&joined),
                form_crossings: crate::measure::self_crossings(&concatenated),
            });
        }
        Ok(out)
    }
}

fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// The index of the centre nearest to `p`.
fn nearest(p: &[f64], centres: &[Vec<f64>]) -> usize {
    (0..centres.len())
        .min_by(|&a, &b| distance2(p, &centres[a]).total_cmp(&distance2(p, &centres[b])))
        .unwrap_or(0)
}

/// The centres of Lloyd's k-means of `points` into at most `k` groups, seeded by farthest
/// points from the first (deterministic), slowest (smallest norm) first.
fn k_means(points: &[Vec<f64>], k: usize) -> Vec<Vec<f64>> {
    let mut centres: Vec<Vec<f64>> = points.first().cloned().into_iter().collect();
    while centres.len() < k.min(points.len()) {
        let gap = |p: &Vec<f64>| distance2(p, &centres[nearest(p, &centres)]);
        match points.iter().max_by(|a, b| gap(a).total_cmp(&gap(b))) {
            Some(p) if gap(p) > 0.0 => centres.push(p.clone()),
            _ => break,
        }
    }
    let mut groups: Vec<usize> = Vec::new();
    for _ in 0..100 {
        let next: Vec<usize> = points.iter().map(|p| nearest(p, &centres)).collect();
        if next == groups {
            break;
        }
        groups = next;
        for (g, centre) in centres.iter_mut().enumerate() {
            let members: Vec<&Vec<f64>> = points
                .iter()
                .zip(&groups)
                .filter(|(_, h)| **h == g)
                .map(|(p, _)| p)
                .collect();
            if members.is_empty() {
                continue;
            }
            for (i, c) in centre.iter_mut().enumerate() {
                *c = members.iter().map(|m| m[i]).sum::<f64>() / members.len() as f64;
            }
        }
    }
    let norm = |c: &Vec<f64>| c.iter().map(|v| v * v).sum::<f64>();
    centres.sort_by(|a, b| norm(a).total_cmp(&norm(b)));
    centres
}

/// The stroke of the word `a b` (as the set writes it) that draws both letters, if one does.
fn pair_stroke(set: &GlyphSet, a: char, b: char) -> Result<Option<WordStroke>> {
    let plan = word_plan(set, &[a, b], Join::Auto, 0.0)?;
    Ok(plan
        .strokes
        .into_iter()
        .find(|s| s.letters.contains(&0) && s.letters.contains(&1)))
}

/// The pen's velocity where the mean movement of the word `c next` passes closest to the
/// junction at the end of `c` (height `y`), while it follows the last target of `c` or the
/// first of `next`; font units per second. `None` when the two are not one stroke.
pub(crate) fn join_velocity(
    set: &GlyphSet,
    c: char,
    next: char,
    y: f64,
) -> Result<Option<[f64; 2]>> {
    let Some(body) = pair_stroke(set, c, next)? else {
        return Ok(None);
    };
    let problem = stroke_problem(&body.plan, &set.dynamics, set.units_per_em, 1.0);
    let solver = |error| Error::Solver {
        glyph: c,
        stroke: 0,
        error,
    };
    let problem = problem.map_err(solver)?;
    let motion = problem.mean().map_err(solver)?;
    // The steps of the last target of `c` and the first of `next`.
    let Some(first) = body.target_letters.iter().position(|&l| l == 1) else {
        return Ok(None);
    };
    let bounds = &problem.boundaries;
    let steps = bounds[first.saturating_sub(1)]..bounds[(first + 1).min(bounds.len() - 1)];
    let at = [set.glyphs[&c].advance, y];
    let nearest = steps.min_by(|&a, &b| {
        distance(motion.positions[a], at).total_cmp(&distance(motion.positions[b], at))
    });
    Ok(nearest.map(|i| motion.velocities[i]))
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        return 0.0;
    }
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

impl Writer<'_> {
    /// Plans, problems and backward passes of `form` at smoothness level `level`
    /// ([`FontJoins::form_strokes`]).
    pub fn prepare_form(&self, joins: &FontJoins, form: Form, level: i32) -> Result<PreparedWord> {
        let strokes = joins.form_strokes(self.layout().set(), self.options().join, form)?;
        self.prepare_strokes(form.letter, strokes, level)
    }

    /// Variants `variants` of every form of `forms`, in parallel, at the origin: `result[v][f]`
    /// holds the strokes of form `f` in variant `variants.start + v`, in mm on the page with
    /// the baseline at 0 (see [`Writer::write_block`]).
    pub fn write_forms(
        &self,
        joins: &FontJoins,
        forms: &[Form],
        variants: std::ops::Range<u64>,
    ) -> Result<Vec<Vec<Vec<InkStroke>>>> {
        let slots: Vec<WordSlot> = forms
            .iter()
            .enumerate()
            .map(|(i, form)| WordSlot {
                chars: form.letters(),
                x: 0.0,
                baseline: 0.0,
                line_start: 0.0,
                line: 0,
                page: 0,
                index: i as u64,
            })
            .collect();
        let key = |slot: &WordSlot| forms[slot.index as usize];
        self.write_keyed(&slots, variants, key, |form, level| {
            self.prepare_form(joins, form, level)
                .map(std::sync::Arc::new)
        })
    }
}

fn no_stroke(letter: char) -> Error {
    Error::Option {
        name: "form",
        reason: format!("{letter:?} has no main stroke to join"),
    }
}

fn unit(v: [f64; 2]) -> [f64; 2] {
    let n = ductus_maths::hypot(v[0], v[1]);
    if n > 0.0 {
        [v[0] / n, v[1] / n]
    } else {
        [1.0, 0.0]
    }
}
