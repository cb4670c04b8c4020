//! The brush models' numbers, the union's cleanliness and real handwriting.
//!
//! Over 800 lines: the two pen models share their fixtures (timed strokes, extents across a
//! contour, real handwriting), which would be repeated in smaller files.

use std::f64::consts::PI;
use std::slice;

use super::*;
use crate::svg::{Page, SvgOptions, SvgWriter};

/// A stroke sampled every `dt` along a path given as a function of time, for `duration` s:
/// velocities by central differences, accelerations zero.
fn sampled(duration: f64, dt: f64, path: impl Fn(f64) -> [f64; 2]) -> InkStroke {
    let n = (duration / dt).round() as usize;
    let points: Vec<[f64; 2]> = (0..=n).map(|i| path(i as f64 * dt)).collect();
    let velocities = (0..=n)
        .map(|i| {
            let t = i as f64 * dt;
            let (a, b) = (path(t - 1e-6), path(t + 1e-6));
            [(b[0] - a[0]) / 2e-6, (b[1] - a[1]) / 2e-6]
        })
        .collect();
    InkStroke::new(points, velocities, vec![[0.0; 2]; n + 1], dt)
}

/// A straight stroke from `from` in direction `direction` (unit) at constant `speed` for
/// `length` mm.
fn straight(from: [f64; 2], direction: [f64; 2], speed: f64, length: f64) -> InkStroke {
    sampled(length / speed, 0.01, move |t| {
        [
            from[0] + direction[0] * speed * t,
            from[1] + direction[1] * speed * t,
        ]
    })
}

