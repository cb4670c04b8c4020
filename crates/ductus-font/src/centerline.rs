//! Centerlines: the pen paths of a filled glyph outline.
//!
//! Most fonts draw a stroke as the filled region between its two sides. [`centerlines`] recovers
//! what a pen would have followed: the centerlines (medial axis) of the filled region, split into
//! strokes the way a writer draws them, with the local stroke width at every vertex. The result
//! is in font units, y up, like the outline; the strokes are not yet ordered or oriented (that is
//! [`pen_strokes`](crate::pen_strokes)' job once they are pen paths).
//!
//! # Method: a raster medial axis
//!
//! Real outlines overlap and intersect themselves (Ecolier draws every letter as overlapping
//! pieces), so the method works on pixels, where a union is free and nothing is degenerate:
//!
//! 1. **Fill.** The paths are flattened (to [`FLATTEN_TOLERANCE_PX`]) and rasterised at
//!    [`CenterlineOptions::resolution`] pixels per em (default [`DEFAULT_RESOLUTION`]) with a
//!    [`MARGIN_PX`] border by the **non-zero winding rule**: the exact signed area of the
//!    outline in each pixel is accumulated along the rows, as font rasterisers do, and pixels
//!    at least [`MIN_COVERAGE`] covered are inside. Non-zero filling is how fonts are rendered,
//!    and it makes overlapping contours of the same orientation one region: their **union**
//!    (opposite ones cancel: counters). The low coverage threshold keeps hairlines thinner
//!    than a pixel connected. Holes smaller than [`MIN_HOLE_EM`] square (slivers where
//!    contours nearly touch) are filled.
//! 2. **Distance.** The exact Euclidean distance from each inside pixel to the nearest outside
//!    pixel, with which pixel that is (a column scan, then the Felzenszwalb–Huttenlocher lower
//!    envelope of parabolas along the rows). The distance to the outline is that less
//!    [`RADIUS_OFFSET_PX`]; the stroke width is twice the distance to the outline.
//! 3. **Skeleton.** Distance-ordered homotopic thinning: inside pixels are visited from the
//!    outline inwards (by increasing distance, exactly), and a pixel is removed when that keeps
//!    the topology (a *simple* pixel: 8-connected foreground, 4-connected background), unless
//!    it ends a line and is on the θ-medial axis ([`MEDIAL_ANGLE_DEG`]). What is left is a
//!    one-pixel-wide, connected skeleton on the ridge of the distance map: the medial axis,
//!    mostly without its branches into the corners of square ends. The skeleton is traced into
//!    a graph: nodes are line ends and junctions (adjacent junction pixels are one node),
//!    edges the pixel chains between them, and closed chains without a junction (an 'o') are
//!    cycles.
//! 4. **Prune.** Branches from a junction to a free end that reach (to the outline) less than
//!    [`CenterlineOptions::spur_factor`] × the stroke width at the junction are corner
//!    artifacts and are removed, repeatedly (all of a junction's at once, so that a square
//!    end's two corner branches go together); junctions joined by an edge shorter than
//!    [`JUNCTION_MERGE_FACTOR`] × their mean width become one node (the skeleton of an 'x'
//!    crossing is two 3-way junctions with a short edge between them: it becomes one 4-way
//!    junction). Nodes left with two branches are dissolved: the pen goes on.
//! 5. **Strokes.** At each junction the branches are paired by the smoothest continuation,
//!    greedily best pair first, when the turn is below [`MAX_TURN_DEG`]; the directions are
//!    measured from the edge of the junction region (its radius) to one branch width further
//!    out, where the skeleton is no longer bent by the junction. Edges joined through paired
//!    branches form one stroke, an unpaired branch ends its stroke at the junction, and every
//!    edge belongs to exactly one stroke: an 'x' gives two strokes straight through, a 't' its
//!    stem and its bar, an 'e' one stroke from the end of its bar round the bowl to its tail.
//!    Through a junction a stroke is bridged by a cubic that keeps the two branch directions,
//!    since the skeleton inside a junction bends towards the other branches; an unpaired
//!    branch ends where it meets such a bridge (the stem of a 'T' on the bar's axis, the arch
//!    of an 'n' on the stem's), else at the junction.
//! 6. **Ends and output.** A free end that runs into a corner is cut back to where its
//!    distance to the outline is the stroke's ([`END_CUT_RATIO`]). Thinning stops about half a
//!    stroke width short of a stroke's end, so every free end is extended to the outline along
//!    a quadratic fitted to its last three radii (which keeps a curved stroke's curvature).
//!    The pixel chains are smoothed by a moving average (radius [`SMOOTH_RADIUS_PX`], ends
//!    kept), simplified to [`SIMPLIFY_TOLERANCE_PX`] (and widths to [`WIDTH_TOLERANCE_PX`])
//!    and mapped back to font units. A dot (an i's dot: a blob whose skeleton is shorter than
//!    its half width, [`DOT_MAX_LENGTH`]) comes out as a one-point path (a `MoveTo` and a
//!    `LineTo` to the same point); an elongated dot as a short stroke.
//!
//! Strokes come in no particular order or direction: they are pen paths for
//! [`pen_strokes`](crate::pen_strokes).
//!
//! # Accuracy
//!
//! Measured at the default 256 pixels per em on shapes whose axis is known (the tests: bars,
//! an arc of a band, a ring, an X, a T, a plus, an L): every vertex lies within 0.4 % of the
//! em of the true axis, ends within 0.4 % of the true ends (free ends, and the stem's end on
//! the bar of the 'T'), and widths along the middle
//! of strokes within 4 % of the true width, unbiased (over 40 bars of many widths and angles
//! the mean error is 0.04 pixel, the worst 0.74 pixel). Errors scale with one over the
//! resolution. Near junctions the distance measures the junction, not the stroke, so widths
//! there are larger (across a bridged junction they are interpolated between the branches);
//! at an extended free end the vertex is on the outline and its width is 0.
//!
//! # Cost and limits
//!
//! About half a millisecond a glyph of a text font at the default resolution (fill, distance,
//! thinning and graph in shares of roughly 25, 33, 29 and 13 %). Never panics: non-finite
//! coordinates, a raster above [`MAX_PIXELS`], unusable parameters and an exceeded
//! [`CenterlineOptions::work_limit`] are errors; degenerate, zero-area and self-intersecting
//! outlines give their (possibly empty) centerlines.

