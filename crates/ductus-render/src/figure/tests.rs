//! The figure: a valid document in mm, ellipses of known covariances, profile axes that map
//! known values to their ticks, determinism and refused data.

use super::*;

/// A horizontal stroke 40 mm long written in 2 s (dt = 0.01): speed a triangle from 0 to
/// 40 mm/s at t = 1 s and back, command 5 everywhere; targets at both ends and in the middle.
fn stroke() -> FigureStroke {
    let n = 201;
    let speeds: Vec<f64> = (0..n)
        .map(|i| 40.0 * (1.0 - (i as f64 - 100.0).abs() / 100.0))
        .collect();
    let mut x = 0.0;
    let points: Vec<[f64; 2]> = speeds
        .iter()
        .map(|s| {
            x += s * 0.01;
            [10.0 + x, 30.0]
        })
        .collect();
    let gaussian = |mean: [f64; 2], start: f64, end: f64| Gaussian {
        mean,
        covariance: [[1.0, 0.0], [0.0, 1.0]],
        start,
        end,
    };
    let trace = Trace {
        points: points.clone(),
        speeds: speeds.clone(),
        commands: vec![5.0; n - 1],
    };
    let sample = Trace {
        points: points.iter().map(|&[x, y]| [x, y + 1.0]).collect(),
        speeds: speeds.iter().map(|s| 0.9 * s).collect(),
        commands: vec![4.0; n - 1],
    };
    FigureStroke {
        start: 0.0,
        dt: 0.01,
        gaussians: vec![
            gaussian([10.0, 30.0], 0.0, 0.5),
            gaussian([30.0, 30.0], 0.5, 1.5),
            gaussian([50.0, 30.0], 1.5, 2.01),
        ],
        mean: trace,
        samples: vec![sample],
    }
}

fn figure(strokes: Vec<FigureStroke>) -> Figure {
    Figure {
        title: "a <test> & more".to_owned(),
        strokes,
        command_label: "command (snap) |u|".to_owned(),
        command_unit: "mm/s⁴".to_owned(),
    }
}

/// The numbers of a path's `d` (`M x,y L x,y …` or `l`).
fn path_points(d: &str) -> Vec<[f64; 2]> {
    d.split(' ')
        .filter_map(|pair| {
            let (x, y) = pair.split_once(',')?;
            Some([x.parse().ok()?, y.parse().ok()?])
        })
        .collect()
}

/// The points of the path of the mean movement in a plot.
fn mean_points(plot: roxmltree::Node<'_, '_>) -> Vec<[f64; 2]> {
    let mean = plot
        .descendants()
        .find(|n| n.attribute("class") == Some("mean"))
        .unwrap()
        .children()
        .find(|n| n.has_tag_name("path"))
        .unwrap();
    path_points(mean.attribute("d").unwrap())
}

fn attr(node: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    node.attribute(name)
        .unwrap_or_else(|| panic!("no {name}"))
        .parse()
        .unwrap_or_else(|_| panic!("{name} is not a number"))
}

fn group<'a, 'i>(doc: &'a roxmltree::Document<'i>, id: &str) -> roxmltree::Node<'a, 'i> {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no #{id}"))
}

