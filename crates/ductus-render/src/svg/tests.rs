//! Tests of the plotter SVG writer: the document, layers, paths, fills, the guide layer and
//! refused input. Over 800 lines: each refusal is checked to leave the output untouched, on
//! the same writer fixtures.

use super::*;
use proptest::prelude::*;

const INKSCAPE: &str = "http://www.inkscape.org/namespaces/inkscape";
const SVG: &str = "http://www.w3.org/2000/svg";
/// usvg's pixels per millimetre (96 dpi).
const PX_PER_MM: f64 = 96.0 / 25.4;

/// A layer to write: its label and strokes; `None` writes the strokes at the root.
type Layer<'a> = (Option<&'a str>, Vec<Vec<[f64; 2]>>);

/// The document of `layers` on `page` with `options`, titled "test".
fn write_svg(page: Page, options: &SvgOptions, layers: &[Layer<'_>]) -> String {
    let mut svg =
        SvgWriter::new(Vec::new(), page, options, Some("test"), Some("a test page")).unwrap();
    for (label, strokes) in layers {
        if let Some(label) = label {
            svg.begin_layer(label).unwrap();
        }
        for stroke in strokes {
            svg.stroke(stroke).unwrap();
        }
        if label.is_some() {
            svg.end_layer().unwrap();
        }
    }
    String::from_utf8(svg.finish().unwrap()).unwrap()
}

/// Every `d` attribute of the document, in file order.
fn path_data(text: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name((SVG, "path")))
        .map(|n| n.attribute("d").unwrap().to_owned())
        .collect()
}

/// The numbers of a path's data, as written.
fn numbers(d: &str) -> Vec<&str> {
    d.split([' ', ','])
        .filter(|t| !t.is_empty() && !t.chars().all(|c| c.is_ascii_alphabetic()))
        .collect()
}

/// Paths of a usvg group and its descendants.
fn usvg_paths(group: &usvg::Group) -> Vec<&usvg::Path> {
    let mut paths = Vec::new();
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => paths.extend(usvg_paths(g)),
            usvg::Node::Path(p) => paths.push(p),
            _ => {}
        }
    }
    paths
}

/// A wobbly handwriting-like stroke: `n` points along a loop of a few millimetres.
fn wobble(n: usize, x0: f64, y0: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1).max(1) as f64 * std::f64::consts::TAU;
            [
                x0 + 3.0 * t + 1.5 * ductus_maths::sin(t),
                y0 - 2.0 * ductus_maths::sin(1.5 * t),
            ]
        })
        .collect()
}

#[test]
fn usvg_reads_pages_in_millimetres_and_points_where_they_were_written() {
    for (page, point) in [
        (Page::A4, [10.0, 20.0]),
        (Page::LETTER, [200.5, 270.25]),
        (
            Page {
                width: 100.0,
                height: 50.0,
            },
            [0.0, 0.0],
        ),
        (
            Page {
                width: 1000.0,
                height: 3.5,
            },
            [999.0, 3.0],
        ),
    ] {
        let strokes = vec![
            vec![point, [point[0] + 0.5, point[1]]],
            wobble(40, 5.0, 2.0),
            vec![[1.0, 1.0]],
        ];
        let text = write_svg(
            page,
            &SvgOptions::default(),
            &[
                (Some("a"), strokes.clone()),
                (None, vec![strokes[0].clone()]),
            ],
        );
        let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
        let size = tree.size();
        assert!(
            (f64::from(size.width()) - page.width * PX_PER_MM).abs() < 1e-3 * page.width,
            "{page:?}: width {} px",
            size.width()
        );
        assert!(
            (f64::from(size.height()) - page.height * PX_PER_MM).abs() < 1e-3 * page.height,
            "{page:?}: height {} px",
            size.height()
        );
        let paths = usvg_paths(tree.root());
        assert_eq!(paths.len(), 4, "{page:?}");
        let first = paths[0];
        assert!(first.fill().is_none(), "{page:?}");
        let stroke = first.stroke().expect("stroked");
        // In user units, which are millimetres: the viewBox maps them to pixels.
        assert!(
            (f64::from(stroke.width().get()) - 0.35).abs() < 1e-6,
            "{page:?}: pen {}",
            stroke.width().get()
        );
        let (sx, sy) = first.abs_transform().get_scale();
        assert!(
            (f64::from(sx) - PX_PER_MM).abs() < 1e-4 && (f64::from(sy) - PX_PER_MM).abs() < 1e-4,
            "{page:?}: scale {sx} × {sy}"
        );
        assert_eq!(stroke.linecap(), usvg::LineCap::Round, "{page:?}");
        assert_eq!(stroke.linejoin(), usvg::LineJoin::Round, "{page:?}");
        let mut start = first.data().points()[0];
        first.abs_transform().map_point(&mut start);
        for (got, want) in [start.x, start.y].into_iter().zip(point) {
            assert!(
                (f64::from(got) - want * PX_PER_MM).abs() < 1e-3,
                "{page:?}: {got} px for {want} mm"
            );
        }
    }
}