/// The extent of the outline along the line through `point` in direction `across` (unit): the
/// distance between the first and the last crossing of a contour edge.
fn extent_across(contours: &[Contour], point: [f64; 2], across: [f64; 2]) -> f64 {
    let mut ts: Vec<f64> = Vec::new();
    // Along-line coordinate t and signed distance from the line s of each vertex.
    let along = [across[1], -across[0]];
    for contour in contours {
        for k in 0..contour.len() {
            let (a, b) = (contour[k], contour[(k + 1) % contour.len()]);
            let rel = |p: [f64; 2]| {
                let q = sub(p, point);
                (
                    q[0] * across[0] + q[1] * across[1],
                    q[0] * along[0] + q[1] * along[1],
                )
            };
            let ((ta, sa), (tb, sb)) = (rel(a), rel(b));
            if (sa <= 0.0) != (sb <= 0.0) {
                ts.push(ta + (tb - ta) * sa / (sa - sb));
            }
        }
    }
    let max = ts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = ts.iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

/// The signed area of all the contours together, mm²: holes count negative.
fn total_area(contours: &[Contour]) -> f64 {
    contours.iter().map(|c| signed_area(c)).sum()
}

/// The default speed brush without tapers, so that the width is the formula end to end.
fn no_taper() -> SpeedBrush {
    SpeedBrush {
        taper: 0.0,
        ..SpeedBrush::default()
    }
}

/// The outline as a filled SVG on a `page`, rendered at `dpi`: the inked area, mm².
fn inked_area(contours: &[Contour], page: Page, dpi: f64) -> f64 {
    let mut svg = SvgWriter::new(Vec::new(), page, &SvgOptions::default(), None, None).unwrap();
    svg.fill(contours).unwrap();
    let bytes = svg.finish().unwrap();
    dark_area(&bytes, dpi)
}

/// The SVG rendered at `dpi`: the area of its dark pixels, mm².
fn dark_area(svg: &[u8], dpi: f64) -> f64 {
    let image = crate::svg_to_gray(svg, dpi).unwrap();
    let mut dark = 0u64;
    for y in 0..image.height {
        for x in 0..image.width {
            dark += u64::from(image.get(x, y).is_some_and(|l| l < 128));
        }
    }
    let pixel = 25.4 / dpi;
    dark as f64 * pixel * pixel
}

#[test]
fn width_at_constant_speed_is_the_formula() {
    let brush = no_taper();
    for speed in [3.0, 12.0, 24.0, 48.0, 1000.0] {
        let s = straight([5.0, 5.0], [1.0, 0.0], speed, 10.0);
        let contours = outline(&[s], &Brush::Speed(brush)).unwrap();
        assert_eq!(contours.len(), 1, "speed {speed}");
        let expected = brush.width(speed);
        for x in [7.0, 10.0, 13.0] {
            let w = extent_across(&contours, [x, 5.0], [0.0, 1.0]);
            assert!(
                (w - expected).abs() < 3.0 * GRID,
                "speed {speed}, x {x}: width {w}, formula {expected}"
            );
        }
    }
    // The formula itself: full up to the reference speed, then the inverse power, then thin.
    assert_eq!(brush.width(brush.speed), 0.7);
    assert!(
        (brush.width(2.0 * brush.speed) - 0.7 * ductus_maths::powf(0.5f64, 0.35)).abs() < 1e-12
    );
    assert_eq!(brush.width(50.0 * brush.speed), 0.2);
}

#[test]
fn tapers_make_the_ends_thin() {
    let brush = SpeedBrush {
        taper: 2.0,
        ..SpeedBrush::default()
    };
    let s = straight([5.0, 5.0], [1.0, 0.0], 3.0, 10.0);
    let contours = outline(slice::from_ref(&s), &Brush::Speed(brush)).unwrap();
    let width = |x: f64| extent_across(&contours, [x, 5.0], [0.0, 1.0]);
    let smooth = |x: f64| x * x * (3.0 - 2.0 * x);
    for along in [0.5, 1.0, 1.5] {
        let expected = brush.thin + (brush.full - brush.thin) * smooth(along / 2.0);
        for w in [width(5.0 + along), width(15.0 - along)] {
            // The simplification follows the taper within half the tolerance on each edge.
            assert!(
                (w - expected).abs() < DEFAULT_TOLERANCE,
                "{along} mm from an end: {w}, expected {expected}"
            );
        }
    }
    // Between the tapers the simplified width follows the model within the tolerance.
    assert!(
        (width(10.0) - brush.full).abs() < DEFAULT_TOLERANCE,
        "{}",
        width(10.0)
    );
    // The round tips: the outline reaches thin/2 beyond the ends, within the disc's sides.
    let xs = contours[0].iter().map(|p| p[0]);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    let end = 5.0 + s.points.len().saturating_sub(1) as f64 * 0.03;
    assert!(
        (5.0 - lo - brush.thin / 2.0).abs() < DEFAULT_TOLERANCE / 2.0,
        "{lo}"
    );
    assert!(
        (hi - end - brush.thin / 2.0).abs() < DEFAULT_TOLERANCE / 2.0,
        "{hi}"
    );
}

#[test]
fn nib_width_follows_the_direction() {
    let nib = Nib {
        width: 1.0,
        angle: 30.0,
        hairline: 0.1,
    };
    let brush = Brush::Nib(nib);
    let (s30, c30) = (0.5, 0.75f64.sqrt());
    // (direction, expected width across it)
    let cases = [
        ([1.0, 0.0], s30),
        ([0.0, 1.0], c30),
        ([c30, -s30], 0.1), // along the edge, up and to the right
        ([-c30, s30], 0.1), // along the edge, backwards
        ([s30, c30], 1.0),  // across the edge, down and to the right
        ([-1.0, 0.0], s30), // right to left
    ];
    for (direction, expected) in cases {
        let s = straight([10.0, 10.0], direction, 20.0, 8.0);
        let contours = outline(&[s], &brush).unwrap();
        assert!(
            (nib.mark_width(direction) - expected).abs() < 1e-12,
            "{direction:?}"
        );
        let middle = [10.0 + 4.0 * direction[0], 10.0 + 4.0 * direction[1]];
        let w = extent_across(&contours, middle, [direction[1], -direction[0]]);
        assert!(
            (w - expected).abs() < 3.0 * GRID,
            "{direction:?}: width {w}, expected {expected}"
        );
    }
}

#[test]
fn dots_are_discs() {
    let dot = [InkStroke::new(
        vec![[3.0, 4.0]],
        vec![[0.0; 2]],
        vec![[0.0; 2]],
        0.01,
    )];
    for (brush, radius) in [
        (Brush::Speed(SpeedBrush::default()), 0.35),
        (Brush::Nib(Nib::default()), 0.4),
        (
            Brush::Speed(SpeedBrush {
                full: 3.0,
                ..SpeedBrush::default()
            }),
            1.5,
        ),
    ] {
        let contours = outline(&dot, &brush).unwrap();
        assert_eq!(contours.len(), 1, "{brush:?}");
        // Vertices a little outside the circle, sides a little inside, within the tolerance.
        for p in &contours[0] {
            let r = ductus_maths::hypot(p[0] - 3.0, p[1] - 4.0);
            assert!(
                r > radius && r < radius + DEFAULT_TOLERANCE,
                "{brush:?}: vertex at {r}, radius {radius}"
            );
        }
        let area = signed_area(&contours[0]);
        let disc = PI * radius * radius;
        // The area of the disc, to the grid.
        assert!(
            (area - disc).abs() < 1e-3 * disc,
            "{brush:?}: {area} against {disc}"
        );
    }
    // A stroke that stays within the tolerance is a dot too.
    let resting = straight([3.0, 4.0], [1.0, 0.0], 0.1, 0.01);
    let contours = outline(&[resting], &Brush::default()).unwrap();
    assert_eq!(contours.len(), 1);
    let area = signed_area(&contours[0]);
    assert!((area - PI * 0.1225).abs() < 1e-3 * PI * 0.1225, "{area}");
}

#[test]
fn overlaps_are_unioned() {
    // An X of two strokes and a third that retraces part of the first.
    let brush = Brush::Speed(no_taper());
    let strokes = [
        straight([2.0, 2.0], [0.6, 0.8], 12.0, 10.0),
        straight([8.0, 2.0], [-0.6, 0.8], 12.0, 10.0),
        straight([3.2, 3.6], [0.6, 0.8], 12.0, 4.0),
    ];
    let parts: f64 = strokes
        .iter()
        .map(|s| total_area(&outline(slice::from_ref(s), &brush).unwrap()))
        .sum();
    let contours = outline(&strokes, &brush).unwrap();
    assert_eq!(contours.len(), 1, "one shape, no holes");
    let union = total_area(&contours);
    assert!(union < parts - 0.5, "union {union} against parts {parts}");
    // Rasterised, the outline covers its own area: nothing is counted twice or left out.
    let page = Page {
        width: 12.0,
        height: 12.0,
    };
    let inked = inked_area(&contours, page, 2400.0);
    assert!(
        (inked - union).abs() < 0.01 * union,
        "inked {inked} against area {union}"
    );
}

#[test]
fn loops_leave_holes_and_cusps_no_spikes() {
    // One and a half turns of a 2 mm circle: the overlap is unioned, the inside is a hole.
    let circle = sampled(1.5, 0.01, |t| {
        let a = t * 2.0 * PI;
        [
            10.0 + 2.0 * ductus_maths::cos(a),
            10.0 + 2.0 * ductus_maths::sin(a),
        ]
    });
    let brush = Brush::Speed(no_taper());
    let contours = outline(&[circle], &brush).unwrap();
    let areas: Vec<f64> = contours.iter().map(|c| signed_area(c)).collect();
    assert_eq!(areas.len(), 2, "{areas:?}");
    assert!(areas[0] > 0.0 && areas[1] < 0.0, "{areas:?}");
    let w = brush_width(&brush, 4.0 * PI);
    let ring = PI * (ductus_maths::powi(2.0 + w / 2.0, 2) - ductus_maths::powi(2.0 - w / 2.0, 2));
    assert!(
        (areas[0] + areas[1] - ring).abs() < 0.02 * ring,
        "{areas:?}, ring {ring}"
    );

    // A cusp: right, stop, back left and down; and a zig-zag of sharp turns.
    let cusp = sampled(2.0, 0.01, |t| {
        let x = 5.0 * ductus_maths::powi(ductus_maths::sin(PI * t / 2.0), 2) * (2.0 - t).max(0.0);
        [5.0 + x, 5.0 + 0.5 * t * t]
    });
    let zigzag = sampled(1.0, 0.01, |t| {
        let phase = (t * 8.0).fract();
        [5.0 + 10.0 * t, 5.0 + 2.0 * (phase - 0.5).abs()]
    });
    for (name, stroke) in [("cusp", &cusp), ("zig-zag", &zigzag)] {
        for brush in [
            Brush::Speed(SpeedBrush::default()),
            Brush::Nib(Nib::default()),
        ] {
            let contours = outline(slice::from_ref(stroke), &brush).unwrap();
            let case = format!("{name}, {brush:?}");
            assert_within_reach(&case, &contours, &[&stroke.points], reach(&brush));
        }
    }
}

/// The width of a brush at a speed (no taper).
fn brush_width(brush: &Brush, speed: f64) -> f64 {
    match brush {
        Brush::Speed(b) => b.width(speed),
        Brush::Nib(n) => n.width,
    }
}

/// How far from the centerline an outline may reach: half the widest mark, plus the
/// tolerance.
fn reach(brush: &Brush) -> f64 {
    match brush {
        Brush::Speed(b) => b.full / 2.0 + DEFAULT_TOLERANCE,
        Brush::Nib(n) => n.width / 2.0 + DEFAULT_TOLERANCE,
    }
}

/// Every outline point lies within `reach` of one of the polylines (no spikes); a failure
/// names the `case`.
fn assert_within_reach(case: &str, contours: &[Contour], lines: &[&[[f64; 2]]], reach: f64) {
    for p in contours.iter().flatten() {
        let d = lines
            .iter()
            .flat_map(|line| line.windows(2))
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let d = sub(b, a);
                let q = sub(*p, a);
                let len2 = d[0] * d[0] + d[1] * d[1];
                let t = if len2 > 0.0 {
                    ((q[0] * d[0] + q[1] * d[1]) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                ductus_maths::hypot(q[0] - t * d[0], q[1] - t * d[1])
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            d <= reach,
            "{case}: point {p:?} is {d} mm from the centerline, reach {reach}"
        );
    }
}

/// The default speed brush with one `change`.
fn speed_with(change: fn(&mut SpeedBrush)) -> Brush {
    let mut brush = SpeedBrush::default();
    change(&mut brush);
    Brush::Speed(brush)
}

/// The default nib with one `change`.
fn nib_with(change: fn(&mut Nib)) -> Brush {
    let mut nib = Nib::default();
    change(&mut nib);
    Brush::Nib(nib)
}

#[test]
fn bad_input_is_an_error() {
    let mut strokes = [
        straight([0.0, 0.0], [1.0, 0.0], 10.0, 1.0),
        straight([0.0, 0.0], [1.0, 0.0], 10.0, 1.0),
    ];
    strokes[1].points[3][0] = f64::NAN;
    let e = outline(&strokes, &Brush::default()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Point {
                stroke: 1,
                point: 3,
                ..
            }
        ),
        "{e}"
    );
    let empty = InkStroke::new(vec![], vec![], vec![], 0.01);
    let e = outline(&[empty], &Brush::default()).unwrap_err();
    assert!(matches!(e, Error::EmptyStroke { stroke: 0 }), "{e}");
    assert!(outline(&[], &Brush::default()).unwrap().is_empty());

    // (case, brush, the option the error names), at the default tolerance
    let bad_brushes = [
        (
            "thin above full",
            speed_with(|b| b.thin = 1.0),
            "brush thin width",
        ),
        (
            "NaN full width",
            speed_with(|b| b.full = f64::NAN),
            "brush full width",
        ),
        (
            "huge full width",
            speed_with(|b| b.full = 60.0),
            "brush full width",
        ),
        (
            "zero exponent",
            speed_with(|b| b.exponent = 0.0),
            "brush exponent",
        ),
        (
            "negative speed",
            speed_with(|b| b.speed = -1.0),
            "brush speed",
        ),
        (
            "infinite taper",
            speed_with(|b| b.taper = f64::INFINITY),
            "brush taper",
        ),
        (
            "NaN nib angle",
            nib_with(|n| n.angle = f64::NAN),
            "nib angle",
        ),
        (
            "hairline above width",
            nib_with(|n| n.hairline = 2.0),
            "nib hairline",
        ),
        ("zero nib width", nib_with(|n| n.width = 0.0), "nib width"),
    ];
    // (case, tolerance), with the default brush: the option is the brush tolerance
    let bad_tolerances = [
        ("zero tolerance", 0.0),
        ("NaN tolerance", f64::NAN),
        ("coarse tolerance", 2.0),
    ];
    let bad_options = bad_brushes
        .into_iter()
        .map(|(case, brush, option)| (case, brush, DEFAULT_TOLERANCE, option))
        .chain(
            bad_tolerances
                .map(|(case, tolerance)| (case, Brush::default(), tolerance, "brush tolerance")),
        );
    let good = &strokes[..1];
    for (case, brush, tolerance, option) in bad_options {
        let e = outline_with_tolerance(good, &brush, tolerance).expect_err(case);
        assert!(
            matches!(e, Error::Option { name, .. } if name == option),
            "{case}: {e}, expected option {option:?}"
        );
    }
}

#[test]
fn fill_writes_one_path_and_refuses_bad_points() {
    let mut svg = SvgWriter::new(Vec::new(), Page::A4, &SvgOptions::default(), None, None).unwrap();
    svg.begin_layer("brush").unwrap();
    // A square with a square hole, a contour that rounds to a point (skipped), and a
    // repeated closing point (dropped).
    let contours = vec![
        vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0], [0.0, 0.0]],
        vec![[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [3.0, 1.0]],
        vec![[9.0, 9.0], [9.001, 9.0], [9.0, 9.001]],
    ];
    svg.fill(&contours).unwrap();
    svg.fill::<Contour>(&[]).unwrap();
    let nan = vec![vec![[0.0, 0.0], [f64::NAN, 1.0], [1.0, 1.0]]];
    let e = svg.fill(&nan).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Contour {
                path: 2,
                contour: 0,
                point: 1,
                ..
            }
        ),
        "{e}"
    );
    let text = String::from_utf8(svg.finish().unwrap()).unwrap();
    let expected = "<path d=\"M 0.00,0.00 L 4.00,0.00 4.00,4.00 0.00,4.00 Z \
                    M 1.00,1.00 L 1.00,3.00 3.00,3.00 3.00,1.00 Z\" fill=\"black\" \
                    stroke=\"none\" fill-rule=\"nonzero\"/>\n</g>\n</svg>\n";
    assert!(text.ends_with(expected), "{text}");
    // usvg reads it as one filled path, without a stroke.
    let tree = usvg::Tree::from_data(text.as_bytes(), &usvg::Options::default()).unwrap();
    let mut paths = 0;
    visit(tree.root(), &mut |path| {
        paths += 1;
        assert!(path.fill().is_some() && path.stroke().is_none());
    });
    assert_eq!(paths, 1);
    // The hole is empty: 16 − 4 mm² of ink.
    let inked = dark_area(text.as_bytes(), 600.0);
    assert!((inked - 12.0).abs() < 0.4, "{inked}");
}

