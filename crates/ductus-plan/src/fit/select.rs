//! Choosing the smallest plan within the tolerance: targets added where the movement misses
//! most, then the ones it can do without removed, and a glyph's budget of targets kept.

use kurbo::Point;

use super::FitOptions;
use super::path::{Candidate, Path};
use super::polyline::{Polyline, source_smoothing};

/// Levenberg–Marquardt iterations of each optimisation of a plan's timing.
pub(crate) const OPTIMISE_ITERATIONS: usize = 4;

/// Insertions that do not improve on the best fit made before the refinement gives up: where
/// no target helps on its own, the next one may.
const LOOKAHEAD: usize = 2;

/// How far over the limit a removal may leave the fit for its timing to be optimised before the
/// removal is given up.
const REMOVAL_SLACK: f64 = 1.25;

/// The duration of the segment left by a removed target, relative to the two it replaces.
const MERGED_SEGMENT: f64 = 0.85;

/// Closest that a target added for fidelity may be to another, em.
const MIN_REFINE_GAP: f64 = 0.02;

/// One stroke being fitted: its path, the arclengths of its salient points (the first is the
/// start, the others have a target each) and the best plan found.
pub(crate) struct Selection {
    pub(crate) path: Path,
    pub(crate) points: Vec<f64>,
    pub(crate) best: Candidate,
}

impl Selection {
    /// The smallest plan of `line` (em units) within the options' tolerance that the search
    /// finds; `None` when no plan of it can be solved.
    pub(crate) fn new(line: &Polyline, options: &FitOptions) -> Option<Self> {
        let smoothing = options
            .smoothing
            .unwrap_or_else(|| source_smoothing(&line.points));
        let mut path = Path::new(line, smoothing);
        path.context = options.context;
        let points = path.salient(options.relevance);
        let best = path.model(&points, options)?;
        let mut selection = Self { path, points, best };
        selection.refine(options);
        selection.optimise(options);
        selection.prune(options);
        Some(selection)
    }

    /// Adds targets where the movement misses most while it misses by more than the tolerance:
    /// with the model's timing (cheap, and close to the optimised one), the best plan's timing
    /// optimised where that does not help, and up to [`LOOKAHEAD`] insertions that do not help
    /// before giving up. The best plan is kept.
    fn refine(&mut self, options: &FitOptions) {
        let tolerance = options.tolerance();
        let path = &self.path;
        let mut current = (self.points.clone(), self.best.clone());
        let (mut stale, mut optimised) = (0, false);
        while self.best.deviation > tolerance && current.0.len() < options.max_targets + 1 {
            let at = current.1.worst_at;
            let tries = [
                insert_point(&current.0, at),
                split_segment(&current.0, at),
                split_neighbour(&current.0, at),
            ];
            let Some(next) = tries
                .into_iter()
                .flatten()
                .filter_map(|more| path.model(&more, options).map(|c| (more, c)))
                .min_by(|a, b| a.1.deviation.total_cmp(&b.1.deviation))
            else {
                break;
            };
            if next.1.deviation < self.best.deviation {
                self.points = next.0.clone();
                self.best = next.1.clone();
                (stale, optimised) = (0, false);
            } else {
                // The best plan's own timing may be what is wrong.
                if !optimised {
                    optimised = true;
                    if let Some(c) = self.retimed(options)
                        && c.deviation < self.best.deviation
                    {
                        self.best = c;
                        current = (self.points.clone(), self.best.clone());
                        continue;
                    }
                }
                stale += 1;
                if stale > LOOKAHEAD {
                    break;
                }
            }
            current = next;
        }
    }

    /// The best plan with its timing optimised ([`OPTIMISE_ITERATIONS`]), measured.
    fn retimed(&self, options: &FitOptions) -> Option<Candidate> {
        self.path.optimise(
            &self.points,
            &self.best.timing,
            OPTIMISE_ITERATIONS,
            options,
        )
    }

    /// Optimises the timing of the best plan, keeping it if it does not move further from the
    /// path than the tolerance allows.
    fn optimise(&mut self, options: &FitOptions) -> bool {
        let limit = options.tolerance().max(self.best.deviation);
        match self.retimed(options) {
            Some(c) if c.deviation <= limit => {
                self.best = c;
                true
            }
            _ => false,
        }
    }

    /// The plan without the target of point `i`: its two segments become one.
    fn without(&self, i: usize, options: &FitOptions) -> Option<(Vec<f64>, Candidate)> {
        if i == 0 || i + 1 >= self.points.len() {
            return None;
        }
        let mut fewer = self.points.clone();
        fewer.remove(i);
        let mut timing = self.best.timing.clone();
        let merged = timing.durations[i - 1] + timing.durations[i];
        timing.durations.remove(i);
        timing.durations[i - 1] = merged * MERGED_SEGMENT;
        let c = self.path.candidate(&fewer, &timing, options)?;
        Some((fewer, c))
    }

