//! Tests of [`pen_strokes`] on hand-built letters (em 1000, x-height 500, y up) and on random
//! glyphs.
//!
//! Over 800 lines: every rule of `pen_strokes` (merging, orientation, order, delayed marks)
//! is tested on the same hand-built letters, defined once here.

use kurbo::{
    BezPath, Circle, ParamCurve, ParamCurveArclen, ParamCurveNearest, PathEl, Point, Shape, Vec2,
};
use proptest::prelude::*;

use super::*;

/// Positions and tangents are compared to this.
const TOL: f64 = 1e-9;

fn metrics() -> Metrics {
    Metrics {
        units_per_em: 1000.0,
        ascender: 800.0,
        descender: -200.0,
        x_height: Some(500.0),
        cap_height: Some(700.0),
    }
}

fn glyph(paths: Vec<BezPath>) -> SourceGlyph {
    SourceGlyph {
        name: None,
        advance: 600.0,
        paths,
    }
}

fn strokes(paths: Vec<BezPath>) -> Vec<PenStroke> {
    pen_strokes(&glyph(paths), &metrics())
}

fn polyline(points: &[(f64, f64)]) -> BezPath {
    let mut path = BezPath::new();
    for (i, &(x, y)) in points.iter().enumerate() {
        if i == 0 {
            path.move_to((x, y));
        } else {
            path.line_to((x, y));
        }
    }
    path
}

fn polygon(points: &[(f64, f64)]) -> BezPath {
    let mut path = polyline(points);
    path.close_path();
    path
}

/// A Hershey-style dot: a zero-length line.
fn dot(x: f64, y: f64) -> BezPath {
    polyline(&[(x, y), (x, y)])
}

fn assert_point(actual: Point, expected: (f64, f64)) {
    let expected = Point::new(expected.0, expected.1);
    assert!(
        actual.distance(expected) <= TOL,
        "point {actual:?}, expected {expected:?}"
    );
}

fn assert_dir(actual: Vec2, expected: (f64, f64)) {
    let expected = Vec2::new(expected.0, expected.1).normalize();
    assert!(
        (actual - expected).hypot() <= TOL,
        "direction {actual:?}, expected {expected:?}"
    );
}

fn kinds(strokes: &[PenStroke]) -> Vec<StrokeKind> {
    strokes.iter().map(|s| s.kind).collect()
}

fn reverse_all(paths: &[BezPath]) -> Vec<BezPath> {
    paths.iter().map(BezPath::reverse_subpaths).collect()
}

fn arclen(path: &BezPath) -> f64 {
    path.segments().map(|s| s.arclen(1e-12)).sum()
}

fn total_arclen<'a>(paths: impl IntoIterator<Item = &'a BezPath>) -> f64 {
    paths.into_iter().map(arclen).sum()
}

/// Distance from `p` to the nearest point of any output stroke (segment ends are checked
/// directly, as the numerical nearest-point search on a looping cubic can miss its own end by
/// 1e-9).
fn distance_to_strokes(p: Point, strokes: &[PenStroke]) -> f64 {
    strokes
        .iter()
        .flat_map(|s| s.path.segments())
        .map(|seg| {
            let nearest = seg.nearest(p, 1e-12).distance_sq.sqrt();
            nearest
                .min(seg.start().distance(p))
                .min(seg.end().distance(p))
        })
        .chain(strokes.iter().map(|s| s.entry.distance(p)))
        .fold(f64::INFINITY, f64::min)
}

/// The union of the output equals the input: same total length, every input point on a stroke.
fn assert_geometry_kept(input: &[BezPath], output: &[PenStroke], relative: f64) {
    let before = total_arclen(input);
    let after = total_arclen(output.iter().map(|s| &s.path));
    assert!(
        (before - after).abs() <= relative * before.max(1.0),
        "arc length {after}, input {before}"
    );
    for path in input {
        for el in path.elements() {
            let points: &[Point] = match el {
                PathEl::MoveTo(p) | PathEl::LineTo(p) => std::slice::from_ref(p),
                PathEl::QuadTo(_, p) | PathEl::CurveTo(_, _, p) => std::slice::from_ref(p),
                PathEl::ClosePath => &[],
            };
            for &p in points {
                let d = distance_to_strokes(p, output);
                assert!(d <= 1e-9, "input point {p:?} is {d} from the output");
            }
        }
    }
}