/// Calls `f` on every path of a usvg group and its descendants.
fn visit(group: &usvg::Group, f: &mut impl FnMut(&usvg::Path)) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => visit(g, f),
            usvg::Node::Path(p) => f(p),
            _ => {}
        }
    }
}

/// A line of real handwriting from the embedded cursive set, one group of strokes per word.
pub(super) fn handwriting() -> Vec<Vec<InkStroke>> {
    use ductus_plan::{GlyphSet, Layout, LayoutOptions, WriteOptions, Writer, place};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    let set = GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let writer = Writer::new(layout.clone(), WriteOptions::default()).unwrap();
    let words: Vec<_> = place(&layout, "quick brown fox, jiggly", 5.0, 5.0, 200.0, None).collect();
    writer.write_block(&words, 0..1).unwrap().remove(0)
}

#[test]
fn real_handwriting_gives_clean_outlines() {
    let words = handwriting();
    let page = Page {
        width: 150.0,
        height: 20.0,
    };
    let dpi = 1200.0;
    let mut plotter = SvgWriter::new(Vec::new(), page, &SvgOptions::default(), None, None).unwrap();
    for word in &words {
        for s in word {
            plotter.stroke(&s.points).unwrap();
        }
    }
    let plotter_ink = dark_area(&plotter.finish().unwrap(), dpi);
    for brush in [
        Brush::Speed(SpeedBrush::default()),
        Brush::Nib(Nib::default()),
    ] {
        let mut svg = SvgWriter::new(Vec::new(), page, &SvgOptions::default(), None, None).unwrap();
        let mut area = 0.0;
        for (i, word) in words.iter().enumerate() {
            let case = format!("{brush:?}, word {i}");
            let contours = outline(word, &brush).unwrap();
            assert!(!contours.is_empty(), "{case}");
            assert!(
                contours.iter().flatten().flatten().all(|x| x.is_finite()),
                "{case}"
            );
            // Every shape starts with a positive outer boundary.
            assert!(signed_area(&contours[0]) > 0.0, "{case}");
            let lines: Vec<&[[f64; 2]]> = word.iter().map(|s| s.points.as_slice()).collect();
            assert_within_reach(&case, &contours, &lines, reach(&brush));
            area += total_area(&contours);
            assert_eq!(
                outline(word, &brush).unwrap(),
                contours,
                "{case}: deterministic"
            );
            svg.fill(&contours).unwrap();
        }
        let bytes = svg.finish().unwrap();
        let inked = dark_area(&bytes, dpi);
        assert!(
            (inked - area).abs() < 0.02 * area,
            "{brush:?}: inked {inked} mm², contours {area} mm²"
        );
        // The brushes are wider than the 0.35 mm plotter pen on average, not wildly so.
        let ratio = inked / plotter_ink;
        assert!(
            (1.0..3.0).contains(&ratio),
            "{brush:?}: {ratio} of the plotter's ink"
        );
    }
}