mod distance;
mod graph;
mod raster;
mod stroke;
#[cfg(test)]
mod tests;
mod thin;

use std::time::{Duration, Instant};

use kurbo::BezPath;

pub(crate) use stroke::segment_distance;

/// Pixels per em of the raster by default: a stroke of a text font (0.08–0.15 em) is 20–40
/// pixels wide, so a pixel is 0.4 % of the em and each glyph takes well under 2 ms.
pub const DEFAULT_RESOLUTION: f64 = 256.0;

/// Default [`CenterlineOptions::spur_factor`]. Corner artifacts left by thinning reach up to
/// about half the junction width, typographic overhangs about one (the bar of DejaVu's 't'
/// left of its stem 0.9, the foot of a 'b' below its bowl 1.1), strokes much further. At 1.2
/// overhangs go: a 't' is its stem and a bar from it, a 'b' one stroke down the stem and round
/// the bowl. At 0.8 they stay: the 't' bar crosses its stem (which
/// [`pen_strokes`](crate::pen_strokes) then delays as a crossing bar) and a 'b' is a stem and
/// a bowl.
pub const DEFAULT_SPUR_FACTOR: f64 = 1.2;

/// Most pixels a glyph's raster may have: 2048 × 2048, eight ems square at the default
/// resolution (the largest glyph of DejaVu Sans needs 341 × 341), which bounds the working
/// memory (about 15 bytes a pixel) to some 60 MB.
pub const MAX_PIXELS: usize = 1 << 22;

/// Empty pixels around the glyph's box, so that every inside pixel has an outside pixel beyond
/// it and all its neighbours inside the image.
pub const MARGIN_PX: usize = 3;

/// Pixels covered at least this much by the filled outline are inside. Below one half, so that
/// hairlines thinner than a pixel stay connected (Ecolier's are 0.003 em, 0.8 pixel at the
/// default resolution); the outline moves out by about half a pixel less this, which
/// [`RADIUS_OFFSET_PX`] allows for.
pub const MIN_COVERAGE: f32 = 0.25;

/// Largest distance, in pixels, between a curve and the line segments it is flattened into.
pub const FLATTEN_TOLERANCE_PX: f64 = 0.1;

/// Holes (outside regions enclosed by the glyph) smaller in area than a square of this side
/// (in ems) are filled: slivers where contours nearly touch. Real counters, even the eye of a
/// bold 'e', are several times larger.
pub const MIN_HOLE_EM: f64 = 0.02;

