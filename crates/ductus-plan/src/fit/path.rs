//! One stroke prepared for fitting, and its candidate plans: targets at salient points, means by
//! least squares in two scenarios, the result measured against the source.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

use kurbo::{Point, Vec2};

use super::means::{Scenario, Stations};
use super::optimise::Timing;
use super::polyline::{Polyline, curvature, smooth_points, tangent};
use super::salient::salient_points;
use super::timing::{Clock, model_durations, slowness};
use super::{FitOptions, em_dynamics};
use crate::measure::PolylineIndex;
use crate::model::{Ellipse, Target};

/// Sample spacing along strokes, em.
const SPACING: f64 = 0.0025;

/// Spacing of the points of the source where a plan's distance to it is measured, em.
const PROBE_SPACING: f64 = 0.005;

/// Spacing of the stations where the fit compares the movement with the path, em: a station
/// every 2 % of the em is several per sub-movement (half as many as at 1 %, for a fifth less
/// fitting time and the same fidelity, `docs/performance.md`).
const STATION_SPACING: f64 = 0.02;

/// Standard deviation of the curvature smoothing (for the timing), em.
const CURVATURE_SMOOTHING: f64 = 0.01;

/// Weight of the stroke's last station in the fit, relative to all stations together: the pen
/// lifts there, so the stroke must end where its source does.
const END_WEIGHT: f64 = 0.25;

/// A target is at a corner where the smoothed path turns by more than this within
/// [`CORNER_REACH`] of it, radians (about 57°).
const CORNER_TURN: f64 = 1.0;

/// Half the length over which a corner's turn is measured, em.
const CORNER_REACH: f64 = 0.03;

/// The standard deviations of a target at a corner, relative to the others': a tighter target
/// keeps the corner. Without it the letters of Hershey scripts read 0.78 by OCR against the
/// source font's 0.82; with it 0.83 (`docs/legibility.md`).
const CORNER_TIGHTNESS: f64 = 0.7;

/// Length of the neighbours' movements in the joined scenario of the fit, em.
const CONTEXT_LENGTH: f64 = 0.15;

/// Solves a path remembers: the search asks again for plans it solved a few solves before (the
/// optimiser's last step measured as a candidate, the same insertion reached by two tries).
const MEMO_SIZE: usize = 16;

/// A scenario of a stroke's fit and its weight in the least squares of the means.
pub(crate) type Weighted = (Scenario, f64);

/// A stroke prepared for fitting, em units.
pub(crate) struct Path {
    /// Weight of the joined scenario in the fits (0: the glyph alone).
    pub(crate) context: f64,
    /// Equally spaced samples of the smoothed path.
    samples: Vec<Point>,
    /// Their spacing, em.
    spacing: f64,
    /// The slowness of each interval (the clock's shape).
    slowness: Vec<f64>,
    /// Arclengths of the stations.
    stations: Vec<f64>,
    /// The stations on the smoothed path.
    pub(crate) station_points: Vec<Point>,
    /// The path's unit tangent at each station.
    tangents: Vec<Vec2>,
    /// The smoothed path, indexed for distances.
    pub(crate) path_index: PolylineIndex,
    /// Points of the source every [`PROBE_SPACING`]: where a movement's distance to the source
    /// is measured.
    probes: Vec<Point>,
    /// Their arclengths.
    probe_arclengths: Vec<f64>,
    /// The source, indexed for distances.
    source_index: PolylineIndex,
    /// The latest solves, for plans asked for again.
    memo: RefCell<Memo>,
}

/// The movement of one plan: what the measures of a candidate and the optimiser's residuals use
/// of a solve.
pub(crate) struct Movement {
    /// The targets, em, their means fitted.
    pub(crate) targets: Vec<Target>,
    /// The positions of the glyph's part of the movement in each scenario, and the scenario's
    /// weight in the fit.
    pub(crate) scenarios: Vec<(Vec<Point>, f64)>,
}

/// One remembered solve: its plan, its movement (`None`: it could not be solved) and, once a
/// candidate was made of it, the candidate's deviation and worst place.
struct Solved {
    points: Vec<f64>,
    timing: Timing,
    movement: Option<Rc<Movement>>,
    measured: Option<(f64, f64)>,
}

