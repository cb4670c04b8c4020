//! Stage 5: from the pruned graph to strokes: branches paired at junctions, edges chained
//! through paired branches, junctions bridged, free ends extended to the outline, then
//! smoothing and simplification.

use kurbo::{BezPath, CubicBez, Line, ParamCurve, PathSeg, Point, Vec2};

use super::graph::Graph;
use super::raster::Grid;
use super::{
    Centerline, DOT_MAX_LENGTH, END_CUT_RATIO, Field, MAX_TURN_DEG, SIMPLIFY_TOLERANCE_PX,
    SMOOTH_RADIUS_PX, WIDTH_TOLERANCE_PX,
};

/// Junctions with more branches than this are not a writer's (hatching, noise): their
/// branches all end there, and pairing stays linear in the size of the graph.
const MAX_PAIRED_BRANCHES: usize = 16;

/// Step (pixels) of the march from a free end to the outline.
const MARCH_STEP_PX: f64 = 0.5;

/// A centerline in pixel coordinates.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct PixelLine {
    pub(super) points: Vec<Point>,
    /// Stroke width (pixels) at each point.
    pub(super) widths: Vec<f64>,
    pub(super) closed: bool,
}

impl PixelLine {
    /// The public form, in font units.
    pub(super) fn to_font(&self, grid: &Grid) -> Centerline {
        let mut path = BezPath::new();
        let mut widths = Vec::with_capacity(self.points.len() + 1);
        for (i, (&p, &w)) in self.points.iter().zip(&self.widths).enumerate() {
            let p = grid.font_point(p);
            if i == 0 {
                path.move_to(p);
            } else {
                path.line_to(p);
            }
            widths.push(w / grid.scale);
        }
        if self.points.len() == 1 {
            path.line_to(grid.font_point(self.points[0]));
            widths.push(widths[0]);
        }
        if self.closed && self.points.len() > 1 {
            path.close_path();
        }
        Centerline {
            path,
            widths,
            closed: self.closed && self.points.len() > 1,
        }
    }
}

/// Where a branch leaves its junction.
#[derive(Clone, Copy, Debug)]
struct Branch {
    /// Unit direction away from the junction, measured beyond the junction region.
    direction: Vec2,
    /// Points of the branch (counted from the junction) inside the junction region, dropped
    /// when a stroke goes through.
    trim: usize,
    /// The first point kept: where a bridge through the junction starts or ends.
    start: Point,
}

/// The strokes of a pruned graph, in pixel coordinates.
pub(super) fn strokes(graph: &Graph, field: &Field<'_>) -> Vec<PixelLine> {
    let ends = graph.incidence();
    let edges = &graph.edges;
    // branch[e][side] at junctions (3 or more branches).
    let mut branch: Vec<[Option<Branch>; 2]> = vec![[None; 2]; edges.len()];
    let mut partner: Vec<[Option<(usize, usize)>; 2]> = vec![[None; 2]; edges.len()];
    for (n, list) in ends.iter().enumerate() {
        if !graph.nodes[n].alive || list.len() < 2 {
            continue;
        }
        let node = &graph.nodes[n];
        for &(e, side) in list {
            let points = branch_points(&edges[e].pixels, side, field);
            branch[e][side] = Some(measure_branch(&points, node.centre, node.reach, field));
        }
        pair(list, &branch, &mut partner);
    }
    // The bridges through each junction, where unpaired branches there end.
    let mut through: Vec<Vec<CubicBez>> = vec![Vec::new(); graph.nodes.len()];
    for (n, list) in ends.iter().enumerate() {
        for &(e, side) in list {
            if let Some((e2, s2)) = partner[e][side]
                && (e, side) < (e2, s2)
                && let Some(curve) = bridge_curve(branch[e][side], branch[e2][s2])
            {
                through[n].push(curve);
            }
        }
    }

    let mut lines = Vec::new();
    let mut used = vec![false; edges.len()];
    let alive: Vec<usize> = (0..edges.len()).filter(|&e| edges[e].alive).collect();
    // Open strokes start at unpaired ends; what is left are closed chains of paired ends.
    for pass in [false, true] {
        for &e in &alive {
            for side in 0..2 {
                if used[e] || (!pass && partner[e][side].is_some()) {
                    continue;
                }
                let (walk, closed) = walk(e, side, &partner, &mut used);
                let junctions = Junctions {
                    ends: &ends,
                    branch: &branch,
                    through: &through,
                };
                lines.push(assemble(graph, &junctions, &walk, closed, field));
            }
        }
    }
    for cycle in &graph.cycles {
        let points: Vec<Point> = cycle.iter().map(|&p| field.centre(p)).collect();
        let widths = cycle.iter().map(|&p| 2.0 * field.radius(p)).collect();
        lines.push(finish(points, widths, true, [false, false], field));
    }
    for (n, node) in graph.nodes.iter().enumerate() {
        if node.alive && ends[n].is_empty() {
            lines.push(PixelLine {
                points: vec![node.centre],
                widths: vec![2.0 * node.radius],
                closed: false,
            });
        }
    }
    lines.retain(|line| !line.points.is_empty());
    lines
}

