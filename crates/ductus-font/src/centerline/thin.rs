//! Stage 3: distance-ordered homotopic thinning.
//!
//! Inside pixels are visited by increasing distance to the outline (ties in raster order); a
//! pixel is removed when it is *simple* (removing it changes neither the 8-connected components
//! of the foreground nor the 4-connected components of the background), unless it is the end
//! of a line **and** on the medial axis proper. When a pixel is removed, its neighbours already
//! visited are visited again, so pixels that only become removable later are not left behind.
//! (Pudney, "Distance-ordered homotopic thinning", Computer Vision and Image Understanding 72,
//! 1998, in two dimensions.)
//!
//! "On the medial axis proper" is the θ-medial axis: seen from the pixel, its nearest outside
//! pixel and that of one of its neighbours are at least [`MEDIAL_ANGLE_DEG`] apart. In a
//! stroke they are on opposite sides (180°); on the bisector of a corner of angle 2β they are
//! 180° − 2β apart (90° for a square corner). So line ends survive in strokes and in sharp
//! wedges (tapering ends), while the branches towards the corners of square ends, which the
//! medial axis also has, are eroded; and which of them survives never depends on the order of
//! visits.

use std::collections::VecDeque;

use super::distance::Distances;
use super::{Budget, CenterlineError, MEDIAL_ANGLE_DEG};

/// Nearest outside pixels closer together than this (pixels) never make a pixel medial.
const MIN_SPREAD_PX: f64 = 2.0;

