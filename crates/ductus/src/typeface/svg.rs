//! The pen's centerlines as SVG: the single-line SVG 1.1 font ([`svg_font`]) and the
//! OpenType-SVG drawing of each glyph of a [`FontPen::SingleLine`](super::FontPen::SingleLine)
//! font, both simplified within [`SVG_TOLERANCE`].

use ductus_plan::{GlyphSet, InkStroke};

use super::{FontOptions, LINE_WIDTH, UNITS_PER_EM, glyph_name, set_metrics, write_forms};
use crate::Result;

/// The path tolerance of the SVG font's centerlines, font units: half a unit.
pub const SVG_TOLERANCE: f64 = 0.5;

/// The single-line font of `set`: an SVG 1.1 font (`<font>`, `<font-face>`, `<glyph>`), the
/// format of Inkscape's Hershey Text extension and the EMS fonts, for plotters and engravers.
///
/// Each glyph's `d` is the pen's centerline (open subpaths, one per pen-down stroke, in font
/// units with y up, within [`SVG_TOLERANCE`]); the pen and weight do not apply. Form 0 of
/// each character carries its `unicode`; the other forms are glyphs named `a.alt1` … without
/// one, which readers that select glyphs by character skip (ours does). The source's kerning is
/// `<hkern>` between the characters; the licence goes into `<metadata>`.
pub fn svg_font(set: &GlyphSet, options: &FontOptions) -> Result<String> {
    use ductus_render::text::{escape_xml, fixed};
    let forms = write_forms(set, options, false)?;
    let m = set_metrics(set, forms.per_unit);
    let names = &forms.names;
    let number = |v: f64| fixed(v, 1);
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\">\n<metadata>\n");
    for text in [&names.copyright, &names.description, &names.licence]
        .into_iter()
        .flatten()
    {
        out.push_str(&escape_xml(text));
        out.push('\n');
    }
    out.push_str("</metadata>\n<defs>\n");
    out.push_str(&format!(
        "<font id=\"{}\" horiz-adv-x=\"{}\">\n<font-face font-family=\"{}\" \
         units-per-em=\"{UNITS_PER_EM}\" ascent=\"{}\" descent=\"{}\" x-height=\"{}\" \
         cap-height=\"{}\"/>\n<missing-glyph horiz-adv-x=\"{}\"/>\n",
        escape_xml(&names.postscript_name()),
        number(forms.space),
        escape_xml(&names.family),
        number(m.ascender),
        number(m.descender),
        number(m.x_height),
        number(m.cap_height),
        number(forms.space),
    ));
    out.push_str(&format!(
        "<glyph unicode=\" \" glyph-name=\"space\" horiz-adv-x=\"{}\"/>\n",
        number(forms.space)
    ));
    for (i, c) in forms.plain() {
        let advance = number(set.glyphs[&c].advance * forms.per_unit);
        for (j, variant) in forms.written.iter().enumerate() {
            let d = centerline(&variant[i], forms.per_mm);
            let unicode = if j == 0 {
                format!("unicode=\"{}\" ", escape_xml(&c.to_string()))
            } else {
                String::new()
            };
            out.push_str(&format!(
                "<glyph {unicode}glyph-name=\"{}\" horiz-adv-x=\"{advance}\" d=\"{d}\"/>\n",
                glyph_name(c, j)
            ));
        }
    }
    // The source's kerning: SVG kerning narrows a pair by `k`.
    let chars: Vec<char> = forms.plain().map(|(_, c)| c).collect();
    for &c in &chars {
        for (next, value) in &set.glyphs[&c].kerning {
            let k = -(value * forms.per_unit);
            if chars.contains(next) && fixed(k, 1) != "0.0" {
                out.push_str(&format!(
                    "<hkern u1=\"{}\" u2=\"{}\" k=\"{}\"/>\n",
                    escape_xml(&c.to_string()),
                    escape_xml(&next.to_string()),
                    number(k)
                ));
            }
        }
    }
    out.push_str("</font>\n</defs>\n</svg>\n");
    Ok(out)
}

/// The pen's path of `stroke` (mm on the page) in font units, simplified within
/// [`SVG_TOLERANCE`]; y is multiplied by `y` (−1: y up, as SVG fonts have it; 1: y down, as
/// OpenType-SVG).
fn simplified(stroke: &InkStroke, per_mm: f64, y: f64) -> Vec<[f64; 2]> {
    let points: Vec<[f64; 2]> = stroke
        .points
        .iter()
        .map(|&[px, py]| [px * per_mm, y * py * per_mm])
        .collect();
    ductus_render::svg::simplify(&points, SVG_TOLERANCE)
}

/// The pen's centerlines of `strokes` as the SVG font's path data: font units, y up, one
/// decimal, one subpath per stroke.
fn centerline(strokes: &[InkStroke], per_mm: f64) -> String {
    let number = |v: f64| ductus_render::text::fixed(v, 1);
    let mut d = String::new();
    for stroke in strokes {
        for (n, [px, py]) in simplified(stroke, per_mm, -1.0).iter().enumerate() {
            if !d.is_empty() {
                d.push(' ');
            }
            d.push_str(if n == 0 { "M " } else { "L " });
            d.push_str(&format!("{} {}", number(*px), number(*py)));
        }
    }
    d
}

/// The OpenType-SVG drawing of a single-line glyph: its centerlines (within [`SVG_TOLERANCE`],
/// then whole units), stroked in the text's colour with round ends and joins,
/// [`LINE_WIDTH`] × `weight` wide; nothing for a glyph without ink.
pub(super) fn single_line(strokes: &[InkStroke], per_mm: f64, weight: f64) -> String {
    // Whole units, y down; each subpath's first point absolute, then relative moves between
    // the rounded points (small numbers: half the bytes of absolute ones, and no drift).
    let mut d = String::new();
    for stroke in strokes {
        let mut last: Option<[i64; 2]> = None;
        let mut relative = false;
        for p in simplified(stroke, per_mm, 1.0) {
            let q = [p[0].round() as i64, p[1].round() as i64];
            match last {
                None => {
                    if !d.is_empty() {
                        d.push(' ');
                    }
                    d.push_str(&format!("M{} {}", q[0], q[1]));
                }
                Some(l) if l != q => {
                    let step = [q[0] - l[0], q[1] - l[1]];
                    // Coordinates after a moveto without a command would be absolute.
                    d.push_str(if relative { " " } else { "l" });
                    d.push_str(&format!("{} {}", step[0], step[1]));
                    relative = true;
                }
                Some(_) => {}
            }
            last = Some(q);
        }
    }
    if d.is_empty() {
        return String::new();
    }
    format!(
        "<path d=\"{d}\" fill=\"none\" stroke=\"currentColor\" stroke-width=\"{}\" \
         stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
        ductus_render::text::fixed(LINE_WIDTH * weight * per_mm, 1)
    )
}
