//! Outlines in font units → TrueType contours: integer points, quadratic curves only.

use kurbo::{BezPath, PathEl, Point};
use read_fonts::tables::glyf::CurvePoint;
use write_fonts::tables::glyf::{Bbox, Contour, SimpleGlyph};

/// One piece of a contour on the integer grid: an optional quadratic control point and the
/// on-curve point it ends at.
type Piece = (Option<[i16; 2]>, [i16; 2]);

/// The TrueType glyph of `path` (font units, y up): every cubic split into quadratics within
/// `tolerance` units, points rounded to integers, repeated points and the middle points of
/// straight runs removed, contours that enclose nothing dropped. `None` for an empty outline.
/// A coordinate that is not finite or does not fit in 16 bits is an error (its description).
pub(crate) fn simple_glyph(path: &BezPath, tolerance: f64) -> Result<Option<SimpleGlyph>, String> {
    let mut contours = Vec::new();
    let mut start: Option<[i16; 2]> = None;
    let mut pieces: Vec<Piece> = Vec::new();
    let mut last = Point::ZERO;
    for element in path.elements() {
        match *element {
            PathEl::MoveTo(p) => {
                if let Some(start) = start.take() {
                    contours.extend(contour(start, std::mem::take(&mut pieces)));
                }
                start = Some(grid(p)?);
                last = p;
            }
            PathEl::LineTo(p) => {
                pieces.push((None, grid(p)?));
                last = p;
            }
            PathEl::QuadTo(c, p) => {
                pieces.push((Some(grid(c)?), grid(p)?));
                last = p;
            }
            PathEl::CurveTo(c1, c2, p) => {
                let cubic = kurbo::CubicBez::new(last, c1, c2, p);
                for (_, _, quad) in cubic.to_quads(tolerance) {
                    pieces.push((Some(grid(quad.p1)?), grid(quad.p2)?));
                }
                last = p;
            }
            PathEl::ClosePath => {
                if let Some(start) = start.take() {
                    contours.extend(contour(start, std::mem::take(&mut pieces)));
                }
            }
        }
        if start.is_none() && !pieces.is_empty() {
            return Err("a path segment comes before any move-to".into());
        }
    }
    if let Some(start) = start {
        contours.extend(contour(start, pieces));
    }
    if contours.is_empty() {
        return Ok(None);
    }
    let mut bbox = Bbox {
        x_min: i16::MAX,
        y_min: i16::MAX,
        x_max: i16::MIN,
        y_max: i16::MIN,
    };
    for point in contours.iter().flatten() {
        bbox.x_min = bbox.x_min.min(point.x);
        bbox.y_min = bbox.y_min.min(point.y);
        bbox.x_max = bbox.x_max.max(point.x);
        bbox.y_max = bbox.y_max.max(point.y);
    }
    Ok(Some(SimpleGlyph {
        bbox,
        contours: contours.into_iter().map(Contour::from).collect(),
        instructions: Vec::new(),
        overlaps: false,
    }))
}

/// A point rounded to the integer grid of font units.
fn grid(p: Point) -> Result<[i16; 2], String> {
    let round = |v: f64| {
        let r = v.round();
        if r.is_finite() && (f64::from(i16::MIN)..=f64::from(i16::MAX)).contains(&r) {
            Ok(r as i16)
        } else {
            Err(format!(
                "the point ({}, {}) is outside the 16-bit range of font units",
                p.x, p.y
            ))
        }
    };
    Ok([round(p.x)?, round(p.y)?])
}

/// The points of one closed contour from `start` through `pieces`, or `None` when nothing is
/// left that encloses an area.
fn contour(start: [i16; 2], pieces: Vec<Piece>) -> Option<Vec<CurvePoint>> {
    // Repeated on-curve points (lines of length zero) go; the closing point is implicit.
    let mut kept: Vec<Piece> = Vec::with_capacity(pieces.len());
    let mut at = start;
    for piece in pieces {
        if piece.0.is_none() && piece.1 == at {
            continue;
        }
        at = piece.1;
        kept.push(piece);
    }
    // The contour as a cycle of on-curve points, each with the control point before it: the
    // start's is the closing segment's (none for the straight line back to it).
    let mut closing = None;
    if kept.last().is_some_and(|p| p.1 == start) {
        closing = kept.pop().and_then(|p| p.0);
    }
    let mut ring: Vec<Piece> = Vec::with_capacity(kept.len() + 1);
    ring.push((closing, start));
    ring.extend(kept);
    // A point between two straight segments on one line adds nothing.
    let mut i = 0;
    while i < ring.len() && ring.len() > 2 {
        let n = ring.len();
        let prev = ring[(i + n - 1) % n].1;
        let (into, here) = ring[i];
        let (out_of, next) = ring[(i + 1) % n];
        if into.is_none() && out_of.is_none() && collinear_between(prev, here, next) {
            ring.remove(i);
            // The point before may now be between two straight segments on one line.
            i = i.saturating_sub(1);
        } else {
            i += 1;
        }
    }
    let points: Vec<CurvePoint> = ring
        .iter()
        .flat_map(|&(control, point)| {
            control
                .map(|[x, y]| CurvePoint::off_curve(x, y))
                .into_iter()
                .chain(std::iter::once(CurvePoint::on_curve(point[0], point[1])))
        })
        .collect();
    let on_curve = ring.len();
    let area = twice_area(&points);
    (on_curve >= 2 && points.len() >= 3 && area != 0).then_some(points)
}

