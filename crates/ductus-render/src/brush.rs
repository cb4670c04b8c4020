//! Brush and broad-nib outlines: timed strokes to filled, non-overlapping contours.
//!
//! Over 800 lines: the geometry below (why every piece of an outline stays positive, so that
//! the union is exact) is about the one polygon builder both pen models share (`Pieces`), and
//! splitting the builder from its argument or from its two callers would scatter one proof.
//!
//! Two pen models ([`Brush`]):
//!
//! - [`SpeedBrush`], the brush of the paper's section 5: paint deposited inversely to the pen's
//!   speed, so the mark's width is an inverse power of the speed, clamped between a thin and a
//!   full width, with smooth tapers over the first and last millimetres of every stroke. The
//!   mark is the sweep of a disc whose diameter follows the width: round caps and joins.
//! - [`Nib`], a broad (italic) nib: a flat edge held at a fixed angle, whose mark is as wide as
//!   the edge's extent across the direction of travel, `width · |sin(direction − angle)|`, and
//!   never thinner than a hairline.
//!
//! [`outline`] turns a group of strokes (a word) into polygons and unions them with
//! [i_overlay](https://docs.rs/i_overlay) into clean contours that do not overlap: outer
//! boundaries and holes, ready for [`SvgWriter::fill`](crate::SvgWriter::fill).
//!
//! # Geometry
//!
//! Each stroke's centerline is simplified first, greedily and in linear time, within 2/√5 of
//! the tolerance (for the speed brush in (x, y, width), so that width changes are kept too and
//! the edges p ± h·n stay within the tolerance; see `SIMPLIFY`). The outline is then a sum of
//! polygons of positive orientation, and the union keeps the points of positive winding number,
//! which for such pieces is exactly the points some piece covers:
//!
//! - speed brush: *one closed polygon per stroke* — the left offset forward, a round end cap,
//!   the right offset backward, a round start cap. As a chain it is the sum of each segment's
//!   trapezoid (the centerline ± the half widths along its normal) and, at each vertex, a fan
//!   on the outer side of the turn (a round join); on the inner side it runs through the
//!   centerline vertex itself (a *pivot*: offset of the incoming segment → vertex → offset of
//!   the outgoing one), whose edges the neighbouring trapezoids cancel, so every piece stays
//!   positive however tight the turn — even where the radius of curvature is below the half
//!   width and the inner offset folds. Where it is sound a join is a single mitre point
//!   instead: on the outer side when the mitre strays at most the tolerance from the round
//!   join, on the inner side when both neighbouring quadrilaterals stay convex. A segment whose
//!   width grows by at least its length is swept by the disc of its wide end, which is added as
//!   a disc; the polygon is cut there. Fan points that rounding to the grid would make
//!   degenerate are left out, so the pieces stay positive on the grid too.
//! - nib: for each segment, the parallelogram the nib's edge sweeps moving straight from one
//!   point to the next — which is *exact*: the union of these parallelograms is the Minkowski
//!   sum of the simplified centerline and the edge. Consecutive parallelograms are merged into
//!   one ribbon while the edge crosses the path from the same side. The hairline is a round
//!   pen of that width swept along the same line (a rectangular nib of that thickness would
//!   differ from it by at most half the hairline at the ends).
//! - a dot (a stroke whose points all lie within the tolerance of each other) is a disc: of
//!   diameter [`SpeedBrush::full`] (a resting pen deposits the most paint) or [`Nib::width`].
//!
//! Discs are polygons of the disc's area whose vertices and sides stray less than the
//! tolerance outside and inside the circle; round joins and caps are arcs of such polygons.
//! All strokes of a group go to one union (i_overlay, `Positive` fill rule), which
//! runs on a fixed integer grid of [`GRID`] mm in page coordinates, so results are exact in
//! integers, deterministic, and a stroke's outline does not depend on the other strokes of the
//! group beyond where they overlap.
//!
//! # Orientation
//!
//! Contours are closed implicitly (the last point is not repeated). In page coordinates (x
//! right, y down) an outer boundary has a positive [`signed_area`] and a hole a negative one;
//! on paper, outer boundaries therefore run clockwise and holes anticlockwise. Under SVG's
//! `nonzero` fill rule (or `evenodd`: no contour overlaps another) the holes stay empty.
//!
//!
//! Over 800 lines: both pen models, their validation, the sweep into contours and the union;
//! the models share the sweep and the union, so they stay together.

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay::{IntOverlayOptions, Overlay, ShapeType};
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::core::solver::{Precision, Solver, Strategy};
use i_overlay::i_float::int::point::IntPoint;

use std::f64::consts::{PI, TAU};

use crate::ink::InkStroke;
use crate::svg::{MAX_COORDINATE, MAX_STROKE_WIDTH};
use crate::{Error, Result};

mod crowding;
#[cfg(test)]
mod tests;

/// The outline tolerance of [`outline`], mm: 0.02, a tenth of a fine pen's line and twice the
/// default SVG precision (0.01 mm), so rounding and geometry errors are alike.
pub const DEFAULT_TOLERANCE: f64 = 0.02;

/// Finest outline tolerance, mm: 1 µm, ten steps of [`GRID`]; finer would only resolve the grid.
pub const MIN_TOLERANCE: f64 = 0.001;

/// Coarsest outline tolerance, mm: 1 mm, a quarter of a 4 mm x-height; coarser is not a letter.
pub const MAX_TOLERANCE: f64 = 1.0;