/// The latest solves of a path, newest last, and the options they were made with. A solve is a
/// function of the plan's points and timing and of the options only, so a plan asked for again
/// with the same bits gets the same movement without solving it again.
#[derive(Default)]
struct Memo {
    options: Option<FitOptions>,
    entries: VecDeque<Solved>,
}

impl Memo {
    /// The remembered solve of `points` and `timing` with `options`, if any; forgets everything
    /// when the options changed.
    fn find(
        &mut self,
        points: &[f64],
        timing: &Timing,
        options: &FitOptions,
    ) -> Option<&mut Solved> {
        if self.options.as_ref() != Some(options) {
            self.options = Some(options.clone());
            self.entries.clear();
            return None;
        }
        self.entries
            .iter_mut()
            .rev()
            .find(|e| same_bits(&e.points, points) && same_timing(&e.timing, timing))
    }

    fn insert(&mut self, solved: Solved) {
        if self.entries.len() == MEMO_SIZE {
            self.entries.pop_front();
        }
        self.entries.push_back(solved);
    }
}

/// Whether two slices hold the same bits (an exact comparison: `-0.0` and `0.0` differ).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn same_timing(a: &Timing, b: &Timing) -> bool {
    same_bits(&a.durations, &b.durations)
        && a.along.to_bits() == b.along.to_bits()
        && a.across.to_bits() == b.across.to_bits()
}

/// One candidate plan of a stroke and how it fits.
#[derive(Clone, Debug)]
pub(crate) struct Candidate {
    /// Its timing and ellipses.
    pub(crate) timing: Timing,
    /// The targets, em, their means fitted.
    pub(crate) targets: Vec<Target>,
    /// Hausdorff distance between the regenerated mean and the source, em.
    pub(crate) deviation: f64,
    /// Where along the path (arclength, em) the movement misses the source most.
    pub(crate) worst_at: f64,
}

impl Path {
    /// The path of `line` smoothed with a Gaussian of `smoothing` em.
    pub(crate) fn new(line: &Polyline, smoothing: f64) -> Self {
        let length = line.length();
        let count = ((length / SPACING).ceil() as usize + 1).max(8);
        let raw = line.resample(count);
        let spacing = length / (count - 1) as f64;
        let samples = smooth_points(&raw, smoothing / spacing);
        let kappa = curvature(&samples, spacing, CURVATURE_SMOOTHING);
        let stations_count = ((length / STATION_SPACING).ceil() as usize).max(8);
        let stations: Vec<f64> = (0..=stations_count)
            .map(|i| length * i as f64 / stations_count as f64)
            .collect();
        // Stations index the samples by arclength along the source, as the clock does.
        let station_points = stations
            .iter()
            .map(|&s| {
                let x = (s / spacing).clamp(0.0, (samples.len() - 1) as f64);
                let k = (x.floor() as usize).min(samples.len() - 2);
                samples[k].lerp(samples[k + 1], x - k as f64)
            })
            .collect();
        let tangents = stations
            .iter()
            .map(|&s| tangent(&samples, ((s / spacing).round() as usize).min(count - 1)))
            .collect();
        let probes_count = ((length / PROBE_SPACING).ceil() as usize).max(2);
        let probe_arclengths: Vec<f64> = (0..=probes_count)
            .map(|i| length * i as f64 / probes_count as f64)
            .collect();
        let probes = probe_arclengths.iter().map(|&s| line.at(s)).collect();
        Self {
            context: 0.0,
            slowness: slowness(&kappa, spacing),
            path_index: PolylineIndex::new(&samples),
            samples,
            spacing,
            stations,
            station_points,
            tangents,
            probes,
            probe_arclengths,
            source_index: PolylineIndex::new(&line.points),
            memo: RefCell::default(),
        }
    }

    /// Total length, em.
    pub(crate) fn length(&self) -> f64 {
        self.spacing * (self.samples.len() - 1) as f64
    }

    /// The salient points for a removal threshold `relevance`.
    pub(crate) fn salient(&self, relevance: f64) -> Vec<f64> {
        salient_points(&self.samples, self.spacing, relevance)
    }

    /// The model's segment durations of salient points `points`.
    pub(crate) fn model_durations(&self, points: &[f64], options: &FitOptions) -> Vec<f64> {
        model_durations(points, options.segment_time)
    }

