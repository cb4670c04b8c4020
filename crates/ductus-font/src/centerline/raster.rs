//! Stage 1: the glyph's filled region as pixels, by the non-zero winding rule.

use kurbo::{Affine, BezPath, PathEl, Point, Rect};

use super::{CenterlineError, Clock, FLATTEN_TOLERANCE_PX, MARGIN_PX, MAX_PIXELS};

/// Where the pixels are. Pixel `(i, j)` covers `[i, i + 1) × [j, j + 1)` of pixel space (y up,
/// row 0 at the bottom); a point of pixel space is `origin + p / scale` in font units.
#[derive(Clone, Copy, Debug)]
pub(super) struct Grid {
    pub(super) width: usize,
    pub(super) height: usize,
    /// Pixels per font unit.
    pub(super) scale: f64,
    /// The font-unit point at pixel-space (0, 0).
    pub(super) origin: Point,
}

impl Grid {
    /// Pixel-space point `p` in font units.
    pub(super) fn font_point(self, p: Point) -> Point {
        Point::new(
            self.origin.x + p.x / self.scale,
            self.origin.y + p.y / self.scale,
        )
    }

    /// The map from font units to pixel space.
    fn pixel_transform(self) -> Affine {
        let s = self.scale;
        Affine::new([s, 0.0, 0.0, s, -self.origin.x * s, -self.origin.y * s])
    }
}

/// The raster the outline needs, or `None` for an outline that draws nothing.
pub(super) fn grid(
    outline: &[BezPath],
    units_per_em: f64,
    resolution: f64,
) -> Result<Option<Grid>, CenterlineError> {
    let mut bounds: Option<Rect> = None;
    let mut add = |p: Point| {
        bounds = Some(bounds.map_or(Rect::from_points(p, p), |b| b.union_pt(p)));
    };
    for (index, path) in outline.iter().enumerate() {
        let mut pending_move = None;
        for el in path.elements() {
            let points: &[Point] = match el {
                PathEl::MoveTo(p) => {
                    pending_move = Some(*p);
                    std::slice::from_ref(p)
                }
                PathEl::LineTo(p) => std::slice::from_ref(p),
                PathEl::QuadTo(a, b) => &[*a, *b],
                PathEl::CurveTo(a, b, c) => &[*a, *b, *c],
                PathEl::ClosePath => &[],
            };
            if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
                return Err(CenterlineError::NonFinite { path: index });
            }
            // A lone MoveTo draws nothing: only subpaths with segments count for the box.
            if !matches!(el, PathEl::MoveTo(_) | PathEl::ClosePath) {
                if let Some(m) = pending_move.take() {
                    add(m);
                }
                points.iter().copied().for_each(&mut add);
            }
        }
    }
    let Some(bounds) = bounds else {
        return Ok(None);
    };
    let scale = resolution / units_per_em;
    let margin = MARGIN_PX as f64;
    let width = (bounds.width() * scale).ceil() + 2.0 * margin + 1.0;
    let height = (bounds.height() * scale).ceil() + 2.0 * margin + 1.0;
    let pixels = width * height;
    if !pixels.is_finite() || pixels > MAX_PIXELS as f64 {
        return Err(CenterlineError::TooLarge {
            width,
            height,
            limit: MAX_PIXELS,
        });
    }
    Ok(Some(Grid {
        width: width as usize,
        height: height as usize,
        scale,
        origin: Point::new(bounds.x0 - margin / scale, bounds.y0 - margin / scale),
    }))
}

/// The inside pixels (1) of the outline by the non-zero rule, sampled at pixel centres.
pub(super) fn fill(
    outline: &[BezPath],
    grid: &Grid,
    clock: &Clock,
) -> Result<Vec<u8>, CenterlineError> {
    let (w, h) = (grid.width, grid.height);
    let mut filler = Filler {
        delta: vec![0; w * h],
        width: w,
        height: h,
        start: None,
        current: None,
    };
    let to_pixels = grid.pixel_transform();
    for path in outline {
        kurbo::flatten(
            path.iter().map(|el| to_pixels * el),
            FLATTEN_TOLERANCE_PX,
            |el| filler.element(el),
        );
        filler.close();
        filler.start = None;
        filler.current = None;
        clock.check("filling")?;
    }
    let mut mask = vec![0u8; w * h];
    for (row_delta, row_mask) in filler.delta.chunks(w).zip(mask.chunks_mut(w)) {
        let mut winding = 0i32;
        for (d, m) in row_delta.iter().zip(row_mask) {
            winding = winding.wrapping_add(*d);
            *m = u8::from(winding != 0);
        }
    }
    Ok(mask)
}

