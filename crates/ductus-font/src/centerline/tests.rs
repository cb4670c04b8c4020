//! Tests of [`centerlines`]: shapes whose medial axis is known, inputs that must not panic,
//! the time limit, and real fonts.

use kurbo::{Arc, BezPath, PathEl, Point, Shape, Vec2};
use proptest::prelude::*;

use super::*;
use crate::test_support::outline_font as font;

const EM: f64 = 1000.0;

fn run(outline: &[BezPath]) -> Vec<Centerline> {
    centerlines(outline, EM, &CenterlineOptions::default()).unwrap()
}

/// The vertices of a centerline.
fn vertices(line: &Centerline) -> Vec<Point> {
    line.path
        .elements()
        .iter()
        .filter_map(|el| match el {
            PathEl::MoveTo(p) | PathEl::LineTo(p) => Some(*p),
            _ => None,
        })
        .collect()
}

fn polygon(points: &[(f64, f64)]) -> BezPath {
    let mut path = BezPath::new();
    for (i, &p) in points.iter().enumerate() {
        if i == 0 {
            path.move_to(p);
        } else {
            path.line_to(p);
        }
    }
    path.close_path();
    path
}

/// A bar of width `w` around the segment `a`–`b`, counter-clockwise.
fn bar(a: (f64, f64), b: (f64, f64), w: f64) -> BezPath {
    let (a, b) = (Point::from(a), Point::from(b));
    let n = (b - a).normalize().turn_90() * (w / 2.0);
    polygon(&[
        (a - n).into(),
        (b - n).into(),
        (b + n).into(),
        (a + n).into(),
    ])
}

fn circle(c: (f64, f64), r: f64, counter_clockwise: bool) -> BezPath {
    let path = kurbo::Circle::new(c, r).to_path(0.01);
    if counter_clockwise {
        path
    } else {
        path.reverse_subpaths()
    }
}

/// The band between radii `r0` < `r1` around `c` from angle `a0` to `a1` (degrees, a0 < a1).
/// The unit vector at `angle` radians from +x (kurbo's `Vec2::from_angle` calls the platform libm).
fn unit(angle: f64) -> Vec2 {
    let (sin, cos) = ductus_maths::sin_cos(angle);
    Vec2::new(cos, sin)
}

fn sector(c: (f64, f64), r0: f64, r1: f64, a0: f64, a1: f64) -> BezPath {
    let c = Point::from(c);
    let (a0, a1) = (a0.to_radians(), a1.to_radians());
    let mut path = BezPath::new();
    path.move_to(c + unit(a0) * r1);
    let outer = Arc::new(c, (r1, r1), a0, a1 - a0, 0.0);
    outer.append_iter(0.01).for_each(|el| path.push(el));
    path.line_to(c + unit(a1) * r0);
    let inner = Arc::new(c, (r0, r0), a1, a0 - a1, 0.0);
    inner.append_iter(0.01).for_each(|el| path.push(el));
    path.close_path();
    path
}

/// Points every unit along the polyline through `points`.
fn dense(points: &[Point]) -> Vec<Point> {
    let mut out = vec![points[0]];
    for pair in points.windows(2) {
        let n = (pair[1] - pair[0]).hypot().ceil().max(1.0) as usize;
        out.extend((1..=n).map(|k| pair[0].lerp(pair[1], k as f64 / n as f64)));
    }
    out
}

fn line(a: (f64, f64), b: (f64, f64)) -> Vec<Point> {
    dense(&[a.into(), b.into()])
}

fn arc_points(c: (f64, f64), r: f64, a0: f64, a1: f64) -> Vec<Point> {
    let n = ((a1 - a0).abs().to_radians() * r).ceil() as usize;
    (0..=n)
        .map(|k| {
            let a = (a0 + (a1 - a0) * k as f64 / n as f64).to_radians();
            Point::from(c) + unit(a) * r
        })
        .collect()
}

fn distance_to(p: Point, axis: &[Point]) -> f64 {
    axis.iter()
        .map(|q| (p - *q).hypot())
        .fold(f64::INFINITY, f64::min)
}