/// The area of the points within `radius` of a polyline, counted on a grid of `step` mm: the
/// swept-disc model, independent of the outline's construction.
fn swept_area(line: &[[f64; 2]], radius: f64, step: f64) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in line {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] - radius - step);
            hi[k] = hi[k].max(p[k] + radius + step);
        }
    }
    let (nx, ny) = (
        ((hi[0] - lo[0]) / step).ceil() as usize,
        ((hi[1] - lo[1]) / step).ceil() as usize,
    );
    let mut inside = vec![false; nx * ny];
    let cell = |v: f64, lo: f64| ((v - lo) / step).floor().max(0.0) as usize;
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (x0, x1) = (
            cell(a[0].min(b[0]) - radius, lo[0]),
            cell(a[0].max(b[0]) + radius, lo[0]) + 1,
        );
        let (y0, y1) = (
            cell(a[1].min(b[1]) - radius, lo[1]),
            cell(a[1].max(b[1]) + radius, lo[1]) + 1,
        );
        for j in y0..y1.min(ny) {
            for i in x0..x1.min(nx) {
                let p = [
                    lo[0] + (i as f64 + 0.5) * step,
                    lo[1] + (j as f64 + 0.5) * step,
                ];
                let d = sub(b, a);
                let q = sub(p, a);
                let len2 = d[0] * d[0] + d[1] * d[1];
                let t = if len2 > 0.0 {
                    ((q[0] * d[0] + q[1] * d[1]) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                if ductus_maths::hypot(q[0] - t * d[0], q[1] - t * d[1]) <= radius {
                    inside[j * nx + i] = true;
                }
            }
        }
    }
    inside.iter().filter(|&&x| x).count() as f64 * step * step
}