/// Reversing every input path changes nothing in the output but rounding.
fn assert_reversal_invariant(paths: &[BezPath]) {
    let forward = strokes(paths.to_vec());
    let backward = strokes(reverse_all(paths));
    assert_eq!(forward.len(), backward.len());
    for (f, b) in forward.iter().zip(&backward) {
        assert_eq!(f.kind, b.kind);
        assert_point(f.entry, (b.entry.x, b.entry.y));
        assert_point(f.exit, (b.exit.x, b.exit.y));
        assert_dir(f.entry_tangent, (b.entry_tangent.x, b.entry_tangent.y));
        assert_dir(f.exit_tangent, (b.exit_tangent.x, b.exit_tangent.y));
        assert!((arclen(&f.path) - arclen(&b.path)).abs() <= 1e-9);
    }
}

/// 'i': a stem given bottom to top and a zero-length dot above the x-height.
fn letter_i() -> Vec<BezPath> {
    vec![polyline(&[(100.0, 0.0), (100.0, 500.0)]), dot(100.0, 650.0)]
}

#[test]
fn i_stem_is_main_and_drawn_down_dot_is_delayed() {
    let out = strokes(letter_i());
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
    assert_point(out[0].entry, (100.0, 500.0));
    assert_point(out[0].exit, (100.0, 0.0));
    assert_dir(out[0].entry_tangent, (0.0, -1.0));
    assert_dir(out[0].exit_tangent, (0.0, -1.0));
    assert_point(out[1].entry, (100.0, 650.0));
    assert_point(out[1].exit, (100.0, 650.0));
    assert_dir(out[1].entry_tangent, (1.0, 0.0));
    assert_dir(out[1].exit_tangent, (1.0, 0.0));
    assert_eq!(out[1].path.segments().count(), 1, "the dot stays a stroke");
    assert_geometry_kept(&letter_i(), &out, 1e-9);
    assert_reversal_invariant(&letter_i());
}

#[test]
fn i_with_a_polygon_dot_starts_the_dot_at_its_top_right() {
    let square = polygon(&[(95.0, 645.0), (95.0, 655.0), (105.0, 655.0), (105.0, 645.0)]);
    let paths = vec![polyline(&[(100.0, 0.0), (100.0, 500.0)]), square];
    let out = strokes(paths.clone());
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
    assert_point(out[1].entry, (105.0, 655.0));
    assert_dir(out[1].entry_tangent, (-1.0, 0.0));
    assert_point(out[1].exit, (105.0, 655.0));
    assert_geometry_kept(&paths, &out, 1e-9);
    assert_reversal_invariant(&paths);
}

/// 't': stem drawn bottom to top, bar right to left, crossing at 200 below the stem's top.
fn letter_t() -> Vec<BezPath> {
    vec![
        polyline(&[(100.0, 0.0), (100.0, 700.0)]),
        polyline(&[(250.0, 500.0), (0.0, 500.0)]),
    ]
}

#[test]
fn t_bar_is_delayed_and_drawn_left_to_right() {
    let out = strokes(letter_t());
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
    assert_point(out[0].entry, (100.0, 700.0));
    assert_dir(out[0].entry_tangent, (0.0, -1.0));
    assert_point(out[1].entry, (0.0, 500.0));
    assert_point(out[1].exit, (250.0, 500.0));
    assert_dir(out[1].entry_tangent, (1.0, 0.0));
    assert_geometry_kept(&letter_t(), &out, 1e-9);
    assert_reversal_invariant(&letter_t());
}

/// A bar at the x-height that starts on the stem (the centerline of a filled t whose left stub
/// is too short to keep) is delayed like a crossing one; the same bar lower down (the middle bar
/// of an F), or ending on the stem at both ends (an H's bar between two stems), is main.
#[test]
fn a_bar_ending_on_the_stem_at_the_x_height_is_delayed() {
    let stem = polyline(&[(100.0, 700.0), (100.0, 0.0)]);
    let t = strokes(vec![
        stem.clone(),
        polyline(&[(100.0, 500.0), (300.0, 500.0)]),
    ]);
    assert_eq!(kinds(&t), [StrokeKind::Main, StrokeKind::Delayed]);
    let f_middle = strokes(vec![
        stem.clone(),
        polyline(&[(100.0, 300.0), (300.0, 300.0)]),
    ]);
    assert_eq!(kinds(&f_middle), [StrokeKind::Main; 2]);
    let h = strokes(vec![
        stem,
        polyline(&[(400.0, 700.0), (400.0, 0.0)]),
        polyline(&[(100.0, 500.0), (400.0, 500.0)]),
    ]);
    assert!(kinds(&h).iter().all(|k| *k == StrokeKind::Main));
}