#[test]
fn layers_are_inkscape_layers_in_order_with_escaped_labels() {
    let labels = [
        "pen 1",
        r#"a<b&c"d'e>f"#,
        "tab\there, newline\nthere, return\rthere",
        "ünïcødé ✒ &amp;",
        "",
    ];
    let layers: Vec<Layer<'_>> = labels
        .iter()
        .enumerate()
        .map(|(i, label)| (Some(*label), vec![wobble(10, 1.0, 5.0); i + 1]))
        .collect();
    let mut svg = SvgWriter::new(
        Vec::new(),
        Page::A4,
        &SvgOptions::default(),
        Some("<title> & \"quotes\""),
        Some("line 1\nline 2 <&>"),
    )
    .unwrap();
    svg.stroke(&[[1.0, 2.0], [3.0, 4.0]]).unwrap(); // at the root, before the layers
    for (label, strokes) in &layers {
        svg.begin_layer(label.unwrap()).unwrap();
        for stroke in strokes {
            svg.stroke(stroke).unwrap();
        }
        svg.end_layer().unwrap();
    }
    svg.begin_layer("left open").unwrap();
    svg.stroke(&[[5.0, 5.0]]).unwrap();
    let text = String::from_utf8(svg.finish().unwrap()).unwrap();

    let doc = roxmltree::Document::parse(&text).unwrap();
    let root = doc.root_element();
    assert!(root.has_tag_name((SVG, "svg")));
    let child = |name| {
        root.children()
            .find(|n| n.has_tag_name((SVG, name)))
            .unwrap()
            .text()
            .unwrap()
            .to_owned()
    };
    assert_eq!(child("title"), "<title> & \"quotes\"");
    assert_eq!(child("desc"), "line 1\nline 2 <&>");
    let groups: Vec<_> = root
        .children()
        .filter(|n| n.has_tag_name((SVG, "g")))
        .collect();
    assert_eq!(groups.len(), labels.len() + 1);
    for (i, g) in groups.iter().enumerate() {
        assert_eq!(
            g.attribute((INKSCAPE, "groupmode")),
            Some("layer"),
            "group {i}"
        );
        assert_eq!(
            g.attribute("id"),
            Some(format!("layer{}", i + 1).as_str()),
            "group {i}"
        );
        let label = labels.get(i).copied().unwrap_or("left open");
        assert_eq!(g.attribute((INKSCAPE, "label")), Some(label), "group {i}");
        let paths = g.children().filter(|n| n.is_element()).count();
        assert_eq!(paths, if i < labels.len() { i + 1 } else { 1 }, "group {i}");
    }
    // The root stroke comes first, as it was written.
    let first = root
        .children()
        .find(|n| n.has_tag_name((SVG, "path")) || n.has_tag_name((SVG, "g")))
        .unwrap();
    assert_eq!(first.attribute("d"), Some("M 1.00,2.00 L 3.00,4.00"));
    // The style is given once, on the root.
    let style = [
        ("fill", "none"),
        ("stroke", "black"),
        ("stroke-width", "0.35"),
        ("stroke-linecap", "round"),
        ("stroke-linejoin", "round"),
    ];
    for (name, value) in style {
        assert_eq!(root.attribute(name), Some(value), "{name}");
    }
    assert_eq!(text.matches("stroke-width").count(), 1);
    // One path per line.
    let path_lines = text.lines().filter(|l| l.starts_with("<path ")).count();
    assert_eq!(path_lines, 1 + (1..=labels.len()).sum::<usize>() + 1);
    assert_eq!(text.matches("<path").count(), path_lines);
}

