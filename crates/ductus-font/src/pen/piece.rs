//! A working stroke: a run of segments, open or closed, and the geometry the rules need.

use kurbo::{
    BezPath, CubicBez, Line, ParamCurveArclen, PathEl, PathSeg, Point, QuadBez, Rect, Vec2,
};

use super::MAX_COORDINATE;

/// Accuracy of arc-length computations, relative to the em: far below anything the rules compare.
const ARCLEN_ACCURACY_EM: f64 = 1e-9;

/// Tangent of a stroke without extent (a dot): any unit vector works; left-to-right is the
/// direction of writing.
const FALLBACK_TANGENT: Vec2 = Vec2::new(1.0, 0.0);

/// One pen movement being assembled: segments in travel order, each starting where the previous
/// one ends. A dot is a piece whose segments all have zero extent (or a single zero-length line).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Piece {
    /// The segments in travel order; never empty.
    pub(super) segs: Vec<PathSeg>,
    /// Whether the pen returns to the start (the path is a loop).
    pub(super) closed: bool,
}

impl Piece {
    /// Where the pen goes down.
    pub(super) fn start(&self) -> Point {
        seg_start(&self.segs[0])
    }

    /// Where the pen lifts.
    pub(super) fn end(&self) -> Point {
        self.segs.last().map_or_else(|| self.start(), seg_end)
    }

    /// The same piece travelled the other way.
    pub(super) fn reversed(&self) -> Piece {
        Piece {
            segs: self.segs.iter().rev().map(PathSeg::reverse).collect(),
            closed: self.closed,
        }
    }

    /// Bounding box of the curve (not of the control points).
    pub(super) fn bbox(&self) -> Rect {
        let mut rect = Rect::from_points(self.start(), self.start());
        for seg in &self.segs {
            rect = rect.union(kurbo::Shape::bounding_box(seg));
        }
        rect
    }

    /// Larger side of the bounding box.
    pub(super) fn size(&self) -> f64 {
        let b = self.bbox();
        b.width().max(b.height())
    }

    /// Arc length, accurate to far below the tolerances used (`em` scales the accuracy).
    pub(super) fn arclen(&self, em: f64) -> f64 {
        self.segs
            .iter()
            .map(|s| s.arclen(ARCLEN_ACCURACY_EM * em))
            .sum()
    }

    /// Whether the piece has no extent beyond `eps`: a dot.
    pub(super) fn is_dot(&self, eps: f64) -> bool {
        self.size() <= eps
    }

    /// Unit tangent at the start in travel direction; (1, 0) when the piece has no extent.
    pub(super) fn entry_tangent(&self, eps: f64) -> Vec2 {
        self.first_direction(eps).unwrap_or(FALLBACK_TANGENT)
    }

    /// Unit tangent at the end in travel direction; (1, 0) when the piece has no extent.
    pub(super) fn exit_tangent(&self, eps: f64) -> Vec2 {
        self.reversed()
            .first_direction(eps)
            .map_or(FALLBACK_TANGENT, |d| -d)
    }

    /// Direction from the start to the first point (control points included) farther than `eps`:
    /// the limit of the derivative at the start, also where leading control points coincide.
    fn first_direction(&self, eps: f64) -> Option<Vec2> {
        self.segs.iter().find_map(|seg| {
            let pts = seg_points(seg);
            pts[1..]
                .iter()
                .map(|q| *q - pts[0])
                .find(|d| d.hypot() > eps)
                .map(Vec2::normalize)
        })
    }

    /// The piece as a one-subpath `BezPath`, closed with `ClosePath` for loops.
    pub(super) fn to_path(&self) -> BezPath {
        let mut path = BezPath::new();
        path.move_to(self.start());
        for seg in &self.segs {
            path.push(seg.as_path_el());
        }
        if self.closed {
            path.close_path();
        }
        path
    }
}

/// Start point of a segment.
pub(super) fn seg_start(seg: &PathSeg) -> Point {
    match seg {
        PathSeg::Line(l) => l.p0,
        PathSeg::Quad(q) => q.p0,
        PathSeg::Cubic(c) => c.p0,
    }
}

/// End point of a segment.
pub(super) fn seg_end(seg: &PathSeg) -> Point {
    match seg {
        PathSeg::Line(l) => l.p1,
        PathSeg::Quad(q) => q.p2,
        PathSeg::Cubic(c) => c.p3,
    }
}