/// Vertex `k` of a 12-gon of radius 250 around (250, 250), vertex 0 on the right.
fn dodecagon_vertex(k: usize) -> (f64, f64) {
    let angle = (k as f64 * 30.0).to_radians();
    (
        250.0 + 250.0 * ductus_maths::cos(angle),
        250.0 + 250.0 * ductus_maths::sin(angle),
    )
}

#[test]
fn o_polygon_starts_at_one_oclock_going_anticlockwise() {
    // Given clockwise, starting on the left.
    let points: Vec<(f64, f64)> = (0..12).map(|k| dodecagon_vertex((18 - k) % 12)).collect();
    let paths = vec![polygon(&points)];
    let out = strokes(paths.clone());
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].kind, StrokeKind::Main);
    // Vertex 2 is at 60° from the x axis: one o'clock.
    assert_point(out[0].entry, dodecagon_vertex(2));
    assert_point(out[0].exit, dodecagon_vertex(2));
    let (a, b) = (dodecagon_vertex(2), dodecagon_vertex(3));
    assert_dir(out[0].entry_tangent, (b.0 - a.0, b.1 - a.1));
    let c = dodecagon_vertex(1);
    assert_dir(out[0].exit_tangent, (a.0 - c.0, a.1 - c.1));
    assert!(matches!(
        out[0].path.elements().last(),
        Some(PathEl::ClosePath)
    ));
    assert!(
        out[0].path.area() > 0.0,
        "anticlockwise in y-up coordinates"
    );
    assert_geometry_kept(&paths, &out, 1e-9);
    assert_reversal_invariant(&paths);
}

#[test]
fn o_curve_is_split_at_one_oclock() {
    let circle = Circle::new((250.0, 250.0), 250.0).to_path(1e-9);
    let paths = vec![circle.reverse_subpaths()];
    let out = strokes(paths.clone());
    assert_eq!(out.len(), 1);
    let angle = 60f64.to_radians();
    let expected = Point::new(
        250.0 + 250.0 * ductus_maths::cos(angle),
        250.0 + 250.0 * ductus_maths::sin(angle),
    );
    // Four cubics approximate the circle to about 3e-4 of the radius.
    assert!(out[0].entry.distance(expected) < 0.1, "{:?}", out[0].entry);
    assert!(out[0].entry_tangent.x < -0.8 && out[0].entry_tangent.y > 0.0);
    assert_eq!(out[0].entry, out[0].exit);
    assert!(out[0].path.area() > 0.0);
    assert_geometry_kept(&paths, &out, 1e-9);
    assert_reversal_invariant(&paths);
}

fn letter_h() -> Vec<BezPath> {
    vec![
        polyline(&[(400.0, 350.0), (0.0, 350.0)]),
        polyline(&[(400.0, 0.0), (400.0, 700.0)]),
        polyline(&[(0.0, 700.0), (0.0, 0.0)]),
    ]
}

#[test]
fn h_left_stem_right_stem_then_bar_all_main() {
    let out = strokes(letter_h());
    assert_eq!(kinds(&out), [StrokeKind::Main; 3]);
    assert_point(out[0].entry, (0.0, 700.0));
    assert_point(out[1].entry, (400.0, 700.0));
    assert_dir(out[1].entry_tangent, (0.0, -1.0));
    assert_point(out[2].entry, (0.0, 350.0));
    assert_dir(out[2].entry_tangent, (1.0, 0.0));
    assert_geometry_kept(&letter_h(), &out, 1e-9);
    assert_reversal_invariant(&letter_h());
}

fn letter_x() -> Vec<BezPath> {
    vec![
        polyline(&[(0.0, 0.0), (400.0, 500.0)]),
        polyline(&[(400.0, 0.0), (0.0, 500.0)]),
    ]
}

/// The two diagonals of an x: the backslash is the body, the '/' crosses it in the middle and is
/// written after the word (the cross rule); each is drawn down.
#[test]
fn x_diagonals_top_left_first_each_drawn_down() {
    let out = strokes(letter_x());
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
    assert_point(out[0].entry, (0.0, 500.0));
    assert_dir(out[0].entry_tangent, (400.0, -500.0));
    assert_point(out[1].entry, (400.0, 500.0));
    assert_dir(out[1].entry_tangent, (-400.0, -500.0));
    assert_reversal_invariant(&letter_x());
}

