//! Stage 1: the glyph's filled region as pixels, by the non-zero winding rule, with the exact
//! coverage of each pixel.

use kurbo::{Affine, BezPath, PathEl, Point, Rect};

use super::{Budget, CenterlineError, FLATTEN_TOLERANCE_PX, MARGIN_PX, MAX_PIXELS, MIN_COVERAGE};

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

/// The inside pixels (1) of the outline: those at least [`MIN_COVERAGE`] covered by the
/// non-zero fill.
///
/// Coverage is the exact signed area of the outline in each pixel, accumulated along each row
/// (the method of font rasterisers such as font-rs), clamped to 1 in magnitude: overlapping
/// contours of the same orientation add up to full coverage (their union), opposite ones cancel
/// (a counter, or a zero-area contour), as the non-zero rule has it for whole pixels.
pub(super) fn fill(
    outline: &[BezPath],
    grid: &Grid,
    budget: &Budget,
) -> Result<Vec<u8>, CenterlineError> {
    let (w, h) = (grid.width, grid.height);
    let stride = w + 2;
    let mut filler = Filler {
        area: vec![0.0; stride * h],
        stride,
        height: h,
        start: None,
        current: None,
    };
    let to_pixels = grid.pixel_transform();
    for path in outline {
        // The work of a segment is the pixel rows it crosses (the filler's cost), at least one.
        let (mut work, mut last) = (0u64, None::<kurbo::Point>);
        kurbo::flatten(
            path.iter().map(|el| to_pixels * el),
            FLATTEN_TOLERANCE_PX,
            |el| {
                if let PathEl::MoveTo(p) | PathEl::LineTo(p) = el {
                    let rows = last.map_or(0.0, |q| (p.y - q.y).abs().min(1e12));
                    work = work.saturating_add(1 + rows as u64);
                    last = Some(p);
                }
                filler.element(el)
            },
        );
        filler.close();
        filler.start = None;
        filler.current = None;
        budget.spend(work, "filling")?;
    }
    let mut mask = vec![0u8; w * h];
    for (row_area, row_mask) in filler.area.chunks(stride).zip(mask.chunks_mut(w)) {
        let mut coverage = 0.0f32;
        for (a, m) in row_area.iter().zip(row_mask) {
            coverage += *a;
            *m = u8::from(coverage.abs() >= MIN_COVERAGE);
        }
    }
    // The margin is outside by construction (rounding residue aside): make it certain, since
    // the later stages look at every inside pixel's neighbours.
    for j in 0..h {
        for i in 0..w {
            if i < MARGIN_PX || j < MARGIN_PX || i + MARGIN_PX >= w || j + MARGIN_PX >= h {
                mask[j * w + i] = 0;
            }
        }
    }
    Ok(mask)
}

/// Accumulates the signed area each flattened edge adds to the pixels of each row: the running
/// sum of a row's values is the coverage of each pixel (font-rs's accumulation buffer).
struct Filler {
    /// `stride` values a row (two beyond the image, where edges at its right end spill).
    area: Vec<f32>,
    stride: usize,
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
            (1.0, p0, p1)
        } else {
            (-1.0, p1, p0)
        };
        let dxdy = (b.x - a.x) / (b.y - a.y);
        let h = self.height as f64;
        let last = (self.stride - 1) as f64;
        let cell = |x: f64| x.clamp(0.0, last) as usize;
        let y_start = a.y.clamp(0.0, h);
        let y_end = b.y.clamp(0.0, h);
        let mut x = a.x + (y_start - a.y) * dxdy;
        let mut y = y_start;
        while y < y_end {
            let row = y.floor();
            let next_y = (row + 1.0).min(y_end);
            let dy = next_y - y;
            let next_x = x + dxdy * dy;
            let d = dy * dir;
            let line = &mut self.area[row as usize * self.stride..][..self.stride];
            let (x0, x1) = if x < next_x { (x, next_x) } else { (next_x, x) };
            let (x0_floor, x1_ceil) = (x0.floor(), x1.ceil());
            let (i0, i1) = (cell(x0_floor), cell(x1_ceil));
            if x1_ceil <= x0_floor + 1.0 {
                // Within one pixel: the part right of the edge's mid x spills to the next.
                let right = 0.5 * (x + next_x) - x0_floor;
                line[i0] += (d - d * right) as f32;
                line[cell(x0_floor + 1.0)] += (d * right) as f32;
            } else {
                let s = (x1 - x0).recip();
                let x0f = x0 - x0_floor;
                let a0 = 0.5 * s * (1.0 - x0f) * (1.0 - x0f);
                let x1f = x1 - x1_ceil + 1.0;
                let am = 0.5 * s * x1f * x1f;
                line[i0] += (d * a0) as f32;
                if x1_ceil == x0_floor + 2.0 {
                    line[cell(x0_floor + 1.0)] += (d * (1.0 - a0 - am)) as f32;
                } else {
                    let a1 = s * (1.5 - x0f);
                    line[cell(x0_floor + 1.0)] += (d * (a1 - a0)) as f32;
                    for xi in i0 + 2..i1.saturating_sub(1) {
                        line[xi] += (d * s) as f32;
                    }
                    let a2 = a1 + (x1_ceil - x0_floor - 3.0) * s;
                    line[cell(x1_ceil - 1.0)] += (d * (1.0 - a2 - am)) as f32;
                }
                line[i1] += (d * am) as f32;
            }
            x = next_x;
            y = next_y;
        }
    }
}

/// Fills the holes (outside regions not connected to the border, 4-connected) of fewer than
/// `max_area` pixels.
pub(super) fn fill_small_holes(mask: &mut [u8], w: usize, h: usize, max_area: f64) {
    const OUT: u8 = 2;
    const HOLE: u8 = 3;
    // Marks the 4-connected outside pixels from `seed` with `mark`; returns them if asked.
    let flood = |mask: &mut [u8], seed: usize, mark: u8, region: &mut Option<Vec<usize>>| {
        let mut stack = vec![seed];
        mask[seed] = mark;
        while let Some(p) = stack.pop() {
            if let Some(region) = region.as_mut() {
                region.push(p);
            }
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
                }
            }
        }
    };
    // Outside pixels reachable from the border (the margin is outside).
    if mask.first() == Some(&0) {
        flood(mask, 0, OUT, &mut None);
    }
    for seed in 0..mask.len() {
        if mask[seed] == 0 {
            let mut region = Some(Vec::new());
            flood(mask, seed, HOLE, &mut region);
            let region = region.unwrap_or_default();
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