#[test]
fn numbers_have_exactly_the_precision_and_no_negative_zero() {
    // Near zero on both sides, near ties, large, and a random walk across the origin.
    let tricky = [
        0.0,
        -0.0,
        1e-12,
        -1e-12,
        -0.001,
        -0.004,
        -0.0049,
        0.0049,
        -0.005,
        0.005,
        0.125,
        -0.125,
        2.5,
        -2.5,
        0.999,
        -0.999,
        99_999.999,
        -99_999.999,
        12_345.678_9,
        -1.5e-7,
    ];
    let mut walk = Vec::new();
    let mut p = [-0.3, 0.2];
    for i in 0..500u32 {
        let a = f64::from(i) * 2.399_963;
        p = [
            p[0] + 0.003 * ductus_maths::cos(a),
            p[1] + 0.003 * ductus_maths::sin(a),
        ];
        walk.push(p);
    }
    for precision in 0..=MAX_PRECISION {
        let options = SvgOptions {
            precision,
            simplify: 0.0,
            ..SvgOptions::default()
        };
        let dots: Vec<Vec<[f64; 2]>> = tricky.iter().map(|&x| vec![[x, -x]]).collect();
        let text = write_svg(
            Page::A4,
            &options,
            &[(None, dots.clone()), (Some("walk"), vec![walk.clone()])],
        );
        let data = path_data(&text);
        assert_eq!(data.len(), tricky.len() + 1, "precision {precision}");
        for d in &data {
            for number in numbers(d) {
                let digits = number.strip_prefix('-').unwrap_or(number);
                let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
                assert!(
                    !int.is_empty() && int.chars().all(|c| c.is_ascii_digit()),
                    "{number} at precision {precision}"
                );
                assert_eq!(frac.len(), precision, "{number} at precision {precision}");
                assert!(
                    frac.chars().all(|c| c.is_ascii_digit()),
                    "{number} at precision {precision}"
                );
                let value: f64 = number.parse().unwrap();
                assert!(
                    !(number.starts_with('-') && value == 0.0),
                    "negative zero {number} at precision {precision}"
                );
            }
        }
        // Each dot's coordinates are those of `{:.*}`, but for ties at the last decimal.
        let unit = ductus_maths::powi(10f64, -(precision as i32));
        for (d, &x) in data.iter().zip(&tricky) {
            let got = numbers(d);
            assert_eq!(got.len(), 4, "{d} at precision {precision}"); // M x,y l 0,0
            for (text, want) in [(got[0], x), (got[1], -x)] {
                let value: f64 = text.parse().unwrap();
                assert!(
                    (value - want).abs() <= 0.5 * unit + 1e-9,
                    "{text} for {want} at precision {precision}"
                );
                let scaled = want * ductus_maths::powi(10f64, precision as i32);
                let tie = ((scaled - scaled.trunc()).abs() - 0.5).abs() < 1e-6;
                let std = format!("{want:.precision$}");
                let std = if std.parse::<f64>() == Ok(0.0) {
                    std.trim_start_matches('-').to_owned()
                } else {
                    std
                };
                assert!(
                    tie || text == std,
                    "{text} vs {std} at precision {precision}"
                );
            }
            assert!(
                got[2..].iter().all(|n| n.parse::<f64>() == Ok(0.0)),
                "{d} at precision {precision}"
            );
        }
    }
}