/// The segment with its start point moved to `p` (used to make split points bit-identical).
pub(super) fn with_start(seg: PathSeg, p: Point) -> PathSeg {
    match seg {
        PathSeg::Line(l) => PathSeg::Line(Line::new(p, l.p1)),
        PathSeg::Quad(q) => PathSeg::Quad(QuadBez::new(p, q.p1, q.p2)),
        PathSeg::Cubic(c) => PathSeg::Cubic(CubicBez::new(p, c.p1, c.p2, c.p3)),
    }
}

/// The segment with its end point moved to `p`.
pub(super) fn with_end(seg: PathSeg, p: Point) -> PathSeg {
    with_start(seg.reverse(), p).reverse()
}

/// All points of a segment, control points included, in order.
pub(super) fn seg_points(seg: &PathSeg) -> Vec<Point> {
    match seg {
        PathSeg::Line(l) => vec![l.p0, l.p1],
        PathSeg::Quad(q) => vec![q.p0, q.p1, q.p2],
        PathSeg::Cubic(c) => vec![c.p0, c.p1, c.p2, c.p3],
    }
}

/// Splits a path into pieces, one per subpath, dropping subpaths with a non-finite coordinate or
/// one beyond [`MAX_COORDINATE`].
///
/// Tolerates malformed element sequences instead of panicking: a drawing element before any
/// `MoveTo` starts a subpath at its own end point, a `ClosePath` with nothing open is ignored, and
/// a `MoveTo` with no drawing after it becomes a dot (a zero-length line), so no point is lost.
pub(super) fn split_subpaths(path: &BezPath) -> Vec<Piece> {
    let mut pieces = Vec::new();
    let mut current: Option<Builder> = None;
    for el in path.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                pieces.extend(current.take().and_then(Builder::finish));
                current = Some(Builder::new(p));
            }
            PathEl::ClosePath => {
                if let Some(mut b) = current.take() {
                    b.close();
                    let start = b.start;
                    pieces.extend(b.finish());
                    // Drawing after a ClosePath continues from the subpath's start.
                    current = Some(Builder::new(start));
                    if let Some(c) = current.as_mut() {
                        c.after_close = true;
                    }
                }
            }
            drawing => {
                let b = current.get_or_insert_with(|| Builder::new(el_end(drawing)));
                b.push(drawing);
            }
        }
    }
    pieces.extend(current.and_then(Builder::finish));
    pieces
}

/// End point of a drawing element (MoveTo included for completeness).
fn el_end(el: PathEl) -> Point {
    match el {
        PathEl::MoveTo(p) | PathEl::LineTo(p) | PathEl::QuadTo(_, p) | PathEl::CurveTo(_, _, p) => {
            p
        }
        PathEl::ClosePath => Point::ORIGIN,
    }
}

/// Whether a point is finite and within [`MAX_COORDINATE`].
fn is_usable(p: Point) -> bool {
    p.x.abs() <= MAX_COORDINATE && p.y.abs() <= MAX_COORDINATE
}

/// Collects the segments of one subpath.
struct Builder {
    start: Point,
    last: Point,
    segs: Vec<PathSeg>,
    closed: bool,
    finite: bool,
    /// Started implicitly after a `ClosePath`: an empty one is not a dot of its own.
    after_close: bool,
}

impl Builder {
    fn new(start: Point) -> Self {
        Builder {
            start,
            last: start,
            segs: Vec::new(),
            closed: false,
            finite: is_usable(start),
            after_close: false,
        }
    }

    fn push(&mut self, el: PathEl) {
        let seg = match el {
            PathEl::LineTo(p) => PathSeg::Line(Line::new(self.last, p)),
            PathEl::QuadTo(p1, p2) => PathSeg::Quad(QuadBez::new(self.last, p1, p2)),
            PathEl::CurveTo(p1, p2, p3) => PathSeg::Cubic(CubicBez::new(self.last, p1, p2, p3)),
            PathEl::MoveTo(_) | PathEl::ClosePath => return,
        };
        self.finite &= seg_points(&seg).iter().all(|p| is_usable(*p));
        self.last = seg_end(&seg);
        self.segs.push(seg);
    }

    fn close(&mut self) {
        if self.last != self.start {
            self.push(PathEl::LineTo(self.start));
        }
        self.closed = true;
    }

    fn finish(mut self) -> Option<Piece> {
        if !self.finite {
            return None;
        }
        if self.segs.is_empty() {
            if self.after_close {
                return None;
            }
            self.segs
                .push(PathSeg::Line(Line::new(self.start, self.start)));
        }
        Some(Piece {
            segs: self.segs,
            closed: self.closed,
        })
    }
}