    /// The relevance of the salient point at `s` between those at `before` and `after`: its
    /// turning angle times the harmonic length of its two segments (chords of the smoothed
    /// path), as in the discrete curve evolution.
    pub(crate) fn relevance(&self, before: f64, s: f64, after: f64) -> f64 {
        let (a, b, c) = (self.at(before).0, self.at(s).0, self.at(after).0);
        let (u, v) = (b - a, c - b);
        let (l1, l2) = (u.hypot(), v.hypot());
        if l1 == 0.0 || l2 == 0.0 {
            return 0.0;
        }
        ductus_maths::atan2(u.cross(v), u.dot(v)).abs() * l1 * l2 / (l1 + l2)
    }

    /// How much the smoothed path turns within [`CORNER_REACH`] of arclength `s`, radians.
    fn turn_at(&self, s: f64) -> f64 {
        let (a, b) = (
            self.at((s - CORNER_REACH).max(0.0)),
            self.at((s + CORNER_REACH).min(self.length())),
        );
        let (u, v) = (a.1, b.1);
        ductus_maths::atan2(u.cross(v), u.dot(v)).abs()
    }

    fn at(&self, s: f64) -> (Point, Vec2) {
        let k = ((s / self.spacing).round() as usize).min(self.samples.len() - 1);
        (self.samples[k], tangent(&self.samples, k))
    }