/// Line ends survive thinning only where, seen from the end, its nearest outline point and a
/// neighbour's are at least this many degrees apart (the θ-medial axis): 180° on the axis of a
/// stroke, 180° − 2β on the bisector of a corner of angle 2β. So the axis runs into wedges
/// sharper than 40° (tapering ends) but not towards wider corners (the corners of a square end).
pub const MEDIAL_ANGLE_DEG: f64 = 140.0;

/// A free end of the skeleton is cut back to the first point whose distance to the outline is
/// this fraction of the stroke's half width next to the end: the branches of the medial axis
/// into the corners of a square end are narrower than the stroke all along, and raster noise
/// often keeps one of them (a hook).
pub const END_CUT_RATIO: f64 = 0.9;

/// A stroke with two free ends whose skeleton, once cut back at its ends
/// ([`END_CUT_RATIO`]), is shorter than this many half widths is a dot (a round or square blob,
/// whose medial axis is a point and its corner branches): one point at its widest.
pub const DOT_MAX_LENGTH: f64 = 1.0;

/// Pixels from the centre of an inside pixel to the outline, less than the distance to the
/// nearest outside pixel's centre: the outline lies on average half a pixel before that
/// centre, and [`MIN_COVERAGE`] moves it out by a quarter. Calibrated on bars of many widths,
/// angles and offsets (mean width error 0.04 pixel, the test `widths_are_unbiased`).
pub const RADIUS_OFFSET_PX: f64 = 0.25;

/// Junctions joined by an edge shorter than this times the mean of their widths are one
/// junction (the two 3-way junctions of a crossing).
pub const JUNCTION_MERGE_FACTOR: f64 = 1.0;

/// Largest turn, in degrees, between the two branches at a junction for the pen to go straight
/// through; branches that only continue each other at a sharper turn end their strokes there.
pub const MAX_TURN_DEG: f64 = 60.0;

/// Radius, in pixels, of the moving average that smooths the pixel chains (ends kept).
pub const SMOOTH_RADIUS_PX: usize = 2;

/// Largest distance, in pixels, between the smoothed chain and the simplified polyline.
pub const SIMPLIFY_TOLERANCE_PX: f64 = 0.25;

/// Largest difference, in pixels, between the smoothed widths and those interpolated along
/// the simplified polyline.
pub const WIDTH_TOLERANCE_PX: f64 = 1.0;

/// One pen path recovered from a filled outline.
#[derive(Clone, Debug, PartialEq)]
pub struct Centerline {
    /// The centerline in font units, y up: a polyline (`MoveTo` then `LineTo`s), closed with
    /// `ClosePath` when it is a loop. A dot is a `MoveTo` and a `LineTo` to the same point.
    pub path: BezPath,
    /// The local stroke width (twice the distance to the outline, font units) at each vertex
    /// of `path` (its `MoveTo` and `LineTo` points, in order; `ClosePath` adds none).
    pub widths: Vec<f64>,
    /// Whether the path is a loop (closed with `ClosePath`).
    pub closed: bool,
}

/// How [`centerlines`] rasterises and prunes.
#[derive(Clone, Debug, PartialEq)]
pub struct CenterlineOptions {
    /// Pixels per em of the raster ([`DEFAULT_RESOLUTION`]): accuracy and cost grow with it.
    pub resolution: f64,
    /// Branches from a junction to a free end reaching less than this times the stroke width
    /// at the junction are removed ([`DEFAULT_SPUR_FACTOR`]).
    pub spur_factor: f64,
    /// Give up with [`CenterlineError::WorkLimit`] after this much work: one unit per pixel
    /// row an outline segment crosses while filling, per pixel of the raster for the mask and
    /// the distance transform, per pixel thinned, and per edge and node of every pruning round.
    /// A count, not a time, so that whether a glyph converts is the same on every machine and
    /// under any load. No limit by default; [`crate::GLYPH_WORK_LIMIT`] is what
    /// [`crate::glyph_strokes`] uses.
    pub work_limit: Option<u64>,
}

impl Default for CenterlineOptions {
    fn default() -> Self {
        CenterlineOptions {
            resolution: DEFAULT_RESOLUTION,
            spur_factor: DEFAULT_SPUR_FACTOR,
            work_limit: None,
        }
    }
}