/// A script 'a' in two pieces: entry stroke and bowl, then stem and exit stroke (given reversed).
fn cursive_a() -> Vec<BezPath> {
    let mut bowl = BezPath::new();
    bowl.move_to((0.0, 20.0));
    bowl.curve_to((100.0, 20.0), (250.0, 300.0), (350.0, 480.0));
    bowl.curve_to((250.0, 520.0), (80.0, 450.0), (80.0, 250.0));
    bowl.curve_to((80.0, 50.0), (300.0, 50.0), (350.0, 480.0));
    let mut stem = BezPath::new();
    stem.move_to((350.0, 480.0));
    stem.line_to((380.0, 40.0));
    stem.curve_to((400.0, 0.0), (450.0, 20.0), (500.0, 120.0));
    vec![bowl, stem.reverse_subpaths()]
}

#[test]
fn cursive_a_pieces_merge_into_one_left_to_right_stroke() {
    let out = strokes(cursive_a());
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].kind, StrokeKind::Main);
    assert_point(out[0].entry, (0.0, 20.0));
    assert_dir(out[0].entry_tangent, (1.0, 0.0));
    assert_point(out[0].exit, (500.0, 120.0));
    assert_dir(out[0].exit_tangent, (50.0, 100.0));
    assert_eq!(out[0].path.segments().count(), 5);
    assert_geometry_kept(&cursive_a(), &out, 1e-9);
    assert_reversal_invariant(&cursive_a());
}

/// A script 'v': entry stroke from the baseline, down, up, and a short exit: its ends are further
/// apart vertically than horizontally, yet it is written from the baseline.
fn cursive_v() -> Vec<BezPath> {
    vec![polyline(&[
        (420.0, 480.0),
        (350.0, 500.0),
        (220.0, 0.0),
        (100.0, 500.0),
        (0.0, 0.0),
    ])]
}

#[test]
fn cursive_entry_stroke_keeps_left_to_right() {
    let out = strokes(cursive_v());
    assert_eq!(out.len(), 1);
    assert_point(out[0].entry, (0.0, 0.0));
    assert_dir(out[0].entry_tangent, (100.0, 500.0));
    assert_point(out[0].exit, (420.0, 480.0));
    assert_reversal_invariant(&cursive_v());
}

#[test]
fn hershey_script_entry_at_joining_height_keeps_left_to_right() {
    // A Hershey-scripts 'u'-like body: enters at half the x-height, rises to the top, comes down,
    // and leaves near the x-height at the right: the top end is the right one, yet the writer
    // starts at the left.
    let body = polyline(&[
        (250.0, 480.0),
        (220.0, 400.0),
        (200.0, 0.0),
        (150.0, 0.0),
        (100.0, 50.0),
        (150.0, 500.0),
        (0.0, 250.0),
    ]);
    let out = strokes(vec![body.clone()]);
    assert_point(out[0].entry, (0.0, 250.0));
    assert_dir(out[0].entry_tangent, (150.0, 250.0));
    assert_point(out[0].exit, (250.0, 480.0));
    assert_reversal_invariant(&[body]);
}

#[test]
fn straight_lead_in_clear_of_the_body_is_the_glyph_entry() {
    // EMS Allure 'k': a straight lead-in from the joining height, then the body (here, a stem
    // with a loop), which starts higher.
    let paths = vec![
        polyline(&[(97.6, 337.0), (31.5, 252.0), (-31.5, 183.0)]),
        polyline(&[
            (72.5, 356.0),
            (400.0, 700.0),
            (18.9, 139.0),
            (-18.9, 12.6),
            (340.0, 346.0),
        ]),
    ];
    let out = strokes(paths.clone());
    assert_eq!(kinds(&out), [StrokeKind::Main; 2]);
    assert_point(out[0].entry, (-31.5, 183.0));
    assert_dir(out[0].entry_tangent, (63.0, 69.0));
    // The body's ends are far apart horizontally: written from the left.
    assert_point(out[1].entry, (72.5, 356.0));
    assert_reversal_invariant(&paths);
}