#[test]
fn writing_simplifies_and_drops_points_that_print_the_same() {
    // 1000 collinear points: one segment.
    let line: Vec<[f64; 2]> = (0..1000)
        .map(|i| [10.0 + 0.01 * f64::from(i), 5.0])
        .collect();
    let text = write_svg(
        Page::A4,
        &SvgOptions::default(),
        &[(None, vec![line.clone()])],
    );
    assert_eq!(path_data(&text), ["M 10.00,5.00 L 19.99,5.00"]);
    // Without simplification, points 0.001 mm apart print alike at 0.01 mm and are dropped.
    let options = SvgOptions {
        simplify: 0.0,
        ..SvgOptions::default()
    };
    let fine: Vec<[f64; 2]> = (0..=100).map(|i| [f64::from(i) * 0.001, 0.0]).collect();
    let text = write_svg(Page::A4, &options, &[(None, vec![fine, line])]);
    let data = path_data(&text);
    assert_eq!(numbers(&data[0]).len(), 2 * 11);
    assert_eq!(numbers(&data[1]).len(), 2 * 1000);
    // A stroke that prints as one point is a dot.
    let text = write_svg(
        Page::A4,
        &options,
        &[(None, vec![vec![[1.0, 1.0], [1.001, 1.0], [1.0, 1.004]]])],
    );
    assert_eq!(path_data(&text), ["M 1.00,1.00 l 0.00,0.00"]);
    // A closed loop keeps its end on its start.
    let circle: Vec<[f64; 2]> = (0..=360)
        .map(|i| {
            let a = f64::from(i).to_radians();
            [
                50.0 + 5.0 * ductus_maths::cos(a),
                50.0 + 5.0 * ductus_maths::sin(a),
            ]
        })
        .collect();
    let text = write_svg(Page::A4, &SvgOptions::default(), &[(None, vec![circle])]);
    let data = path_data(&text);
    let n = numbers(&data[0]);
    assert_eq!(&n[..2], ["55.00", "50.00"]);
    assert_eq!(&n[n.len() - 2..], ["55.00", "50.00"]);
    // Points spaced 1° on a 5 mm circle: the 0.02 mm tolerance keeps about one in ten. A chord
    // of 10° strays 0.019 mm from the arc, one of 11° 0.023 mm: 37 points are the fewest.
    assert!((37..=90).contains(&(n.len() / 2)), "{} points", n.len() / 2);
}

#[test]
fn same_strokes_same_bytes() {
    let layers: Vec<Layer<'_>> = vec![(
        Some("one"),
        (0..20).map(|i| wobble(50, i as f64, 10.0)).collect(),
    )];
    let a = write_svg(Page::A4, &SvgOptions::default(), &layers);
    let b = write_svg(Page::A4, &SvgOptions::default(), &layers);
    assert_eq!(a, b);
}

/// A writer that fails after `budget` bytes.
struct Failing {
    budget: usize,
}

