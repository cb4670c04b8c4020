//! The contact sheet of a fitted set (`ductus plan --preview`): one cell per glyph showing the
//! source paths, the fitted Gaussians and the regenerated movement, drawn by
//! [`ductus_render::sheet::plan_sheet`] from the fit's plain data.

use ductus_font::GlyphSource;
use ductus_plan::{SetFit, StrokeKind};
use ductus_render::sheet::{SheetGlyph, SheetMetrics, SheetTarget, plan_sheet};

/// The contact sheet of a fitted set as SVG text (millimetres; see [`ductus_render::sheet`]).
pub fn contact_sheet(source: &GlyphSource, fit: &SetFit) -> String {
    let glyphs: Vec<SheetGlyph<'_>> = fit
        .glyphs
        .iter()
        .map(|(c, g)| SheetGlyph {
            c: *c,
            advance: g.plan.advance,
            paths: source.glyph(*c).map_or(&[], |g| g.paths.as_slice()),
            targets: g
                .strokes
                .iter()
                .flat_map(|s| &s.plan.targets)
                .map(|t| {
                    let (angle, a, b) = ductus_mpc::covariance_ellipse(t.covariance_matrix());
                    SheetTarget {
                        mean: t.mean,
                        angle,
                        axes: [a, b],
                    }
                })
                .collect(),
            strokes: g
                .strokes
                .iter()
                .map(|s| {
                    let delayed = s.plan.kind == StrokeKind::Delayed;
                    (s.motion.positions.as_slice(), delayed)
                })
                .collect(),
        })
        .collect();
    let metrics = &fit.set.metrics;
    let metrics = SheetMetrics {
        ascender: metrics.ascender,
        descender: metrics.descender,
        units_per_em: fit.set.units_per_em,
    };
    plan_sheet(&fit.set.name, &metrics, &glyphs)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use ductus_font::{Metrics, PenStroke, SourceFormat, SourceGlyph};
    use ductus_plan::{FitOptions, fit_glyph, fit_source};
    use kurbo::{BezPath, Vec2};

    use ductus_font::GlyphSource;
    use ductus_render::sheet::CELL;
    use ductus_render::text::fixed;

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
        assert_eq!(fixed(-0.0001, 3), "0.000");
        assert_eq!(fixed(-1.5, 3), "-1.500");
    }
}
