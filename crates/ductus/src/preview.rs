//! The contact sheet of a fitted set (`ductus plan --preview`): one cell per glyph showing the source paths,
//! the fitted Gaussians and the regenerated movement.
//!
//! The sheet is an SVG in millimetres with a matching viewBox. Font units (y up) are scaled so
//! that every glyph of the set fits its cell at one common scale, and flipped to SVG's y down.
//! Coordinates are printed with [`DECIMALS`] decimals so that sheets diff cleanly.

use std::fmt::Write;

use ductus_font::GlyphSource;
use ductus_plan::{SetFit, StrokeKind, Target};
use kurbo::{BezPath, PathEl, Point, Rect, Shape};

use ductus_render::text::{escape_xml as escape, fixed};

use crate::label;

/// Side of one cell, mm.
const CELL: f64 = 25.0;
/// Most cells in a row.
const COLUMNS: usize = 10;
/// Space around the glyph inside its cell, mm.
const MARGIN: f64 = 1.5;
/// Height of the label band at the top of each cell, mm.
const LABEL_BAND: f64 = 3.5;
/// Decimals of every printed coordinate (µm resolution).
const DECIMALS: usize = 3;

/// The contact sheet of a fitted set as SVG text.
pub fn contact_sheet(source: &GlyphSource, fit: &SetFit) -> String {
    let count = fit.glyphs.len();
    let columns = count.clamp(1, COLUMNS);
    let rows = count.div_ceil(columns).max(1);
    let (width, height) = (columns as f64 * CELL, rows as f64 * CELL);

    // One scale for the whole sheet: the vertical extent of every glyph (at least ascender to
    // descender) and the widest glyph fit the inner cell.
    let metrics = &fit.set.metrics;
    let mut top = metrics.ascender;
    let mut bottom = metrics.descender;
    let mut widest: f64 = 0.0;
    let mut boxes = Vec::with_capacity(count);
    for (c, g) in &fit.glyphs {
        let mut bbox: Option<Rect> = None;
        let mut add = |r: Rect| bbox = Some(bbox.map_or(r, |b| b.union(r)));
        for path in source_paths(source, *c) {
            add(path.bounding_box());
        }
        for s in &g.strokes {
            for p in &s.motion.positions {
                add(Rect::from_points((p[0], p[1]), (p[0], p[1])));
            }
            for t in &s.plan.targets {
                add(Rect::from_points(
                    (t.mean[0], t.mean[1]),
                    (t.mean[0], t.mean[1]),
                ));
            }
        }
        let advance = g.plan.advance;
        let (x0, x1) = match bbox {
            Some(b) => {
                top = top.max(b.y1);
                bottom = bottom.min(b.y0);
                (b.x0.min(0.0), b.x1.max(advance))
            }
            None => (0.0, advance.max(0.0)),
        };
        widest = widest.max(x1 - x0);
        boxes.push((x0, x1));
    }
    let inner_w = CELL - 2.0 * MARGIN;
    let inner_h = CELL - LABEL_BAND - 2.0 * MARGIN;
    let mut scale = inner_h / (top - bottom).max(f64::MIN_POSITIVE);
    if widest > 0.0 {
        scale = scale.min(inner_w / widest);
    }
    if !scale.is_finite() || scale <= 0.0 {
        scale = inner_h / fit.set.units_per_em;
    }

    let mut svg = String::new();
    let _ = writeln!(svg, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}">"#,
        w = num(width),
        h = num(height)
    );
    let _ = writeln!(
        svg,
        "<title>{} — {} glyphs</title>",
        escape(&fit.set.name),
        count
    );
    let _ = writeln!(
        svg,
        r#"<rect x="0.000" y="0.000" width="{}" height="{}" fill="white"/>"#,
        num(width),
        num(height)
    );
    for (i, ((c, g), (x0, x1))) in fit.glyphs.iter().zip(&boxes).enumerate() {
        let cell_x = (i % columns) as f64 * CELL;
        let cell_y = (i / columns) as f64 * CELL;
        let left = cell_x + MARGIN + 0.5 * (inner_w - (x1 - x0) * scale);
        let base = cell_y + LABEL_BAND + MARGIN + top * scale;
        let at = |x: f64, y: f64| (left + (x - x0) * scale, base - y * scale);
        let _ = writeln!(svg, r#"<g id="glyph-{:04X}">"#, u32::from(*c));
        let _ = writeln!(
            svg,
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#dddddd" stroke-width="0.1"/>"##,
            num(cell_x),
            num(cell_y),
            num(CELL),
            num(CELL)
        );
        let _ = writeln!(
            svg,
            r##"<text x="{}" y="{}" font-family="sans-serif" font-size="2.8" fill="#666666">{}</text>"##,
            num(cell_x + MARGIN),
            num(cell_y + LABEL_BAND - 0.5),
            escape(&cell_label(*c))
        );
        // Baseline.
        let (bx0, by) = at(*x0, 0.0);
        let (bx1, _) = at(*x1, 0.0);
        let _ = writeln!(
            svg,
            r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#eeeeee" stroke-width="0.1"/>"##,
            num(bx0),
            num(by),
            num(bx1),
            num(by)
        );
        let paths = source_paths(source, *c);
        if !paths.is_empty() {
            let _ = writeln!(
                svg,
                r##"<g fill="none" stroke="#bbbbbb" stroke-width="0.15">"##
            );
            for path in paths {
                let _ = writeln!(svg, r#"<path d="{}"/>"#, path_data(path, &at));
            }
            let _ = writeln!(svg, "</g>");
        }
        let targets: Vec<&Target> = g.strokes.iter().flat_map(|s| &s.plan.targets).collect();
        if !targets.is_empty() {
            let _ = writeln!(
                svg,
                r##"<g fill="#4a90d9" fill-opacity="0.25" stroke="none">"##
            );
            for t in &targets {
                let (cx, cy) = at(t.mean[0], t.mean[1]);
                let (theta, a, b) = ductus_mpc::covariance_ellipse(t.covariance_matrix());
                let _ = writeln!(
                    svg,
                    r#"<ellipse cx="{x}" cy="{y}" rx="{}" ry="{}" transform="rotate({} {x} {y})"/>"#,
                    num(a * scale),
                    num(b * scale),
                    num(-theta.to_degrees()),
                    x = num(cx),
                    y = num(cy),
                );
            }
            let _ = writeln!(svg, "</g>");
            let _ = writeln!(svg, r##"<g fill="#1f5fa8" stroke="none">"##);
            for t in &targets {
                let (cx, cy) = at(t.mean[0], t.mean[1]);
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{}" cy="{}" r="0.25"/>"#,
                    num(cx),
                    num(cy)
                );
            }
            let _ = writeln!(svg, "</g>");
        }
        if !g.strokes.is_empty() {
            let _ = writeln!(
                svg,
                r##"<g fill="none" stroke="#222222" stroke-width="0.3" stroke-linecap="round" stroke-linejoin="round">"##
            );
            for s in &g.strokes {
                let mut points = String::new();
                for p in &s.motion.positions {
                    let (x, y) = at(p[0], p[1]);
                    if !points.is_empty() {
                        points.push(' ');
                    }
                    let _ = write!(points, "{},{}", num(x), num(y));
                }
                let dash = match s.plan.kind {
                    StrokeKind::Delayed => r#" stroke-dasharray="0.8 0.5""#,
                    StrokeKind::Main => "",
                };
                let _ = writeln!(svg, r#"<polyline points="{points}"{dash}/>"#);
            }
            let _ = writeln!(svg, "</g>");
        }
        let _ = writeln!(svg, "</g>");
    }
    svg.push_str("</svg>\n");
    svg
}

fn source_paths(source: &GlyphSource, c: char) -> &[BezPath] {
    source.glyph(c).map_or(&[], |g| g.paths.as_slice())
}

/// The label of a cell: the character, or its code point when it is not visible.
fn cell_label(c: char) -> String {
    if c.is_control() || c.is_whitespace() {
        label(c)
    } else {
        format!("{c}  U+{:04X}", u32::from(c))
    }
}

/// SVG path data of a font-unit path mapped by `at`.
fn path_data(path: &BezPath, at: &impl Fn(f64, f64) -> (f64, f64)) -> String {
    let mut d = String::new();
    let point = |d: &mut String, p: Point| {
        let (x, y) = at(p.x, p.y);
        let _ = write!(d, " {},{}", num(x), num(y));
    };
    for el in path.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                d.push_str(" M");
                point(&mut d, p);
            }
            PathEl::LineTo(p) => {
                d.push_str(" L");
                point(&mut d, p);
            }
            PathEl::QuadTo(p1, p2) => {
                d.push_str(" Q");
                point(&mut d, p1);
                point(&mut d, p2);
            }
            PathEl::CurveTo(p1, p2, p3) => {
                d.push_str(" C");
                point(&mut d, p1);
                point(&mut d, p2);
                point(&mut d, p3);
            }
            PathEl::ClosePath => d.push_str(" Z"),
        }
    }
    d.trim_start().to_owned()
}