impl Write for Failing {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if buf.len() > self.budget {
            return Err(std::io::Error::other("disk full"));
        }
        self.budget -= buf.len();
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn bad_input_is_an_error_that_says_what_and_why() {
    let ok = SvgOptions::default();
    let with = |f: fn(&mut SvgOptions)| {
        let mut o = ok.clone();
        f(&mut o);
        o
    };
    let new = |page: Page, options: &SvgOptions| {
        SvgWriter::new(Vec::new(), page, options, None, None).map(drop)
    };
    let stroke = |points: &[[f64; 2]]| {
        let mut svg = SvgWriter::new(Vec::new(), Page::A4, &ok, None, None).unwrap();
        svg.stroke(&[[1.0, 1.0]]).unwrap();
        let before = svg.sink.out.len();
        let result = svg.stroke(points);
        assert_eq!(
            svg.sink.out.len(),
            before,
            "a refused stroke writes nothing: {points:?}"
        );
        result
    };
    let page = |width, height| Page { width, height };
    let cases: Vec<(&str, Result<()>, &str)> = vec![
        (
            "NaN point",
            stroke(&[[0.0, 0.0], [f64::NAN, 1.0]]),
            "stroke 1, point 1: (NaN, 1) mm is not finite",
        ),
        (
            "infinite point",
            stroke(&[[f64::INFINITY, 1.0]]),
            "is not finite",
        ),
        ("far point", stroke(&[[1.0, -2e5]]), "MAX_COORDINATE"),
        ("empty stroke", stroke(&[]), "stroke 1: no points"),
        (
            "zero width",
            new(page(0.0, 297.0), &ok),
            "page 0 × 297 mm: the sides must be finite and positive",
        ),
        (
            "negative height",
            new(page(210.0, -1.0), &ok),
            "finite and positive",
        ),
        (
            "NaN page",
            new(page(f64::NAN, 1.0), &ok),
            "finite and positive",
        ),
        (
            "infinite page",
            new(page(f64::INFINITY, 1.0), &ok),
            "finite and positive",
        ),
        (
            "huge page",
            new(page(20_000.0, 10.0), &ok),
            "beyond 10000 mm",
        ),
        (
            "precision",
            new(Page::A4, &with(|o| o.precision = 7)),
            "option `precision`: 7 decimals",
        ),
        (
            "negative tolerance",
            new(Page::A4, &with(|o| o.simplify = -0.1)),
            "option `simplify`",
        ),
        (
            "NaN tolerance",
            new(Page::A4, &with(|o| o.simplify = f64::NAN)),
            "option `simplify`",
        ),
        (
            "zero width pen",
            new(Page::A4, &with(|o| o.stroke_width = 0.0)),
            "option `stroke_width`",
        ),
        (
            "wide pen",
            new(Page::A4, &with(|o| o.stroke_width = 51.0)),
            "at most 50 mm",
        ),
        (
            "NaN pen",
            new(Page::A4, &with(|o| o.stroke_width = f64::NAN)),
            "option `stroke_width`",
        ),
        (
            "no colour",
            new(Page::A4, &with(|o| o.stroke = " ".into())),
            "is empty",
        ),
        (
            "quote",
            new(Page::A4, &with(|o| o.stroke = "red\" onload=\"x".into())),
            "has the character '\"'",
        ),
        (
            "markup",
            new(Page::A4, &with(|o| o.stroke = "<b>".into())),
            "has the character '<'",
        ),
        (
            "ampersand",
            new(Page::A4, &with(|o| o.stroke = "a&b".into())),
            "has the character '&'",
        ),
        (
            "long colour",
            new(Page::A4, &with(|o| o.stroke = "a".repeat(65))),
            "longer than 64 bytes",
        ),
        (
            "control character in a title",
            SvgWriter::new(Vec::new(), Page::A4, &ok, Some("a\u{1}b"), None).map(drop),
            "option `title`: \"a\\u{1}b\" has the character U+0001",
        ),
        (
            "nested layer",
            SvgWriter::new(Vec::new(), Page::A4, &ok, None, None).and_then(|mut svg| {
                svg.begin_layer("a")?;
                svg.begin_layer("b")
            }),
            "begin_layer while a layer is open",
        ),
        (
            "end without begin",
            SvgWriter::new(Vec::new(), Page::A4, &ok, None, None)
                .and_then(|mut svg| svg.end_layer()),
            "end_layer without an open layer",
        ),
        (
            "failing writer",
            SvgWriter::new(Failing { budget: 1000 }, Page::A4, &ok, None, None).and_then(
                |mut svg| {
                    for _ in 0..100 {
                        svg.stroke(&wobble(20, 1.0, 1.0))?;
                    }
                    svg.finish().map(drop)
                },
            ),
            "cannot write: disk full",
        ),
    ];
    for (name, result, message) in cases {
        let error = result.expect_err(name);
        let text = error.to_string();
        assert!(text.contains(message), "{name}: {text:?} lacks {message:?}");
        let io = matches!(error, Error::Io(_));
        assert_eq!(io, name == "failing writer", "{name}: {error:?}");
    }
    // Colours that are fine.
    for colour in [
        "black",
        "#1a2b3c",
        "rgb(0, 0, 128)",
        "hsl(120,100%,25%)",
        "rgba(0,0,0,.5)",
    ] {
        assert!(new(Page::A4, &with_colour(colour)).is_ok(), "{colour}");
    }
}

/// The default options with the pen colour `colour`.
fn with_colour(colour: &str) -> SvgOptions {
    SvgOptions {
        stroke: colour.to_owned(),
        ..SvgOptions::default()
    }
}

/// Distance from `p` to the segment `a`–`b`, computed independently of the implementation.
fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let len = ductus_maths::hypot(ab[0], ab[1]);
    let to_a = ductus_maths::hypot(p[0] - a[0], p[1] - a[1]);
    let to_b = ductus_maths::hypot(p[0] - b[0], p[1] - b[1]);
    if len == 0.0 {
        return to_a;
    }
    let along = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len;
    if along <= 0.0 || along >= len {
        return to_a.min(to_b);
    }
    ((p[0] - a[0]) * ab[1] - (p[1] - a[1]) * ab[0]).abs() / len
}

