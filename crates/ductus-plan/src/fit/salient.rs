//! Salient points of a stroke: its ends, curvature extrema and inflections.

/// Curvature (per em) a bend needs to count as salient: a radius of a quarter em or tighter.
pub(crate) const MIN_SALIENT_CURVATURE: f64 = 4.0;

/// Closest two salient points may be, em: about the size of a pen's smallest deliberate movement.
pub(crate) const MIN_SALIENT_GAP: f64 = 0.04;

/// Longest stretch without a target, em: a letter's sub-movements are rarely longer than a
/// third of the em, and a long gap leaves the path between two targets to chance.
pub(crate) const MAX_SEGMENT: f64 = 0.3;

/// Arclength positions of the salient points of a stroke sampled every `spacing` (curvature
/// `kappa` per sample, em⁻¹), ends included, in increasing order.
pub(crate) fn salient_points(kappa: &[f64], spacing: f64) -> Vec<f64> {
    let n = kappa.len();
    let length = spacing * (n.saturating_sub(1)) as f64;
    // (priority, arclength): ends first, then stronger bends, inflections last.
    let mut candidates: Vec<(f64, f64)> = vec![(f64::INFINITY, 0.0), (f64::INFINITY, length)];
    for k in 1..n.saturating_sub(1) {
        let a = kappa[k].abs();
        if a >= MIN_SALIENT_CURVATURE && a >= kappa[k - 1].abs() && a > kappa[k + 1].abs() {
            candidates.push((a, k as f64 * spacing));
        }
    }
    let window = (MIN_SALIENT_GAP / spacing).ceil() as usize;
    for k in 0..n.saturating_sub(1) {
        if kappa[k] * kappa[k + 1] < 0.0 {
            let before = kappa[k.saturating_sub(window)..=k]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            let after = kappa[k + 1..(k + 1 + window).min(n)]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            if before.min(after) >= 0.5 * MIN_SALIENT_CURVATURE {
                // Below every bend in priority.
                candidates.push((0.0, (k as f64 + 0.5) * spacing));
            }
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let gap = MIN_SALIENT_GAP.min(length / 2.0);
    let mut chosen: Vec<f64> = Vec::new();
    for (_, s) in candidates {
        if chosen.iter().all(|c| (c - s).abs() >= gap) {
            chosen.push(s);
        }
    }
    chosen.sort_by(f64::total_cmp);
    chosen.dedup();
    split_long_segments(&chosen, MAX_SEGMENT)
}

/// Inserts equally spaced points into every gap longer than `max`.
pub(crate) fn split_long_segments(points: &[f64], max: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(points.len());
    for (i, &s) in points.iter().enumerate() {
        if i > 0 {
            let prev = points[i - 1];
            let pieces = ((s - prev) / max).ceil() as usize;
            for j in 1..pieces {
                out.push(prev + (s - prev) * j as f64 / pieces as f64);
            }
        }
        out.push(s);
    }
    out
}