#[test]
fn the_document_is_an_svg_in_millimetres_that_usvg_reads() {
    let svg = figure_svg(&figure(vec![stroke()]), &FigureOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    let w: f64 = root
        .attribute("width")
        .unwrap()
        .strip_suffix("mm")
        .unwrap()
        .parse()
        .unwrap();
    let h: f64 = root
        .attribute("height")
        .unwrap()
        .strip_suffix("mm")
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(
        root.attribute("viewBox"),
        Some(format!("0 0 {w:.2} {h:.2}").as_str())
    );
    // 40 mm of stroke plus 2σ ellipses and margins is narrower than the minimum width.
    assert_eq!(w, 120.0);
    // Top panel: 4 mm of ellipse height + 10 mm margins + title; two 48 mm plots, the band.
    let panel = PLOT_TOP + 30.0 + PLOT_BOTTOM;
    let expected = 4.0 + 10.0 + TITLE_SIZE + 2.0 * panel + BAND_HEIGHT + BAND_BOTTOM;
    assert!(
        (h - (expected * 10.0).ceil() / 10.0).abs() < 1e-9,
        "{h} vs {expected}"
    );
    assert!(svg.contains("<title>a &lt;test&gt; &amp; more</title>"));
    assert!(svg.contains("2 standard deviations"));
    assert!(svg.contains("speed (mm/s)"));
    assert!(svg.contains("command (snap) |u| (mm/s⁴)"));
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    assert!((f64::from(tree.size().width()) - w * 96.0 / 25.4).abs() < 0.5);
    // No negative zero, and the same data gives the same bytes.
    assert!(!svg.contains("-0.00"));
    assert_eq!(
        svg,
        figure_svg(&figure(vec![stroke()]), &FigureOptions::default()).unwrap()
    );
    // And it renders: the mean's middle is dark on white paper (labels are not drawn).
    let image = crate::svg_to_gray(svg.as_bytes(), 200.0).unwrap();
    let mean = group(&doc, "mean")
        .children()
        .find(|n| n.has_tag_name("path"))
        .unwrap();
    let p = path_points(mean.attribute("d").unwrap());
    let [x, y] = p[p.len() / 2];
    let px = |mm: f64| (mm / 25.4 * 200.0) as u32;
    assert!(image.get(px(x), px(y)).is_some_and(|l| l < 128));
    assert!(image.get(px(x), px(y) - 40).is_some_and(|l| l > 250));
}

#[test]
fn an_ellipse_has_the_axes_and_orientation_of_its_covariance() {
    // σ = 4 mm along 30° (towards +y, that is down on the page), 1 mm across.
    let (s, c) = ductus_maths::sin_cos(30f64.to_radians());
    let (a2, b2) = (16.0, 1.0);
    let cov = [
        [c * c * a2 + s * s * b2, c * s * (a2 - b2)],
        [c * s * (a2 - b2), s * s * a2 + c * c * b2],
    ];
    let (rx, ry, angle) = ellipse_axes(cov, 2.0).unwrap();
    assert!((rx - 8.0).abs() < 1e-12 && (ry - 2.0).abs() < 1e-12);
    assert!((angle - 30.0).abs() < 1e-9, "{angle}");
    // −60° is 120°: angles are kept in (−90, 90].
    let flipped = [[cov[0][0], -cov[0][1]], [-cov[1][0], cov[1][1]]];
    assert!((ellipse_axes(flipped, 1.0).unwrap().2 + 30.0).abs() < 1e-9);
    let vertical = ellipse_axes([[1.0, 0.0], [0.0, 9.0]], 1.0).unwrap();
    assert_eq!(vertical, (3.0, 1.0, 90.0));

    let mut one = stroke();
    one.gaussians = vec![Gaussian {
        mean: [30.0, 30.0],
        covariance: cov,
        start: 0.0,
        end: 2.01,
    }];
    let svg = figure_svg(&figure(vec![one]), &FigureOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let ellipse = group(&doc, "gaussians")
        .children()
        .find(|n| n.has_tag_name("ellipse"))
        .unwrap();
    assert_eq!((attr(ellipse, "rx"), attr(ellipse, "ry")), (8.0, 2.0));
    let (cx, cy) = (attr(ellipse, "cx"), attr(ellipse, "cy"));
    assert_eq!(
        ellipse.attribute("transform"),
        Some(format!("rotate(30.00 {cx:.2} {cy:.2})").as_str())
    );
    assert_eq!(ellipse.attribute("fill"), Some(target_colour(0).as_str()));
    // Through usvg: the bounding box of the rotated ellipse has half-sides 2·√Σxx, 2·√Σyy.
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    let node = tree
        .node_by_id("target-0")
        .expect("the ellipse keeps its id");
    let bounds = node.abs_bounding_box().expect("drawn");
    let px = 96.0 / 25.4;
    let half_w = f64::from(bounds.width()) / px / 2.0;
    let half_h = f64::from(bounds.height()) / px / 2.0;
    assert!((half_w - 2.0 * cov[0][0].sqrt()).abs() < 0.02, "{half_w}");
    assert!((half_h - 2.0 * cov[1][1].sqrt()).abs() < 0.02, "{half_h}");
    assert!((f64::from(bounds.left() + bounds.right()) / px / 2.0 - cx).abs() < 0.02);
}

#[test]
fn the_profile_axes_map_known_values_to_their_ticks() {
    let options = FigureOptions::default();
    let svg = figure_svg(&figure(vec![stroke()]), &options).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let speed = group(&doc, "speed");
    let text = |class: &str, label: &str| {
        speed
            .descendants()
            .find(|n| n.attribute("class") == Some(class) && n.text() == Some(label))
            .unwrap_or_else(|| panic!("no {class} label {label}"))
    };
    // 2 s of stroke: ticks every 0.5 s to 2.0; speeds up to 40 mm/s: every 10 to 40.
    for t in ["0.0", "0.5", "1.0", "1.5", "2.0"] {
        text("time", t);
    }
    for v in ["0", "10", "20", "30", "40"] {
        text("value", v);
    }
    let points = mean_points(speed);
    // A triangle: simplification keeps its three corners.
    assert_eq!(points.len(), 3, "{points:?}");
    let peak = points[1];
    // The peak, 40 mm/s at 1 s, is under the "1.0" tick and level with the "40" tick.
    assert!((peak[0] - attr(text("time", "1.0"), "x")).abs() < 0.006);
    let y40 = attr(text("value", "40"), "y") - 0.35 * LABEL_SIZE;
    assert!((peak[1] - y40).abs() < 0.006, "{peak:?} vs {y40}");
    // And in mm from the layout: the plot spans PLOT_LEFT to width − PLOT_RIGHT over 0–2 s.
    let x = PLOT_LEFT + 0.5 * (120.0 - PLOT_LEFT - PLOT_RIGHT);
    assert!((peak[0] - x).abs() < 0.006, "{} vs {x}", peak[0]);
    let zero = attr(text("value", "0"), "y") - 0.35 * LABEL_SIZE;
    assert!((points[0][1] - zero).abs() < 0.006 && (zero - y40 - 30.0).abs() < 0.006);
    // The command plot: 5 is the top value of ticks every 1 to 5.
    let command = group(&doc, "command");
    let flat = mean_points(command);
    assert_eq!(flat.len(), 2);
    assert!((flat[0][1] - (y40 + 48.0)).abs() < 0.006, "{flat:?}");
    // The band: the middle target from 0.5 to 1.5 s, a quarter of the width each side.
    let band = group(&doc, "targets");
    let rect = band
        .children()
        .filter(|n| n.has_tag_name("rect"))
        .nth(1)
        .unwrap();
    let span = 120.0 - PLOT_LEFT - PLOT_RIGHT;
    assert!((attr(rect, "x") - (PLOT_LEFT + 0.25 * span)).abs() < 0.006);
    assert!((attr(rect, "width") - 0.5 * span).abs() < 0.011);
    assert_eq!(rect.attribute("fill"), Some(target_colour(1).as_str()));
}

#[test]
fn without_profiles_only_the_trace_is_drawn() {
    let options = FigureOptions {
        profiles: false,
        ..FigureOptions::default()
    };
    let svg = figure_svg(&figure(vec![stroke()]), &options).unwrap();
    assert!(!svg.contains("id=\"speed\"") && !svg.contains("id=\"targets\""));
    assert!(svg.contains("id=\"mean\"") && svg.contains("id=\"samples\""));
}

#[test]
fn nice_ticks_are_round_steps_covering_the_maximum() {
    for (max, step, top, decimals) in [
        (2.0, 0.5, 2.0, 1),
        (40.0, 10.0, 40.0, 0),
        (41.0, 10.0, 50.0, 0),
        (0.0, 0.2, 1.0, 1),
        (1234.0, 500.0, 1500.0, 0),
        (0.037, 0.01, 0.04, 2),
    ] {
        let (s, t, d) = nice_ticks(max);
        assert!((s - step).abs() < 1e-12 * step, "{max}: step {s}");
        assert!((t - top).abs() < 1e-9 * top, "{max}: top {t}");
        assert_eq!(d, decimals, "{max}");
    }
}

#[test]
fn bad_data_is_refused_naming_the_stroke() {
    let options = FigureOptions::default();
    let err = |f: Figure| figure_svg(&f, &options).unwrap_err().to_string();
    assert!(err(figure(vec![])).contains("no points"));
    let mut short = stroke();
    short.samples[0].speeds.pop();
    let e = err(figure(vec![stroke(), short]));
    assert!(e.contains("stroke 1") && e.contains("sample 0"), "{e}");
    let mut singular = stroke();
    singular.gaussians[2].covariance = [[1.0, 1.0], [1.0, 1.0]];
    let e = err(figure(vec![singular]));
    assert!(
        e.contains("target 2") && e.contains("positive definite"),
        "{e}"
    );
    let mut nan = stroke();
    nan.mean.points[7][0] = f64::NAN;
    let e = err(figure(vec![nan]));
    assert!(e.contains("point 7") && e.contains("not finite"), "{e}");
    let mut negative = stroke();
    negative.mean.speeds[3] = -1.0;
    assert!(err(figure(vec![negative])).contains("speed or command of -1"));
    let wide = FigureOptions {
        sigmas: 6.0,
        ..FigureOptions::default()
    };
    let e = figure_svg(&figure(vec![stroke()]), &wide)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sigmas"), "{e}");
    let mut huge = stroke();
    huge.mean.points[5] = [20_000.0, 30.0];
    let e = err(figure(vec![huge]));
    assert!(e.contains("larger than"), "{e}");
}