/// What can go wrong recovering centerlines.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CenterlineError {
    /// A coordinate of the outline is NaN or infinite.
    #[error("path {path} of the outline has a non-finite coordinate")]
    NonFinite {
        /// Index of the path in the outline.
        path: usize,
    },
    /// The units per em or an option is not usable.
    #[error("{what} is {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The glyph's raster would exceed [`MAX_PIXELS`].
    #[error(
        "the glyph needs a {width:.0} × {height:.0} pixel raster at this resolution, more than \
         the limit of {limit} pixels (eight ems square at 256 pixels per em)"
    )]
    TooLarge {
        /// Raster width in pixels (may be infinite for absurd coordinates).
        width: f64,
        /// Raster height in pixels.
        height: f64,
        /// [`MAX_PIXELS`].
        limit: usize,
    },
    /// [`CenterlineOptions::work_limit`] was exceeded.
    #[error(
        "the outline needs more than the work limit of {limit} units ({work} when {stage} \
         stopped): a pathological outline, such as thousands of overlapping contours"
    )]
    WorkLimit {
        /// Work counted when the stage stopped.
        work: u64,
        /// The limit.
        limit: u64,
        /// The stage that was running or had just finished.
        stage: &'static str,
    },
}

/// The centerlines of a filled outline: one per stroke, as a writer would draw them.
///
/// `outline` is the glyph's contours in font units (any number of subpaths per path; open
/// subpaths are closed for filling), filled with the non-zero rule. See the
/// [module documentation](self) for the method and its accuracy.
///
/// ```
/// use ductus_font::centerline::{CenterlineOptions, centerlines};
/// use kurbo::{PathEl, Rect, Shape};
///
/// // A bar 600 units long and 100 wide: one stroke along its middle, 100 wide.
/// let bar = Rect::new(100.0, 100.0, 700.0, 200.0).to_path(0.1);
/// let lines = centerlines(&[bar], 1000.0, &CenterlineOptions::default())?;
/// assert_eq!(lines.len(), 1);
/// let ends: Vec<_> = lines[0].path.elements().iter().filter_map(PathEl::end_point).collect();
/// let (first, last) = (ends[0], ends[ends.len() - 1]);
/// assert!((first.x.min(last.x) - 100.0).abs() < 10.0 && (first.x.max(last.x) - 700.0).abs() < 10.0);
/// assert!((first.y - 150.0).abs() < 10.0 && (last.y - 150.0).abs() < 10.0);
/// let widest = lines[0].widths.iter().copied().fold(0.0, f64::max);
/// assert!((widest - 100.0).abs() < 10.0);
/// # Ok::<(), ductus_font::centerline::CenterlineError>(())
/// ```
///
/// # Errors
///
/// [`CenterlineError::NonFinite`] for a NaN or infinite coordinate,
/// [`CenterlineError::InvalidParameter`] for units per em, a resolution or a spur factor that
/// is not a positive finite number, [`CenterlineError::TooLarge`] when the raster would exceed
/// [`MAX_PIXELS`] and [`CenterlineError::WorkLimit`] when the work limit is exceeded. An empty
/// outline (a space) gives no centerlines, not an error.
pub fn centerlines(
    outline: &[BezPath],
    units_per_em: f64,
    options: &CenterlineOptions,
) -> Result<Vec<Centerline>, CenterlineError> {
    run(outline, units_per_em, options, None)
}

/// Time spent in each stage of one [`centerlines`] call (the tests' profile: the library itself
/// never reads the clock), and the work counted against [`CenterlineOptions::work_limit`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct StageTimes {
    /// Validation, flattening, filling and hole filling.
    pub(crate) fill: Duration,
    /// The distance transform.
    pub(crate) distance: Duration,
    /// Thinning.
    pub(crate) skeleton: Duration,
    /// Tracing, pruning, merging, pairing and output.
    pub(crate) graph: Duration,
    /// Units of work, as the work limit counts them.
    pub(crate) work: u64,
}

impl std::ops::AddAssign for StageTimes {
    fn add_assign(&mut self, other: Self) {
        self.fill += other.fill;
        self.distance += other.distance;
        self.skeleton += other.skeleton;
        self.graph += other.graph;
        self.work += other.work;
    }
}

/// [`centerlines`], with the time each stage took and the work counted.
#[cfg(test)]
pub(crate) fn centerlines_timed(
    outline: &[BezPath],
    units_per_em: f64,
    options: &CenterlineOptions,
) -> (Result<Vec<Centerline>, CenterlineError>, StageTimes) {
    let mut times = StageTimes::default();
    let result = run(outline, units_per_em, options, Some(&mut times));
    (result, times)
}

fn run(
    outline: &[BezPath],
    units_per_em: f64,
    options: &CenterlineOptions,
    mut times: Option<&mut StageTimes>,
) -> Result<Vec<Centerline>, CenterlineError> {
    let budget = Budget::new(options.work_limit);
    let result = stages(outline, units_per_em, options, &budget, &mut times);
    if let Some(times) = times {
        times.work = budget.work.get();
    }
    result
}