    /// The targets of salient points `points` (the first is the start, where the pen rests, and
    /// has none) with `timing`, means at the points: target `i` is the aim of segment `i`, its
    /// ellipse along the path's tangent there.
    fn targets(&self, points: &[f64], timing: &Timing, options: &FitOptions) -> Vec<Target> {
        let last = points.len() - 1;
        points
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, &s)| {
                let (p, t) = self.at(s);
                let along = if i == last {
                    options.sigma_along
                } else {
                    options.sigma_along_straight
                };
                // Where the path turns sharply, a tighter target: the pen keeps the corner that
                // makes the letter (an r's shoulder, the point of a v) rather than rounding it.
                let k = if i != last && self.turn_at(s) > CORNER_TURN {
                    CORNER_TIGHTNESS
                } else {
                    1.0
                };
                Target {
                    mean: [p.x, p.y],
                    ellipse: Some(Ellipse {
                        theta: ductus_maths::atan2(t.y, t.x),
                        a: along * timing.along * k,
                        b: options.sigma_across * timing.across * k,
                    }),
                    covariance: None,
                    duration: timing.durations[i - 1],
                    velocity: None,
                }
            })
            .collect()
    }

    /// The targets of `points` with `timing`, their means fitted, and the scenarios they were
    /// fitted in: alone, from rest at the entry to rest at the end, and joined (when
    /// [`Path::context`] is positive), the pen arriving at the entry from a neighbour before and
    /// heading on along the exit to one after, as in a word.
    pub(crate) fn solve(
        &self,
        points: &[f64],
        timing: &Timing,
        options: &FitOptions,
    ) -> Option<(Vec<Target>, Vec<Weighted>)> {
        let durations = &timing.durations;
        let clock = Clock::new(&self.slowness, self.spacing, points, durations);
        let mut targets = self.targets(points, timing, options);
        let dynamics = em_dynamics(options);
        let anchors: Vec<Point> = targets
            .iter()
            .map(|t| Point::new(t.mean[0], t.mean[1]))
            .collect();
        let total: f64 = durations.iter().sum();
        let end = total + crate::SETTLE_TIME;
        let count = self.station_points.len();
        let times: Vec<f64> = self.stations.iter().map(|&s| clock.time_at(s)).collect();
        let mut weights = vec![1.0; count];
        weights[count - 1] = END_WEIGHT * count as f64;
        let (entry, t_in) = self.at(0.0);
        let mut alone_times = times.clone();
        alone_times[count - 1] = end;
        let alone = Scenario::new(
            &targets,
            &vec![None; targets.len()],
            entry,
            &dynamics,
            &Stations {
                times: alone_times,
                points: &self.station_points,
                tangents: &self.tangents,
                weights: weights.clone(),
            },
            0.0..end,
        )
        .ok()?;
        let mut scenarios = vec![(alone, 1.0)];
        if self.context > 0.0 {
            let (exit, t_out) = self.at(self.length());
            let segment = model_durations(&[0.0, CONTEXT_LENGTH], options.segment_time)[0];
            let circle = |p: Point| Target {
                mean: [p.x, p.y],
                ellipse: Some(Ellipse {
                    theta: 0.0,
                    a: options.sigma_along,
                    b: options.sigma_along,
                }),
                covariance: None,
                duration: segment,
                velocity: None,
            };
            let before = entry - t_in * CONTEXT_LENGTH;
            let after = exit + t_out * CONTEXT_LENGTH;
            let mut joined = vec![circle(entry)];
            joined.extend(targets.iter().cloned());
            joined.push(circle(after));
            let mut fixed = vec![None; joined.len()];
            fixed[0] = Some(entry);
            fixed[joined.len() - 1] = Some(after);
            weights[count - 1] = 1.0;
            let joined = Scenario::new(
                &joined,
                &fixed,
                before,
                &dynamics,
                &Stations {
                    times: times.iter().map(|t| segment + t).collect(),
                    points: &self.station_points,
                    tangents: &self.tangents,
                    weights,
                },
                segment..segment + total,
            )
            .ok()?;
            scenarios.push((joined, self.context));
        }
        let refs: Vec<(&Scenario, f64)> = scenarios.iter().map(|(s, w)| (s, *w)).collect();
        let means = super::means::solve(&refs, &anchors)?;
        for (t, m) in targets.iter_mut().zip(means.chunks(2)) {
            t.mean = [m[0], m[1]];
        }
        Some((targets, scenarios))
    }

    /// The movement of the plan of `points` with `timing` ([`Path::solve`]), remembered: the
    /// second of its values is the candidate's deviation and worst place when a candidate was
    /// already measured from it.
    pub(crate) fn movement(
        &self,
        points: &[f64],
        timing: &Timing,
        options: &FitOptions,
    ) -> (Option<Rc<Movement>>, Option<(f64, f64)>) {
        if let Some(e) = self.memo.borrow_mut().find(points, timing, options) {
            return (e.movement.clone(), e.measured);
        }
        let movement = self
            .solve(points, timing, options)
            .map(|(targets, scenarios)| {
                let means: Vec<f64> = targets.iter().flat_map(|t| t.mean).collect();
                let scenarios = scenarios
                    .iter()
                    .map(|(s, w)| (s.positions(&means), *w))
                    .collect();
                Rc::new(Movement { targets, scenarios })
            });
        self.memo.borrow_mut().insert(Solved {
            points: points.to_vec(),
            timing: timing.clone(),
            movement: movement.clone(),
            measured: None,
        });
        (movement, None)
    }

    /// The plan of `points` with the model's timing, measured.
    pub(crate) fn model(&self, points: &[f64], options: &FitOptions) -> Option<Candidate> {
        self.candidate(points, &Timing::model(self, points, options), options)
    }

    /// The plan of `points` with `timing`, measured against the source: the movement alone is
    /// the plan's own (the same problem, solved through the responses to the means).
    pub(crate) fn candidate(
        &self,
        points: &[f64],
        timing: &Timing,
        options: &FitOptions,
    ) -> Option<Candidate> {
        let (movement, measured) = self.movement(points, timing, options);
        let movement = movement?;
        let candidate = |(deviation, worst_at)| Candidate {
            timing: timing.clone(),
            targets: movement.targets.clone(),
            deviation,
            worst_at,
        };
        if let Some(measured) = measured {
            return Some(candidate(measured));
        }
        let positions = &movement.scenarios[0].0;
        let index = PolylineIndex::new(positions);
        // The farthest probe of the source from the movement, then the farthest step of the
        // movement from the source if it is farther still.
        let (mut deviation, mut worst_at) = index
            .farthest(&self.probes, 0.0)
            .map_or((0.0, 0.0), |(i, d)| (d, self.probe_arclengths[i]));
        if let Some((t, d)) = self.source_index.farthest(positions, deviation) {
            deviation = d;
            worst_at = self.nearest_arclength(positions[t]);
        }
        if let Some(e) = self.memo.borrow_mut().find(points, timing, options) {
            e.measured = Some((deviation, worst_at));
        }
        Some(candidate((deviation, worst_at)))
    }

    /// The arclength of the smoothed path's sample nearest to `p`.
    fn nearest_arclength(&self, p: Point) -> f64 {
        let (mut best, mut at) = (f64::INFINITY, 0);
        for (k, q) in self.samples.iter().enumerate() {
            let d = q.distance_squared(p);
            if d < best {
                best = d;
                at = k;
            }
        }
        at as f64 * self.spacing
    }
}