/// Thinnest width of any mark, mm: 10 µm, finer than any pen (and a hundred steps of [`GRID`],
/// so a mark never collapses on the grid).
pub const MIN_WIDTH: f64 = 0.01;

/// Largest exponent of the speed brush: 4. A steeper power is a step, not a brush.
pub const MAX_EXPONENT: f64 = 4.0;

/// Largest reference speed of the speed brush, mm/s: 10 m/s, beyond any hand (a unit mistake
/// otherwise, mm/min taken for mm/s).
pub const MAX_SPEED: f64 = 10_000.0;

/// Longest speed smoothing, seconds: 1 s, the length of a whole letter's movement; beyond it
/// the width no longer follows the pen.
pub const MAX_SMOOTHING: f64 = 1.0;

/// Longest taper, mm: 1 m, longer than any stroke; a value beyond is a unit mistake.
pub const MAX_TAPER: f64 = 1000.0;

/// The grid of the union, mm: 0.1 µm. Page coordinates up to [`MAX_COORDINATE`] plus the
/// widest mark stay below 2³⁰ grid steps, the range of i_overlay's 32-bit integer engine.
pub const GRID: f64 = 1e-4;

/// Most sides of a disc: 256, enough for a 25 mm radius at 0.005 mm tolerance; finer
/// tolerances on wider discs are capped here.
pub const MAX_ARC_SEGMENTS: usize = 256;

/// Fewest sides of a disc: 8, so that a tiny dot still reads as round.
const MIN_ARC_SEGMENTS: usize = 8;

/// Largest turn that may be mitred: 90°, beyond which a mitre is more than √2 times the half
/// width long (and a round join is due anyway at any tolerance below 41 % of the half width).
const MAX_MITRE_TURN: f64 = PI / 2.0;

/// The centerline's simplification distance, in tolerances: 2/√5 ≈ 0.89. The speed brush
/// simplifies in (x, y, width): a distance d there moves a width by at most d and an edge
/// p ± h·n (h half the width) by at most |Δp| + |Δh| ≤ √(1 + ¼)·d, so at d = 2/√5 of the
/// tolerance the edges stay within the tolerance and the widths within 0.9 of it. The nib
/// simplifies in (x, y): its exact sweep moves by at most |Δp|.
const SIMPLIFY: f64 = 0.894_427_190_999_916;

/// Most samples one simplified segment spans: 32, so the greedy simplification stays linear
/// (at most 32² distance checks per kept point) while a long straight run costs only a vertex
/// every 32 samples.
const MAX_RUN: usize = 32;

/// Most edges for i_overlay's list solver: 10 000, below which its documentation finds it
/// faster than the tree solver (the words of a line have 1 000–4 000).
const MAX_LIST_EDGES: usize = 10_000;

/// Most work one union may take, in the units of its estimate (see `brush/crowding.rs`: the
/// pairs of edges close enough to cross, times the pairs per edge), checked before it. A word's
/// outline at the default brush and nib is far below: at most 30 000 from 0.5 to 10 mm
/// x-heights, 1.2 million for a word of 40 letters at 40 mm with the nib. Letters far smaller
/// than the brush pile every edge of a word onto every other: a 0.2 mm word under the 0.7 mm
/// brush estimated 64 million and took 14 s to union (about 0.2 µs a unit). This limit is
/// under half a second, and more is refused ([`Error::Crowded`]) before the union.
pub const MAX_UNION_WORK: u64 = 2_000_000;

/// Grid steps per millimetre.
const SCALE: f64 = 1.0 / GRID;

/// Segments shorter than this, mm, are merged with their neighbours: their direction is noise.
const MIN_SEGMENT: f64 = 10.0 * GRID;

// Every offset point fits the 32-bit engine: the farthest coordinate plus a mitred half width
// (mitres are at most √2 longer: turns of 90° or more are not mitred; arc points lie at most
// 4 % outside their circle), with margin.
const _: () = assert!((MAX_COORDINATE + MAX_STROKE_WIDTH) * SCALE < (1u64 << 30) as f64);

/// A brush whose width falls with the pen's speed (paper, section 5), with tapered ends.
///
/// The width at speed `v` is `full · (speed / v)^exponent`, at most `full` and at least `thin`;
/// within `taper` of either end of a stroke (along it) it blends smoothly down to `thin`.
/// The defaults suit 4 mm x-height handwriting from ductus's writer, whose pen moves at about
/// 2–147 mm/s (5th–95th percentile of a line of the embedded cursive set, median 62 mm/s):
/// full width up to 30 mm/s, about 0.53 mm at the median speed, 0.37 mm at 180 mm/s. A steeper
/// fall makes beads at every slow point of the movement (cusps, tight turns).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedBrush {
    /// Widest mark, mm, where the pen is slowest; between [`MIN_WIDTH`] and
    /// [`MAX_STROKE_WIDTH`]. Default 0.7, a medium brush pen at 4 mm x-height.
    pub full: f64,
    /// Thinnest mark, mm, where the pen is fastest and at the tips; at least [`MIN_WIDTH`]
    /// and at most `full`. Default 0.2.
    pub thin: f64,
    /// Speed up to which the mark is `full` wide, mm/s, positive and at most [`MAX_SPEED`].
    /// Default 30.
    pub speed: f64,
    /// Power of the fall with speed, positive and at most [`MAX_EXPONENT`]. Default 0.35.
    pub exponent: f64,
    /// Length of the taper at each end, mm, 0 (none) to [`MAX_TAPER`]. Default 1.
    pub taper: f64,
    /// Time over which the speed is averaged before it sets the width, seconds, 0 (none) to
    /// [`MAX_SMOOTHING`]. Default 0.1: a brush's bristles do not follow the tremor of the
    /// sampled movement (its speed flickers from one step to the next), only the
    /// strokes' own slowing and speeding up, a few times a second.
    pub smoothing: f64,
}