/// Checks what [`simplify`] promises for `points` at `tolerance`: ends kept, order, and every
/// input point within `tolerance` of its kept segment, by brute force.
fn check_simplify(points: &[[f64; 2]], tolerance: f64) -> std::result::Result<(), TestCaseError> {
    let mut scratch = simplify::Scratch::default();
    simplify::kept_indices(points, tolerance, &mut scratch);
    let kept = &scratch.kept;
    let out = simplify(points, tolerance);
    prop_assert_eq!(out.len(), kept.len());
    for (o, &i) in out.iter().zip(kept) {
        prop_assert_eq!(*o, points[i]);
    }
    if points.is_empty() {
        prop_assert!(kept.is_empty());
        return Ok(());
    }
    prop_assert_eq!(kept[0], 0);
    prop_assert_eq!(*kept.last().unwrap(), points.len() - 1);
    prop_assert!(kept.windows(2).all(|w| w[0] < w[1]), "kept out of order");
    if tolerance == 0.0 {
        prop_assert_eq!(kept.len(), points.len());
    }
    for w in kept.windows(2) {
        let (a, b) = (points[w[0]], points[w[1]]);
        for &p in &points[w[0] + 1..w[1]] {
            let d = distance_to_segment(p, a, b);
            prop_assert!(
                d <= tolerance * (1.0 + 1e-9) + 1e-12,
                "{:?} dropped at {} from {:?}–{:?}, tolerance {}",
                p,
                d,
                a,
                b,
                tolerance
            );
        }
    }
    Ok(())
}

/// Whether the end `e` works from the anchor `a` for the points `passed` between them under the
/// sleeve's rule, brute force and with angles: every passed point farther than `tolerance` from
/// `a` is at most asin(tolerance / r) off the direction of `e`, and no farther from `a` than `e`.
/// `slack` > 0 leans towards yes, < 0 towards no (rounding at the boundaries).
fn sleeve_allows(
    a: [f64; 2],
    e: [f64; 2],
    passed: &[[f64; 2]],
    tolerance: f64,
    slack: f64,
) -> bool {
    let to_e = ductus_maths::hypot(e[0] - a[0], e[1] - a[1]);
    let heading = ductus_maths::atan2(e[1] - a[1], e[0] - a[0]);
    passed.iter().all(|p| {
        let r = ductus_maths::hypot(p[0] - a[0], p[1] - a[1]);
        if r <= tolerance * (1.0 + slack) {
            return true;
        }
        let off = (ductus_maths::atan2(p[1] - a[1], p[0] - a[0]) - heading)
            .rem_euclid(std::f64::consts::TAU);
        let off = off.min(std::f64::consts::TAU - off);
        let half = ductus_maths::asin((tolerance / r).min(1.0));
        off < half + slack && to_e >= r * (1.0 - slack)
    })
}

/// Checks that `simplify` is the greedy sleeve against [`sleeve_allows`]: from each kept point,
/// every end up to the next kept point works, and the one after it does not.
fn check_greedy(points: &[[f64; 2]], tolerance: f64) -> std::result::Result<(), TestCaseError> {
    if tolerance.is_nan() || tolerance <= 0.0 {
        // Every point is kept ([`check_simplify`]).
        return Ok(());
    }
    let mut scratch = simplify::Scratch::default();
    simplify::kept_indices(points, tolerance, &mut scratch);
    let slack = 1e-9;
    for w in scratch.kept.windows(2) {
        let (a, b) = (w[0], w[1]);
        for e in a + 1..=b {
            prop_assert!(
                sleeve_allows(points[a], points[e], &points[a + 1..e], tolerance, slack),
                "{} to {} kept, but {} does not work from {}",
                a,
                b,
                e,
                a
            );
        }
        if b + 1 < points.len() {
            prop_assert!(
                !sleeve_allows(
                    points[a],
                    points[b + 1],
                    &points[a + 1..=b],
                    tolerance,
                    -slack
                ),
                "{} works from {}, yet {} was kept",
                b + 1,
                a,
                b
            );
        }
    }
    Ok(())
}

/// Ramer–Douglas–Peucker with segment distances, recursive, for comparison: the number of
/// points it keeps.
fn rdp_count(points: &[[f64; 2]], tolerance: f64) -> usize {
    fn split(points: &[[f64; 2]], tolerance: f64) -> usize {
        let (a, b) = (points[0], points[points.len() - 1]);
        let far = (1..points.len() - 1)
            .map(|i| (i, distance_to_segment(points[i], a, b)))
            .fold(None, |m: Option<(usize, f64)>, (i, d)| match m {
                Some((_, md)) if md >= d => m,
                _ => Some((i, d)),
            });
        match far {
            Some((i, d)) if d >= tolerance => {
                split(&points[..=i], tolerance) + split(&points[i..], tolerance) - 1
            }
            _ => 2,
        }
    }
    if points.len() <= 2 || tolerance.is_nan() || tolerance <= 0.0 {
        points.len()
    } else {
        split(points, tolerance)
    }
}

