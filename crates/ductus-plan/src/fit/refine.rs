//! Where the regenerated mean misses its stroke, and where to add targets.

use kurbo::Point;

use super::{salient, timing};
use crate::measure::PolylineIndex;
use crate::solve::Motion;

/// Most targets added per refinement pass.
const REFINE_BATCH: usize = 6;

/// Closest that a target added for fidelity may be to another, em.
const MIN_REFINE_GAP: f64 = 0.01;

/// How far the mean misses the stroke around each stroke sample: the larger of the sample's
/// distance to the mean's path and the distance to the stroke of the pen at the time it should
/// pass the sample. Its maximum is the Hausdorff distance of the two paths.
pub(super) fn misses(
    motion: &Motion,
    samples: &[Point],
    source: &PolylineIndex,
    clock: &timing::Clock,
    spacing: f64,
) -> Vec<f64> {
    let path: Vec<Point> = motion
        .positions
        .iter()
        .map(|p| Point::new(p[0], p[1]))
        .collect();
    let mean = PolylineIndex::new(&path);
    let mut out: Vec<f64> = samples.iter().map(|&p| mean.distance(p)).collect();
    for (t, &p) in path.iter().enumerate() {
        let s = clock.arclength_at(t as f64 * motion.dt);
        let k = ((s / spacing).round() as usize).min(out.len() - 1);
        out[k] = out[k].max(source.distance(p));
    }
    out
}

/// The salient points with targets added at the worst misses above `tolerance` (local maxima at
/// least [`salient::MIN_SALIENT_GAP`] apart, at most [`REFINE_BATCH`] at a time), or `None` when
/// no target can be added.
pub(super) fn refine(
    points: &[f64],
    misses: &[f64],
    spacing: f64,
    tolerance: f64,
    max_targets: usize,
) -> Option<Vec<f64>> {
    let mut peaks: Vec<(f64, f64)> = (0..misses.len())
        .filter(|&k| {
            misses[k] > tolerance
                && (k == 0 || misses[k] >= misses[k - 1])
                && (k + 1 == misses.len() || misses[k] >= misses[k + 1])
        })
        .map(|k| (misses[k], k as f64 * spacing))
        .collect();
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = points.to_vec();
    let mut added: Vec<f64> = Vec::new();
    for (_, s) in peaks {
        if added.len() >= REFINE_BATCH || out.len() >= max_targets {
            break;
        }
        if added
            .iter()
            .any(|a| (a - s).abs() < salient::MIN_SALIENT_GAP)
        {
            continue;
        }
        if let Some(next) = insert_point(&out, s) {
            added.push(s);
            out = next;
        }
    }
    (!added.is_empty()).then_some(out)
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