impl Default for SpeedBrush {
    fn default() -> Self {
        SpeedBrush {
            full: 0.7,
            thin: 0.2,
            speed: 30.0,
            exponent: 0.35,
            taper: 1.0,
            smoothing: 0.1,
        }
    }
}

impl SpeedBrush {
    /// The width at pen speed `speed` (mm/s) away from the tapers, mm.
    ///
    /// ```
    /// use ductus_render::brush::SpeedBrush;
    ///
    /// let brush = SpeedBrush::default();
    /// assert_eq!(brush.width(0.0), 0.7);
    /// let quarter = 0.7 * ductus_maths::powf(0.25, 0.35);
    /// assert!((brush.width(4.0 * brush.speed) - quarter).abs() < 1e-12);
    /// assert_eq!(brush.width(10_000.0), 0.2);
    /// ```
    pub fn width(&self, speed: f64) -> f64 {
        if speed <= self.speed {
            self.full
        } else {
            (self.full * ductus_maths::powf(self.speed / speed, self.exponent)).max(self.thin)
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        check_width("brush full width", self.full, MAX_STROKE_WIDTH)?;
        check_width("brush thin width", self.thin, self.full)?;
        check_positive("brush speed", self.speed, MAX_SPEED, " mm/s")?;
        check_positive("brush exponent", self.exponent, MAX_EXPONENT, "")?;
        check_between("brush taper", self.taper, 0.0, MAX_TAPER, " mm")?;
        check_between("brush smoothing", self.smoothing, 0.0, MAX_SMOOTHING, " s")
    }
}

/// A broad nib: a flat edge `width` mm long held at `angle` degrees.
///
/// The mark is `width · |sin(direction − angle)|` wide across the direction of travel, and at
/// least `hairline`: moving along the edge draws a hairline, moving across it the full width.
/// Angles are measured on paper from the baseline, anticlockwise (the edge of a 35° nib rises to
/// the right). The defaults are an italic hand at 4 mm x-height (five nib widths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nib {
    /// Length of the edge, mm, between [`MIN_WIDTH`] and [`MAX_STROKE_WIDTH`]. Default 0.8.
    pub width: f64,
    /// Angle of the edge from the baseline, degrees anticlockwise on paper, −180 to 180.
    /// Default 35, the italic nib angle.
    pub angle: f64,
    /// Thinnest mark, mm, at least [`MIN_WIDTH`] and at most `width`. Default 0.1.
    pub hairline: f64,
}

impl Default for Nib {
    fn default() -> Self {
        Nib {
            width: 0.8,
            angle: 35.0,
            hairline: 0.1,
        }
    }
}

impl Nib {
    /// The width of the mark moving in `direction` (page coordinates, x right, y down; any
    /// length but zero), mm: `max(width · |sin(direction − angle)|, hairline)`.
    ///
    /// ```
    /// use ductus_render::brush::Nib;
    ///
    /// let nib = Nib { width: 1.0, angle: 30.0, hairline: 0.1 };
    /// assert!((nib.mark_width([1.0, 0.0]) - 0.5).abs() < 1e-12); // sin 30°
    /// assert!((nib.mark_width([0.0, 1.0]) - 0.75f64.sqrt()).abs() < 1e-12); // cos 30°
    /// // Up and to the right along the edge (y is down on the page): a hairline.
    /// let (sin, cos) = ductus_maths::sin_cos(30f64.to_radians());
    /// let along = [cos, -sin];
    /// assert!((nib.mark_width(along) - 0.1).abs() < 1e-12);
    /// ```
    pub fn mark_width(&self, direction: [f64; 2]) -> f64 {
        let [ax, ay] = self.edge();
        let length = ductus_maths::hypot(direction[0], direction[1]);
        let across = (direction[0] * ay - direction[1] * ax).abs() / length;
        (self.width * across).max(self.hairline)
    }

    /// The unit vector of the edge in page coordinates (y down).
    fn edge(&self) -> [f64; 2] {
        let (sin, cos) = ductus_maths::sin_cos(self.angle.to_radians());
        [cos, -sin]
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        check_width("nib width", self.width, MAX_STROKE_WIDTH)?;
        check_width("nib hairline", self.hairline, self.width)?;
        if !(self.angle.is_finite() && (-180.0..=180.0).contains(&self.angle)) {
            return option(
                "nib angle",
                format!("{}°; it must be between −180° and 180°", self.angle),
            );
        }
        Ok(())
    }
}

/// What draws the outlines: a speed-dependent round brush or a broad nib.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Brush {
    /// Width from the pen's speed, tapered ends ([`SpeedBrush`]).
    Speed(SpeedBrush),
    /// Width from the direction against a nib angle ([`Nib`]).
    Nib(Nib),
}

impl Default for Brush {
    /// The default [`SpeedBrush`].
    fn default() -> Self {
        Brush::Speed(SpeedBrush::default())
    }
}