/// The stages of [`centerlines`], timed into `times` when there are any.
fn stages(
    outline: &[BezPath],
    units_per_em: f64,
    options: &CenterlineOptions,
    budget: &Budget,
    times: &mut Option<&mut StageTimes>,
) -> Result<Vec<Centerline>, CenterlineError> {
    check_parameter("units per em", units_per_em)?;
    check_parameter("the resolution", options.resolution)?;
    check_parameter("the spur factor", options.spur_factor)?;
    let mut lap = times.is_some().then(Instant::now);
    let mut split = |stage: fn(&mut StageTimes) -> &mut Duration| {
        if let (Some(times), Some(start)) = (times.as_deref_mut(), lap) {
            let now = Instant::now();
            *stage(times) += now - start;
            lap = Some(now);
        }
    };

    let Some(grid) = raster::grid(outline, units_per_em, options.resolution)? else {
        return Ok(Vec::new());
    };
    let mut mask = raster::fill(outline, &grid, budget)?;
    let min_hole = MIN_HOLE_EM * options.resolution;
    raster::fill_small_holes(&mut mask, grid.width, grid.height, min_hole * min_hole);
    split(|t| &mut t.fill);
    budget.spend(mask.len() as u64, "filling")?;
    if !mask.iter().any(|&m| m != 0) {
        return Ok(Vec::new());
    }

    let distances = distance::squared_distances(&mask, grid.width, grid.height);
    split(|t| &mut t.distance);
    budget.spend(mask.len() as u64, "the distance transform")?;

    let skeleton = thin::skeleton(&mask, &distances, grid.width, budget)?;
    split(|t| &mut t.skeleton);

    let field = Field {
        mask: &mask,
        d2: &distances.d2,
        width: grid.width,
        height: grid.height,
    };
    let mut graph = graph::Graph::trace(&skeleton, &field);
    graph.simplify(&field, options.spur_factor, budget)?;
    let lines = stroke::strokes(&graph, &field)
        .into_iter()
        .map(|line| line.to_font(&grid))
        .collect();
    split(|t| &mut t.graph);
    Ok(lines)
}

fn check_parameter(what: &'static str, value: f64) -> Result<(), CenterlineError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(CenterlineError::InvalidParameter {
            what,
            value,
            reason: "it must be a positive finite number",
        })
    }
}

/// The work limit: the work done so far, counted by the stages as they go.
#[derive(Debug)]
struct Budget {
    limit: Option<u64>,
    work: std::cell::Cell<u64>,
}

impl Budget {
    fn new(limit: Option<u64>) -> Self {
        Budget {
            limit,
            work: std::cell::Cell::new(0),
        }
    }

    /// Counts `work` more units done by `stage`; an error once the total is over the limit.
    fn spend(&self, work: u64, stage: &'static str) -> Result<(), CenterlineError> {
        let work = self.work.get().saturating_add(work);
        self.work.set(work);
        match self.limit {
            Some(limit) if work > limit => Err(CenterlineError::WorkLimit { work, limit, stage }),
            _ => Ok(()),
        }
    }
}

/// The filled region and its distance map, which the later stages look things up in.
#[derive(Clone, Copy, Debug)]
struct Field<'a> {
    /// 1 for inside pixels, row-major, row 0 at the bottom.
    mask: &'a [u8],
    /// Squared distance (pixels²) from each pixel to the nearest outside pixel.
    d2: &'a [u32],
    width: usize,
    height: usize,
}

impl Field<'_> {
    /// Distance from the centre of pixel `index` to the outline, in pixels.
    fn radius(&self, index: u32) -> f64 {
        let d2 = self.d2.get(index as usize).copied().unwrap_or(0);
        (f64::from(d2).sqrt() - RADIUS_OFFSET_PX).max(0.0)
    }

    /// Whether the pixel containing point `p` (pixel coordinates) is inside.
    fn inside(&self, p: kurbo::Point) -> bool {
        if !(p.x >= 0.0 && p.y >= 0.0) {
            return false;
        }
        let (i, j) = (p.x as usize, p.y as usize);
        i < self.width && j < self.height && self.mask[j * self.width + i] != 0
    }

    /// The centre of pixel `index`, in pixel coordinates.
    fn centre(&self, index: u32) -> kurbo::Point {
        let index = index as usize;
        kurbo::Point::new(
            (index % self.width) as f64 + 0.5,
            (index / self.width) as f64 + 0.5,
        )
    }
}