fn num(v: f64) -> String {
    fixed(v, DECIMALS)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use ductus_font::{Metrics, PenStroke, SourceFormat, SourceGlyph};
    use ductus_plan::{FitOptions, fit_glyph, fit_source};
    use kurbo::{BezPath, Vec2};

    use super::*;

    /// A source with an 'l' (one stroke), an 'i' (a stem and a delayed dot) and a '<' without
    /// strokes, fitted from hand-made pen strokes.
    fn fitted() -> (GlyphSource, SetFit) {
        let line = |a: (f64, f64), b: (f64, f64)| {
            let mut p = BezPath::new();
            p.move_to(a);
            p.line_to(b);
            p
        };
        let mut curve = BezPath::new();
        curve.move_to((100.0, 700.0));
        curve.curve_to((100.0, 100.0), (150.0, 0.0), (300.0, 50.0));
        let dot = line((150.0, 650.0), (152.0, 652.0));
        let stem = line((150.0, 450.0), (150.0, 0.0));
        let glyph = |paths: Vec<BezPath>| SourceGlyph {
            name: None,
            advance: 400.0,
            paths,
        };
        let source = GlyphSource {
            name: "Test & <sheet>".into(),
            format: SourceFormat::SvgDrawing,
            licence: None,
            metrics: Metrics {
                units_per_em: 1000.0,
                ascender: 800.0,
                descender: -200.0,
                x_height: Some(500.0),
                cap_height: None,
            },
            glyphs: BTreeMap::from([
                ('l', glyph(vec![curve.clone()])),
                ('i', glyph(vec![stem.clone(), dot.clone()])),
                ('<', glyph(vec![])),
            ]),
            kerning: BTreeMap::new(),
            filled: false,
        };
        let pen = |path: &BezPath, kind| {
            let first = path.segments().next().unwrap();
            let last = path.segments().last().unwrap();
            PenStroke {
                path: path.clone(),
                kind,
                entry: first.eval(0.0),
                entry_tangent: Vec2::new(0.0, -1.0),
                exit: last.eval(1.0),
                exit_tangent: Vec2::new(1.0, 0.0),
                width: None,
            }
        };
        use kurbo::ParamCurve;
        let options = FitOptions::default();
        let mut fit = fit_source(&source, Some(&[][..]), &options).unwrap();
        let strokes = [
            ('l', vec![pen(&curve, ductus_font::StrokeKind::Main)]),
            (
                'i',
                vec![
                    pen(&stem, ductus_font::StrokeKind::Main),
                    pen(&dot, ductus_font::StrokeKind::Delayed),
                ],
            ),
            ('<', vec![]),
        ];
        for (c, s) in strokes {
            let g = fit_glyph(c, &s, 400.0, 1000.0, &options).unwrap();
            fit.set.glyphs.insert(c, g.plan.clone());
            fit.glyphs.push((c, g));
        }
        (source, fit)
    }

    #[test]
    fn the_sheet_parses_and_shows_every_target() {
        let (source, fit) = fitted();
        let svg = contact_sheet(&source, &fit);
        let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
        assert_eq!(tree.size().width(), (3.0 * CELL * 96.0 / 25.4) as f32);
        let targets = fit.target_count();
        assert!(targets >= 3, "{targets}");
        assert_eq!(svg.matches("<ellipse ").count(), targets);
        assert_eq!(svg.matches("<circle ").count(), targets);
        assert_eq!(svg.matches("<polyline ").count(), 3);
        assert_eq!(svg.matches("stroke-dasharray").count(), 1);
        assert!(svg.contains("Test &amp; &lt;sheet&gt;"));
        assert!(svg.contains("&lt;  U+003C"));
        assert!(!svg.contains("-0.000"));
        // Fixed precision: every coordinate has three decimals.
        let mut checked = 0;
        for name in [
            "x",
            "y",
            "x1",
            "y1",
            "cx",
            "cy",
            "rx",
            "ry",
            "d",
            "points",
            "transform",
        ] {
            for value in svg.split(&format!(" {name}=\"")).skip(1) {
                let value = value.split('"').next().unwrap();
                for number in value
                    .split([' ', ',', '(', ')'])
                    .filter(|w| w.parse::<f64>().is_ok())
                {
                    assert_eq!(number.split('.').nth(1).map(str::len), Some(3), "{number}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 100, "{checked}");
    }

    #[test]
    fn the_sheet_maps_font_units_into_the_cell_with_y_down() {
        let (source, fit) = fitted();
        let svg = contact_sheet(&source, &fit);
        // The 'l' (the first cell) starts high and ends low, right: its first motion point lies
        // above (smaller y) and left of its last.
        let l = svg.split(r#"<g id="glyph-006C">"#).nth(1).unwrap();
        let points = l.split(r#"points=""#).nth(1).unwrap();
        let points: Vec<(f64, f64)> = points
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        let (first, last) = (points[0], points[points.len() - 1]);
        assert!(first.1 < last.1, "{first:?} {last:?}");
        assert!(first.0 < last.0, "{first:?} {last:?}");
        for (x, y) in points {
            assert!(
                (0.0..=CELL).contains(&x) && (0.0..=CELL).contains(&y),
                "{x} {y}"
            );
        }
    }

    #[test]
    fn axes_of_a_rotated_ellipse() {
        let e = ductus_plan::Ellipse {
            theta: 0.5,
            a: 3.0,
            b: 1.0,
        };
        let (theta, a, b) = ductus_mpc::covariance_ellipse(e.covariance());
        assert!((theta - 0.5).abs() < 1e-12 && (a - 3.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12);
        assert_eq!(num(-0.0001), "0.000");
        assert_eq!(num(-1.5), "-1.500");
    }
}