impl Brush {
    /// Checks the brush's fields.
    pub fn validate(&self) -> Result<()> {
        match self {
            Brush::Speed(b) => b.validate(),
            Brush::Nib(n) => n.validate(),
        }
    }
}

/// One closed contour, mm, page coordinates; the last point is not repeated.
pub type Contour = Vec<[f64; 2]>;

/// The outlines of a group of strokes (a word) with `brush`, unioned into contours that do not
/// overlap, at [`DEFAULT_TOLERANCE`]; see [`outline_with_tolerance`].
pub fn outline(strokes: &[InkStroke], brush: &Brush) -> Result<Vec<Contour>> {
    outline_with_tolerance(strokes, brush, DEFAULT_TOLERANCE)
}

/// The outlines of a group of strokes with `brush`, within `tolerance` mm of the model (see the
/// [module documentation](self)), unioned into contours that do not overlap.
///
/// Each shape of the union comes as its outer boundary (positive [`signed_area`]) followed by
/// its holes (negative), shapes in a deterministic order. No strokes give no contours. A stroke
/// that fails [`validate`](crate::ink::validate) (numbered by its index in `strokes`), a brush that fails
/// [`Brush::validate`] or a tolerance outside [`MIN_TOLERANCE`]..=[`MAX_TOLERANCE`] is an error.
///
/// ```
/// use ductus_render::brush::{Brush, SpeedBrush, outline, signed_area};
/// use ductus_render::ink::InkStroke;
///
/// // 10 mm to the right at a constant 50 mm/s, sampled every 10 ms.
/// let points: Vec<[f64; 2]> = (0..=20).map(|i| [0.5 * f64::from(i), 5.0]).collect();
/// let velocities = vec![[50.0, 0.0]; points.len()];
/// let accelerations = vec![[0.0; 2]; points.len()];
/// let stroke = InkStroke::new(points.to_vec(), velocities.to_vec(), accelerations.to_vec(), 0.01);
/// let brush = SpeedBrush { taper: 0.0, ..SpeedBrush::default() };
/// let contours = outline(&[stroke], &Brush::Speed(brush))?;
/// assert_eq!(contours.len(), 1);
/// // 10 mm long, brush.width(50) wide, plus the two half-disc caps.
/// let w = brush.width(50.0);
/// let area = 10.0 * w + std::f64::consts::PI * w * w / 4.0;
/// assert!((signed_area(&contours[0]) - area).abs() < 0.02 * area);
/// # Ok::<(), ductus_render::Error>(())
/// ```
pub fn outline_with_tolerance(
    strokes: &[InkStroke],
    brush: &Brush,
    tolerance: f64,
) -> Result<Vec<Contour>> {
    pieces(strokes, brush, tolerance)?.union(&[])
}

/// [`outline_with_tolerance`] with the areas of `cuts` (closed polygons, mm, either
/// orientation) taken away: a stroke drawn past where its outline should end (to leave the
/// brush's taper and cap beyond) is cut there. A cut with a non-finite coordinate is an error.
pub fn outline_cut(
    strokes: &[InkStroke],
    brush: &Brush,
    tolerance: f64,
    cuts: &[Contour],
) -> Result<Vec<Contour>> {
    if cuts.iter().flatten().flatten().any(|v| !v.is_finite()) {
        return option("brush cut", "has a coordinate that is not finite".into());
    }
    let cuts: Vec<Vec<IntPoint<i32>>> = cuts
        .iter()
        .map(|cut| {
            let mut points: Vec<IntPoint<i32>> = cut.iter().map(|&p| grid(p)).collect();
            if signed_area(cut) < 0.0 {
                points.reverse();
            }
            points
        })
        .collect();
    pieces(strokes, brush, tolerance)?.union(&cuts)
}

/// The positively oriented polygons of `strokes` under `brush`, checked.
fn pieces(strokes: &[InkStroke], brush: &Brush, tolerance: f64) -> Result<Pieces> {
    brush.validate()?;
    check_between(
        "brush tolerance",
        tolerance,
        MIN_TOLERANCE,
        MAX_TOLERANCE,
        " mm",
    )?;
    for (index, stroke) in strokes.iter().enumerate() {
        crate::ink::validate(stroke, index)?;
    }
    let mut pieces = Pieces {
        tolerance,
        ..Pieces::default()
    };
    for stroke in strokes {
        match brush {
            Brush::Speed(b) => pieces.speed_stroke(stroke, b),
            Brush::Nib(n) => pieces.nib_stroke(stroke, n),
        }
    }
    Ok(pieces)
}

/// The signed area of a closed contour, mm² (the shoelace formula in page
/// coordinates): positive for the outer boundaries of [`outline`], negative for its holes.
///
/// ```
/// use ductus_render::brush::signed_area;
///
/// assert_eq!(signed_area(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]), 2.0);
/// assert_eq!(signed_area(&[[0.0, 0.0], [0.0, 1.0], [2.0, 1.0], [2.0, 0.0]]), -2.0);
/// ```
pub fn signed_area(contour: &[[f64; 2]]) -> f64 {
    let Some(&last) = contour.last() else {
        return 0.0;
    };
    let mut previous = last;
    let mut twice = 0.0;
    for &p in contour {
        twice += previous[0] * p[1] - p[0] * previous[1];
        previous = p;
    }
    twice / 2.0
}