#[test]
fn straight_arm_from_the_stem_is_drawn_from_its_top() {
    // Printed 'k': the upper arm ends at the stem at the joining height; it is no entry.
    let paths = vec![
        polyline(&[(0.0, 700.0), (0.0, 0.0)]),
        polyline(&[(0.0, 200.0), (300.0, 500.0)]),
        polyline(&[(100.0, 300.0), (300.0, 0.0)]),
    ];
    let out = strokes(paths);
    assert_point(out[0].entry, (0.0, 700.0));
    assert_point(out[1].entry, (300.0, 500.0));
    assert_point(out[2].entry, (100.0, 300.0));
}

#[test]
fn slash_turning_into_a_loop_is_not_an_entry_stroke() {
    // A '%' slash, continued into its upper circle: it ends inside, not at the right side.
    let slash = polyline(&[
        (0.0, 0.0),
        (400.0, 650.0),
        (250.0, 650.0),
        (150.0, 550.0),
        (250.0, 450.0),
        (200.0, 600.0),
    ]);
    let out = strokes(vec![slash]);
    assert_point(out[0].entry, (200.0, 600.0));
}

#[test]
fn a_peak_comes_before_its_bar_though_it_starts_at_the_baseline() {
    let paths = vec![
        polyline(&[(-150.0, 250.0), (150.0, 250.0)]),
        polyline(&[(0.0, 700.0), (250.0, 0.0)]),
        polyline(&[(0.0, 700.0), (-250.0, 0.0)]),
    ];
    let out = strokes(paths.clone());
    assert_eq!(kinds(&out), [StrokeKind::Main; 2]);
    // The two diagonals meet at the apex: one movement, up the left side and down the right.
    assert_point(out[0].entry, (-250.0, 0.0));
    assert_point(out[0].exit, (250.0, 0.0));
    assert_point(out[1].entry, (-150.0, 250.0));
    assert_geometry_kept(&paths, &out, 1e-9);
    assert_reversal_invariant(&paths);
}

#[test]
fn straight_slash_is_drawn_from_the_top() {
    let out = strokes(vec![polyline(&[(0.0, 0.0), (300.0, 700.0)])]);
    assert_point(out[0].entry, (300.0, 700.0));
}

#[test]
fn pieces_of_one_movement_merge_but_a_pen_lift_stays() {
    let split = vec![
        polyline(&[(100.0, 700.0), (100.0, 300.0)]),
        polyline(&[(100.0, 0.0), (100.0, 300.0)]),
    ];
    let out = strokes(split.clone());
    assert_eq!(out.len(), 1);
    assert_point(out[0].entry, (100.0, 700.0));
    assert_point(out[0].exit, (100.0, 0.0));
    assert_geometry_kept(&split, &out, 1e-9);

    let lifted = vec![
        polyline(&[(100.0, 700.0), (100.0, 300.0)]),
        polyline(&[(100.0, 0.0), (100.0, 280.0)]),
    ];
    assert_eq!(strokes(lifted).len(), 2);
}

#[test]
fn ends_within_tolerance_are_bridged() {
    let gap = 0.5 * JOIN_TOLERANCE_EM * 1000.0;
    let paths = vec![
        polyline(&[(100.0, 700.0), (100.0, 300.0)]),
        polyline(&[(100.0 + gap, 300.0), (100.0 + gap, 0.0)]),
    ];
    let out = strokes(paths.clone());
    assert_eq!(out.len(), 1);
    let expected = total_arclen(&paths) + gap;
    assert!((arclen(&out[0].path) - expected).abs() < 1e-9);
}

#[test]
fn at_a_junction_the_smoothest_continuation_joins() {
    // A 'Y': the right arm is more nearly in line with the stem than the left one.
    let paths = vec![
        polyline(&[(0.0, 700.0), (200.0, 300.0)]),
        polyline(&[(350.0, 700.0), (200.0, 300.0)]),
        polyline(&[(200.0, 300.0), (200.0, 0.0)]),
    ];
    let out = strokes(paths.clone());
    assert_eq!(out.len(), 2);
    assert_point(out[0].entry, (0.0, 700.0));
    assert_point(out[0].exit, (200.0, 300.0));
    assert_point(out[1].entry, (350.0, 700.0));
    assert_point(out[1].exit, (200.0, 0.0));
    assert_geometry_kept(&paths, &out, 1e-9);
    assert_reversal_invariant(&paths);
}

#[test]
fn exclamation_dot_is_main_after_the_bar() {
    let paths = vec![dot(100.0, 0.0), polyline(&[(100.0, 200.0), (100.0, 700.0)])];
    let out = strokes(paths);
    assert_eq!(kinds(&out), [StrokeKind::Main; 2]);
    assert_point(out[0].entry, (100.0, 700.0));
    assert_point(out[1].entry, (100.0, 0.0));
}

