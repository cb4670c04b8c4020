//! Joining paths that continue each other into one pen movement.

use kurbo::{Line, PathSeg};

use super::MAX_RULE_PIECES;
use super::piece::Piece;

/// One possible join: the end `end_a` of piece `a` meets the end `end_b` of piece `b`.
#[derive(Clone, Copy, Debug)]
struct Join {
    a: usize,
    /// `true`: the end of `a`; `false`: its start.
    end_a: bool,
    b: usize,
    /// `true`: the end of `b`; `false`: its start.
    end_b: bool,
    /// Cosine of the turn at the join (1 = straight on).
    smoothness: f64,
    gap: f64,
}

/// Joins open, non-dot pieces whose ends meet within `tolerance`, reversing one where needed, and
/// closes every piece whose own ends meet. Loops and dots are passed through. With more than
/// [`MAX_RULE_PIECES`] open pieces nothing is joined.
///
/// Where several ends meet at one point (a junction like the middle of a 'Y') the smoothest
/// continuation is joined first, as a writer goes straight on through a junction. A gap that is
/// not exactly zero is bridged with a straight line, so that no input point moves.
pub(super) fn merge(pieces: Vec<Piece>, tolerance: f64, eps: f64) -> Vec<Piece> {
    let (mut open, mut done): (Vec<Piece>, Vec<Piece>) = pieces
        .into_iter()
        .partition(|p| !p.closed && !p.is_dot(eps));
    if open.len() <= MAX_RULE_PIECES {
        while let Some(join) = best_join(&open, tolerance, eps) {
            let b = open.remove(join.b);
            let a_index = if join.a > join.b { join.a - 1 } else { join.a };
            let a = &open[a_index];
            // Orient a to end at the join and b to start there.
            let a = if join.end_a { a.clone() } else { a.reversed() };
            let b = if join.end_b { b.reversed() } else { b };
            open[a_index] = concatenate(a, b);
        }
    }
    for mut piece in open {
        close_if_ends_meet(&mut piece, tolerance);
        done.push(piece);
    }
    done
}

/// Marks a piece whose start and end meet within `tolerance` as a loop, bridging any gap.
pub(super) fn close_if_ends_meet(piece: &mut Piece, tolerance: f64) {
    let (start, end) = (piece.start(), piece.end());
    if !piece.closed && start.distance(end) <= tolerance {
        if start != end {
            piece.segs.push(PathSeg::Line(Line::new(end, start)));
        }
        piece.closed = true;
    }
}

/// The best join among the open pieces: smoothest first, then smallest gap, then lowest indices.
fn best_join(open: &[Piece], tolerance: f64, eps: f64) -> Option<Join> {
    let mut best: Option<Join> = None;
    for a in 0..open.len() {
        for b in a + 1..open.len() {
            for end_a in [false, true] {
                for end_b in [false, true] {
                    let Some(join) = candidate(open, a, end_a, b, end_b, tolerance, eps) else {
                        continue;
                    };
                    let better = best.is_none_or(|best| {
                        (join.smoothness, -join.gap) > (best.smoothness, -best.gap)
                    });
                    if better {
                        best = Some(join);
                    }
                }
            }
        }
    }
    best
}

/// The join of the given ends, if they meet within `tolerance`.
fn candidate(
    open: &[Piece],
    a: usize,
    end_a: bool,
    b: usize,
    end_b: bool,
    tolerance: f64,
    eps: f64,
) -> Option<Join> {
    let (pa, pb) = (&open[a], &open[b]);
    let point_a = if end_a { pa.end() } else { pa.start() };
    let point_b = if end_b { pb.end() } else { pb.start() };
    let gap = point_a.distance(point_b);
    if gap > tolerance {
        return None;
    }
    // Travel direction arriving at the join along a, and leaving it along b.
    let arrive = if end_a {
        pa.exit_tangent(eps)
    } else {
        -pa.entry_tangent(eps)
    };
    let leave = if end_b {
        -pb.exit_tangent(eps)
    } else {
        pb.entry_tangent(eps)
    };
    Some(Join {
        a,
        end_a,
        b,
        end_b,
        smoothness: arrive.dot(leave),
        gap,
    })
}

/// `a` followed by `b`, bridging the gap between them with a line if it is not zero.
fn concatenate(mut a: Piece, b: Piece) -> Piece {
    let (end, start) = (a.end(), b.start());
    if end != start {
        a.segs.push(PathSeg::Line(Line::new(end, start)));
    }
    a.segs.extend(b.segs);
    a
}