fn option<T>(name: &'static str, reason: String) -> Result<T> {
    Err(Error::Option { name, reason })
}

fn check_width(name: &'static str, width: f64, max: f64) -> Result<()> {
    check_between(name, width, MIN_WIDTH, max, " mm")
}

/// Option `name` is finite and from `min` to `max` (`unit` follows the numbers in the error).
fn check_between(name: &'static str, value: f64, min: f64, max: f64, unit: &str) -> Result<()> {
    if value.is_finite() && (min..=max).contains(&value) {
        return Ok(());
    }
    option(
        name,
        format!("{value}{unit}; it must be between {min} and {max}{unit}"),
    )
}

/// Option `name` is finite, positive and at most `max` (`unit` follows the numbers in the
/// error).
fn check_positive(name: &'static str, value: f64, max: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 && value <= max {
        return Ok(());
    }
    option(
        name,
        format!("{value}{unit}; it must be positive and at most {max}{unit}"),
    )
}

/// The positively oriented polygons of a group, on the grid, and the scratch of building them.
#[derive(Debug, Default)]
struct Pieces {
    tolerance: f64,
    overlay_points: usize,
    polygons: Vec<Vec<IntPoint<i32>>>,
    /// (x, y, half width) of the stroke being outlined.
    samples: Vec<[f64; 3]>,
    kept: Vec<usize>,
    /// The simplified centerline and its half widths.
    line: Vec<[f64; 2]>,
    half: Vec<f64>,
    /// Running sums of the speed along the stroke being built.
    speeds: Vec<f64>,
    /// The unit normals of a run's segments and the mitres at its vertices.
    normals: Vec<[f64; 2]>,
    mitres: Vec<[Option<[f64; 2]>; 2]>,
    turns: Vec<f64>,
}

impl Pieces {
    fn speed_stroke(&mut self, stroke: &InkStroke, brush: &SpeedBrush) {
        let points = &stroke.points;
        if let Some(centre) = dot(points, self.tolerance) {
            self.disc(centre, brush.full / 2.0);
            return;
        }
        let total: f64 = points.windows(2).map(|w| length(sub(w[1], w[0]))).sum();
        // The speed averaged over `smoothing` seconds centred on each sample (a running sum).
        let reach = (0.5 * brush.smoothing / stroke.dt).round() as usize;
        self.speeds.clear();
        self.speeds.push(0.0);
        for i in 0..points.len() {
            let last = self.speeds[i];
            self.speeds.push(last + stroke.speed(i));
        }
        let speed = |i: usize| {
            let (a, b) = (i.saturating_sub(reach), (i + reach).min(points.len() - 1));
            (self.speeds[b + 1] - self.speeds[a]) / (b + 1 - a) as f64
        };
        let speeds: Vec<f64> = (0..points.len()).map(speed).collect();
        self.samples.clear();
        let mut along = 0.0;
        for (i, &p) in points.iter().enumerate() {
            if i > 0 {
                along += length(sub(p, points[i - 1]));
            }
            let mut width = brush.width(speeds[i]);
            if brush.taper > 0.0 {
                let x = (along.min(total - along) / brush.taper).clamp(0.0, 1.0);
                width = brush.thin + (width - brush.thin) * x * x * (3.0 - 2.0 * x);
            }
            self.samples.push([p[0], p[1], width]);
        }
        // Simplified in (x, y, width) within SIMPLIFY · tolerance: see [`SIMPLIFY`].
        simplify3(&self.samples, self.tolerance * SIMPLIFY, &mut self.kept);
        self.line.clear();
        self.half.clear();
        for &i in &self.kept {
            let [x, y, w] = self.samples[i];
            push_distinct(&mut self.line, &mut self.half, [x, y], w / 2.0);
        }
        self.ribbon();
    }

    fn nib_stroke(&mut self, stroke: &InkStroke, nib: &Nib) {
        let points = &stroke.points;
        if let Some(centre) = dot(points, self.tolerance) {
            self.disc(centre, nib.width / 2.0);
            return;
        }
        self.samples.clear();
        self.samples
            .extend(points.iter().map(|p| [p[0], p[1], 0.0]));
        simplify3(&self.samples, self.tolerance * SIMPLIFY, &mut self.kept);
        self.line.clear();
        self.half.clear();
        for &i in &self.kept {
            push_distinct(
                &mut self.line,
                &mut self.half,
                points[i],
                nib.hairline / 2.0,
            );
        }
        // The nib's edge, swept: one ribbon per run of segments it crosses from the same side.
        let [ex, ey] = nib.edge();
        let a = [ex * nib.width / 2.0, ey * nib.width / 2.0];
        let line = std::mem::take(&mut self.line);
        let mut start = 0;
        let mut side = 0.0;
        for i in 0..line.len().saturating_sub(1) {
            let d = sub(line[i + 1], line[i]);
            let cross = d[0] * a[1] - d[1] * a[0];
            // Positive orientation needs the forward offset e with cross(d, e) < 0.
            let s = if cross > 0.0 { -1.0 } else { 1.0 };
            if i == 0 {
                side = s;
            } else if s != side {
                self.nib_run(&line[start..=i], a, side);
                start = i;
                side = s;
            }
        }
        if line.len() >= 2 {
            self.nib_run(&line[start..], a, side);
        }
        self.line = line;
        // The hairline: a round pen of that width along the same line.
        self.ribbon();
    }

