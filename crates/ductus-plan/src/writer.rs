//! Handwriting on the page: laid-out words → pen movements in millimetres, many seeded variants.
//!
//! Each word is one [`word_plan`] (letters joined by concatenation, delayed strokes after the
//! body); each of its strokes one minimal-intervention problem whose backward pass is computed
//! once per word and smoothness level and shared by every variant and every occurrence of the
//! word: a variant only moves target means (letter spacing, Fig. 8 perturbations) — a new
//! feed-forward through the same gains, `O(N)` — and draws its own noise (the exact sampler).
//! Baseline, size and slant are applied to the movement on the page.
//!
//! Every draw comes from a stream named by the seed, the variant and the word's or line's index
//! in the text ([`ductus_mpc::seeded_rng`]), so a variant is a pure function of (text, options,
//! seed, variant index), whatever the number of threads.

use std::collections::HashMap;
use std::ops::Range;
use std::sync::{Arc, Mutex, PoisonError};

use ductus_ink::{Affine, map_covariance, map_point, map_vector};
use ductus_mpc::{DuctusRng, Riccati, Trajectory, seeded_rng};
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

use crate::hand::Variation;
use crate::layout::{Layout, paragraphs};
use crate::model::{Dynamics, StrokeKind, Target};
use crate::solve::{StrokeEnds, StrokeProblem, stroke_problem_with_ends};
use crate::word::{Join, WordStroke, word_plan};
use crate::{Error, Result};

/// Smoothness levels per standard deviation: a variant's smoothness is drawn from a normal law
/// and rounded to a level, so that the backward passes of a word are shared by every variant
/// with the same level (at most `4 · LEVELS_PER_SD + 1` of them).
pub const LEVELS_PER_SD: f64 = 2.0;

/// Smoothness draws are clamped to this many standard deviations.
const LEVEL_CLAMP: f64 = 2.0;

/// How many smoothness levels there are: `2 · LEVEL_CLAMP · LEVELS_PER_SD + 1`.
pub const LEVELS: u64 = 9;

/// Correlation time of the target perturbations, seconds of the plans' own timing (whatever the
/// tempo): about three sub-movements, so that
/// neighbouring targets move partly together (a letter bends rather than kinks) while each target
/// still moves its own sub-movement.
pub const PERTURBATION_TIME: f64 = 0.15;

/// Slowest tempo accepted: a quarter of the plans' own pace.
pub const MIN_TEMPO: f64 = 0.25;

/// Fastest tempo accepted: four times the plans' own pace (at the default 5 ms steps a
/// sub-movement is then only a couple of steps long).
pub const MAX_TEMPO: f64 = 4.0;

/// Largest standard deviation (em) along an ellipse used for its mean's perturbation. The long
/// ellipses of straight runs (0.2 em by default) let the pen pass without slowing down; moved by
/// their full spread, their means would leave the ends of short strokes and pull the pen past
/// them (a tail, then a retrace).
pub const ALONG_LIMIT: f64 = 0.05;

/// Stream names of [`seeded_rng`] paths: `[variant, stream, index]`.
const HAND_STREAM: u64 = 0;
const LINE_STREAM: u64 = 1;
const WORD_STREAM: u64 = 2;

/// How words are written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WriteOptions {
    /// Which strokes of a word are joined.
    pub join: Join,
    /// The spread of every source of variability.
    pub variation: Variation,
    /// The user's seed.
    pub seed: u64,
    /// Writing speed relative to the plans' own timing: the movement is the plans' own, on a
    /// clock running `tempo` times faster — every duration divided by it, velocities multiplied
    /// by it, accelerations by its square, samples `dt / tempo` apart. This is the plan solved
    /// with every duration and the sub-movement time of eq. 10 divided by `tempo` (the control
    /// weight then follows the timing) on a time step divided by it too, so the letters keep
    /// exactly their shape and smoothness. Between [`MIN_TEMPO`] and [`MAX_TEMPO`].
    pub tempo: f64,
}