/// A coordinate for the property tests, mm: anywhere on a small page, or a small integer.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -100.0..100.0f64,
        // Small integers give duplicates and exactly collinear points.
        (-3i32..=3).prop_map(f64::from),
    ]
}

proptest! {
    #[test]
    fn simplify_keeps_ends_order_and_tolerance(
        points in prop::collection::vec([coordinate(), coordinate()], 0..120),
        tolerance in prop_oneof![Just(0.0), 0.0..0.1f64, 0.1..50.0f64],
    ) {
        check_simplify(&points, tolerance)?;
        check_greedy(&points, tolerance)?;
    }

    #[test]
    fn simplify_a_random_walk(
        steps in prop::collection::vec([-1.0..1.0f64, -1.0..1.0f64], 1..400),
        tolerance in 0.0..2.0f64,
    ) {
        let mut p = [0.0, 0.0];
        let points: Vec<[f64; 2]> = steps.iter().map(|s| { p = [p[0] + s[0], p[1] + s[1]]; p }).collect();
        check_simplify(&points, tolerance)?;
        check_greedy(&points, tolerance)?;
    }
}

/// A polyline in a table of cases.
type Points = &'static [[f64; 2]];

/// Duplicates and collinear points, for the tolerances that keep every point.
const UNSIMPLIFIED: Points = &[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]];

/// Small cases of [`simplify`]: (case, points, tolerance, the points kept).
const SIMPLIFY_CASES: &[(&str, Points, f64, Points)] = &[
    // Tolerance 0 (or below, or NaN) keeps every point, duplicates and collinear ones too.
    ("tolerance 0", UNSIMPLIFIED, 0.0, UNSIMPLIFIED),
    ("negative tolerance", UNSIMPLIFIED, -1.0, UNSIMPLIFIED),
    ("NaN tolerance", UNSIMPLIFIED, f64::NAN, UNSIMPLIFIED),
    // Short inputs come back as they are.
    ("no points", &[], 1.0, &[]),
    ("one point", &[[1.0, 2.0]], 1.0, &[[1.0, 2.0]]),
    (
        "a point twice",
        &[[1.0, 2.0], [1.0, 2.0]],
        1.0,
        &[[1.0, 2.0], [1.0, 2.0]],
    ),
    // A pen that turns back keeps its turning point (a line distance would drop it).
    (
        "turning back",
        &[[0.0, 0.0], [10.0, 0.0], [5.0, 0.0]],
        0.1,
        &[[0.0, 0.0], [10.0, 0.0], [5.0, 0.0]],
    ),
    // A point at exactly the tolerance is kept; just within it, dropped.
    (
        "at the tolerance",
        &[[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]],
        0.5,
        &[[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]],
    ),
    (
        "within the tolerance",
        &[[0.0, 0.0], [1.0, 0.49], [2.0, 0.0]],
        0.5,
        &[[0.0, 0.0], [2.0, 0.0]],
    ),
];

#[test]
fn simplify_cases() {
    // A straight line of 1000 collinear points, in any direction and with uneven spacing,
    // collapses to its ends.
    for (dx, dy) in [(1.0, 0.0), (0.0, -1.0), (0.3, 0.7), (-1e-3, 2e-3)] {
        let line: Vec<[f64; 2]> = (0..1000)
            .map(|i| {
                let t = f64::from(i) + 0.3 * ductus_maths::sin(f64::from(i) * 1.7);
                [5.0 + dx * t, -2.0 + dy * t]
            })
            .collect();
        assert_eq!(
            simplify(&line, 1e-6),
            vec![line[0], line[999]],
            "direction ({dx}, {dy})"
        );
    }
    for &(case, points, tolerance, expected) in SIMPLIFY_CASES {
        assert_eq!(simplify(points, tolerance), expected, "{case}");
    }
}

#[test]
fn simplify_keeps_no_more_points_than_rdp_on_smooth_strokes() {
    // Handwriting-like loops, sampled finely, and a spiral: the greedy sleeve keeps about as
    // many points as Ramer–Douglas–Peucker (fewer on these), never many more.
    let spiral: Vec<[f64; 2]> = (0..20_000)
        .map(|i| {
            let t = f64::from(i) * 1e-3;
            [t * ductus_maths::cos(t), t * ductus_maths::sin(t)]
        })
        .collect();
    for (points, tolerance) in [
        (wobble(500, 1.0, 5.0), 0.02),
        (wobble(2000, 1.0, 5.0), 0.01),
        (wobble(300, 1.0, 5.0), 0.1),
        (spiral.clone(), 0.02),
        (spiral, 0.2),
    ] {
        let (sleeve, rdp) = (
            simplify(&points, tolerance).len(),
            rdp_count(&points, tolerance),
        );
        assert!(
            sleeve <= rdp,
            "{} points at {tolerance}: sleeve {sleeve}, RDP {rdp}",
            points.len()
        );
    }
}