    fn nib_run(&mut self, run: &[[f64; 2]], a: [f64; 2], side: f64) {
        let e = [a[0] * side, a[1] * side];
        let mut polygon = Vec::with_capacity(2 * run.len());
        polygon.extend(run.iter().map(|&p| grid(add(p, e))));
        polygon.extend(run.iter().rev().map(|&p| grid(sub(p, e))));
        self.push(polygon);
    }

    /// The round-pen sweep of `self.line` with half widths `self.half`: one closed polygon per
    /// run of segments (see [`Pieces::run`]), cut only at *steep* segments, whose width grows
    /// by at least their length: there the narrow end's disc lies inside the wide end's, the
    /// segment's sweep is that disc, and it is added as one.
    fn ribbon(&mut self) {
        let n = self.line.len();
        if n == 1 {
            self.disc(self.line[0], self.half[0]);
        }
        if n < 2 {
            return;
        }
        let mut start = 0;
        for i in 0..n - 1 {
            let (h0, h1) = (self.half[i], self.half[i + 1]);
            let d = sub(self.line[i + 1], self.line[i]);
            if (h1 - h0).abs() >= length(d) {
                self.run(start, i);
                let wide = if h1 > h0 { i + 1 } else { i };
                self.disc(self.line[wide], self.half[wide]);
                start = i + 1;
            }
        }
        self.run(start, n - 1);
    }

    /// The closed outline of the sweep along `self.line[start..=end]`: the left offset forward,
    /// the end cap, the right offset backward, the start cap. It is the sum of positive pieces:
    /// each segment's trapezoid (the centerline ± the half widths along its normal), and at
    /// each vertex a fan on the outer side of the turn (a round join); on the inner side the
    /// outline runs through the centerline vertex (a pivot), which the neighbouring trapezoids
    /// cancel however tight the turn. Its winding number counts the pieces covering a point.
    fn run(&mut self, start: usize, end: usize) {
        if start == end {
            self.disc(self.line[start], self.half[start]);
            return;
        }
        let (line, half) = (&self.line, &self.half);
        self.normals.clear();
        self.normals.extend(line[start..=end].windows(2).map(|w| {
            let d = sub(w[1], w[0]);
            let l = length(d);
            [d[1] / l, -d[0] / l]
        }));
        let normals = &self.normals;
        let normal = |k: usize| normals[k - start];
        // The turn at each inner vertex k, from segment k − 1 to k, in (−π, π]: positive turns
        // have their outer side on the left (+ normal) offset.
        self.turns.clear();
        self.turns.extend(normals.windows(2).map(|w| {
            let (a, b) = (w[0], w[1]);
            ductus_maths::atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
        }));
        let turns = &self.turns;
        let turn = |k: usize| turns[k - start - 1];
        // Joins are mitred where the mitre is sound: on the outer side of a turn where it
        // strays at most the tolerance from the round join, on the inner side (the meeting
        // point of the two offsets) wherever both segments' quadrilaterals stay convex.
        let tolerance = self.tolerance;
        self.mitres.clear();
        self.mitres.extend((start..=end).map(|k| {
            if k == start || k == end {
                return [None; 2];
            }
            let phi = turn(k);
            let cos_half = ductus_maths::cos(phi / 2.0);
            if phi.abs() >= MAX_MITRE_TURN {
                return [None; 2];
            }
            let m = add(normal(k - 1), normal(k));
            let scale = half[k] / (length(m) * cos_half);
            let (left, right) = (
                Some([m[0] * scale, m[1] * scale]),
                Some([-m[0] * scale, -m[1] * scale]),
            );
            // (Less a grid step, which rounding may add.)
            let round = half[k] * (1.0 / cos_half - 1.0) > tolerance - GRID;
            match (round, phi > 0.0) {
                (false, _) => [left, right],
                (true, true) => [None, right],
                (true, false) => [left, None],
            }
        }));
        let mitres = &mut self.mitres;
        // The offsets of segment k: left at its start and end, right at its start and end.
        let ends = |mitres: &[[Option<[f64; 2]>; 2]], k: usize| {
            let n = normal(k);
            let (a, b) = (
                [n[0] * half[k], n[1] * half[k]],
                [n[0] * half[k + 1], n[1] * half[k + 1]],
            );
            let (s, e) = (mitres[k - start], mitres[k + 1 - start]);
            [
                s[0].unwrap_or(a),
                e[0].unwrap_or(b),
                e[1].unwrap_or([-b[0], -b[1]]),
                s[1].unwrap_or([-a[0], -a[1]]),
            ]
        };
        // Each pass only removes mitres (the inner ones first), so this ends.
        loop {
            let mut changed = false;
            for k in start..end {
                let o = ends(mitres, k);
                let quad = [
                    grid(add(line[k], o[0])),
                    grid(add(line[k + 1], o[1])),
                    grid(add(line[k + 1], o[2])),
                    grid(add(line[k], o[3])),
                ];
                if convex(&quad) {
                    continue;
                }
                let mut inner = false;
                for j in [k, k + 1] {
                    if j > start && j < end {
                        let side = usize::from(turn(j) > 0.0);
                        inner |= mitres[j - start][side].take().is_some();
                    }
                }
                if !inner {
                    for j in [k, k + 1] {
                        for side in 0..2 {
                            changed |= mitres[j - start][side].take().is_some();
                        }
                    }
                }
                changed |= inner;
            }
            if !changed {
                break;
            }
        }
        let mitres = &self.mitres;
        let mitre = |k: usize, side: usize| mitres[k - start][side];
        let at = |k: usize, n: [f64; 2], sign: f64| {
            let h = half[k] * sign;
            grid([line[k][0] + h * n[0], line[k][1] + h * n[1]])
        };
        let mut polygon = Vec::with_capacity(4 * (end - start + 1) + 2 * MIN_ARC_SEGMENTS);
        // Left offset, forward.
        polygon.push(at(start, normal(start), 1.0));
        for k in start + 1..end {
            if let Some(m) = mitre(k, 0) {
                polygon.push(grid(add(line[k], m)));
                continue;
            }
            let (before, after) = (normal(k - 1), normal(k));
            polygon.push(at(k, before, 1.0));
            let phi = turn(k);
            if phi > 0.0 {
                fan(&mut polygon, line[k], half[k], before, phi, tolerance);
            } else {
                polygon.push(grid(line[k]));
                polygon.push(at(k, after, 1.0));
            }
        }
        let last = normal(end - 1);
        polygon.push(at(end, last, 1.0));
        // End cap: half a turn about the last point, from the left side to the right.
        fan(&mut polygon, line[end], half[end], last, PI, tolerance);
        // Right offset, backward.
        for k in (start + 1..end).rev() {
            if let Some(m) = mitre(k, 1) {
                polygon.push(grid(add(line[k], m)));
                continue;
            }
            let (before, after) = (normal(k - 1), normal(k));
            polygon.push(at(k, after, -1.0));
            let phi = turn(k);
            if phi > 0.0 {
                polygon.push(grid(line[k]));
                polygon.push(at(k, before, -1.0));
            } else {
                let from = [-after[0], -after[1]];
                fan(&mut polygon, line[k], half[k], from, -phi, tolerance);
            }
        }
        let first = normal(start);
        polygon.push(at(start, first, -1.0));
        // Start cap, back to the first point (not repeated).
        let from = [-first[0], -first[1]];
        fan(&mut polygon, line[start], half[start], from, PI, tolerance);
        if polygon.first() == polygon.last() {
            polygon.pop();
        }
        self.push(polygon);
    }