/// The edges of one stroke, `(edge, side it is entered by)`, following paired ends from
/// `(e, side)`; and whether it closed on itself.
fn walk(
    e: usize,
    side: usize,
    partner: &[[Option<(usize, usize)>; 2]],
    used: &mut [bool],
) -> (Vec<(usize, usize)>, bool) {
    let mut walk = Vec::new();
    let (mut e, mut side) = (e, side);
    let start = (e, side);
    loop {
        used[e] = true;
        walk.push((e, side));
        match partner[e][1 - side] {
            Some(next) if next == start => return (walk, true),
            Some((next, next_side)) if !used[next] => (e, side) = (next, next_side),
            _ => return (walk, false),
        }
    }
}

/// Pairs the branches at one junction by the smallest turn, greedily, below [`MAX_TURN_DEG`];
/// two branches (a dissolved junction) always continue each other.
fn pair(
    list: &[(usize, usize)],
    branch: &[[Option<Branch>; 2]],
    partner: &mut [[Option<(usize, usize)>; 2]],
) {
    if list.len() > MAX_PAIRED_BRANCHES {
        return;
    }
    let direction = |&(e, side): &(usize, usize)| branch[e][side].map(|b| b.direction);
    let mut candidates = Vec::new();
    for i in 0..list.len() {
        for j in i + 1..list.len() {
            let (Some(u), Some(v)) = (direction(&list[i]), direction(&list[j])) else {
                continue;
            };
            // Straight on is v = -u: the turn is the angle between -u and v.
            let turn = ductus_maths::acos((-u.dot(v)).clamp(-1.0, 1.0)).to_degrees();
            if turn < MAX_TURN_DEG || list.len() == 2 {
                candidates.push((turn, i, j));
            }
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut taken = vec![false; list.len()];
    for (_, i, j) in candidates {
        if taken[i] || taken[j] {
            continue;
        }
        taken[i] = true;
        taken[j] = true;
        let (a, b) = (list[i], list[j]);
        partner[a.0][a.1] = Some(b);
        partner[b.0][b.1] = Some(a);
    }
}

/// Pixel centres of edge `pixels` read from its `side` end.
fn branch_points(pixels: &[u32], side: usize, field: &Field<'_>) -> Vec<Point> {
    let mut points: Vec<Point> = pixels.iter().map(|&p| field.centre(p)).collect();
    if side == 1 {
        points.reverse();
    }
    points
}

/// The direction of a branch (`points` from the junction outwards) between the edge of the
/// junction region (`reach` from `centre`) and one branch width further.
fn measure_branch(points: &[Point], centre: Point, reach: f64, field: &Field<'_>) -> Branch {
    let last = points.len().saturating_sub(1);
    let beyond = |from: usize, distance: f64| {
        (from..points.len())
            .find(|&i| (points[i] - centre).hypot() >= distance)
            .unwrap_or(last)
    };
    let near = beyond(0, reach);
    let width = points.get(near).map_or(0.0, |&p| 2.0 * radius_at(field, p));
    let far = beyond(near, reach + width.max(2.0));
    let mut direction = points.get(far).zip(points.get(near)).map(|(f, n)| *f - *n);
    if direction.is_none_or(|d| d.hypot() < 1e-9) {
        direction = points.get(last).map(|&p| p - centre);
    }
    let direction = direction
        .filter(|d| d.hypot() > 1e-9)
        .map_or(Vec2::ZERO, Vec2::normalize);
    Branch {
        direction,
        trim: near,
        start: points.get(near).copied().unwrap_or(centre),
    }
}

/// Distance to the outline (pixels) at the pixel containing `p`.
fn radius_at(field: &Field<'_>, p: Point) -> f64 {
    if !(p.x >= 0.0 && p.y >= 0.0) {
        return 0.0;
    }
    let (i, j) = (p.x as usize, p.y as usize);
    if i >= field.width || j >= field.height {
        return 0.0;
    }
    field.radius((j * field.width + i) as u32)
}

/// What [`assemble`] needs to know of the junctions.
#[derive(Clone, Copy, Debug)]
struct Junctions<'a> {
    /// Edge ends at each node.
    ends: &'a [Vec<(usize, usize)>],
    /// `branch[e][side]`, at junctions.
    branch: &'a [[Option<Branch>; 2]],
    /// The bridges of the strokes going through each node.
    through: &'a [Vec<CubicBez>],
}

/// The polyline of one walk: its edges' pixels, bridged through the junctions between them;
/// an end at a junction that another stroke goes through is taken to that stroke's bridge
/// (the stem of a 'T' starts on the bar's axis, not at the junction's centre below it).
fn assemble(
    graph: &Graph,
    junctions: &Junctions<'_>,
    walk: &[(usize, usize)],
    closed: bool,
    field: &Field<'_>,
) -> PixelLine {
    let Junctions {
        ends,
        branch,
        through,
    } = *junctions;
    let node_at = |e: usize, side: usize| graph.edges[e].ends[side];
    // Where the ends of an open walk meet another stroke's bridge.
    let snap_at = |e: usize, side: usize| {
        let b = branch[e][side]?;
        snap(
            b,
            &through[node_at(e, side)],
            graph.nodes[node_at(e, side)].reach,
        )
    };
    let (snap_start, snap_end) = match (walk.first(), walk.last()) {
        (Some(&(e0, s0)), Some(&(e1, s1))) if !closed => (snap_at(e0, s0), snap_at(e1, 1 - s1)),
        _ => (None, None),
    };
    // Each edge's points in walking order, with its widths, trimmed at pass-through junctions.
    let mut pieces: Vec<(Vec<Point>, Vec<f64>)> = Vec::with_capacity(walk.len());
    for (k, &(e, side)) in walk.iter().enumerate() {
        let pixels = &graph.edges[e].pixels;
        let mut points = branch_points(pixels, side, field);
        let mut widths: Vec<f64> = pixels.iter().map(|&p| 2.0 * field.radius(p)).collect();
        if side == 1 {
            widths.reverse();
        }
        let through_start = k > 0 || closed || snap_start.is_some();
        let through_end = k + 1 < walk.len() || closed || snap_end.is_some();
        let head = if through_start {
            branch[e][side].map_or(0, |b| b.trim)
        } else {
            0
        };
        let tail = if through_end {
            branch[e][1 - side].map_or(0, |b| b.trim)
        } else {
            0
        };
        let n = points.len();
        let (from, to) = if head + tail < n {
            (head, n - tail)
        } else {
            (n / 2, n / 2 + 1)
        };
        points.truncate(to);
        points.drain(..from);
        widths.truncate(to);
        widths.drain(..from);
        pieces.push((points, widths));
    }
    let mut points = Vec::new();
    let mut widths = Vec::new();
    for (k, (p, w)) in pieces.iter().enumerate() {
        if k > 0 {
            let (e0, s0) = walk[k - 1];
            let (e1, s1) = walk[k];
            bridge(
                &mut points,
                &mut widths,
                p,
                w,
                branch[e0][1 - s0],
                branch[e1][s1],
            );
        }
        points.extend_from_slice(p);
        widths.extend_from_slice(w);
    }
    if closed
        && let (Some(&(e0, s0)), Some(&(e1, s1))) = (walk.last(), walk.first())
        && let (Some(&p), Some(&w)) = (points.first(), widths.first())
    {
        bridge(
            &mut points,
            &mut widths,
            &[p],
            &[w],
            branch[e0][1 - s0],
            branch[e1][s1],
        );
    }
    if let Some(q) = snap_start {
        points.reverse();
        widths.reverse();
        approach(&mut points, &mut widths, q);
        points.reverse();
        widths.reverse();
    }
    if let Some(q) = snap_end {
        approach(&mut points, &mut widths, q);
    }
    let free = |e: usize, side: usize| ends[node_at(e, side)].len() == 1;
    let free_ends = match (walk.first(), walk.last()) {
        (Some(&(e0, s0)), Some(&(e1, s1))) if !closed => [free(e0, s0), free(e1, 1 - s1)],
        _ => [false, false],
    };
    finish(points, widths, closed, free_ends, field)
}

/// Appends the cubic from the end of `points` to the start of `next` that leaves along the
/// incoming branch's direction and arrives along the outgoing one's (points about a pixel
/// apart, ends excluded); widths are interpolated.
fn bridge(
    points: &mut Vec<Point>,
    widths: &mut Vec<f64>,
    next: &[Point],
    next_widths: &[f64],
    incoming: Option<Branch>,
    outgoing: Option<Branch>,
) {
    let (Some(&p0), Some(&p3), Some(&w0), Some(&w3)) = (
        points.last(),
        next.first(),
        widths.last(),
        next_widths.first(),
    ) else {
        return;
    };
    let d = (p3 - p0).hypot();
    let steps = d.ceil() as usize;
    if steps < 2 {
        return;
    }
    let curve = hermite(
        p0,
        incoming.map(|b| -b.direction),
        p3,
        outgoing.map(|b| b.direction),
    );
    for k in 1..steps {
        let t = k as f64 / steps as f64;
        points.push(curve.eval(t));
        widths.push(w0 + (w3 - w0) * t);
    }
}

/// The cubic from `p0` leaving along `t0` to `p3` arriving along `t1` (unit vectors; none for
/// straight), its control arms a third of the distance.
fn hermite(p0: Point, t0: Option<Vec2>, p3: Point, t1: Option<Vec2>) -> CubicBez {
    let d = (p3 - p0).hypot() / 3.0;
    let (t0, t1) = (t0.unwrap_or(Vec2::ZERO), t1.unwrap_or(Vec2::ZERO));
    CubicBez::new(p0, p0 + t0 * d, p3 - t1 * d, p3)
}

/// The bridge through a junction between two paired branches.
fn bridge_curve(a: Option<Branch>, b: Option<Branch>) -> Option<CubicBez> {
    let (a, b) = (a?, b?);
    Some(hermite(
        a.start,
        Some(-a.direction),
        b.start,
        Some(b.direction),
    ))
}

/// Where an unpaired branch, continued from its first kept point towards its junction (at
/// most three junction radii), first meets a bridge through the junction.
fn snap(branch: Branch, through: &[CubicBez], reach: f64) -> Option<Point> {
    let reach = 3.0 * reach.max(1.0);
    let line = Line::new(branch.start, branch.start - branch.direction * reach);
    through
        .iter()
        .flat_map(|&curve| PathSeg::Cubic(curve).intersect_line(line))
        .map(|hit| hit.line_t)
        .min_by(f64::total_cmp)
        .map(|t| line.eval(t))
}

/// Continues the line from its last point straight to `q` (points about a pixel apart, the
/// last width kept).
fn approach(points: &mut Vec<Point>, widths: &mut Vec<f64>, q: Point) {
    let (Some(&p), Some(&w)) = (points.last(), widths.last()) else {
        return;
    };
    let steps = (q - p).hypot().ceil().max(1.0) as usize;
    for k in 1..=steps {
        points.push(p.lerp(q, k as f64 / steps as f64));
        widths.push(w);
    }
}

/// Cuts corner branches off the free ends, smooths, extends the free ends to the outline and
/// simplifies; a line between two free ends shorter than [`DOT_MAX_LENGTH`] half widths is a
/// dot, one point at its widest.
fn finish(
    mut points: Vec<Point>,
    mut widths: Vec<f64>,
    closed: bool,
    free_ends: [bool; 2],
    field: &Field<'_>,
) -> PixelLine {
    if !closed {
        if free_ends[0] {
            let cut = corner_tip(points.iter().copied(), widths.iter().copied());
            points.drain(..cut);
            widths.drain(..cut);
        }
        if free_ends[1] {
            let cut = corner_tip(points.iter().rev().copied(), widths.iter().rev().copied());
            points.truncate(points.len() - cut);
            widths.truncate(widths.len() - cut);
        }
        let length: f64 = points.windows(2).map(|p| (p[1] - p[0]).hypot()).sum();
        let widest = (0..widths.len()).max_by(|&a, &b| widths[a].total_cmp(&widths[b]));
        if let Some(widest) = widest
            && free_ends == [true, true]
            && length < DOT_MAX_LENGTH * widths[widest] / 2.0
        {
            return PixelLine {
                points: vec![points[widest]],
                widths: vec![widths[widest]],
                closed: false,
            };
        }
    }
    let (mut points, mut widths) = smooth(&points, &widths, closed);
    if !closed && points.len() >= 2 {
        if free_ends[1] {
            extend(&mut points, &mut widths, field);
        }
        if free_ends[0] {
            points.reverse();
            widths.reverse();
            extend(&mut points, &mut widths, field);
            points.reverse();
            widths.reverse();
        }
    }
    let keep = simplify(&points, &widths, closed);
    PixelLine {
        points: keep.iter().map(|&i| points[i]).collect(),
        widths: keep.iter().map(|&i| widths[i]).collect(),
        closed: closed && keep.len() >= 3,
    }
}

/// How many points to drop from the start of a line (`points` from a free end, with their
/// widths) because they run into a corner rather than along the stroke: those before the first
/// whose distance to the outline reaches [`END_CUT_RATIO`] of the stroke's half width next to
/// the end (the largest distance within three times that half width of the end). On the branches
/// of the medial axis into the corners of a square end the distance is always smaller than
/// the stroke's; along a stroke, a round end or a gently tapering end it is not, or only at
/// the very tip.
fn corner_tip(points: impl Iterator<Item = Point>, widths: impl Iterator<Item = f64>) -> usize {
    /// The first guess at the stroke's half width: the largest within this many pixels.
    const START_PX: f64 = 4.0;
    let points: Vec<Point> = points.collect();
    let radii: Vec<f64> = widths.map(|w| w / 2.0).collect();
    let n = points.len().min(radii.len());
    let mut arc = Vec::with_capacity(n);
    let mut run = 0.0;
    for k in 0..n {
        if k > 0 {
            run += (points[k] - points[k - 1]).hypot();
        }
        arc.push(run);
    }
    let largest_within = |length: f64| {
        (0..n)
            .take_while(|&k| arc[k] <= length)
            .map(|k| radii[k])
            .fold(0.0, f64::max)
    };
    // The fixed point R = largest within 3R: it runs up a corner branch, whose distance grows
    // faster than 1/3 per unit of length, to the stroke, but stays in a gentle taper.
    let mut half_width = largest_within(START_PX);
    for _ in 0..64 {
        let next = largest_within(3.0 * half_width);
        if next <= half_width {
            break;
        }
        half_width = next;
    }
    (0..n)
        .find(|&k| radii[k] >= END_CUT_RATIO * half_width)
        .unwrap_or(0)
}

/// Moving average of radius [`SMOOTH_RADIUS_PX`]: symmetric windows shrinking to the ends of
/// an open line (which stay), wrapping around a closed one.
fn smooth(points: &[Point], widths: &[f64], closed: bool) -> (Vec<Point>, Vec<f64>) {
    let n = points.len();
    let mut out_points = Vec::with_capacity(n);
    let mut out_widths = Vec::with_capacity(n);
    for i in 0..n {
        let r = if closed {
            SMOOTH_RADIUS_PX.min((n - 1) / 2)
        } else {
            SMOOTH_RADIUS_PX.min(i).min(n - 1 - i)
        };
        let (mut sum, mut width) = (Vec2::ZERO, 0.0);
        for k in 0..=2 * r {
            let j = (i + n + k - r) % n;
            sum += points[j].to_vec2();
            width += widths[j];
        }
        let count = (2 * r + 1) as f64;
        out_points.push((sum / count).to_point());
        out_widths.push(width / count);
    }
    (out_points, out_widths)
}

/// Extends the line from its end to the outline: the last half radius of the skeleton is
/// replaced by a quadratic fitted (least squares, in arc length) to the stretch from half a
/// radius to three radii before the end, followed until it leaves the region; widths along it
/// are twice the distance to the outline, 0 at the new end, which is on the outline. (The last
/// pixels of a skeleton bend towards the corners of a square end; a quadratic keeps the
/// stroke's curvature.)
fn extend(points: &mut Vec<Point>, widths: &mut Vec<f64>, field: &Field<'_>) {
    let Some(&tip) = points.last() else {
        return;
    };
    let radius = radius_at(field, tip).max(2.0);
    // Arc distance of each point back from the tip.
    let n = points.len();
    let mut back = vec![0.0; n];
    for k in (0..n - 1).rev() {
        back[k] = back[k + 1] + (points[k + 1] - points[k]).hypot();
    }
    let total = back[0];
    if total < 1e-9 {
        return;
    }
    let (near, far) = if total >= 1.5 * radius {
        (0.5 * radius, 3.0 * radius)
    } else {
        (0.0, total)
    };
    let window: Vec<(f64, Point)> = (0..n)
        .filter(|&k| back[k] >= near && back[k] <= far)
        .map(|k| (-back[k], points[k]))
        .collect();
    let Some(curve) = EndCurve::fit(&window, radius) else {
        return;
    };
    // Drop the points the curve replaces, then march along it.
    let keep = (0..n).rev().find(|&k| back[k] >= near).unwrap_or(0) + 1;
    points.truncate(keep);
    widths.truncate(keep);
    let max_steps = ((4.0 * radius + 8.0) / MARCH_STEP_PX).ceil() as usize;
    let mut t = -near;
    let mut last_inside = curve.at(t);
    for _ in 0..max_steps {
        let next = curve.at(t + MARCH_STEP_PX);
        if !field.inside(next) {
            points.push(last_inside.midpoint(next));
            widths.push(0.0);
            return;
        }
        t += MARCH_STEP_PX;
        last_inside = next;
        if (points.last().copied().unwrap_or(next) - next).hypot() >= 1.0 {
            points.push(next);
            widths.push(2.0 * radius_at(field, next));
        }
    }
}

/// A quadratic in arc length fitted to the end of a line: position `a + b t + c t²`.
#[derive(Clone, Copy, Debug)]
struct EndCurve {
    a: Vec2,
    b: Vec2,
    c: Vec2,
}

impl EndCurve {
    /// Least squares through `(t, point)` samples (t ≤ 0, the end at 0); a line when the
    /// samples are too few or too short for a curvature, or when the curvature radius would be
    /// below `max_radius`; `None` when they are one point.
    fn fit(samples: &[(f64, Point)], max_radius: f64) -> Option<EndCurve> {
        let count = samples.len() as f64;
        if samples.len() < 2 {
            return None;
        }
        let mean_t = samples.iter().map(|s| s.0).sum::<f64>() / count;
        let mean_p = samples.iter().map(|s| s.1.to_vec2()).sum::<Vec2>() / count;
        // Centred t for conditioning; refer back to t = 0 at the end.
        let (mut s2, mut s3, mut s4) = (0.0, 0.0, 0.0);
        let (mut p1, mut p2) = (Vec2::ZERO, Vec2::ZERO);
        for &(t, p) in samples {
            let u = t - mean_t;
            let d = p.to_vec2() - mean_p;
            s2 += u * u;
            s3 += u * u * u;
            s4 += u * u * u * u;
            p1 += d * u;
            p2 += d * (u * u);
        }
        if s2 < 1e-9 {
            return None;
        }
        // Normal equations of d ≈ β u + γ (u² − s2/count).
        let m = s4 - s2 * s2 / count;
        let det = s2 * m - s3 * s3;
        let span = samples.iter().map(|s| s.0).fold(0.0, f64::min).abs();
        let (beta, gamma) = if samples.len() >= 4 && span >= 4.0 && det.abs() > 1e-9 * s2 * m {
            let beta = (p1 * m - p2 * s3) / det;
            let gamma = (p2 * s2 - p1 * s3) / det;
            // A curvature sharper than the stroke's own radius is noise: use the line.
            if 2.0 * gamma.hypot() * max_radius > beta.hypot2() {
                (p1 / s2, Vec2::ZERO)
            } else {
                (beta, gamma)
            }
        } else {
            (p1 / s2, Vec2::ZERO)
        };
        // d(u) = β u + γ (u² − s2/count), u = t − mean_t.
        let offset = -s2 / count;
        let a = mean_p + beta * (-mean_t) + gamma * (mean_t * mean_t + offset);
        let b = beta - gamma * (2.0 * mean_t);
        let c = gamma;
        Some(EndCurve { a, b, c })
    }

    fn at(&self, t: f64) -> Point {
        (self.a + self.b * t + self.c * (t * t)).to_point()
    }
}

/// Indices of the points kept by Ramer–Douglas–Peucker: a point is needed when it is further
/// than [`SIMPLIFY_TOLERANCE_PX`] from the chord or its width differs by more than
/// [`WIDTH_TOLERANCE_PX`] from the chord's interpolated width (a closed line is split at the
/// point furthest from its first).
fn simplify(points: &[Point], widths: &[f64], closed: bool) -> Vec<usize> {
    let n = points.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    let mut stack = Vec::new();
    if closed {
        let far = (1..n)
            .max_by(|&a, &b| {
                let da = (points[a] - points[0]).hypot2();
                let db = (points[b] - points[0]).hypot2();
                da.total_cmp(&db)
            })
            .unwrap_or(n - 1);
        keep[far] = true;
        stack.push((0, far));
        stack.push((far, n));
    } else {
        keep[n - 1] = true;
        stack.push((0, n - 1));
    }
    while let Some((a, b)) = stack.pop() {
        let (pa, pb) = (points[a], points[b % n]);
        let (wa, wb) = (widths[a], widths[b % n]);
        let mut worst = (0.0, a);
        for i in a + 1..b {
            let (d, t) = segment_distance(points[i], pa, pb);
            let dw = (widths[i] - (wa + (wb - wa) * t)).abs();
            let error = (d / SIMPLIFY_TOLERANCE_PX).max(dw / WIDTH_TOLERANCE_PX);
            if error > worst.0 {
                worst = (error, i);
            }
        }
        if worst.0 > 1.0 {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    (0..n).filter(|&i| keep[i]).collect()
}

/// Distance from `p` to the segment `a`–`b`, and the parameter of the nearest point.
pub(crate) fn segment_distance(p: Point, a: Point, b: Point) -> (f64, f64) {
    let ab = b - a;
    let len2 = ab.hypot2();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p - (a + ab * t)).hypot(), t)
}
