//! Tests of [`centerlines`]: shapes whose medial axis is known, inputs that must not panic,
//! the time limit, and real fonts.

use kurbo::{Arc, BezPath, PathEl, Point, Shape, Vec2};

use super::*;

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
fn sector(c: (f64, f64), r0: f64, r1: f64, a0: f64, a1: f64) -> BezPath {
    let c = Point::from(c);
    let (a0, a1) = (a0.to_radians(), a1.to_radians());
    let mut path = BezPath::new();
    path.move_to(c + Vec2::from_angle(a0) * r1);
    let outer = Arc::new(c, (r1, r1), a0, a1 - a0, 0.0);
    outer.append_iter(0.01).for_each(|el| path.push(el));
    path.line_to(c + Vec2::from_angle(a1) * r0);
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
            Point::from(c) + Vec2::from_angle(a) * r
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
                let x = 150.0 + (y - 200.0).powi(2) / 200.0;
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

/// Writes the raster, skeleton and strokes of `outline` (pixel coordinates) for a look with
/// `scripts/show.py`-style tools: debugging only.
#[allow(dead_code)]
fn dump(outline: &[BezPath], em: f64, file: &str) {
    use std::fmt::Write;
    let options = CenterlineOptions::default();
    let grid = raster::grid(outline, em, options.resolution)
        .unwrap()
        .unwrap();
    let clock = Clock::new(None);
    let mut mask = raster::fill(outline, &grid, &clock).unwrap();
    let min_hole = MIN_HOLE_EM * options.resolution;
    raster::fill_small_holes(&mut mask, grid.width, grid.height, min_hole * min_hole);
    let distances = distance::squared_distances(&mask, grid.width, grid.height);
    let skeleton = thin::skeleton(&mask, &distances, grid.width, &clock).unwrap();
    let field = Field {
        mask: &mask,
        d2: &distances.d2,
        width: grid.width,
        height: grid.height,
    };
    let mut graph = graph::Graph::trace(&skeleton, &field);
    let raw = graph.clone();
    graph.simplify(&field, options.spur_factor);
    let lines = stroke::strokes(&graph, &field);
    let mut out = String::new();
    writeln!(out, "{} {}", grid.width, grid.height).unwrap();
    for j in 0..grid.height {
        let row: String = (0..grid.width)
            .map(|i| {
                let p = j * grid.width + i;
                let offsets = thin::ring_offsets(grid.width);
                let m = mask[p] != 0 && thin::medial(p, &distances, grid.width, &offsets);
                match (mask[p], skeleton[p]) {
                    (_, 1) if m => 'M',
                    (_, 1) => '#',
                    (1, _) if m => 'm',
                    (1, _) => '.',
                    _ => ' ',
                }
            })
            .collect();
        writeln!(out, "{row}").unwrap();
    }
    for (name, g) in [("raw", &raw), ("pruned", &graph)] {
        for n in g.nodes.iter().filter(|n| n.alive) {
            writeln!(
                out,
                "node {name} {} {} {} {}",
                n.centre.x, n.centre.y, n.radius, n.reach
            )
            .unwrap();
        }
    }
    for l in &lines {
        let pts: Vec<String> = l
            .points
            .iter()
            .zip(&l.widths)
            .map(|(p, w)| format!("{:.2},{:.2},{:.2}", p.x, p.y, w))
            .collect();
        writeln!(out, "line {} {}", l.closed, pts.join(" ")).unwrap();
    }
    std::fs::write(file, out).unwrap();
}

#[test]
#[ignore = "debugging: writes /tmp/centerline-*.txt"]
fn dump_cases() {
    for case in cases() {
        dump(
            &case.outline,
            EM,
            &format!("/tmp/centerline-{}.txt", case.name),
        );
    }
}

/// The font of `tests/fonts/outline/` named `name`.
fn font(name: &str) -> crate::GlyphSource {
    let path = format!(
        "{}/../../tests/fonts/outline/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    crate::ttf::read(&data, &crate::ttf::Options::default()).unwrap()
}

/// DejaVu Sans, from outside the repository: stroke counts of letters with a known answer.
#[test]
#[ignore = "needs /work/shared/fonts/outline/DejaVuSans.ttf; prints stroke counts"]
fn dejavu_stroke_counts() {
    let Ok(data) = std::fs::read("/work/shared/fonts/outline/DejaVuSans.ttf") else {
        return;
    };
    let font = crate::ttf::read(&data, &crate::ttf::Options::default()).unwrap();
    let em = font.metrics.units_per_em;
    let letters = std::env::var("LETTERS").unwrap_or_else(|_| "celosijtxf".to_owned());
    for c in letters.chars() {
        let glyph = font.glyph(c).unwrap();
        let lines = centerlines(&glyph.paths, em, &CenterlineOptions::default()).unwrap();
        let closed = lines.iter().filter(|l| l.closed).count();
        println!("{c}: {} strokes ({closed} closed)", lines.len());
        if std::env::var("DUMP").is_ok() {
            dump(&glyph.paths, em, &format!("/tmp/dejavu-{c}.txt"));
        }
    }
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
        let (mut glyphs, mut strokes) = (0, 0);
        for (c, glyph) in &font.glyphs {
            let (lines, t) = centerlines_timed(&glyph.paths, em, &CenterlineOptions::default());
            let lines = lines.unwrap_or_else(|e| panic!("{name} {c:?}: {e}"));
            times += t;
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