    /// A polygon of the disc's area: vertices slightly outside the circle, sides inside.
    fn disc(&mut self, centre: [f64; 2], radius: f64) {
        let sides = arc_segments(radius, self.tolerance);
        let step = TAU / sides as f64;
        let radius = radius * (TAU / (sides as f64 * ductus_maths::sin(step))).sqrt();
        let polygon = (0..sides)
            .map(|k| {
                let (sin, cos) = ductus_maths::sin_cos(step * k as f64);
                grid([centre[0] + radius * cos, centre[1] + radius * sin])
            })
            .collect();
        self.push(polygon);
    }

    fn push(&mut self, polygon: Vec<IntPoint<i32>>) {
        self.overlay_points += polygon.len();
        self.polygons.push(polygon);
    }

    /// The union, less the (positively oriented) `cuts`: points of positive winding number,
    /// outer boundaries positive, holes negative.
    fn union(self, cuts: &[Vec<IntPoint<i32>>]) -> Result<Vec<Contour>> {
        if self.polygons.is_empty() {
            return Ok(Vec::new());
        }
        let work = crowding::union_work(&self.polygons);
        if work > MAX_UNION_WORK {
            return Err(Error::Crowded {
                work,
                limit: MAX_UNION_WORK,
            });
        }
        let points = self.overlay_points + cuts.iter().map(Vec::len).sum::<usize>();
        // i_overlay's list solver beats its tree below about 10 000 edges (its documentation;
        // measured here too), and a word of handwriting has a few thousand.
        let solver = if points <= MAX_LIST_EDGES {
            Solver::with_strategy_and_precision(Strategy::List, Precision::ABSOLUTE)
        } else {
            Solver::AUTO
        };
        let mut overlay = Overlay::<i32>::new_custom(points, IntOverlayOptions::default(), solver);
        for polygon in &self.polygons {
            overlay.add_contour(polygon, ShapeType::Subject);
        }
        for cut in cuts {
            overlay.add_contour(cut, ShapeType::Clip);
        }
        let rule = if cuts.is_empty() {
            OverlayRule::Subject
        } else {
            OverlayRule::Difference
        };
        let shapes = overlay.overlay(rule, FillRule::Positive);
        Ok(shapes
            .into_iter()
            .flatten()
            .map(|contour| {
                contour
                    .into_iter()
                    .map(|p| [f64::from(p.x) * GRID, f64::from(p.y) * GRID])
                    .collect()
            })
            .collect())
    }
}

/// The centre of `points` when they all lie within `tolerance` of it (a dot).
fn dot(points: &[[f64; 2]], tolerance: f64) -> Option<[f64; 2]> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let size = ductus_maths::hypot(hi[0] - lo[0], hi[1] - lo[1]);
    (size <= 2.0 * tolerance).then(|| [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0])
}

/// Appends a point unless it is within [`MIN_SEGMENT`] of the last one (then keeps the wider).
fn push_distinct(line: &mut Vec<[f64; 2]>, half: &mut Vec<f64>, p: [f64; 2], h: f64) {
    if let (Some(&last), Some(last_half)) = (line.last(), half.last_mut())
        && length(sub(p, last)) < MIN_SEGMENT
    {
        *last_half = last_half.max(h);
        return;
    }
    line.push(p);
    half.push(h);
}

