//! The sheet of a glyph set's motor plans (`ductus plan --preview`): one cell per glyph showing
//! its source paths (grey), its Gaussian targets as 1-σ ellipses with their means (blue) and the
//! regenerated mean movement (dark; delayed strokes dashed).
//!
//! The input is plain data in the set's font units (y up, the origin on the baseline): paths,
//! ellipses and points. The sheet is an SVG in millimetres with a matching viewBox; every glyph
//! fits its cell at one common scale, flipped to SVG's y down, and coordinates are printed with
//! [`DECIMALS`] decimals so that sheets diff cleanly.

use std::fmt::Write;

use kurbo::{BezPath, PathEl, Point, Rect, Shape};

use crate::text::{escape_xml as escape, fixed};

/// Side of one cell, mm.
pub const CELL: f64 = 25.0;
/// Most cells in a row.
pub const COLUMNS: usize = 10;
/// Space around the glyph inside its cell, mm.
const MARGIN: f64 = 1.5;
/// Height of the label band at the top of each cell, mm.
const LABEL_BAND: f64 = 3.5;
/// Decimals of every printed coordinate (µm resolution).
pub const DECIMALS: usize = 3;

/// What one cell shows, in font units (y up, the origin on the baseline).
#[derive(Clone, Debug)]
pub struct SheetGlyph<'a> {
    /// The character: the cell's label and its group's id (`glyph-006C`).
    pub c: char,
    /// Its advance.
    pub advance: f64,
    /// The source's paths.
    pub paths: &'a [BezPath],
    /// Its Gaussian targets, all strokes together.
    pub targets: Vec<SheetTarget>,
    /// Each stroke's mean movement, and whether the stroke is delayed (drawn dashed).
    pub strokes: Vec<(&'a [[f64; 2]], bool)>,
}

/// A Gaussian target as its 1-σ ellipse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SheetTarget {
    /// Its mean.
    pub mean: [f64; 2],
    /// Angle of the first axis from +x towards +y (font units, y up), radians.
    pub angle: f64,
    /// Semi-axes, along the angle and across it.
    pub axes: [f64; 2],
}

/// The set's vertical metrics, font units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SheetMetrics {
    /// Top of the tallest letters.
    pub ascender: f64,
    /// Bottom of the descenders (negative).
    pub descender: f64,
    /// The em, the scale of a set with nothing to draw.
    pub units_per_em: f64,
}

