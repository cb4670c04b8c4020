//! Glyph outlines from ttf-parser into one [`BezPath`] per contour.

use kurbo::{BezPath, PathEl, Point};

/// Largest coordinate magnitude accepted, in font units. glyf coordinates are 16-bit, so they
/// stay below 32 768 even after variations; CFF numbers can be larger reals, but no real design
/// comes near a million units, and such values only appear in corrupt or hostile charstrings.
pub const MAX_COORDINATE: f64 = 1.0e6;

/// Why a glyph's outline was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OutlineFault {
    /// A coordinate is NaN, infinite or beyond [`MAX_COORDINATE`].
    AbsurdCoordinate,
    /// A drawing command came before any `move_to`.
    NoMoveTo,
}

/// Collects the contours of one glyph as closed [`BezPath`]s.
///
/// Each contour ends in `ClosePath`. A final `LineTo` back to the contour's start is removed
/// first (ttf-parser writes the implicit closing line of glyf contours explicitly, CFF does not),
/// so that both formats come out the same: the closing line is represented by `ClosePath` alone,
/// and a contour whose last point is its start returned there by itself.
#[derive(Debug, Default)]
pub(crate) struct ContourCollector {
    contours: Vec<BezPath>,
    current: Option<BezPath>,
    start: Point,
    fault: Option<OutlineFault>,
}

impl ContourCollector {
    /// The contours read, or the first fault seen.
    pub(crate) fn finish(mut self) -> Result<Vec<BezPath>, OutlineFault> {
        self.close_current();
        match self.fault {
            Some(fault) => Err(fault),
            None => Ok(self.contours),
        }
    }

    fn point(&mut self, x: f32, y: f32) -> Option<Point> {
        let p = Point::new(f64::from(x), f64::from(y));
        let sane = |v: f64| v.is_finite() && v.abs() <= MAX_COORDINATE;
        if sane(p.x) && sane(p.y) {
            Some(p)
        } else {
            self.fault.get_or_insert(OutlineFault::AbsurdCoordinate);
            None
        }
    }

    fn current(&mut self) -> Option<&mut BezPath> {
        if self.current.is_none() {
            self.fault.get_or_insert(OutlineFault::NoMoveTo);
        }
        self.current.as_mut()
    }

    fn close_current(&mut self) {
        let Some(mut path) = self.current.take() else {
            return;
        };
        if let Some(PathEl::LineTo(p)) = path.elements().last()
            && *p == self.start
        {
            path.pop();
        }
        // A lone move_to draws nothing: drop it.
        if path.elements().len() > 1 {
            path.close_path();
            self.contours.push(path);
        }
    }
}

impl ttf_parser::OutlineBuilder for ContourCollector {
    fn move_to(&mut self, x: f32, y: f32) {
        self.close_current();
        if let Some(p) = self.point(x, y) {
            let mut path = BezPath::new();
            path.move_to(p);
            self.start = p;
            self.current = Some(path);
        }
    }

    fn line_to(&mut self, x: f32, y: f32) {
        if let Some(p) = self.point(x, y)
            && let Some(path) = self.current()
        {
            path.line_to(p);
        }
    }

    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        if let (Some(p1), Some(p)) = (self.point(x1, y1), self.point(x, y))
            && let Some(path) = self.current()
        {
            path.quad_to(p1, p);
        }
    }

    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        if let (Some(p1), Some(p2), Some(p)) =
            (self.point(x1, y1), self.point(x2, y2), self.point(x, y))
            && let Some(path) = self.current()
        {
            path.curve_to(p1, p2, p);
        }
    }

    fn close(&mut self) {
        self.close_current();
    }
}

/// Reads the contours of glyph `id`: empty for blank glyphs (and for glyphs ttf-parser cannot
/// outline), an error for outlines with absurd coordinates.
pub(crate) fn contours(
    face: &ttf_parser::Face<'_>,
    id: ttf_parser::GlyphId,
) -> Result<Vec<BezPath>, OutlineFault> {
    let mut collector = ContourCollector::default();
    if face.outline_glyph(id, &mut collector).is_none() {
        return Ok(Vec::new());
    }
    collector.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ttf_parser::OutlineBuilder;

    #[test]
    fn explicit_closing_line_becomes_close_path() {
        let mut c = ContourCollector::default();
        c.move_to(0.0, 0.0);
        c.line_to(10.0, 0.0);
        c.line_to(0.0, 0.0);
        c.close();
        let contours = c.finish().expect("valid");
        assert_eq!(contours.len(), 1);
        assert_eq!(
            contours[0].elements(),
            &[
                PathEl::MoveTo(Point::ZERO),
                PathEl::LineTo(Point::new(10.0, 0.0)),
                PathEl::ClosePath
            ]
        );
    }

    #[test]
    fn absurd_and_orphan_points_are_faults() {
        let mut c = ContourCollector::default();
        c.move_to(0.0, 0.0);
        c.line_to(f32::NAN, 0.0);
        assert_eq!(c.finish(), Err(OutlineFault::AbsurdCoordinate));
        let mut c = ContourCollector::default();
        c.line_to(1.0, 0.0);
        assert_eq!(c.finish(), Err(OutlineFault::NoMoveTo));
        let mut c = ContourCollector::default();
        c.move_to(2.0e7, 0.0);
        assert_eq!(c.finish(), Err(OutlineFault::AbsurdCoordinate));
    }
}