#[test]
fn tight_turns_keep_their_area_and_reach() {
    // Slow (full width 0.7 mm, half width 0.35), no taper: a hairpin of radius 0.05 mm and a
    // loop of radius 0.15 mm, both far below the half width.
    let brush = no_taper();
    let h = brush.full / 2.0;
    let speed = 3.0;
    let r = 0.05;
    let hairpin = sampled((6.0 + PI * r) / speed, 0.01, |t| {
        let s = t * speed;
        if s < 3.0 {
            [2.0 + s, 3.0]
        } else if s < 3.0 + PI * r {
            let a = (s - 3.0) / r;
            [
                5.0 + r * ductus_maths::sin(a),
                3.0 + r - r * ductus_maths::cos(a),
            ]
        } else {
            [5.0 - (s - 3.0 - PI * r), 3.0 + 2.0 * r]
        }
    });
    // A prolate trochoid with one loop: x = 2 + c·t − r·sin(ωt), y = 3 + r·cos(ωt).
    let (loop_r, omega) = (0.15, 2.0 * PI);
    let looped = sampled(1.6, 0.01, |t| {
        let t = t - 0.3;
        [
            3.0 + 0.5 * t - loop_r * ductus_maths::sin(omega * t),
            3.0 + loop_r * ductus_maths::cos(omega * t),
        ]
    });
    let page = Page {
        width: 8.0,
        height: 6.0,
    };
    for (name, stroke) in [("hairpin", &hairpin), ("loop", &looped)] {
        let contours = outline(slice::from_ref(stroke), &Brush::Speed(brush)).unwrap();
        assert!(
            contours.iter().all(|c| signed_area(c) > 0.0),
            "{name}: the turn is solid ink, no holes"
        );
        assert_within_reach(name, &contours, &[&stroke.points], h + DEFAULT_TOLERANCE);
        let area = total_area(&contours);
        let inked = inked_area(&contours, page, 2400.0);
        assert!(
            (inked - area).abs() < 0.01 * area,
            "{name}: inked {inked} against contours {area}"
        );
        // Against the swept disc of the unsimplified line: the outline is within the
        // tolerance of it, and on average (the area difference over the perimeter) within half.
        let model = swept_area(&stroke.points, h, 0.004);
        let perimeter: f64 = contours
            .iter()
            .map(|c| {
                (0..c.len())
                    .map(|k| length(sub(c[(k + 1) % c.len()], c[k])))
                    .sum::<f64>()
            })
            .sum();
        let mean = (area - model).abs() / perimeter;
        assert!(
            mean < DEFAULT_TOLERANCE / 2.0,
            "{name}: contours {area} against the swept disc {model}, {mean} mm on average"
        );
        eprintln!(
            "{name}: contours {area}, inked {inked}, swept disc {model}, {mean} mm on average"
        );
        // The nib through the same turns: clean, and within its reach.
        let nib = Brush::Nib(Nib::default());
        let contours = outline(slice::from_ref(stroke), &nib).unwrap();
        let case = format!("{name}, nib");
        assert_within_reach(&case, &contours, &[&stroke.points], reach(&nib));
        let (area, inked) = (total_area(&contours), inked_area(&contours, page, 2400.0));
        assert!(
            (inked - area).abs() < 0.01 * area,
            "{name}, nib: inked {inked} against contours {area}"
        );
    }
}