    /// Removes the targets the plan can do without (the least relevant first: the smallest
    /// turn between the longest segments), each when the fit stays within the tolerance (or
    /// within its deviation, if that is larger) — with its timing optimised where it comes
    /// close — and optimises the timing again if any was removed.
    fn prune(&mut self, options: &FitOptions) {
        let limit = options.tolerance().max(self.best.deviation);
        let mut order: Vec<(f64, f64)> = self
            .points
            .windows(3)
            .map(|w| (self.path.relevance(w[0], w[1], w[2]), w[1]))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut removed = false;
        for (_, p) in order {
            let Some(i) = self.points.iter().position(|&q| q == p) else {
                continue;
            };
            let trial = self.without(i, options).and_then(|(fewer, c)| {
                if c.deviation <= limit {
                    return Some((fewer, c));
                }
                if c.deviation > REMOVAL_SLACK * limit {
                    return None;
                }
                self.path
                    .optimise(&fewer, &c.timing, OPTIMISE_ITERATIONS, options)
                    .filter(|o| o.deviation <= limit)
                    .map(|o| (fewer, o))
            });
            if let Some((fewer, c)) = trial {
                self.points = fewer;
                self.best = c;
                removed = true;
            }
        }
        if removed {
            self.optimise(options);
        }
    }

    /// Targets of the plan.
    pub(crate) fn targets(&self) -> usize {
        self.points.len() - 1
    }
}

/// Removes targets from the strokes of a glyph until it has at most `budget` (a stroke keeps
/// at least one): each time the one whose removal moves its stroke least far from its path, and
/// that stroke's timing optimised again.
pub(crate) fn keep_within(selections: &mut [Selection], budget: usize, options: &FitOptions) {
    loop {
        let total: usize = selections.iter().map(Selection::targets).sum();
        if total <= budget {
            return;
        }
        let mut best: Option<(usize, Vec<f64>, Candidate)> = None;
        for (s, selection) in selections.iter().enumerate() {
            for i in 1..selection.points.len().saturating_sub(1) {
                if let Some((fewer, c)) = selection.without(i, options)
                    && best.as_ref().is_none_or(|b| c.deviation < b.2.deviation)
                {
                    best = Some((s, fewer, c));
                }
            }
        }
        let Some((s, fewer, c)) = best else {
            return;
        };
        let selection = &mut selections[s];
        selection.points = fewer;
        selection.best = c;
        if let Some(c) = selection.retimed(options)
            && c.deviation < selection.best.deviation
        {
            selection.best = c;
        }
    }
}

/// Adds `s` to the sorted salient points, or the middle of its segment when `s` is too close to
/// a point; `None` when the segment is already too short to split.
fn insert_point(points: &[f64], s: f64) -> Option<Vec<f64>> {
    let i = points
        .partition_point(|&p| p < s)
        .clamp(1, points.len() - 1);
    let (lo, hi) = (points[i - 1], points[i]);
    let at = if s - lo >= MIN_REFINE_GAP && hi - s >= MIN_REFINE_GAP {
        s
    } else if hi - lo >= 2.0 * MIN_REFINE_GAP {
        0.5 * (lo + hi)
    } else {
        return None;
    };
    let mut out = points.to_vec();
    out.insert(i, at);
    Some(out)
}

/// The points with the segment that contains `s` split in its middle.
fn split_segment(points: &[f64], s: f64) -> Option<Vec<f64>> {
    let i = points
        .partition_point(|&p| p < s)
        .clamp(1, points.len() - 1);
    let (lo, hi) = (points[i - 1], points[i]);
    if hi - lo < 2.0 * MIN_REFINE_GAP {
        return None;
    }
    let mut out = points.to_vec();
    out.insert(i, 0.5 * (lo + hi));
    Some(out)
}

/// The points with the longer of the two segments next to the one containing `s` split in its
/// middle: where the worst miss is in a segment too short to split, a neighbour is likely the one
/// the pen cannot follow.
fn split_neighbour(points: &[f64], s: f64) -> Option<Vec<f64>> {
    let i = points
        .partition_point(|&p| p < s)
        .clamp(1, points.len() - 1);
    let length = |j: usize| {
        if (1..points.len()).contains(&j) {
            points[j] - points[j - 1]
        } else {
            0.0
        }
    };
    let j = if length(i - 1) >= length(i + 1) {
        i - 1
    } else {
        i + 1
    };
    if !(1..points.len()).contains(&j) {
        return None;
    }
    split_segment(points, 0.5 * (points[j - 1] + points[j]))
}

/// The first point of a polyline (the origin when it has none).
pub(crate) fn start(line: &Polyline) -> Point {
    line.points.first().copied().unwrap_or(Point::ZERO)
}