impl Default for WriteOptions {
    fn default() -> Self {
        Self {
            join: Join::Auto,
            variation: Variation::default(),
            seed: 0,
            tempo: 1.0,
        }
    }
}

/// One word to write and its place on the page (mm, x right, y down).
#[derive(Clone, Debug, PartialEq)]
pub struct WordSlot {
    /// Its characters (all in the set).
    pub chars: Vec<char>,
    /// Page x of its first letter's origin, mm.
    pub x: f64,
    /// Page y of its baseline, mm.
    pub baseline: f64,
    /// Page x where its line starts, mm (the baseline drifts from there).
    pub line_start: f64,
    /// Index of its line in the text (names the line's random stream).
    pub line: u64,
    /// Index of its page (0 when the text is on one page).
    pub page: u64,
    /// Index of the word in the text (names the word's random stream).
    pub index: u64,
}

pub use ductus_ink::{InkStroke, PageTarget};

/// What is drawn once per variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hand {
    /// Slant added to the layout's, degrees.
    pub slant: f64,
    /// Size factor.
    pub size: f64,
    /// Smoothness level (`d · exp(smoothness · level / LEVELS_PER_SD)`).
    pub level: i32,
}

/// The strokes of one word under one smoothness level: plans, problems and backward passes.
#[derive(Debug)]
pub struct PreparedWord {
    strokes: Vec<PreparedStroke>,
}

impl PreparedWord {
    /// The time steps of its strokes' problems: what its memory grows with.
    fn steps(&self) -> usize {
        self.strokes.iter().map(|s| s.problem.problem.steps()).sum()
    }
}

#[derive(Debug)]
struct PreparedStroke {
    stroke: WordStroke,
    problem: StrokeProblem,
    riccati: Riccati,
    /// The sampler's covariance scale at variability 1: `J*/(D·N)`.
    sigma: f64,
    /// Principal axes of the targets' covariances (font units): `[cos θ, sin θ, a, b]`.
    axes: Vec<[f64; 4]>,
    /// Correlation of each target's perturbation with the previous one's:
    /// `exp(−duration / PERTURBATION_TIME)`.
    correlation: Vec<f64>,
}

/// A layout and writing options: writes words and blocks of words.
#[derive(Clone, Debug)]
pub struct Writer<'a> {
    layout: Layout<'a>,
    options: WriteOptions,
    /// Where prepared words are kept from one writing to the next, if anywhere.
    cache: Option<&'a WordCache>,
}

/// Most words a [`WordCache`] keeps; beyond, the least recently used go.
pub const MAX_CACHED_WORDS: usize = 4096;

/// Most time steps of the words a [`WordCache`] keeps (their problems and backward passes take
/// about 500 bytes a step, measured): 180 000 steps are about 90 MB, some 400 words of five
/// letters. Beyond, the least recently used go.
pub const MAX_CACHED_STEPS: usize = 180_000;

/// Most words a [`WordCache`] counts the sightings of before it starts counting again.
const MAX_COUNTED_WORDS: usize = 65_536;

/// Prepared words kept from one writing to the next — an editor's preview line written again
/// after each edit, a book's common words from one chunk to the next — so that a word is
/// prepared (planned, its problems built and its backward passes run) only when it is not here
/// yet: the bytes written are the same either way.
///
/// It keeps at most [`MAX_CACHED_WORDS`] words of [`MAX_CACHED_STEPS`] time steps in all,
/// dropping the least recently used. A cache holds the words of one set under one kind of
/// writer (the set's name and dynamics, the join distance, letter spacing and smoothness
/// spread); a writer of another kind empties it first. When a glyph of the set changes,
/// [`WordCache::forget`] its words.
#[derive(Debug)]
pub struct WordCache {
    inner: Mutex<CacheInner>,
    /// A word is kept once it has been prepared this many times (1: at once).
    admit_after: u32,
}

impl Default for WordCache {
    fn default() -> Self {
        Self::new()
    }
}

type CacheKey = (Vec<char>, i32);

