//! Salient points of a stroke: where its sub-movements begin and end.
//!
//! Discrete curve evolution (Latecki and Lakämper, 1999) on the smoothed path: the vertex whose
//! removal changes the shape least — the smallest relevance `K = β ℓ₁ ℓ₂ / (ℓ₁ + ℓ₂)`, its turning
//! angle β weighted by the lengths of its two segments — is removed, again and again, until every
//! vertex left matters. Small wiggles (the integer grid of a Hershey glyph, a digitiser's noise)
//! go first, whatever their curvature; what stays are the ends, the cusps and the turning points
//! of the letter's big curves. A segment whose path still turns by more than [`MAX_TURN`] is then
//! split where half its turning is done: a loop needs targets on its way round.

use kurbo::Point;

/// Relevance below which a vertex is removed, em: about a 60° turn between two segments of a
/// tenth of an em.
pub(crate) const RELEVANCE: f64 = 0.2;

/// Most a segment between two salient points may turn, radians (about 150°).
pub(crate) const MAX_TURN: f64 = 2.6;

/// Spacing of the vertices the evolution starts from, em.
const VERTEX_SPACING: f64 = 0.01;

/// Distance from a salient point within which the path's turning is the point's, not its
/// segments', em.
const END_REACH: f64 = 0.03;

/// Shortest segment a split may leave, em.
const MIN_SPLIT: f64 = 0.02;

/// Arclength positions of the salient points of a path sampled every `spacing` em, ends
/// included, in increasing order, for a removal threshold `relevance` (em).
pub(crate) fn salient_points(samples: &[Point], spacing: f64, relevance: f64) -> Vec<f64> {
    let n = samples.len();
    if n < 2 {
        return vec![0.0];
    }
    let length = spacing * (n - 1) as f64;
    let stride = ((VERTEX_SPACING / spacing).round() as usize).max(1);
    let mut index: Vec<usize> = (0..n).step_by(stride).collect();
    if index.last() != Some(&(n - 1)) {
        index.push(n - 1);
    }
    let kept = evolve(samples, &index, relevance);
    let mut points: Vec<f64> = kept.iter().map(|&k| k as f64 * spacing).collect();
    let turning = cumulative_turning(samples);
    split_turns(&mut points, &turning, spacing, MAX_TURN);
    points.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    if points.len() < 2 && length > 0.0 {
        points = vec![0.0, length];
    }
    points
}

/// Discrete curve evolution of the vertices `samples[index[..]]` down to `relevance`: the sample
/// indices of the vertices left, ends included.
fn evolve(samples: &[Point], index: &[usize], relevance: f64) -> Vec<usize> {
    let m = index.len();
    if m <= 2 {
        return index.to_vec();
    }
    let mut prev: Vec<usize> = (0..m).map(|i| i.saturating_sub(1)).collect();
    let mut next: Vec<usize> = (0..m).map(|i| (i + 1).min(m - 1)).collect();
    let mut alive = vec![true; m];
    let k = |i: usize, prev: &[usize], next: &[usize]| -> f64 {
        let (a, b, c) = (
            samples[index[prev[i]]],
            samples[index[i]],
            samples[index[next[i]]],
        );
        let (u, v) = (b - a, c - b);
        let (l1, l2) = (u.hypot(), v.hypot());
        if l1 == 0.0 || l2 == 0.0 {
            return 0.0;
        }
        let beta = ductus_maths::atan2(u.cross(v), u.dot(v)).abs();
        beta * l1 * l2 / (l1 + l2)
    };
    let mut relevances: Vec<f64> = (0..m)
        .map(|i| {
            if i == 0 || i == m - 1 {
                f64::INFINITY
            } else {
                k(i, &prev, &next)
            }
        })
        .collect();
    while let Some((i, &r)) = relevances
        .iter()
        .enumerate()
        .filter(|(i, _)| alive[*i])
        .min_by(|a, b| a.1.total_cmp(b.1))
    {
        if r >= relevance {
            break;
        }
        alive[i] = false;
        relevances[i] = f64::INFINITY;
        let (p, q) = (prev[i], next[i]);
        next[p] = q;
        prev[q] = p;
        for j in [p, q] {
            if j != 0 && j != m - 1 {
                relevances[j] = k(j, &prev, &next);
            }
        }
    }
    (0..m).filter(|&i| alive[i]).map(|i| index[i]).collect()
}

/// The absolute turning of the path up to each sample, radians.
pub(crate) fn cumulative_turning(samples: &[Point]) -> Vec<f64> {
    let n = samples.len();
    let mut out = vec![0.0; n];
    for k in 1..n {
        let turn = if k + 1 < n {
            let (u, v) = (samples[k] - samples[k - 1], samples[k + 1] - samples[k]);
            if u.hypot() > 0.0 && v.hypot() > 0.0 {
                ductus_maths::atan2(u.cross(v), u.dot(v)).abs()
            } else {
                0.0
            }
        } else {
            0.0
        };
        out[k] = out[k - 1] + turn;
    }
    out
}

/// Splits every segment of `points` (arclengths) whose path turns by more than `max` away from
/// its ends — the turning within [`END_REACH`] of a salient point belongs to that point (a cusp
/// turns there, not along its segments) — where half of that turning is done, until none does
/// (or the pieces would be shorter than [`MIN_SPLIT`]).
pub(crate) fn split_turns(points: &mut Vec<f64>, turning: &[f64], spacing: f64, max: f64) {
    let at = |s: f64| turning[((s / spacing).round().max(0.0) as usize).min(turning.len() - 1)];
    let mut i = 1;
    while i < points.len() {
        let (a, b) = (points[i - 1], points[i]);
        let (lo, hi) = (a + END_REACH, b - END_REACH);
        if hi - lo >= 2.0 * MIN_SPLIT && at(hi) - at(lo) > max {
            let half = 0.5 * (at(lo) + at(hi));
            let k = turning.partition_point(|&t| t < half);
            let s = (k as f64 * spacing).clamp(lo + MIN_SPLIT, hi - MIN_SPLIT);
            points.insert(i, s);
            continue;
        }
        i += 1;
    }
}