/// The point and interpolated width at fraction `f` of the arc length of a centerline.
fn along(line: &Centerline, f: f64) -> (Point, f64) {
    let v = vertices(line);
    let lengths: Vec<f64> = v.windows(2).map(|p| (p[1] - p[0]).hypot()).collect();
    let mut target = f * lengths.iter().sum::<f64>();
    for (i, &l) in lengths.iter().enumerate() {
        if target <= l && l > 0.0 {
            let t = target / l;
            let w = line.widths[i] + (line.widths[i + 1] - line.widths[i]) * t;
            return (v[i].lerp(v[i + 1], t), w);
        }
        target -= l;
    }
    (v[v.len() - 1], line.widths[v.len() - 1])
}

/// One stroke a shape must give.
struct Truth {
    /// The true axis, densely sampled.
    axis: Vec<Point>,
    /// The true ends (none for a loop).
    ends: Option<[Point; 2]>,
    closed: bool,
    width: f64,
}

struct Case {
    name: &'static str,
    outline: Vec<BezPath>,
    truths: Vec<Truth>,
    /// Where strokes meet: widths are not checked within a width of these.
    junctions: Vec<Point>,
}

fn open(axis: Vec<Point>, width: f64) -> Truth {
    let ends = Some([axis[0], axis[axis.len() - 1]]);
    Truth {
        axis,
        ends,
        closed: false,
        width,
    }
}

fn cases() -> Vec<Case> {
    let parabola = |flip: bool| -> Vec<Point> {
        // The L's inner corner bends the axis: x = 150 + (y - 200)² / 200 below y = 200.
        (0..=100)
            .map(|k| {
                let y = 158.58 + 41.42 * f64::from(k) / 100.0;
                let x = 150.0 + ductus_maths::powi(y - 200.0, 2) / 200.0;
                if flip {
                    Point::new(y, x)
                } else {
                    Point::new(x, y)
                }
            })
            .collect()
    };
    let mut l_axis = line((150.0, 700.0), (150.0, 200.0));
    l_axis.extend(parabola(false).into_iter().rev());
    l_axis.extend(parabola(true));
    l_axis.extend(line((200.0, 150.0), (600.0, 150.0)));
    vec![
        Case {
            name: "bar",
            outline: vec![bar((100.0, 150.0), (700.0, 150.0), 100.0)],
            truths: vec![open(line((100.0, 150.0), (700.0, 150.0)), 100.0)],
            junctions: vec![],
        },
        Case {
            name: "slanted bar",
            outline: vec![bar((150.0, 120.0), (520.0, 760.0), 80.0)],
            truths: vec![open(line((150.0, 120.0), (520.0, 760.0)), 80.0)],
            junctions: vec![],
        },
        Case {
            name: "arc",
            outline: vec![sector((500.0, 300.0), 250.0, 350.0, 20.0, 160.0)],
            truths: vec![open(arc_points((500.0, 300.0), 300.0, 20.0, 160.0), 100.0)],
            junctions: vec![],
        },
        Case {
            name: "ring",
            outline: vec![
                circle((500.0, 400.0), 350.0, true),
                circle((500.0, 400.0), 250.0, false),
            ],
            truths: vec![Truth {
                axis: arc_points((500.0, 400.0), 300.0, 0.0, 360.0),
                ends: None,
                closed: true,
                width: 100.0,
            }],
            junctions: vec![],
        },
        Case {
            name: "X",
            outline: vec![
                bar((250.0, 100.0), (650.0, 700.0), 100.0),
                bar((650.0, 100.0), (250.0, 700.0), 100.0),
            ],
            truths: vec![
                open(line((250.0, 100.0), (650.0, 700.0)), 100.0),
                open(line((650.0, 100.0), (250.0, 700.0)), 100.0),
            ],
            junctions: vec![Point::new(450.0, 400.0)],
        },
        Case {
            name: "T",
            outline: vec![
                bar((100.0, 650.0), (700.0, 650.0), 100.0),
                bar((400.0, 100.0), (400.0, 650.0), 100.0),
            ],
            truths: vec![
                open(line((100.0, 650.0), (700.0, 650.0)), 100.0),
                open(line((400.0, 650.0), (400.0, 100.0)), 100.0),
            ],
            junctions: vec![Point::new(400.0, 650.0)],
        },
        Case {
            name: "plus",
            outline: vec![
                bar((100.0, 400.0), (700.0, 400.0), 100.0),
                bar((400.0, 100.0), (400.0, 700.0), 100.0),
            ],
            truths: vec![
                open(line((100.0, 400.0), (700.0, 400.0)), 100.0),
                open(line((400.0, 100.0), (400.0, 700.0)), 100.0),
            ],
            junctions: vec![Point::new(400.0, 400.0)],
        },
        Case {
            name: "L",
            outline: vec![
                bar((150.0, 100.0), (150.0, 700.0), 100.0),
                bar((100.0, 150.0), (600.0, 150.0), 100.0),
            ],
            truths: vec![open(l_axis, 100.0)],
            junctions: vec![Point::new(150.0, 150.0)],
        },
    ]
}