#[derive(Debug, Default)]
struct CacheInner {
    kind: Option<CacheKind>,
    /// Each word, and when it was last used.
    words: HashMap<CacheKey, (Arc<PreparedWord>, u64)>,
    /// The words by when they were last used, oldest first.
    by_use: std::collections::BTreeMap<u64, CacheKey>,
    /// The time steps of `words`' problems together.
    steps: usize,
    /// The clock of `by_use`.
    clock: u64,
    /// How many times each word not kept has been prepared.
    seen: HashMap<CacheKey, u32>,
}

/// What a prepared word depends on besides its letters and smoothness level.
#[derive(Clone, Debug, PartialEq)]
struct CacheKind {
    set: String,
    numbers: Vec<u64>,
}

impl CacheInner {
    fn clear(&mut self) {
        self.words.clear();
        self.by_use.clear();
        self.seen.clear();
        self.steps = 0;
    }

    /// Drops the least recently used word.
    fn drop_oldest(&mut self) {
        if let Some((_, key)) = self.by_use.pop_first()
            && let Some((word, _)) = self.words.remove(&key)
        {
            self.steps -= word.steps();
        }
    }
}

impl WordCache {
    /// An empty cache that keeps every word it prepares (an editor's: each preview writes the
    /// same line again).
    pub fn new() -> Self {
        Self {
            inner: Mutex::default(),
            admit_after: 1,
        }
    }