/// Whether `here` lies on the straight line from `prev` to `next`, between them.
fn collinear_between(prev: [i16; 2], here: [i16; 2], next: [i16; 2]) -> bool {
    let d1 = [
        i64::from(here[0]) - i64::from(prev[0]),
        i64::from(here[1]) - i64::from(prev[1]),
    ];
    let d2 = [
        i64::from(next[0]) - i64::from(here[0]),
        i64::from(next[1]) - i64::from(here[1]),
    ];
    d1[0] * d2[1] - d1[1] * d2[0] == 0 && d1[0] * d2[0] + d1[1] * d2[1] >= 0
}

/// Twice the signed area of the polygon of the points (control points included), which is
/// zero exactly when the contour encloses nothing on the grid.
fn twice_area(points: &[CurvePoint]) -> i64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            i64::from(a.x) * i64::from(b.y) - i64::from(b.x) * i64::from(a.y)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(path: &mut BezPath, x: f64, y: f64, side: f64) {
        path.move_to((x, y));
        path.line_to((x, y + side));
        path.line_to((x + side, y + side));
        path.line_to((x + side, y));
        path.close_path();
    }

    /// Points are rounded, straight runs and repeats collapse, the bounding box is exact.
    #[test]
    fn polygons_become_integer_contours() {
        let mut path = BezPath::new();
        path.move_to((0.2, 0.0));
        path.line_to((0.0, 50.0));
        path.line_to((0.4, 100.3)); // straight on from the last: dropped
        path.line_to((0.4, 100.1)); // the same point after rounding: dropped
        path.line_to((100.0, 100.0));
        path.line_to((100.0, 0.0));
        path.line_to((0.0, 0.0)); // back at the start: implicit
        path.close_path();
        let glyph = simple_glyph(&path, 1.0).unwrap().unwrap();
        assert_eq!(glyph.contours.len(), 1);
        let points: Vec<[i16; 2]> = glyph.contours[0].iter().map(|p| [p.x, p.y]).collect();
        assert_eq!(points, [[0, 0], [0, 100], [100, 100], [100, 0]]);
        assert!(glyph.contours[0].iter().all(|p| p.on_curve));
        let b = glyph.bbox;
        assert_eq!([b.x_min, b.y_min, b.x_max, b.y_max], [0, 0, 100, 100]);
    }

    /// A cubic becomes quadratics within the tolerance: every point of the quadratic spline
    /// lies within it of the cubic.
    #[test]
    fn cubics_become_quadratics_within_tolerance() {
        let cubic =
            kurbo::CubicBez::new((0.0, 0.0), (0.0, 550.0), (450.0, 1000.0), (1000.0, 1000.0));
        let mut path = BezPath::new();
        path.move_to(cubic.p0);
        path.curve_to(cubic.p1, cubic.p2, cubic.p3);
        path.line_to((1000.0, 0.0));
        path.close_path();
        let glyph = simple_glyph(&path, 1.0).unwrap().unwrap();
        let points = glyph.contours[0].iter().collect::<Vec<_>>();
        let off = points.iter().filter(|p| !p.on_curve).count();
        assert!(off >= 2, "{off} control points");
        // Rebuild the quadratic pieces (explicit on-curve points between them) and compare.
        let mut at = Point::new(0.0, 0.0);
        let mut i = 1;
        use kurbo::ParamCurveNearest;
        while i + 1 < points.len() && !points[i].on_curve {
            let c = Point::new(f64::from(points[i].x), f64::from(points[i].y));
            let p = Point::new(f64::from(points[i + 1].x), f64::from(points[i + 1].y));
            let quad = kurbo::QuadBez::new(at, c, p);
            for k in 0..=10 {
                let q = kurbo::ParamCurve::eval(&quad, f64::from(k) / 10.0);
                let near = cubic.nearest(q, 1e-6).distance_sq.sqrt();
                assert!(near < 2.0, "{near} units from the cubic");
            }
            at = p;
            i += 2;
        }
        assert_eq!(at, Point::new(1000.0, 1000.0));
    }

    /// Degenerate contours go; an empty path is an empty glyph; huge coordinates are refused.
    #[test]
    fn degenerate_and_out_of_range_outlines() {
        let mut path = BezPath::new();
        path.move_to((0.0, 0.0));
        path.line_to((10.0, 10.0));
        path.line_to((20.0, 20.0));
        path.close_path();
        square(&mut path, 0.0, 0.0, 0.3); // rounds to a point
        assert!(simple_glyph(&path, 1.0).unwrap().is_none());
        assert!(simple_glyph(&BezPath::new(), 1.0).unwrap().is_none());
        let mut big = BezPath::new();
        square(&mut big, 0.0, 0.0, 40_000.0);
        let error = simple_glyph(&big, 1.0).unwrap_err();
        assert!(error.contains("16-bit"), "{error}");
        let mut nan = BezPath::new();
        square(&mut nan, f64::NAN, 0.0, 1.0);
        assert!(simple_glyph(&nan, 1.0).is_err());
    }

    /// Two contours stay two, each with its own points.
    #[test]
    fn several_contours() {
        let mut path = BezPath::new();
        square(&mut path, 0.0, 0.0, 100.0);
        square(&mut path, 200.0, 0.0, 50.0);
        let glyph = simple_glyph(&path, 1.0).unwrap().unwrap();
        assert_eq!(glyph.contours.len(), 2);
        assert_eq!(glyph.bbox.x_max, 250);
    }
}