/// Accumulates the winding changes of the flattened edges: `delta[j][i]` is the sum of the
/// directions of the edges crossing row `j`'s centre line just left of pixel `i`'s centre.
struct Filler {
    delta: Vec<i32>,
    width: usize,
    height: usize,
    start: Option<Point>,
    current: Option<Point>,
}

impl Filler {
    fn element(&mut self, el: PathEl) {
        match el {
            PathEl::MoveTo(p) => {
                self.close();
                self.start = Some(p);
                self.current = Some(p);
            }
            PathEl::LineTo(p) => {
                match self.current {
                    Some(c) => self.edge(c, p),
                    None => self.start = Some(p),
                }
                self.current = Some(p);
            }
            PathEl::ClosePath => {
                self.close();
                self.current = self.start;
            }
            // Flattening gives lines only.
            PathEl::QuadTo(..) | PathEl::CurveTo(..) => {}
        }
    }

    /// The closing edge of the current subpath (filling closes every subpath).
    fn close(&mut self) {
        if let (Some(c), Some(s)) = (self.current, self.start) {
            self.edge(c, s);
        }
    }

    fn edge(&mut self, p0: Point, p1: Point) {
        if p0.y == p1.y {
            return;
        }
        let (dir, a, b) = if p0.y < p1.y {
            (1, p0, p1)
        } else {
            (-1, p1, p0)
        };
        // Rows whose centre line y = j + 0.5 is in [a.y, b.y).
        let h = self.height as f64;
        let j0 = (a.y - 0.5).ceil().clamp(0.0, h) as usize;
        let j1 = (b.y - 0.5).ceil().clamp(0.0, h) as usize;
        let slope = (b.x - a.x) / (b.y - a.y);
        let w = self.width as f64;
        for j in j0..j1 {
            let x = a.x + (j as f64 + 0.5 - a.y) * slope;
            // The first pixel whose centre is right of the crossing.
            let i = ((x - 0.5).floor() + 1.0).clamp(0.0, w) as usize;
            if i < self.width {
                let cell = &mut self.delta[j * self.width + i];
                *cell = cell.wrapping_add(dir);
            }
        }
    }
}

/// Fills the holes (outside regions not connected to the border, 4-connected) of fewer than
/// `max_area` pixels.
pub(super) fn fill_small_holes(mask: &mut [u8], w: usize, h: usize, max_area: f64) {
    const OUT: u8 = 2;
    let mut stack = Vec::new();
    let flood = |mask: &mut [u8], seed: usize, stack: &mut Vec<usize>, mark: u8| {
        let mut region = vec![seed];
        mask[seed] = mark;
        stack.push(seed);
        while let Some(p) = stack.pop() {
            let (i, j) = (p % w, p / w);
            let neighbours = [
                (i > 0).then(|| p - 1),
                (i + 1 < w).then(|| p + 1),
                (j > 0).then(|| p - w),
                (j + 1 < h).then(|| p + w),
            ];
            for q in neighbours.into_iter().flatten() {
                if mask[q] == 0 {
                    mask[q] = mark;
                    stack.push(q);
                    region.push(q);
                }
            }
        }
        region
    };
    // Outside pixels reachable from the border (the margin is outside).
    if mask.first() == Some(&0) {
        flood(mask, 0, &mut stack, OUT);
    }
    for seed in 0..mask.len() {
        if mask[seed] == 0 {
            const HOLE: u8 = 3;
            let region = flood(mask, seed, &mut stack, HOLE);
            let fill = if (region.len() as f64) < max_area {
                1
            } else {
                OUT
            };
            for p in region {
                mask[p] = fill;
            }
        }
    }
    for m in mask.iter_mut() {
        *m = u8::from(*m == 1);
    }
}