#[test]
fn simplify_a_million_points_without_recursion() {
    // A spiral of a million points: no recursion, and the promise holds.
    let spiral: Vec<[f64; 2]> = (0..1_000_000)
        .map(|i| {
            let t = f64::from(i) * 1e-4;
            [t * ductus_maths::cos(t), t * ductus_maths::sin(t)]
        })
        .collect();
    check_simplify(&spiral, 0.02).unwrap();
    let kept = simplify(&spiral, 0.02).len();
    assert!(kept > 100 && kept < 100_000, "{kept}");
    // A million points along the ground, then up a cliff: the foot of the cliff is kept.
    let steep: Vec<[f64; 2]> = (0..1_000_000)
        .map(|i| [f64::from(i), if i == 999_999 { 1e9 } else { 0.0 }])
        .collect();
    let out = simplify(&steep, 0.5);
    assert_eq!(
        out.len(),
        3,
        "the start, the last point on the ground, the end"
    );
}

#[test]
fn guide_layers_are_marked_for_plotters_and_ellipses_follow_their_covariance() {
    let mut svg = SvgWriter::new(Vec::new(), Page::A4, &SvgOptions::default(), None, None).unwrap();
    svg.begin_layer("variant 1").unwrap();
    svg.stroke(&[[10.0, 20.0], [30.0, 20.0]]).unwrap();
    svg.end_layer().unwrap();
    svg.begin_guide_layer("guides").unwrap();
    // Standard deviations 2 and 1 mm with the major axis at 30° (y down: clockwise on paper).
    let (s, c) = ductus_maths::sin_cos(30f64.to_radians());
    let (a2, b2) = (4.0, 1.0);
    let cov = [
        [a2 * c * c + b2 * s * s, (a2 - b2) * s * c],
        [(a2 - b2) * s * c, a2 * s * s + b2 * c * c],
    ];
    svg.ellipse([50.0, 60.0], cov, 2.0).unwrap();
    svg.ellipse([70.0, 60.0], [[1.0, 0.0], [0.0, 1.0]], 1.0)
        .unwrap();
    let unit = [[1.0, 0.0], [0.0, 1.0]];
    // (case, centre, covariance, scale)
    let refused = [
        (
            "not positive definite",
            [0.0, 0.0],
            [[1.0, 2.0], [2.0, 1.0]],
            1.0,
        ),
        ("zero scale", [0.0, 0.0], unit, 0.0),
        ("NaN centre", [f64::NAN, 0.0], unit, 1.0),
    ];
    for (case, centre, covariance, scale) in refused {
        assert!(svg.ellipse(centre, covariance, scale).is_err(), "{case}");
    }
    svg.end_layer().unwrap();
    let text = String::from_utf8(svg.finish().unwrap()).unwrap();
    assert!(
        text.contains(r#"<ellipse cx="50.00" cy="60.00" rx="4.00" ry="2.00" transform="rotate(30.0 50.00 60.00)"/>"#),
        "{text}"
    );
    assert!(text.contains(r#"<ellipse cx="70.00" cy="60.00" rx="1.00" ry="1.00"/>"#));
    let doc = roxmltree::Document::parse(&text).unwrap();
    let labels: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute((INKSCAPE, "label")))
        .collect();
    assert_eq!(labels, ["variant 1", "% guides"]);
    // The guides' ink is the thin blue of their group, and usvg reads the ellipses.
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
    assert!(tree.root().has_children());
    let gray = crate::svg_to_gray(text.as_bytes(), 300.0).unwrap();
    let px = |mm: f64| (mm / 25.4 * 300.0).round() as u32;
    // The top of the 30° ellipse's major axis, 4 mm from its centre.
    let tip = [50.0 + 4.0 * c, 60.0 + 4.0 * s];
    assert!(gray.get(px(tip[0]), px(tip[1])).unwrap() < 250);
    assert_eq!(gray.get(px(50.0), px(60.0)).unwrap(), 255);
}