/// The sheet of `glyphs` as SVG text, titled after the set `name`, at one scale that fits every
/// glyph (at least `metrics`' ascender to descender) into its cell.
pub fn plan_sheet(name: &str, metrics: &SheetMetrics, glyphs: &[SheetGlyph<'_>]) -> String {
    let count = glyphs.len();
    let columns = count.clamp(1, COLUMNS);
    let rows = count.div_ceil(columns).max(1);
    let (width, height) = (columns as f64 * CELL, rows as f64 * CELL);

    // One scale for the whole sheet: the vertical extent of every glyph (at least ascender to
    // descender) and the widest glyph fit the inner cell.
    let mut top = metrics.ascender;
    let mut bottom = metrics.descender;
    let mut widest: f64 = 0.0;
    let mut boxes = Vec::with_capacity(count);
    for g in glyphs {
        let mut bbox: Option<Rect> = None;
        let mut add = |r: Rect| bbox = Some(bbox.map_or(r, |b| b.union(r)));
        for path in g.paths {
            add(path.bounding_box());
        }
        for (positions, _) in &g.strokes {
            for p in positions.iter() {
                add(Rect::from_points((p[0], p[1]), (p[0], p[1])));
            }
        }
        for t in &g.targets {
            add(Rect::from_points(
                (t.mean[0], t.mean[1]),
                (t.mean[0], t.mean[1]),
            ));
        }
        let advance = g.advance;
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
        scale = inner_h / metrics.units_per_em;
    }

    let mut svg = String::new();
    let _ = writeln!(svg, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}">"#,
        w = num(width),
        h = num(height)
    );
    let _ = writeln!(svg, "<title>{} — {} glyphs</title>", escape(name), count);
    let _ = writeln!(
        svg,
        r#"<rect x="0.000" y="0.000" width="{}" height="{}" fill="white"/>"#,
        num(width),
        num(height)
    );
    for (i, (g, (x0, x1))) in glyphs.iter().zip(&boxes).enumerate() {
        let cell_x = (i % columns) as f64 * CELL;
        let cell_y = (i / columns) as f64 * CELL;
        let left = cell_x + MARGIN + 0.5 * (inner_w - (x1 - x0) * scale);
        let base = cell_y + LABEL_BAND + MARGIN + top * scale;
        let at = |x: f64, y: f64| (left + (x - x0) * scale, base - y * scale);
        let _ = writeln!(svg, r#"<g id="glyph-{:04X}">"#, u32::from(g.c));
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
            escape(&cell_label(g.c))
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
        let paths = g.paths;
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
        let targets = &g.targets;
        if !targets.is_empty() {
            let _ = writeln!(
                svg,
                r##"<g fill="#4a90d9" fill-opacity="0.25" stroke="none">"##
            );
            for t in targets {
                let (cx, cy) = at(t.mean[0], t.mean[1]);
                let (theta, [a, b]) = (t.angle, t.axes);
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
            for t in targets {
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
            for (positions, delayed) in &g.strokes {
                let mut points = String::new();
                for p in positions.iter() {
                    let (x, y) = at(p[0], p[1]);
                    if !points.is_empty() {
                        points.push(' ');
                    }
                    let _ = write!(points, "{},{}", num(x), num(y));
                }
                let dash = if *delayed {
                    r#" stroke-dasharray="0.8 0.5""#
                } else {
                    ""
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

/// The label of a cell: the character, or its code point when it is not visible.
fn cell_label(c: char) -> String {
    if c.is_control() || c.is_whitespace() {
        format!("U+{:04X}", u32::from(c))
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
    use super::*;

    fn line(a: (f64, f64), b: (f64, f64)) -> BezPath {
        let mut p = BezPath::new();
        p.move_to(a);
        p.line_to(b);
        p
    }

    /// Two cells: one with a path, two targets and a stroke, one empty; the sheet parses, has
    /// one ellipse and mean per target, three decimals everywhere and no `-0.000`.
    #[test]
    fn cells_show_their_paths_targets_and_movements() {
        let paths = [line((100.0, 0.0), (100.0, 500.0))];
        let motion = [[100.0, 0.0], [100.0, 250.0], [101.0, 500.0]];
        let glyphs = [
            SheetGlyph {
                c: 'l',
                advance: 300.0,
                paths: &paths,
                targets: vec![
                    SheetTarget {
                        mean: [100.0, 250.0],
                        angle: 0.5,
                        axes: [30.0, 10.0],
                    },
                    SheetTarget {
                        mean: [100.0, 500.0],
                        angle: 0.0,
                        axes: [10.0, 10.0],
                    },
                ],
                strokes: vec![(&motion, false), (&motion[..1], true)],
            },
            SheetGlyph {
                c: '<',
                advance: 0.0,
                paths: &[],
                targets: vec![],
                strokes: vec![],
            },
        ];
        let metrics = SheetMetrics {
            ascender: 800.0,
            descender: -200.0,
            units_per_em: 1000.0,
        };
        let svg = plan_sheet("A & <b>", &metrics, &glyphs);
        let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
        assert_eq!(tree.size().width(), (2.0 * CELL * 96.0 / 25.4) as f32);
        assert_eq!(svg.matches("<ellipse ").count(), 2);
        assert_eq!(svg.matches("<circle ").count(), 2);
        assert_eq!(svg.matches("<polyline ").count(), 2);
        assert_eq!(svg.matches("stroke-dasharray").count(), 1);
        assert!(svg.contains("<title>A &amp; &lt;b&gt; — 2 glyphs</title>"));
        assert!(svg.contains("&lt;  U+003C"));
        // The rotation is the angle flipped to y down, in degrees.
        assert!(svg.contains(&format!(
            "rotate({} ",
            fixed(-0.5f64.to_degrees(), DECIMALS)
        )));
        assert!(!svg.contains("-0.000"));
        assert_eq!(fixed(-0.0001, DECIMALS), "0.000");
    }
}