    /// An empty cache for a long text: it keeps a word once it has been prepared twice, so
    /// that the words a text uses once do not push out those it uses all the time (a book's
    /// 500 commonest words are two thirds of it).
    pub fn for_text() -> Self {
        Self {
            inner: Mutex::default(),
            admit_after: 2,
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, CacheInner> {
        // A panic elsewhere cannot leave the map half-written: inserts and removals are whole.
        self.inner.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Forgets every word that holds `c` (its glyph changed).
    pub fn forget(&self, c: char) {
        let mut inner = self.lock();
        let CacheInner {
            words,
            by_use,
            steps,
            seen,
            ..
        } = &mut *inner;
        words.retain(|(word, _), (prepared, used)| {
            let keep = !word.contains(&c);
            if !keep {
                by_use.remove(used);
                *steps -= prepared.steps();
            }
            keep
        });
        seen.retain(|(word, _), _| !word.contains(&c));
    }

    /// How many prepared words (per smoothness level) it holds.
    pub fn len(&self) -> usize {
        self.lock().words.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The prepared `word` at `level` for a writer of `kind`, prepared by `prepare` when it is
    /// not here (outside the lock: words prepare in parallel).
    fn get_or_prepare(
        &self,
        kind: &CacheKind,
        word: &[char],
        level: i32,
        prepare: impl FnOnce() -> Result<PreparedWord>,
    ) -> Result<Arc<PreparedWord>> {
        let key = (word.to_vec(), level);
        {
            let mut inner = self.lock();
            if inner.kind.as_ref() != Some(kind) {
                inner.kind = Some(kind.clone());
                inner.clear();
            }
            inner.clock += 1;
            let now = inner.clock;
            let CacheInner { words, by_use, .. } = &mut *inner;
            if let Some((found, used)) = words.get_mut(&key) {
                by_use.remove(used);
                *used = now;
                by_use.insert(now, key);
                return Ok(Arc::clone(found));
            }
        }
        let prepared = Arc::new(prepare()?);
        let mut inner = self.lock();
        if inner.kind.as_ref() != Some(kind) || inner.words.contains_key(&key) {
            return Ok(prepared);
        }
        if inner.seen.len() >= MAX_COUNTED_WORDS {
            inner.seen.clear();
        }
        let seen = inner.seen.entry(key.clone()).or_insert(0);
        *seen += 1;
        if *seen < self.admit_after {
            return Ok(prepared);
        }
        inner.seen.remove(&key);
        let steps = prepared.steps();
        while !inner.words.is_empty()
            && (inner.words.len() >= MAX_CACHED_WORDS || inner.steps + steps > MAX_CACHED_STEPS)
        {
            inner.drop_oldest();
        }
        if steps <= MAX_CACHED_STEPS {
            inner.clock += 1;
            let now = inner.clock;
            inner.by_use.insert(now, key.clone());
            inner.words.insert(key, (Arc::clone(&prepared), now));
            inner.steps += steps;
        }
        Ok(prepared)
    }
}

impl<'a> Writer<'a> {
    /// Checks the options and prepares the writer.
    pub fn new(layout: Layout<'a>, mut options: WriteOptions) -> Result<Self> {
        options.variation.validate()?;
        if let Join::Within(limit) = options.join
            && !(limit.is_finite() && limit >= 0.0)
        {
            return Err(Error::Option {
                name: "join distance",
                reason: format!("must be finite and non-negative, found {limit}"),
            });
        }
        if !(options.tempo.is_finite() && (MIN_TEMPO..=MAX_TEMPO).contains(&options.tempo)) {
            return Err(Error::Option {
                name: "tempo",
                reason: format!(
                    "must be between {MIN_TEMPO} and {MAX_TEMPO}, found {}",
                    options.tempo
                ),
            });
        }
        // Resolved once for the set rather than for every word.
        if options.join == Join::Auto {
            options.join = Join::Within(crate::word::auto_join_distance(layout.set()));
        }
        Ok(Self {
            layout,
            options,
            cache: None,
        })
    }

    /// The writer keeping its prepared words in `cache` (and taking them from it): see
    /// [`WordCache`].
    pub fn with_cache(mut self, cache: &'a WordCache) -> Self {
        self.cache = Some(cache);
        self
    }

    /// The cache it keeps its prepared words in, if any ([`Writer::with_cache`]).
    pub(crate) fn cache(&self) -> Option<&'a WordCache> {
        self.cache
    }

    /// What this writer's prepared words depend on besides their letters and levels.
    fn cache_kind(&self) -> CacheKind {
        let set = self.layout.set();
        let d = &set.dynamics;
        let join = match self.options.join {
            Join::Auto => [0, 0],
            Join::Always => [1, 0],
            Join::Never => [2, 0],
            Join::Within(limit) => [3, limit.to_bits()],
        };
        let mut numbers = join.to_vec();
        numbers.extend([
            self.layout.letter_spacing().to_bits(),
            self.options.variation.smoothness.to_bits(),
            set.units_per_em.to_bits(),
            d.order as u64,
            d.dt.to_bits(),
            d.max_displacement.to_bits(),
            d.segment_time.to_bits(),
        ]);
        CacheKind {
            set: set.name.clone(),
            numbers,
        }
    }

    /// The layout.
    pub fn layout(&self) -> &Layout<'a> {
        &self.layout
    }

    /// The options.
    pub fn options(&self) -> &WriteOptions {
        &self.options
    }

    /// The draws of variant `variant`.
    pub fn hand(&self, variant: u64) -> Hand {
        let v = &self.options.variation;
        let mut rng = seeded_rng(self.options.seed, &[variant, HAND_STREAM]);
        let slant = v.slant * normal(&mut rng);
        let size = ductus_maths::exp(v.size * normal(&mut rng));
        let z = normal(&mut rng).clamp(-LEVEL_CLAMP, LEVEL_CLAMP);
        let level = if v.smoothness > 0.0 {
            (z * LEVELS_PER_SD).round() as i32
        } else {
            0
        };
        Hand { slant, size, level }
    }

    /// The dynamics of smoothness level `level`.
    fn dynamics(&self, level: i32) -> Dynamics {
        let mut dynamics = self.layout.set().dynamics.clone();
        let factor =
            ductus_maths::exp(self.options.variation.smoothness * f64::from(level) / LEVELS_PER_SD);
        dynamics.max_displacement *= factor;
        dynamics
    }

    /// Plans, problems and backward passes of `word` at smoothness level `level`.
    pub fn prepare(&self, word: &[char], level: i32) -> Result<PreparedWord> {
        let set = self.layout.set();
        let plan = word_plan(set, word, self.options.join, self.layout.letter_spacing())?;
        let strokes = plan
            .strokes
            .into_iter()
            .map(|s| (s, StrokeEnds::default()))
            .collect();
        self.prepare_strokes(word.first().copied().unwrap_or('\0'), strokes, level)
    }

    /// Problems and backward passes of `strokes` (each with how it starts and ends) at
    /// smoothness level `level`; solver errors name `glyph`.
    pub(crate) fn prepare_strokes(
        &self,
        glyph: char,
        strokes: Vec<(WordStroke, StrokeEnds)>,
        level: i32,
    ) -> Result<PreparedWord> {
        let set = self.layout.set();
        let dynamics = self.dynamics(level);
        let solver = |stroke: usize, error: ductus_mpc::Error| Error::Solver {
            glyph,
            stroke,
            error,
        };
        let mut prepared = Vec::with_capacity(strokes.len());
        for (i, (stroke, ends)) in strokes.into_iter().enumerate() {
            let problem =
                stroke_problem_with_ends(&stroke.plan, &dynamics, set.units_per_em, 1.0, &ends)
                    .map_err(|e| solver(i, e))?;
            let riccati = Riccati::new(&problem.problem).map_err(|e| solver(i, e))?;
            let steps = problem.problem.steps() as f64;
            let sigma = (riccati.optimal_cost() / (2.0 * steps)).max(0.0);
            let axes = stroke.plan.targets.iter().map(principal_axes).collect();
            let correlation = stroke
                .plan
                .targets
                .iter()
                .map(|t| ductus_maths::exp(-t.duration / PERTURBATION_TIME))
                .collect();
            prepared.push(PreparedStroke {
                stroke,
                problem,
                riccati,
                sigma,
                axes,
                correlation,
            });
        }
        Ok(PreparedWord { strokes: prepared })
    }

    /// Variant `variant` (with hand `hand`) of the word in `slot`, prepared at `hand.level`.
    pub fn write_word(
        &self,
        prepared: &PreparedWord,
        slot: &WordSlot,
        variant: u64,
        hand: &Hand,
    ) -> Result<Vec<InkStroke>> {
        let v = &self.options.variation;
        let layout = &self.layout;
        let em = layout.set().units_per_em;
        let seed = self.options.seed;
        let mut line_rng = seeded_rng(seed, &[variant, LINE_STREAM, slot.line]);
        let drift = ductus_maths::tan((v.drift * normal(&mut line_rng)).to_radians());
        let line_slant = 0.5 * v.slant * normal(&mut line_rng);
        let mut rng = seeded_rng(seed, &[variant, WORD_STREAM, slot.index]);
        let baseline = slot.baseline + v.baseline * layout.x_height() * normal(&mut rng);
        let size = hand.size * (1.0 + 0.5 * v.size * normal(&mut rng)).max(0.5);
        let origin = slot.x + v.spacing * layout.em() * normal(&mut rng);
        // Letter spacing: the offset of each letter from its nominal place, font units.
        let mut shifts = vec![0.0; slot.chars.len()];
        for i in 1..shifts.len() {
            shifts[i] = shifts[i - 1] + v.spacing * em * normal(&mut rng);
        }
        let slant =
            ductus_maths::tan((layout.options().slant + hand.slant + line_slant).to_radians());
        let scale = layout.scale() * size;
        // The page transform, one affine map from font units to mm on the page: scaled,
        // slanted, y down, on the word's drifting baseline. Points take all of it, derivatives
        // its linear part, covariances A Σ Aᵀ; the solver's movement is in ems (`page`).
        let in_font = Affine::new([
            scale,
            drift * scale,
            scale * slant,
            drift * scale * slant - scale,
            origin,
            baseline + drift * (origin - slot.line_start),
        ]);
        let page = in_font * Affine::scale(em);
        let mut out = Vec::with_capacity(prepared.strokes.len());
        for (i, prepared) in prepared.strokes.iter().enumerate() {
            let plan = &prepared.stroke.plan;
            // Perturbations in each ellipse's frame, correlated from one target to the next
            // (an AR(1) process in time): the shape bends smoothly instead of kinking at every
            // target.
            let mut z = [normal(&mut rng), normal(&mut rng)];
            let means: Vec<[f64; 2]> = plan
                .targets
                .iter()
                .enumerate()
                .map(|(t, target)| {
                    let rho = prepared.correlation[t];
                    if t > 0 {
                        let fresh = (1.0 - rho * rho).sqrt();
                        z = [
                            rho * z[0] + fresh * normal(&mut rng),
                            rho * z[1] + fresh * normal(&mut rng),
                        ];
                    }
                    let [c, s, a, b] = prepared.axes[t];
                    let a = a.min(ALONG_LIMIT * em);
                    let (along, across) = (v.targets * a * z[0], v.targets * b * z[1]);
                    let letter = prepared.stroke.target_letters[t];
                    let shift = shifts.get(letter).copied().unwrap_or(0.0);
                    [
                        target.mean[0] + shift + c * along - s * across,
                        target.mean[1] + s * along + c * across,
                    ]
                })
                .collect();
            // The pen goes down where the stroke's first letter has moved to.
            let first = prepared.stroke.letters.first().copied().unwrap_or(0);
            let entry = [
                plan.entry.point[0] + shifts.get(first).copied().unwrap_or(0.0),
                plan.entry.point[1],
            ];
            let (linear, start) = prepared.problem.moved_references(plan, entry, &means, 1.0);
            let solver = |error| Error::Solver {
                glyph: slot.chars.first().copied().unwrap_or('\0'),
                stroke: i,
                error,
            };
            let feedforward = prepared
                .riccati
                .feedforward(&linear, &start)
                .map_err(solver)?;
            let trajectory = prepared
                .riccati
                .sample_feedforward(&feedforward, v.sampling * prepared.sigma, &mut rng)
                .map_err(solver)?;
            let points = trajectory
                .positions()
                .map(|p| map_point(&page, p2(p)))
                .collect();
            // The tempo runs the clock faster: the same path, derivatives scaled.
            let tempo = self.options.tempo;
            let (mut velocities, mut accelerations) =
                derivatives(&trajectory, |d| map_vector(&page, p2(d)));
            if tempo != 1.0 {
                for v in &mut velocities {
                    *v = [v[0] * tempo, v[1] * tempo];
                }
                for a in &mut accelerations {
                    *a = [a[0] * tempo * tempo, a[1] * tempo * tempo];
                }
            }
            // The targets in font units (hence `in_font`), their spread as A Σ Aᵀ.
            let targets = plan
                .targets
                .iter()
                .zip(&means)
                .map(|(target, mean)| PageTarget {
                    mean: map_point(&in_font, *mean),
                    covariance: map_covariance(&in_font, target.covariance_matrix()),
                })
                .collect();
            out.push(InkStroke {
                points,
                velocities,
                accelerations,
                targets,
                dt: trajectory.dt() / tempo,
                delayed: plan.kind == StrokeKind::Delayed,
            });
        }
        Ok(out)
    }

    /// Variants `variants` of the words `words`, in parallel across variants and words:
    /// `result[v][w]` holds the strokes of word `w` in variant `variants.start + v`.
    ///
    /// Each distinct word is prepared once per smoothness level in use.
    pub fn write_block(
        &self,
        words: &[WordSlot],
        variants: Range<u64>,
    ) -> Result<Vec<Vec<Vec<InkStroke>>>> {
        self.write_block_in(words, variants, self.cache)
    }

    /// [`Writer::write_block`] keeping the prepared words in `cache` (when given) and taking
    /// them from it, whatever the writer's own: a stream of many blocks keeps a book's common
    /// words from one block to the next. The bytes are the same either way.
    pub fn write_block_in(
        &self,
        words: &[WordSlot],
        variants: Range<u64>,
        cache: Option<&WordCache>,
    ) -> Result<Vec<Vec<Vec<InkStroke>>>> {
        let kind = cache.map(|_| self.cache_kind());
        self.write_keyed(
            words,
            variants,
            |word| word.chars.as_slice(),
            |chars, level| match (cache, &kind) {
                (Some(cache), Some(kind)) => {
                    cache.get_or_prepare(kind, chars, level, || self.prepare(chars, level))
                }
                _ => self.prepare(chars, level).map(Arc::new),
            },
        )
    }

    /// [`Writer::write_block`] with each word prepared by `prepare` once per distinct
    /// (`key`, smoothness level) in use.
    pub(crate) fn write_keyed<'w, K>(
        &self,
        words: &'w [WordSlot],
        variants: Range<u64>,
        key: impl Fn(&'w WordSlot) -> K + Sync,
        prepare: impl Fn(K, i32) -> Result<Arc<PreparedWord>> + Sync,
    ) -> Result<Vec<Vec<Vec<InkStroke>>>>
    where
        K: Copy + Eq + std::hash::Hash + Send + Sync,
    {
        let hands: Vec<Hand> = variants.clone().map(|v| self.hand(v)).collect();
        // Each distinct (key, level), in order of first use, and where it is in `keys`.
        let mut keys: Vec<(K, i32)> = Vec::new();
        let mut index: HashMap<(K, i32), usize> = HashMap::new();
        for hand in &hands {
            for word in words {
                let k = (key(word), hand.level);
                index.entry(k).or_insert_with(|| {
                    keys.push(k);
                    keys.len() - 1
                });
            }
        }
        let prepared: Vec<Arc<PreparedWord>> = keys
            .par_iter()
            .map(|&(k, level)| prepare(k, level))
            .collect::<Result<_>>()?;
        let jobs: Vec<(usize, usize)> = (0..hands.len())
            .flat_map(|v| (0..words.len()).map(move |w| (v, w)))
            .collect();
        let written: Vec<Vec<InkStroke>> = jobs
            .par_iter()
            .map(|&(v, w)| {
                let hand = &hands[v];
                let word = &words[w];
                let prepared = &prepared[index[&(key(word), hand.level)]];
                self.write_word(prepared, word, variants.start + v as u64, hand)
            })
            .collect::<Result<_>>()?;
        let mut out: Vec<Vec<Vec<InkStroke>>> = Vec::with_capacity(hands.len());
        let mut written = written.into_iter();
        for _ in 0..hands.len() {
            out.push(written.by_ref().take(words.len()).collect());
        }
        Ok(out)
    }
}

/// The words of `text` placed on pages: lines from [`Layout::paragraph`] for each paragraph,
/// aligned within a block `block` mm wide whose left edge is at `left` and top at `top` (the
/// first baseline is one ascent lower), `lines_per_page` lines to a page (all on one page for
/// `None`), indices counted from 0. Lazy: a book streams through.
pub fn place<'t>(
    layout: &'t Layout<'t>,
    text: &'t str,
    left: f64,
    top: f64,
    block: f64,
    lines_per_page: Option<u64>,
) -> impl Iterator<Item = WordSlot> + 't {
    let align = layout.options().align;
    let first = top + layout.ascent();
    let line_height = layout.line_height();
    let per_page = lines_per_page.unwrap_or(u64::MAX).max(1);
    paragraphs(text)
        .flat_map(|p| layout.paragraph(p))
        .enumerate()
        .flat_map(move |(line, l)| {
            let line = line as u64;
            let start = left + l.offset(align, block);
            let baseline = first + (line % per_page) as f64 * line_height;
            l.words
                .into_iter()
                .map(move |w| (line, line / per_page, start, baseline, w))
        })
        .enumerate()
        .map(|(index, (line, page, start, baseline, w))| WordSlot {
            chars: w.chars,
            x: start + w.x,
            baseline,
            line_start: start,
            line,
            page,
            index: index as u64,
        })
}