/// The eight neighbours `(dx, dy)` in ring order: E, NE, N, NW, W, SW, S, SE. Bit `k` of a
/// neighbourhood configuration is neighbour `k`.
pub(super) const RING: [(isize, isize); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// Index offsets of the [`RING`] neighbours in a row-major image `w` pixels wide.
pub(super) fn ring_offsets(w: usize) -> [isize; 8] {
    RING.map(|(dx, dy)| dx + dy * w as isize)
}

/// The neighbour configuration of pixel `p` (which must not be on the image border).
pub(super) fn config(img: &[u8], p: usize, offsets: &[isize; 8]) -> u8 {
    let mut c = 0u8;
    for (k, &o) in offsets.iter().enumerate() {
        if img[p.wrapping_add_signed(o)] != 0 {
            c |= 1 << k;
        }
    }
    c
}

/// Neighbours `a` and `b` (ring positions) are 8-adjacent to each other, or 4-adjacent when
/// `eight` is false.
const fn adjacent(a: usize, b: usize, eight: bool) -> bool {
    let d = (a + 8 - b) % 8;
    d == 1 || d == 7 || (eight && a.is_multiple_of(2) && b.is_multiple_of(2) && (d == 2 || d == 6))
}

/// The connected components of the ring positions in `set`; with `touching`, only those that
/// contain a 4-neighbour (an even position) are counted.
const fn components(set: u8, eight: bool, touching: bool) -> u32 {
    let mut label = [false; 8];
    let mut count = 0;
    let mut start = 0;
    while start < 8 {
        if set & (1 << start) != 0 && !label[start] {
            let mut stack = [0usize; 8];
            let mut top = 1;
            stack[0] = start;
            label[start] = true;
            let mut has_even = false;
            while top > 0 {
                top -= 1;
                let a = stack[top];
                if a.is_multiple_of(2) {
                    has_even = true;
                }
                let mut b = 0;
                while b < 8 {
                    if set & (1 << b) != 0 && !label[b] && adjacent(a, b, eight) {
                        label[b] = true;
                        stack[top] = b;
                        top += 1;
                    }
                    b += 1;
                }
            }
            if has_even || !touching {
                count += 1;
            }
        }
        start += 1;
    }
    count
}

/// The property of a neighbourhood that a lookup table records.
#[derive(Clone, Copy)]
enum Rule {
    /// The centre pixel is simple.
    Simple,
    /// The centre pixel ends a line.
    End,
    /// The centre pixel is inside a line.
    Chain,
}

/// Whether `rule` holds, for each of the 256 configurations of the eight neighbours.
const fn table(rule: Rule) -> [bool; 256] {
    let mut table = [false; 256];
    let mut c = 0;
    while c < 256 {
        let set = c as u8;
        let n = set.count_ones();
        table[c] = match rule {
            Rule::Simple => components(set, true, false) == 1 && components(!set, false, true) == 1,
            // One neighbour, or two that touch side by side (the tip of a staircase line).
            Rule::End => n == 1 || (n == 2 && components(set, false, false) == 1),
            Rule::Chain => n == 2 && components(set, true, false) == 2,
        };
        c += 1;
    }
    table
}

/// Configurations in which the centre pixel is simple.
const SIMPLE: [bool; 256] = table(Rule::Simple);

/// Configurations in which the centre pixel ends a line.
const END: [bool; 256] = table(Rule::End);

/// Configurations of a pixel inside a skeleton line: exactly two neighbours, not touching each
/// other (so the line goes through it one way only).
pub(super) const CHAIN: [bool; 256] = table(Rule::Chain);

/// Whether pixel `p` is on the θ-medial axis (see the module documentation).
pub(super) fn medial(p: usize, distances: &Distances, w: usize, offsets: &[isize; 8]) -> bool {
    let at = |q: usize| ((q % w) as f64, (q / w) as f64);
    let (x, y) = at(p);
    let (fx, fy) = at(distances.feature[p] as usize);
    let (ax, ay) = (fx - x, fy - y);
    let a = ductus_maths::hypot(ax, ay);
    let cos_min = ductus_maths::cos(MEDIAL_ANGLE_DEG.to_radians());
    offsets.iter().any(|&o| {
        let (gx, gy) = at(distances.feature[p.wrapping_add_signed(o)] as usize);
        let (bx, by) = (gx - x, gy - y);
        let spread = ductus_maths::hypot(gx - fx, gy - fy);
        spread >= MIN_SPREAD_PX && ax * bx + ay * by <= cos_min * a * ductus_maths::hypot(bx, by)
    })
}

/// The skeleton (1) of the inside pixels of `mask`; the distances order them.
pub(super) fn skeleton(
    mask: &[u8],
    distances: &Distances,
    w: usize,
    budget: &Budget,
) -> Result<Vec<u8>, CenterlineError> {
    let d2 = &distances.d2;
    /// Pixels visited between two counts of the work.
    const COUNT_EVERY: usize = 4096;
    let key = |p: usize| (u64::from(d2[p]) << 32) | p as u64;
    // Inside pixels by distance, then in raster order: a counting sort on the distance.
    let max = (0..mask.len())
        .filter(|&p| mask[p] != 0)
        .map(|p| d2[p] as usize)
        .max()
        .unwrap_or(0);
    let mut start = vec![0usize; max + 2];
    for p in (0..mask.len()).filter(|&p| mask[p] != 0) {
        start[d2[p] as usize + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut order = vec![0u32; start[max + 1]];
    for p in (0..mask.len()).filter(|&p| mask[p] != 0) {
        let slot = &mut start[d2[p] as usize];
        order[*slot] = p as u32;
        *slot += 1;
    }
    let offsets = ring_offsets(w);
    let mut img = mask.to_vec();
    let mut queue = VecDeque::new();
    for (n, &cursor) in order.iter().enumerate() {
        if n % COUNT_EVERY == 0 {
            budget.spend(COUNT_EVERY.min(order.len() - n) as u64, "thinning")?;
        }
        let cursor = cursor as usize;
        let k = key(cursor);
        queue.push_back(cursor);
        while let Some(p) = queue.pop_front() {
            if img[p] == 0 {
                continue;
            }
            let c = usize::from(config(&img, p, &offsets));
            if !SIMPLE[c] || (END[c] && medial(p, distances, w, &offsets)) {
                continue;
            }
            img[p] = 0;
            for &o in &offsets {
                let q = p.wrapping_add_signed(o);
                if img[q] != 0 && key(q) < k {
                    queue.push_back(q);
                }
            }
        }
    }
    Ok(img)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_classify_known_neighbourhoods() {
        // (configuration, simple, end, chain)
        let cases: [(u8, bool, bool, bool); 8] = [
            (0b0000_0000, false, false, false), // isolated
            (0b1111_1111, false, false, false), // interior
            (0b0000_0001, true, true, false),   // end of a line (E)
            (0b0001_0001, false, false, true),  // middle of a line (E, W)
            (0b0000_0011, true, true, false),   // tip of a staircase (E, NE)
            (0b0000_0101, true, false, false),  // corner of a staircase (E, N)
            (0b0000_0111, true, false, false),  // on a straight edge (E, NE, N)
            (0b0101_0101, false, false, false), // crossing of 4-neighbours
        ];
        for (c, simple, end, chain) in cases {
            let c8 = usize::from(c);
            assert_eq!(SIMPLE[c8], simple, "simple {c:08b}");
            assert_eq!(END[c8], end, "end {c:08b}");
            assert_eq!(CHAIN[c8], chain, "chain {c:08b}");
        }
    }
}
