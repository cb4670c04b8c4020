//! How much work a union is before it is made.
//!
//! The union's time grows with the crossings of its edges, and each crossing splits two edges
//! whose pieces meet the others again. A word's outline has a few thousand edges, each close
//! to a few neighbours (about 10 pairs per edge); letters smaller than the brush pile every
//! edge of a word onto every other (over 150 pairs per edge), and a few thousand edges then
//! make millions of crossings. [`union_work`], linear in the edges, estimates the work as the
//! close pairs times the close pairs per edge; it is checked before the union
//! ([`super::MAX_UNION_WORK`]).

use i_overlay::i_float::int::point::IntPoint;

/// The work estimate of the union of `polygons`: [`close_edge_pairs`]² / edges.
pub(super) fn union_work(polygons: &[Vec<IntPoint<i32>>]) -> u64 {
    let edges: usize = polygons.iter().map(Vec::len).sum();
    let pairs = close_edge_pairs(polygons);
    (u128::from(pairs) * u128::from(pairs) / (edges.max(1) as u128))
        .try_into()
        .unwrap_or(u64::MAX)
}

/// The pairs of edges of `polygons` (closed) that share a cell of a square grid whose side is
/// the edges' median length (at least a quarter of their mean, which bounds the cells counted
/// to nine per edge): each edge counts in every cell its length passes through (cells sampled
/// at half a side apart along it), and a cell of `k` edges makes `k (k − 1) / 2` pairs. Pairs
/// that cross share a cell; pairs that share a cell are close.
fn close_edge_pairs(polygons: &[Vec<IntPoint<i32>>]) -> u64 {
    let edges: Vec<([i64; 2], [i64; 2])> = polygons
        .iter()
        .flat_map(|p| {
            let point = |q: &IntPoint<i32>| [i64::from(q.x), i64::from(q.y)];
            p.iter()
                .zip(p.iter().cycle().skip(1))
                .map(move |(a, b)| (point(a), point(b)))
        })
        .collect();
    if edges.len() < 2 {
        return 0;
    }
    let span = |(a, b): &([i64; 2], [i64; 2])| (b[0] - a[0]).abs().max((b[1] - a[1]).abs());
    let mut spans: Vec<i64> = edges.iter().map(span).collect();
    let mean = spans.iter().sum::<i64>() / spans.len() as i64;
    let middle = spans.len() / 2;
    let median = *spans.select_nth_unstable(middle).1;
    let side = median.max(mean / 4).max(1);
    // Every (cell, edge) once: an edge's samples go along a line, so its cells come in runs.
    let mut cells: Vec<[i64; 2]> = Vec::new();
    for edge @ (a, b) in &edges {
        let steps = 2 * span(edge) / side + 1;
        let first = cells.len();
        for k in 0..=steps {
            let at = |i: usize| a[i] + (b[i] - a[i]) * k / steps;
            let cell = [at(0).div_euclid(side), at(1).div_euclid(side)];
            if cells.len() == first || cells.last() != Some(&cell) {
                cells.push(cell);
            }
        }
    }
    cells.sort_unstable();
    cells
        .chunk_by(|a, b| a == b)
        .map(|run| {
            let k = run.len() as u64;
            k * (k - 1) / 2
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use crate::Error;
    use crate::brush::{Brush, MAX_UNION_WORK, SpeedBrush, outline};
    use crate::ink::InkStroke;

    /// A scribble of `loops` turns of a Lissajous figure `size` mm across, 100 samples a turn,
    /// moving right at `speed` mm/s (a line of loops) or not (the figure written over itself).
    fn scribble(size: f64, loops: usize, speed: f64) -> InkStroke {
        let dt = 0.01;
        let n = 100 * loops;
        let at = |t: f64| {
            let w = std::f64::consts::TAU;
            let (s1, c1) = ductus_maths::sin_cos(w * t);
            let (s2, c2) = ductus_maths::sin_cos(1.5 * w * t);
            let p = [speed * t + size * s1, size * s2];
            let v = [speed + size * w * c1, 1.5 * size * w * c2];
            (p, v)
        };
        let (points, velocities) = (0..=n).map(|i| at(i as f64 * dt)).unzip();
        InkStroke::new(points, velocities, vec![[0.0; 2]; n + 1], dt)
    }

    /// Letters far smaller than the brush are refused before their union (which took seconds
    /// to minutes), and a line of loops at a writing size is not.
    #[test]
    fn a_crowded_outline_is_refused_before_its_union() {
        let brush = Brush::Speed(SpeedBrush::default());
        let started = std::time::Instant::now();
        let e = outline(&[scribble(0.1, 30, 0.0)], &brush).unwrap_err();
        assert!(
            matches!(e, Error::Crowded { work, limit: MAX_UNION_WORK } if work > MAX_UNION_WORK),
            "{e}"
        );
        assert!(
            started.elapsed().as_secs_f64() < 1.0,
            "{:?}",
            started.elapsed()
        );
        assert!(e.to_string().contains("too small for the brush"), "{e}");
        assert!(
            !outline(&[scribble(4.0, 30, 4.0)], &brush)
                .unwrap()
                .is_empty()
        );
    }
}
