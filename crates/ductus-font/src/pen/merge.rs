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
/// continuation is joined first, as a writer goes straight on through a junction; each end joins
/// at most once. A gap that is not exactly zero is bridged with a straight line, so that no input
/// point moves.
pub(super) fn merge(pieces: Vec<Piece>, tolerance: f64, eps: f64) -> Vec<Piece> {
    let (open, mut done): (Vec<Piece>, Vec<Piece>) = pieces
        .into_iter()
        .partition(|p| !p.closed && !p.is_dot(eps));
    let chains = if open.len() <= MAX_RULE_PIECES {
        chain(open, tolerance, eps)
    } else {
        open
    };
    for mut piece in chains {
        close_if_ends_meet(&mut piece, tolerance);
        done.push(piece);
    }
    done
}

/// Index of an end: `2 * piece`, plus one for the end (rather than the start).
fn end_id(piece: usize, end: bool) -> usize {
    2 * piece + usize::from(end)
}

/// Chooses the joins (best first, each end at most once, never closing a chain on itself: that
/// is [`close_if_ends_meet`]'s job) and concatenates the pieces along them.
fn chain(open: Vec<Piece>, tolerance: f64, eps: f64) -> Vec<Piece> {
    let n = open.len();
    let mut joins = candidates(&open, tolerance, eps);
    joins.sort_by(|x, y| {
        y.smoothness
            .total_cmp(&x.smoothness)
            .then(x.gap.total_cmp(&y.gap))
            .then((x.a, x.b, x.end_a, x.end_b).cmp(&(y.a, y.b, y.end_a, y.end_b)))
    });
    let mut partner: Vec<Option<usize>> = vec![None; 2 * n];
    let mut chain_of: Vec<usize> = (0..n).collect();
    for join in joins {
        let (ea, eb) = (end_id(join.a, join.end_a), end_id(join.b, join.end_b));
        if partner[ea].is_some() || partner[eb].is_some() {
            continue;
        }
        let (ca, cb) = (root(&mut chain_of, join.a), root(&mut chain_of, join.b));
        if ca == cb {
            continue;
        }
        chain_of[ca] = cb;
        partner[ea] = Some(eb);
        partner[eb] = Some(ea);
    }
    let mut pieces: Vec<Option<Piece>> = open.into_iter().map(Some).collect();
    let mut out = Vec::new();
    for first in 0..n {
        // Walk each chain from its first piece with a free end (chains have no cycles).
        let start_free = partner[end_id(first, false)].is_none();
        let end_free = partner[end_id(first, true)].is_none();
        if !(start_free || end_free) {
            continue;
        }
        let Some(piece) = pieces[first].take() else {
            continue;
        };
        let mut merged = if start_free { piece } else { piece.reversed() };
        let mut leaving = end_id(first, start_free);
        while let Some(next) = partner[leaving] {
            let (index, entered_at_end) = (next / 2, next % 2 == 1);
            let Some(piece) = pieces[index].take() else {
                break;
            };
            let piece = if entered_at_end {
                piece.reversed()
            } else {
                piece
            };
            merged = concatenate(merged, piece);
            leaving = end_id(index, !entered_at_end);
        }
        out.push(merged);
    }
    // Nothing is left over, as no chain is a cycle; kept for safety all the same.
    out.extend(pieces.into_iter().flatten());
    out
}

/// The chain a piece belongs to (union-find root, with path halving).
fn root(chain_of: &mut [usize], mut i: usize) -> usize {
    while chain_of[i] != i {
        chain_of[i] = chain_of[chain_of[i]];
        i = chain_of[i];
    }
    i
}

/// All joins between ends of distinct pieces that meet within `tolerance`.
fn candidates(open: &[Piece], tolerance: f64, eps: f64) -> Vec<Join> {
    let mut joins = Vec::new();
    for a in 0..open.len() {
        for b in a + 1..open.len() {
            for end_a in [false, true] {
                for end_b in [false, true] {
                    joins.extend(candidate(open, a, end_a, b, end_b, tolerance, eps));
                }
            }
        }
    }
    joins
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