/// Worst errors of one case, in ems.
#[derive(Debug, Default)]
struct Errors {
    axis: f64,
    ends: f64,
    width: f64,
}

fn measure(case: &Case, lines: &[Centerline]) -> Errors {
    assert_eq!(
        lines.len(),
        case.truths.len(),
        "{}: {} strokes: {lines:?}",
        case.name,
        lines.len()
    );
    let mut errors = Errors::default();
    let mut matched = vec![false; lines.len()];
    for truth in &case.truths {
        // The stroke closest to this axis on average.
        let mean = |line: &Centerline| {
            let v = vertices(line);
            v.iter().map(|p| distance_to(*p, &truth.axis)).sum::<f64>() / v.len() as f64
        };
        let (i, line) = lines
            .iter()
            .enumerate()
            .filter(|(i, _)| !matched[*i])
            .min_by(|a, b| mean(a.1).total_cmp(&mean(b.1)))
            .unwrap();
        matched[i] = true;
        assert_eq!(line.closed, truth.closed, "{}: closed", case.name);
        assert_eq!(line.widths.len(), vertices(line).len(), "{}", case.name);
        let v = vertices(line);
        for p in &v {
            errors.axis = errors.axis.max(distance_to(*p, &truth.axis) / EM);
        }
        if let Some([a, b]) = truth.ends {
            let (s, e) = (v[0], v[v.len() - 1]);
            let d =
                ((s - a).hypot().max((e - b).hypot())).min((s - b).hypot().max((e - a).hypot()));
            errors.ends = errors.ends.max(d / EM);
        }
        // Widths interpolated along the middle of the stroke (a fifth of it off each end, all
        // of a loop), away from junctions.
        let (from, to) = if truth.closed { (0.0, 1.0) } else { (0.2, 0.8) };
        for k in 0..=50 {
            let (p, w) = along(line, from + (to - from) * f64::from(k) / 50.0);
            let near_junction = case
                .junctions
                .iter()
                .any(|j| (p - *j).hypot() < 1.5 * truth.width);
            if !near_junction {
                errors.width = errors.width.max((w - truth.width).abs() / truth.width);
            }
        }
    }
    errors
}

#[test]
fn known_axes() {
    for case in cases() {
        let lines = run(&case.outline);
        let errors = measure(&case, &lines);
        println!(
            "{:12} axis {:.2} % em, ends {:.2} % em, widths {:.1} %",
            case.name,
            errors.axis * 100.0,
            errors.ends * 100.0,
            errors.width * 100.0
        );
        assert!(errors.axis < 0.01, "{}: {errors:?}", case.name);
        assert!(errors.ends < 0.03, "{}: {errors:?}", case.name);
        assert!(errors.width < 0.10, "{}: {errors:?}", case.name);
    }
}