/// The width follows the speed averaged over `smoothing`: a speed that flickers from one step
/// to the next (the tremor of a sampled movement) gives a steady width, a slow change of speed
/// still shows.
#[test]
fn smoothing_removes_the_flicker_of_the_speed_from_the_width() {
    let n = 401;
    let dt = 0.01;
    // 20 mm/s on average, ±60 % on alternate steps, and slowing to 5 mm/s over the last second.
    let speed = |i: usize| {
        let base = if i < 300 { 20.0 } else { 5.0 };
        base * if i.is_multiple_of(2) { 1.6 } else { 0.4 }
    };
    let mut points = vec![[10.0, 10.0]];
    for i in 1..n {
        let [x, y] = points[i - 1];
        points.push([x + speed(i) * dt, y]);
    }
    let velocities: Vec<[f64; 2]> = (0..n).map(|i| [speed(i), 0.0]).collect();
    let accelerations = vec![[0.0; 2]; n];
    let stroke = InkStroke::new(points, velocities, accelerations, dt);
    // The outline's width across x = `at` mm: the span of its contour's crossings there.
    let width_at = |brush: &SpeedBrush, at: f64| -> f64 {
        let contours = outline(std::slice::from_ref(&stroke), &Brush::Speed(*brush)).unwrap();
        let mut ys = Vec::new();
        for c in &contours {
            for k in 0..c.len() {
                let (a, b) = (c[k], c[(k + 1) % c.len()]);
                if (a[0] - at) * (b[0] - at) <= 0.0 && a[0] != b[0] {
                    let t = (at - a[0]) / (b[0] - a[0]);
                    ys.push(a[1] + t * (b[1] - a[1]));
                }
            }
        }
        let (lo, hi) = ys
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &y| (l.min(y), h.max(y)));
        hi - lo
    };
    // A brush full up to 4 mm/s: the speeds of this stroke span its fall.
    let smooth = SpeedBrush {
        taper: 0.0,
        speed: 4.0,
        ..SpeedBrush::default()
    };
    let raw = SpeedBrush {
        smoothing: 0.0,
        ..smooth
    };
    // Along the fast part (x from 20 to 60 mm), every 0.13 mm.
    let widths = |brush: &SpeedBrush| -> Vec<f64> {
        (0..300)
            .map(|k| width_at(brush, 20.0 + 0.13 * f64::from(k)))
            .collect()
    };
    let spread = |w: &[f64]| {
        let (lo, hi) = w
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        hi - lo
    };
    let (smoothed, flickering) = (widths(&smooth), widths(&raw));
    // Without smoothing the width jumps between the widths at 32 and 8 mm/s.
    assert!(
        spread(&flickering) > 0.5 * (raw.width(8.0) - raw.width(32.0)),
        "{}",
        spread(&flickering)
    );
    // With it the width is that of the mean speed, within the tolerance.
    assert!(spread(&smoothed) < 0.05, "{}", spread(&smoothed));
    let mean = smoothed.iter().sum::<f64>() / smoothed.len() as f64;
    assert!(
        (mean - smooth.width(20.0)).abs() < 0.03,
        "{mean} vs {}",
        smooth.width(20.0)
    );
    // The slowing at the end still widens the mark (to the width at 5 mm/s).
    let end = stroke.points[n - 20][0];
    assert!((width_at(&smooth, end) - smooth.width(5.0)).abs() < 0.03);
    assert!(
        SpeedBrush {
            smoothing: 2.0,
            ..smooth
        }
        .validate()
        .is_err()
    );
}