/// Sides of a polygon whose inscribed sides would stray at most `tolerance` inside a circle of
/// `radius` (the polygon of equal area strays less, on both sides).
fn arc_segments(radius: f64, tolerance: f64) -> usize {
    if tolerance >= radius {
        return MIN_ARC_SEGMENTS;
    }
    let angle = 2.0 * ductus_maths::acos(1.0 - tolerance / radius);
    let sides = (TAU / angle).ceil();
    // A float in a known range: at least 1, capped before the conversion.
    (sides.min(MAX_ARC_SEGMENTS as f64) as usize).max(MIN_ARC_SEGMENTS)
}

/// Continues `polygon`, whose last point is `centre + radius · from` (`from` a unit vector),
/// along the arc of `angle` (0 to π) about `centre`, turning positively: the fan from the
/// centre is a round join or cap. The end lies on the circle; the points between lie just
/// outside it, as far as the sides between them lie inside, so the area is nearly the
/// sector's. A point that would make a fan triangle degenerate on the grid is left out (the end
/// too, when the arc is shorter than the grid resolves), so every triangle stays positive.
fn fan(
    polygon: &mut Vec<IntPoint<i32>>,
    centre: [f64; 2],
    radius: f64,
    from: [f64; 2],
    angle: f64,
    tolerance: f64,
) {
    let Some(&first) = polygon.last() else {
        return;
    };
    let start = polygon.len();
    let c = grid(centre);
    let step = TAU / arc_segments(radius, tolerance) as f64;
    // A float in a known range (0 to π over a positive step), capped before the conversion.
    let sides = ((angle / step).ceil().clamp(1.0, MAX_ARC_SEGMENTS as f64) as usize).max(1);
    let alpha = angle / sides as f64;
    let outside = radius * 2.0 / (1.0 + ductus_maths::cos(alpha / 2.0));
    let point = |r: f64, j: usize| {
        let (sin, cos) = ductus_maths::sin_cos(alpha * j as f64);
        let u = [from[0] * cos - from[1] * sin, from[0] * sin + from[1] * cos];
        grid([centre[0] + r * u[0], centre[1] + r * u[1]])
    };
    for j in 1..sides {
        let q = point(outside, j);
        if turns_left(c, *polygon.last().unwrap_or(&first), q) {
            polygon.push(q);
        }
    }
    let q = point(radius, sides);
    while polygon.len() > start && !turns_left(c, polygon[polygon.len() - 1], q) {
        polygon.pop();
    }
    if turns_left(c, *polygon.last().unwrap_or(&first), q) {
        polygon.push(q);
    }
}

/// Whether the quadrilateral turns left (positively) at every corner, on the grid.
fn convex(quad: &[IntPoint<i32>; 4]) -> bool {
    (0..4).all(|k| turns_left(quad[k], quad[(k + 1) % 4], quad[(k + 2) % 4]))
}

/// Whether the triangle `c`, `a`, `b` is positively oriented on the grid (exact in `i64`).
fn turns_left(c: IntPoint<i32>, a: IntPoint<i32>, b: IntPoint<i32>) -> bool {
    let (cx, cy) = (i64::from(c.x), i64::from(c.y));
    let (ax, ay) = (i64::from(a.x) - cx, i64::from(a.y) - cy);
    let (bx, by) = (i64::from(b.x) - cx, i64::from(b.y) - cy);
    ax * by - ay * bx > 0
}

/// The length of a vector (coordinates are far from overflow: no need for `hypot`).
fn length(v: [f64; 2]) -> f64 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// The nearest grid point. Exact conversion: validated coordinates and widths stay within
/// 2³⁰ steps (the assertion beside [`GRID`]).
fn grid(p: [f64; 2]) -> IntPoint<i32> {
    IntPoint::new(
        (p[0] * SCALE).round_ties_even() as i32,
        (p[1] * SCALE).round_ties_even() as i32,
    )
}

/// Greedy simplification in (x, y, half width): fills `kept` with the indices kept at
/// `tolerance`, increasing, first and last always kept. From each kept point the next is the
/// farthest (up to [`MAX_RUN`] samples on) whose chord passes within `tolerance` of every
/// sample between — the bound of Ramer–Douglas–Peucker, in linear time.
fn simplify3(points: &[[f64; 3]], tolerance: f64, kept: &mut Vec<usize>) {
    kept.clear();
    let n = points.len();
    if n == 0 {
        return;
    }
    let tolerance2 = tolerance * tolerance;
    let mut a = 0;
    kept.push(0);
    while a + 1 < n {
        let mut best = a + 1;
        for c in a + 2..n.min(a + MAX_RUN + 1) {
            let (pa, pc) = (points[a], points[c]);
            let d = [pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]];
            let len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let inverse = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
            let within = points[a + 1..c].iter().all(|p| {
                let q = [p[0] - pa[0], p[1] - pa[1], p[2] - pa[2]];
                let t = ((q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) * inverse).clamp(0.0, 1.0);
                let e = [q[0] - t * d[0], q[1] - t * d[1], q[2] - t * d[2]];
                e[0] * e[0] + e[1] * e[1] + e[2] * e[2] < tolerance2
            });
            if !within {
                break;
            }
            best = c;
        }
        kept.push(best);
        a = best;
    }
}