#[test]
fn colon_dots_are_both_main_top_first() {
    let out = strokes(vec![dot(100.0, 50.0), dot(100.0, 450.0)]);
    assert_eq!(kinds(&out), [StrokeKind::Main; 2]);
    assert_point(out[0].entry, (100.0, 450.0));
}

#[test]
fn acute_accent_is_delayed_and_drawn_down() {
    let paths = vec![
        polyline(&[
            (0.0, 250.0),
            (400.0, 250.0),
            (200.0, 500.0),
            (0.0, 250.0),
            (380.0, 40.0),
        ]),
        polyline(&[(200.0, 600.0), (300.0, 750.0)]),
    ];
    let out = strokes(paths);
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
    assert_point(out[0].entry, (0.0, 250.0));
    assert_point(out[1].entry, (300.0, 750.0));
}

/// A cursive x: a curved body and a straight crossing diagonal, given first; a 'v' whose strokes
/// meet at an end is not crossed; a capital X (taller than the rule's limit) keeps both.
#[test]
fn the_crossing_stroke_of_an_x_is_delayed() {
    let mut body = BezPath::new();
    body.move_to((0.0, 300.0));
    body.curve_to((150.0, 550.0), (250.0, -50.0), (450.0, 200.0));
    let cross = polyline(&[(50.0, 0.0), (400.0, 500.0)]);
    let out = strokes(vec![cross.clone(), body.clone()]);
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
    assert_point(out[1].entry, (400.0, 500.0));
    let v = strokes(vec![
        polyline(&[(0.0, 500.0), (200.0, 0.0)]),
        polyline(&[(200.0, 0.0), (400.0, 500.0)]),
    ]);
    assert_eq!(kinds(&v).len(), v.len());
    assert!(kinds(&v).iter().all(|k| *k == StrokeKind::Main));
    let capital = strokes(vec![
        polyline(&[(0.0, 0.0), (500.0, 700.0)]),
        polyline(&[(500.0, 0.0), (0.0, 700.0)]),
    ]);
    assert_eq!(kinds(&capital), [StrokeKind::Main; 2]);
}

#[test]
fn plus_and_capital_t_bars_are_main() {
    let plus = strokes(vec![
        polyline(&[(0.0, 350.0), (500.0, 350.0)]),
        polyline(&[(250.0, 100.0), (250.0, 600.0)]),
    ]);
    assert_eq!(kinds(&plus), [StrokeKind::Main; 2]);
    assert_point(plus[0].entry, (250.0, 600.0));

    let capital_t = strokes(vec![
        polyline(&[(250.0, 0.0), (250.0, 700.0)]),
        polyline(&[(500.0, 700.0), (0.0, 700.0)]),
    ]);
    assert_eq!(kinds(&capital_t), [StrokeKind::Main; 2]);
    assert_point(capital_t[0].entry, (0.0, 700.0));
    assert_point(capital_t[1].entry, (250.0, 700.0));
}

#[test]
fn capital_f_top_bar_and_stem_are_one_movement() {
    let out = strokes(vec![
        polyline(&[(0.0, 700.0), (400.0, 700.0)]),
        polyline(&[(0.0, 0.0), (0.0, 700.0)]),
        polyline(&[(0.0, 350.0), (300.0, 350.0)]),
    ]);
    // The top bar and the stem meet at their ends: one movement, written from its top end.
    assert_eq!(kinds(&out), [StrokeKind::Main; 2]);
    assert_point(out[0].entry, (400.0, 700.0));
    assert_dir(out[0].entry_tangent, (-1.0, 0.0));
    assert_point(out[0].exit, (0.0, 0.0));
    assert_dir(out[0].exit_tangent, (0.0, -1.0));
    // The middle bar ends at the stem without crossing it: main, left to right.
    assert_point(out[1].entry, (0.0, 350.0));
    assert_dir(out[1].entry_tangent, (1.0, 0.0));
}

#[test]
fn strokes_starting_at_one_point_take_the_longer_first() {
    // Two loops hanging from one point (they never merge): the larger is written first.
    let small = polygon(&[(0.0, 700.0), (-100.0, 600.0), (100.0, 600.0)]);
    let large = polygon(&[(0.0, 700.0), (-200.0, 300.0), (200.0, 300.0)]);
    let out = strokes(vec![small, large]);
    assert_eq!(out.len(), 2);
    assert_point(out[0].entry, (0.0, 700.0));
    assert!(arclen(&out[0].path) > arclen(&out[1].path));
}