/// DejaVu Sans: the stroke counts of letters whose answer is known, and every mapped glyph
/// (5 918) well formed and without an error, timed (`--nocapture` prints the figures).
#[test]
fn dejavu_stroke_counts() {
    let font = font("DejaVuSans.ttf");
    let em = font.metrics.units_per_em;
    // (letter, strokes, closed ones)
    let expected = [
        ('c', 1, 0),
        ('e', 1, 0),
        ('l', 1, 0),
        ('o', 1, 1),
        ('s', 1, 0),
        ('i', 2, 0),
        ('j', 2, 0),
        ('t', 2, 0),
        ('x', 2, 0),
        ('f', 2, 0),
    ];
    let mut wrong = Vec::new();
    for (c, strokes, closed) in expected {
        let glyph = font.glyph(c).unwrap();
        let lines = run_em(&glyph.paths, em);
        // As pen paths: which strokes pen_strokes delays.
        let pen = crate::pen_strokes(
            &crate::SourceGlyph {
                name: None,
                advance: glyph.advance,
                paths: lines.iter().map(|l| l.path.clone()).collect(),
            },
            &font.metrics,
        );
        let kinds: Vec<_> = pen.iter().map(|s| s.kind).collect();
        let found = (lines.len(), lines.iter().filter(|l| l.closed).count());
        println!(
            "{c}: {} strokes ({} closed); pen strokes {kinds:?}",
            found.0, found.1
        );
        if found != (strokes, closed) {
            wrong.push((c, found));
        }
    }
    let start = std::time::Instant::now();
    let mut times = StageTimes::default();
    let mut failures = Vec::new();
    let mut most = 0;
    for (c, glyph) in &font.glyphs {
        let (lines, t) = centerlines_timed(&glyph.paths, em, &CenterlineOptions::default());
        times += t;
        most = most.max(t.work);
        match lines {
            Ok(lines) => lines.iter().for_each(check_well_formed),
            Err(e) => failures.push(format!("{c:?}: {e}")),
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    println!(
        "all {} glyphs: {:.0} glyphs/s, {:.3} ms a glyph; {times:?}",
        font.glyphs.len(),
        font.glyphs.len() as f64 / elapsed,
        1e3 * elapsed / font.glyphs.len() as f64
    );
    assert!(wrong.is_empty(), "wrong stroke counts: {wrong:?}");
    assert!(failures.is_empty(), "{failures:?}");
    assert_work_margin(most);
}

/// The most work a glyph of a real font took leaves the default limit a margin of ten.
fn assert_work_margin(most: u64) {
    println!("most work of a glyph: {most} units");
    assert!(
        most.saturating_mul(10) <= crate::GLYPH_WORK_LIMIT,
        "a glyph took {most} units of work, within ten times of the default limit {}",
        crate::GLYPH_WORK_LIMIT
    );
}

fn run_em(outline: &[BezPath], em: f64) -> Vec<Centerline> {
    centerlines(outline, em, &CenterlineOptions::default()).unwrap()
}

/// Every mapped glyph of the outline fonts in the repository: no error, and every centerline
/// well formed. Prints the speed (an unoptimised build is several times slower).
#[test]
fn real_fonts_give_centerlines_for_every_glyph() {
    for name in ["DancingScript-Regular.otf", "Ecolier-court.ttf"] {
        let font = font(name);
        let em = font.metrics.units_per_em;
        let start = std::time::Instant::now();
        let mut times = StageTimes::default();
        let (mut glyphs, mut strokes, mut most) = (0, 0, 0);
        for (c, glyph) in &font.glyphs {
            let (lines, t) = centerlines_timed(&glyph.paths, em, &CenterlineOptions::default());
            let lines = lines.unwrap_or_else(|e| panic!("{name} {c:?}: {e}"));
            times += t;
            most = most.max(t.work);
            glyphs += 1;
            strokes += lines.len();
            for line in &lines {
                check_well_formed(line);
            }
            if glyph.paths.iter().any(|p| p.area().abs() > 1.0) {
                assert!(!lines.is_empty(), "{name} {c:?}: ink but no centerline");
            }
        }
        let elapsed = start.elapsed();
        println!(
            "{name}: {glyphs} glyphs, {strokes} strokes, {:.0} glyphs/s; {times:?}",
            glyphs as f64 / elapsed.as_secs_f64()
        );
        assert_work_margin(most);
    }
}

/// A pathological outline — twenty thousand hairline contours six ems tall, over five ems —
/// runs into the default work limit while filling, and is reported rather than waited for.
#[test]
fn a_pathological_outline_meets_the_work_limit() {
    let outline: Vec<BezPath> = (0..20_000)
        .map(|k| {
            let x = k as f64 * 0.25;
            bar((x, -2500.0), (x + 40.0, 3500.0), 1.0)
        })
        .collect();
    let options = CenterlineOptions {
        work_limit: Some(crate::GLYPH_WORK_LIMIT),
        ..CenterlineOptions::default()
    };
    let start = std::time::Instant::now();
    let result = centerlines(&outline, EM, &options);
    println!("stopped after {:?}", start.elapsed());
    match result {
        Err(CenterlineError::WorkLimit { work, limit, stage }) => {
            assert_eq!(limit, crate::GLYPH_WORK_LIMIT);
            assert!(work > limit, "{work}");
            assert_eq!(stage, "filling");
        }
        other => panic!("{:?}", other.map(|l| l.len())),
    }
}

/// Finite vertices, one width per vertex (finite, not negative), `closed` as the path says.
fn check_well_formed(line: &Centerline) {
    let v = vertices(line);
    assert!(v.len() >= 2, "{line:?}");
    assert_eq!(line.widths.len(), v.len(), "{line:?}");
    assert!(
        v.iter().all(|p| p.x.is_finite() && p.y.is_finite()),
        "{line:?}"
    );
    assert!(
        line.widths.iter().all(|w| w.is_finite() && *w >= 0.0),
        "{line:?}"
    );
    let closes = line.path.elements().last() == Some(&PathEl::ClosePath);
    assert_eq!(line.closed, closes, "{line:?}");
}

#[test]
fn empty_outlines_give_nothing() {
    let lone_move = {
        let mut p = BezPath::new();
        p.move_to((10.0, 10.0));
        p
    };
    for outline in [vec![], vec![BezPath::new()], vec![lone_move]] {
        assert_eq!(run(&outline), vec![], "{outline:?}");
    }
}

#[test]
fn degenerate_outlines_give_nothing_or_well_formed_lines() {
    let cases: Vec<(&str, Vec<BezPath>)> = vec![
        ("point", vec![polygon(&[(100.0, 100.0), (100.0, 100.0)])]),
        ("segment", vec![polygon(&[(0.0, 0.0), (500.0, 500.0)])]),
        (
            "zero-area sliver",
            vec![polygon(&[(0.0, 0.0), (500.0, 0.0), (1000.0, 0.0)])],
        ),
        (
            "hairline sliver",
            vec![polygon(&[
                (0.0, 0.0),
                (600.0, 0.0),
                (600.0, 0.5),
                (0.0, 0.5),
            ])],
        ),
        (
            "figure 8",
            vec![polygon(&[
                (100.0, 100.0),
                (500.0, 500.0),
                (500.0, 100.0),
                (100.0, 500.0),
            ])],
        ),
        (
            "cancelling contours",
            vec![
                circle((300.0, 300.0), 200.0, true),
                circle((300.0, 300.0), 200.0, false),
            ],
        ),
        ("open subpath", {
            let mut p = BezPath::new();
            p.move_to((0.0, 0.0));
            p.line_to((400.0, 0.0));
            p.line_to((400.0, 100.0));
            vec![p]
        }),
        ("far away", vec![bar((1e9, 1e9), (1e9 + 500.0, 1e9), 80.0)]),
    ];
    for (name, outline) in cases {
        let lines = centerlines(&outline, EM, &CenterlineOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        for line in &lines {
            check_well_formed(line);
        }
        match name {
            "point"
            | "segment"
            | "zero-area sliver"
            | "hairline sliver"
            | "cancelling contours" => {
                assert!(lines.is_empty(), "{name}: {lines:?}")
            }
            // Two triangles meeting at a point: a dot or a stroke each, maybe one through the
            // waist.
            "figure 8" => assert!(matches!(lines.len(), 1..=3), "{name}: {lines:?}"),
            // Filled as the triangle it closes to.
            "open subpath" | "far away" => assert_eq!(lines.len(), 1, "{name}: {lines:?}"),
            _ => unreachable!(),
        }
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let nan = polygon(&[(0.0, 0.0), (f64::NAN, 100.0), (100.0, 0.0)]);
    let infinite = polygon(&[(0.0, 0.0), (f64::INFINITY, 100.0), (100.0, 0.0)]);
    let huge = bar((0.0, 0.0), (1e9, 0.0), 100.0);
    let absurd = polygon(&[(-1e300, -1e300), (1e300, -1e300), (1e300, 1e300)]);
    let square = bar((0.0, 0.0), (100.0, 0.0), 100.0);
    let options = CenterlineOptions::default();
    let cases: Vec<(Vec<BezPath>, f64, CenterlineOptions, &str)> = vec![
        (vec![square.clone(), nan], EM, options.clone(), "non-finite"),
        (vec![infinite], EM, options.clone(), "non-finite"),
        (vec![huge], EM, options.clone(), "too large"),
        (vec![absurd], EM, options.clone(), "too large"),
        (vec![square.clone()], 0.0, options.clone(), "invalid"),
        (vec![square.clone()], f64::NAN, options.clone(), "invalid"),
        (
            vec![square.clone()],
            EM,
            CenterlineOptions {
                resolution: -1.0,
                ..options.clone()
            },
            "invalid",
        ),
        (
            vec![square],
            EM,
            CenterlineOptions {
                spur_factor: f64::INFINITY,
                ..options
            },
            "invalid",
        ),
    ];
    for (outline, em, options, kind) in cases {
        let error = centerlines(&outline, em, &options).unwrap_err();
        let ok = match (&error, kind) {
            (CenterlineError::NonFinite { path }, "non-finite") => *path == outline.len() - 1,
            (CenterlineError::TooLarge { limit, .. }, "too large") => *limit == MAX_PIXELS,
            (CenterlineError::InvalidParameter { .. }, "invalid") => true,
            _ => false,
        };
        assert!(ok, "{kind}: {error}");
        assert!(!error.to_string().is_empty());
    }
}

#[test]
fn a_tiny_work_limit_is_exceeded() {
    let outline = [bar((100.0, 150.0), (700.0, 150.0), 100.0)];
    let (lines, times) = centerlines_timed(&outline, EM, &CenterlineOptions::default());
    assert_eq!(lines.unwrap().len(), 1);
    // The same count on every run: a limit one unit short of it stops the glyph, one at it not.
    let work = times.work;
    assert!(work > 10_000, "{work}");
    let limited = |limit| CenterlineOptions {
        work_limit: Some(limit),
        ..CenterlineOptions::default()
    };
    match centerlines(&outline, EM, &limited(work - 1)) {
        Err(CenterlineError::WorkLimit { work: w, limit, .. }) => {
            assert_eq!(limit, work - 1);
            assert!(w > limit);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(centerlines(&outline, EM, &limited(work)).unwrap().len(), 1);
}

/// Dots (round, square, slanted, tiny) come out as one short stroke or a one-point path, never
/// vanish, and stay inside the dot.
#[test]
fn dots_are_kept() {
    let dots: Vec<(&str, BezPath, f64)> = vec![
        ("round", circle((300.0, 700.0), 50.0, true), 50.0),
        ("square", bar((250.0, 700.0), (350.0, 700.0), 100.0), 71.0),
        ("slanted", bar((260.0, 660.0), (340.0, 740.0), 90.0), 90.0),
        ("tiny", circle((300.0, 700.0), 4.0, true), 4.0),
    ];
    for (name, dot, reach) in dots {
        let lines = run(&[dot]);
        assert_eq!(lines.len(), 1, "{name}: {lines:?}");
        check_well_formed(&lines[0]);
        for p in vertices(&lines[0]) {
            let d = (p - Point::new(300.0, 700.0)).hypot();
            assert!(d <= reach + 5.0, "{name}: {p:?} is {d} from the centre");
        }
    }
}

#[test]
fn strokes_do_not_depend_on_contour_direction_or_start() {
    // The T with both contours clockwise and started at another corner: the same region
    // (non-zero), the same strokes.
    let t = cases().into_iter().find(|c| c.name == "T").unwrap();
    let clockwise = |points: [(f64, f64); 4]| {
        let mut points = points.to_vec();
        points.rotate_left(2);
        points.reverse();
        polygon(&points)
    };
    let outline = [
        clockwise([
            (100.0, 600.0),
            (700.0, 600.0),
            (700.0, 700.0),
            (100.0, 700.0),
        ]),
        clockwise([
            (350.0, 100.0),
            (450.0, 100.0),
            (450.0, 650.0),
            (350.0, 650.0),
        ]),
    ];
    assert!(outline.iter().all(|p| p.area() < 0.0));
    let errors = measure(&t, &run(&outline));
    assert!(errors.axis < 0.01 && errors.ends < 0.03, "{errors:?}");
}

/// A lattice of overlapping bars: every bar one stroke straight through all its crossings
/// (the bars overhang the outer ones by three widths, more than a spur).
#[test]
fn a_lattice_gives_one_stroke_a_bar() {
    let (count, pitch, width) = (10, 80.0, 24.0);
    let (from, to) = (
        100.0 - 3.0 * width,
        100.0 + pitch * f64::from(count - 1) + 3.0 * width,
    );
    let mut outline = Vec::new();
    let mut axes = Vec::new();
    for k in 0..count {
        let at = 100.0 + pitch * f64::from(k);
        outline.push(bar((from, at), (to, at), width));
        outline.push(bar((at, from), (at, to), width));
        axes.push(line((from, at), (to, at)));
        axes.push(line((at, from), (at, to)));
    }
    let lines = run(&outline);
    assert_eq!(lines.len(), axes.len());
    for line in &lines {
        let v = vertices(line);
        let worst = axes
            .iter()
            .map(|axis| v.iter().map(|p| distance_to(*p, axis)).fold(0.0, f64::max))
            .fold(f64::INFINITY, f64::min);
        assert!(worst < 0.01 * EM, "{worst}: {v:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random polygons (self-intersecting, overlapping, degenerate): never a panic, always
    /// well-formed centerlines.
    #[test]
    fn random_polygons_never_panic(
        polygons in prop::collection::vec(
            prop::collection::vec((-300.0f64..1300.0, -300.0f64..1300.0), 0..12),
            0..4,
        )
    ) {
        let outline: Vec<BezPath> = polygons.iter().filter(|p| !p.is_empty()).map(|p| polygon(p)).collect();
        let lines = centerlines(&outline, EM, &CenterlineOptions::default()).unwrap();
        for line in &lines {
            check_well_formed(line);
        }
    }
}
/// Bars of many widths, angles and offsets against the pixel grid: the width in the middle is
/// unbiased (mean error under 0.15 pixel) and never off by more than a pixel.
#[test]
fn widths_are_unbiased() {
    let scale = DEFAULT_RESOLUTION / EM;
    let errors: Vec<f64> = (0..40)
        .map(|k| {
            let k = f64::from(k);
            let width = 40.0 + 3.7 * k;
            let centre = Point::new(500.0, 500.0 + 0.37 * k);
            let half = unit((7.0 * k).to_radians()) * 300.0;
            let lines = run(&[bar((centre - half).into(), (centre + half).into(), width)]);
            assert_eq!(lines.len(), 1, "bar {k}");
            (along(&lines[0], 0.5).1 - width) * scale
        })
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let worst = errors.iter().map(|e| e.abs()).fold(0.0, f64::max);
    println!("width error (pixels): mean {mean:.3}, worst {worst:.3}");
    assert!(
        mean.abs() < 0.15 && worst < 1.0,
        "mean {mean}, worst {worst}"
    );
}

/// The split of time between the stages on a–z of Dancing Script (run with `--release`).
#[test]
#[ignore = "timing: run with --release --nocapture"]
fn stage_times() {
    let font = font("DancingScript-Regular.otf");
    let em = font.metrics.units_per_em;
    let glyphs: Vec<&crate::SourceGlyph> = ('a'..='z').filter_map(|c| font.glyph(c)).collect();
    let rounds = 20;
    let mut times = StageTimes::default();
    let start = std::time::Instant::now();
    for _ in 0..rounds {
        for glyph in &glyphs {
            let (lines, t) = centerlines_timed(&glyph.paths, em, &CenterlineOptions::default());
            assert!(!lines.unwrap().is_empty());
            times += t;
        }
    }
    let total = start.elapsed().as_secs_f64();
    let n = (rounds * glyphs.len()) as f64;
    let share = |d: Duration| 100.0 * d.as_secs_f64() / total;
    println!(
        "{:.0} glyphs/s ({:.3} ms a glyph): fill {:.0} %, distance {:.0} %, skeleton {:.0} %, \
         graph/prune/pair {:.0} %",
        n / total,
        1e3 * total / n,
        share(times.fill),
        share(times.distance),
        share(times.skeleton),
        share(times.graph)
    );
}