/// The size of a text's layout: enough to size its page before writing it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Extent {
    /// Lines.
    pub lines: u64,
    /// Words.
    pub words: u64,
    /// The widest line, mm.
    pub widest: f64,
}

impl Extent {
    /// Measures `text` laid out by `layout` (one pass, nothing kept).
    pub fn of(layout: &Layout<'_>, text: &str) -> Self {
        let mut m = Extent::default();
        for paragraph in paragraphs(text) {
            for line in layout.paragraph(paragraph) {
                m.lines += 1;
                m.words += line.words.len() as u64;
                m.widest = m.widest.max(line.width);
            }
        }
        m
    }

    /// The width of the block lines align in: the wrap width, or the widest line if wider.
    pub fn block(&self, layout: &Layout<'_>) -> f64 {
        layout
            .options()
            .width
            .unwrap_or(self.widest)
            .max(self.widest)
    }

    /// Lines that fit on a page whose text block is `height` mm tall (at least one).
    pub fn lines_per_page(layout: &Layout<'_>, height: f64) -> u64 {
        let room = height - layout.ascent() - layout.descent();
        if room <= 0.0 {
            return 1;
        }
        (room / layout.line_height()).floor() as u64 + 1
    }

    /// Height from the block's top to the lowest descender of the last line, mm.
    pub fn height(&self, layout: &Layout<'_>) -> f64 {
        layout.ascent()
            + layout.descent()
            + self.lines.saturating_sub(1) as f64 * layout.line_height()
    }
}