#[test]
fn single_dot_glyph_is_one_main_dot() {
    let out = strokes(vec![dot(50.0, 50.0)]);
    assert_eq!(kinds(&out), [StrokeKind::Main]);
    assert_point(out[0].entry, (50.0, 50.0));
    assert_dir(out[0].entry_tangent, (1.0, 0.0));

    let mut lone_move = BezPath::new();
    lone_move.move_to((50.0, 50.0));
    let out = strokes(vec![lone_move]);
    assert_eq!(out.len(), 1);
    assert_point(out[0].exit, (50.0, 50.0));
}

#[test]
fn nan_and_empty_paths_are_dropped_without_panic() {
    let nan = polyline(&[(0.0, 0.0), (f64::NAN, 100.0)]);
    let out = strokes(vec![
        nan.clone(),
        BezPath::new(),
        polyline(&[(0.0, 0.0), (0.0, 500.0)]),
    ]);
    assert_eq!(out.len(), 1);
    assert_point(out[0].entry, (0.0, 500.0));
    assert!(strokes(vec![nan]).is_empty());
    assert!(strokes(Vec::new()).is_empty());
    let inf = polyline(&[(0.0, f64::INFINITY), (1.0, 1.0)]);
    assert!(strokes(vec![inf]).is_empty());
    let huge = polyline(&[(0.0, 0.0), (2.0 * MAX_COORDINATE, 1.0)]);
    assert!(strokes(vec![huge]).is_empty());
    let large = polyline(&[(0.0, 0.0), (MAX_COORDINATE, -MAX_COORDINATE)]);
    let out = strokes(vec![large]);
    assert!(out[0].entry_tangent.is_finite());
}

#[test]
fn malformed_element_sequences_do_not_panic() {
    // kurbo insists on a leading MoveTo; everything after it may be odd.
    let path = BezPath::from_vec(vec![
        PathEl::MoveTo(Point::new(10.0, 10.0)),
        PathEl::ClosePath,
        PathEl::LineTo(Point::new(10.0, 10.0)),
        PathEl::LineTo(Point::new(100.0, 10.0)),
        PathEl::ClosePath,
        PathEl::ClosePath,
        PathEl::MoveTo(Point::new(0.0, 300.0)),
        PathEl::MoveTo(Point::new(0.0, 400.0)),
        PathEl::LineTo(Point::new(0.0, 600.0)),
    ]);
    // A dot at (10, 10), a closed there-and-back line, a dot at (0, 300), a line.
    let out = strokes(vec![path]);
    assert_eq!(out.len(), 4);
}

#[test]
fn glyphs_with_many_paths_stay_fast_and_whole() {
    // A hatched drawing: more strokes than the rules look at (each short, none meeting).
    let paths: Vec<BezPath> = (0..2000)
        .map(|k| {
            let x = f64::from(k % 50) * 20.0;
            let y = f64::from(k / 50) * 20.0;
            polyline(&[(x, y), (x + 10.0, y + 10.0)])
        })
        .collect();
    let start = std::time::Instant::now();
    let out = strokes(paths.clone());
    assert_eq!(out.len(), paths.len());
    assert!(out.iter().all(|s| s.kind == StrokeKind::Main));
    assert_geometry_kept(&paths[..10], &out, f64::INFINITY);
    assert!(start.elapsed().as_secs() < 10, "took {:?}", start.elapsed());
}

#[test]
fn long_chains_of_pieces_merge_quickly() {
    // As many pieces as the rules take, each continuing the last, every other one reversed.
    let point = |k: usize| (k as f64 * 10.0, if k.is_multiple_of(2) { 0.0 } else { 5.0 });
    let paths: Vec<BezPath> = (0..MAX_RULE_PIECES)
        .map(|k| {
            let piece = polyline(&[point(k), point(k + 1)]);
            if k % 2 == 0 {
                piece.reverse_subpaths()
            } else {
                piece
            }
        })
        .collect();
    let start = std::time::Instant::now();
    let out = strokes(paths.clone());
    assert_eq!(out.len(), 1);
    assert_point(out[0].entry, point(0));
    assert_geometry_kept(&paths, &out, 1e-9);
    assert!(start.elapsed().as_secs() < 10, "took {:?}", start.elapsed());
}

#[test]
fn many_bar_candidates_classify_quickly() {
    // Half the rule limit in t-like pairs, side by side.
    let paths: Vec<BezPath> = (0..MAX_RULE_PIECES / 2)
        .flat_map(|k| {
            let x = k as f64 * 300.0;
            [
                polyline(&[(x + 100.0, 700.0), (x + 100.0, 0.0)]),
                polyline(&[(x, 500.0), (x + 250.0, 500.0)]),
            ]
        })
        .collect();
    let start = std::time::Instant::now();
    let out = strokes(paths);
    let delayed = out.iter().filter(|s| s.kind == StrokeKind::Delayed).count();
    assert_eq!(delayed, MAX_RULE_PIECES / 2);
    assert!(start.elapsed().as_secs() < 10, "took {:?}", start.elapsed());
}

#[test]
fn bad_metrics_fall_back_to_defaults() {
    let bad = Metrics {
        units_per_em: f64::NAN,
        ascender: 0.0,
        descender: 0.0,
        x_height: Some(-1.0),
        cap_height: None,
    };
    let out = pen_strokes(&glyph(letter_i()), &bad);
    assert_eq!(kinds(&out), [StrokeKind::Main, StrokeKind::Delayed]);
}

/// Random polyline glyphs on a grid of 50 units: ends either meet exactly or lie at least
/// ten join tolerances apart, so no bridge is added and arc length is kept exactly.
fn grid_glyph() -> impl Strategy<Value = Vec<BezPath>> {
    let point = (0i32..12, -4i32..16).prop_map(|(x, y)| (f64::from(x) * 50.0, f64::from(y) * 50.0));
    let path = (prop::collection::vec(point, 1..6), any::<bool>()).prop_map(|(points, closed)| {
        if closed {
            polygon(&points)
        } else {
            polyline(&points)
        }
    });
    prop::collection::vec(path, 0..7)
}

/// Random cubic glyphs: ends of curves on the 50-unit grid (so ends meet exactly or not at all),
/// control points anywhere.
fn cubic_glyph() -> impl Strategy<Value = Vec<BezPath>> {
    let end = (0i32..12, -4i32..16).prop_map(|(x, y)| (f64::from(x) * 50.0, f64::from(y) * 50.0));
    let control = (-100.0f64..900.0, -300.0f64..900.0);
    let path = (
        end.clone(),
        prop::collection::vec((control.clone(), control, end), 1..4),
    )
        .prop_map(|(start, curves)| {
            let mut path = BezPath::new();
            path.move_to(start);
            for (a, b, c) in curves {
                path.curve_to(a, b, c);
            }
            path
        });
    prop::collection::vec(path, 1..5)
}

fn assert_invariants(paths: &[BezPath], out: &[PenStroke], relative: f64) {
    assert_geometry_kept(paths, out, relative);
    let first_delayed = out
        .iter()
        .position(|s| s.kind == StrokeKind::Delayed)
        .unwrap_or(out.len());
    assert!(
        out[first_delayed..]
            .iter()
            .all(|s| s.kind == StrokeKind::Delayed)
    );
    if !out.is_empty() {
        assert!(first_delayed > 0, "at least one main stroke");
    }
    for s in out {
        assert!((s.entry_tangent.hypot() - 1.0).abs() < 1e-9);
        assert!((s.exit_tangent.hypot() - 1.0).abs() < 1e-9);
        assert_eq!(
            s.path.segments().next().map(|seg| seg.start()),
            Some(s.entry)
        );
        assert_eq!(s.path.segments().last().map(|seg| seg.end()), Some(s.exit));
    }
}

proptest! {
    #[test]
    fn random_polyline_glyphs_keep_geometry(paths in grid_glyph(), with_nan in any::<bool>()) {
        let mut input = paths.clone();
        if with_nan {
            input.push(polyline(&[(0.0, 0.0), (f64::NAN, 1.0)]));
        }
        let out = strokes(input);
        assert_invariants(&paths, &out, 1e-9);
        prop_assert_eq!(out.len() <= paths.len(), true);
    }

    #[test]
    fn random_polyline_glyphs_ignore_input_direction(paths in grid_glyph()) {
        assert_reversal_invariant(&paths);
    }

    #[test]
    fn random_cubic_glyphs_keep_geometry(paths in cubic_glyph()) {
        let out = strokes(paths.clone());
        assert_invariants(&paths, &out, 1e-7);
        assert_reversal_invariant(&paths);
    }
}