/// A standard normal draw.
fn normal(rng: &mut DuctusRng) -> f64 {
    StandardNormal.sample(rng)
}

/// The principal axes `[cos θ, sin θ, a, b]` of a target's covariance: the ellipse as given,
/// or the eigenvectors and square-rooted eigenvalues of the matrix.
fn principal_axes(target: &Target) -> [f64; 4] {
    if let (Some(e), None) = (target.ellipse, target.covariance) {
        let (s, c) = ductus_maths::sin_cos(e.theta);
        return [c, s, e.a, e.b];
    }
    let (theta, a, b) = ductus_mpc::covariance_ellipse(target.covariance_matrix());
    let (s, c) = ductus_maths::sin_cos(theta);
    [c, s, a, b]
}

/// The velocities and accelerations of `trajectory`, each mapped by `linear`: the state's own
/// blocks where it has them (an integrator chain of order 2 for velocities, 3 for
/// accelerations), differences of the level below otherwise.
/// The first two coordinates of a state block, as a point of the plane.
fn p2(d: &[f64]) -> [f64; 2] {
    [d[0], d[1]]
}

fn derivatives(
    trajectory: &Trajectory,
    linear: impl Fn(&[f64]) -> [f64; 2],
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let n = trajectory.steps();
    let d = trajectory.position_dim();
    let block = |k: usize| -> Option<Vec<[f64; 2]>> {
        (trajectory.state_dim() >= (k + 1) * d).then(|| {
            (0..n)
                .map(|t| linear(&trajectory.state(t)[k * d..(k + 1) * d]))
                .collect()
        })
    };
    // Differences of the positions only for a first-order system, which has no velocity block.
    let velocities = block(1).unwrap_or_else(|| {
        let positions: Vec<[f64; 2]> = trajectory.positions().map(&linear).collect();
        differences(&positions, trajectory.dt())
    });
    let accelerations = block(2).unwrap_or_else(|| differences(&velocities, trajectory.dt()));
    (velocities, accelerations)
}

/// Central differences of `values` sampled every `dt` (one-sided at the ends; zeros for a
/// single sample).
fn differences(values: &[[f64; 2]], dt: f64) -> Vec<[f64; 2]> {
    let n = values.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if a == b {
                return [0.0; 2];
            }
            let span = (b - a) as f64 * dt;
            [
                (values[b][0] - values[a][0]) / span,
                (values[b][1] - values[a][1]) / span,
            ]
        })
        .collect()
}
