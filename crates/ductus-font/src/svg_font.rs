//! SVG 1.1 fonts: `<font>`, `<font-face>`, `<glyph>` (the Hershey Text and EMS single-line
//! fonts).
//!
//! # What is read
//!
//! - The first `<font>` element: its `horiz-adv-x` is the default advance, its `id` the name
//!   when `<font-face>` has no `font-family`.
//! - `<font-face>`: `font-family`, `units-per-em` (default 1000, as in SVG 1.1), `ascent`,
//!   `descent` (either sign: the descender is −|descent|). Missing ascent/descent are measured
//!   as the top/bottom of the glyphs.
//! - x-height and cap height are measured as the top of the glyphs `x` and `H` when the font has
//!   them, and taken from `x-height` / `cap-height` otherwise: the Hershey Text and EMS fonts
//!   all declare the same template values (cap height 500, x-height 300) whatever the design
//!   (Hershey Sans 1 `H` reaches 662, its `x` 441).
//! - Every `<glyph>` whose `unicode` is one character (entities are resolved by the XML
//!   parser): `glyph-name`, `horiz-adv-x` (falling back to the font's), and the path `d`, split
//!   into one pen path per subpath. Glyphs whose `unicode` has several characters (ligatures)
//!   or none are skipped; when two glyphs map the same character the first wins, as in SVG 1.1
//!   glyph selection. `<missing-glyph>` is ignored.
//! - `<hkern>` with one-character `u1` and `u2` gives kerning −k (SVG kerning narrows the pair
//!   by k); lists, ranges and glyph-name kerning (`g1`, `g2`) are not read.
//! - The licence is the text of `<metadata>`, trimmed, when present.
//!
//! SVG font glyphs are already in the font coordinate system (y up, baseline at 0), so the
//! paths are not transformed.
//!
//! ```
//! let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><defs>
//!   <font id="Demo" horiz-adv-x="500"><font-face units-per-em="1000" ascent="800" descent="-200"/>
//!     <glyph unicode="l" d="M 100 0 L 100 700"/>
//!     <glyph unicode="=" horiz-adv-x="600" d="M 50 200 L 550 200 M 50 400 L 550 400"/>
//!   </font></defs></svg>"#;
//! let font = ductus_font::svg_font::read(svg)?;
//! assert_eq!(font.glyph('l').unwrap().advance, 500.0);
//! assert_eq!(font.glyph('=').unwrap().paths.len(), 2);
//! # Ok::<(), ductus_font::Error>(())
//! ```

use std::collections::BTreeMap;

use kurbo::{BezPath, PathEl, Shape};
use roxmltree::{Document, Node, ParsingOptions};

use crate::{
    Error, GlyphSource, MAX_GLYPHS, MAX_SOURCE_BYTES, Metrics, Result, SourceFormat, SourceGlyph,
};

/// The SVG namespace; elements without a namespace are accepted too.
pub(crate) const SVG_NS: &str = "http://www.w3.org/2000/svg";

/// Units per em when `<font-face>` does not say (the SVG 1.1 default).
pub const DEFAULT_UNITS_PER_EM: f64 = 1000.0;

/// Most XML nodes parsed from one file: the largest SVG fonts in use have a few thousand glyphs
/// (a node or two each); this bounds memory on hostile input.
pub(crate) const MAX_XML_NODES: u32 = 1_000_000;

/// Reads an SVG 1.1 font.
///
/// Errors: [`Error::SvgFont`] for text that is not XML, has no `<font>`, or has unreadable
/// numbers; [`Error::Path`] (naming the glyph) for bad or non-finite path data;
/// [`Error::NoGlyphs`] when no glyph maps a single character; [`Error::TooLarge`] beyond
/// [`MAX_SOURCE_BYTES`] or [`MAX_GLYPHS`].
pub fn read(text: &str) -> Result<GlyphSource> {
    let doc = parse_xml(text).map_err(|reason| Error::SvgFont { reason })?;
    let font = doc
        .descendants()
        .find(|n| is_svg(n, "font"))
        .ok_or_else(|| Error::SvgFont {
            reason: "there is no <font> element".to_owned(),
        })?;
    let face = font.children().find(|n| is_svg(n, "font-face"));
    let default_advance = number(font, "horiz-adv-x")?;
    let (glyphs, skipped) = glyphs(font, default_advance)?;
    if glyphs.is_empty() {
        return Err(Error::NoGlyphs {
            reason: format!(
                "the SVG font has no <glyph> mapping a single character ({skipped} skipped)"
            ),
        });
    }
    let metrics = metrics(face, &glyphs)?;
    let name = face
        .and_then(|f| f.attribute("font-family"))
        .or_else(|| font.attribute("id"))
        .unwrap_or("SVG font")
        .to_owned();
    let kerning = kerning(font)?;
    let licence = doc
        .descendants()
        .find(|n| is_svg(n, "metadata"))
        .map(all_text)
        .filter(|t| !t.is_empty());
    Ok(GlyphSource {
        name,
        format: SourceFormat::SvgFont,
        licence,
        metrics,
        glyphs,
        kerning,
        filled: false,
    })
}

/// Most bytes the internal entities of a document may expand to, over all their references.
/// Editors declare a few short ones (Illustrator's namespace entities); a document whose
/// entities expand past this (a 50 kB entity referenced 50 000 times is 2.5 GB) is refused
/// before it is parsed, since the parser would build every expansion.
pub const MAX_ENTITY_EXPANSION: usize = 16 << 20;

/// Parses XML with a DTD allowed (the fonts carry the SVG 1.1 DOCTYPE), a node limit and a
/// limit on what its entities expand to ([`MAX_ENTITY_EXPANSION`]).
pub(crate) fn parse_xml(text: &str) -> std::result::Result<Document<'_>, String> {
    if text.len() > MAX_SOURCE_BYTES {
        return Err(format!(
            "the file has {} bytes, more than the limit of {MAX_SOURCE_BYTES}",
            text.len()
        ));
    }
    let expanded = entity_expansion(text);
    if expanded > MAX_ENTITY_EXPANSION {
        return Err(format!(
            "its entities expand to {expanded} bytes or more, beyond the limit of \
             {MAX_ENTITY_EXPANSION} (MAX_ENTITY_EXPANSION)"
        ));
    }
    let options = ParsingOptions {
        allow_dtd: true,
        nodes_limit: MAX_XML_NODES,
        ..ParsingOptions::default()
    };
    Document::parse_with_options(text, options).map_err(|e| format!("not well-formed XML: {e}"))
}

/// How many bytes the references to the internal general entities of `text` expand to, in
/// all (saturating): the entities declared in its DOCTYPE's internal subset, each expanded with
/// the entities it refers to, times how often the document refers to each. 0 without
/// entities. Parameter and external entities are not counted (the parser expands neither).
fn entity_expansion(text: &str) -> usize {
    let Some(start) = text.find("<!DOCTYPE") else {
        return 0;
    };
    let Some(open) = text[start..].find('[').map(|i| start + i) else {
        return 0;
    };
    let Some(close) = text[open..].find("]>").map(|i| open + i) else {
        return 0;
    };
    let subset = &text[open + 1..close];
    // name → its value, as declared.
    let mut values: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
    let mut rest = subset;
    while let Some(i) = rest.find("<!ENTITY") {
        rest = rest[i + "<!ENTITY".len()..].trim_start();
        if rest.starts_with('%') {
            continue;
        }
        let name_end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let name = &rest[..name_end];
        let after = rest[name_end..].trim_start();
        let Some(quote) = after.chars().next().filter(|q| *q == '"' || *q == '\'') else {
            continue;
        };
        if let Some(end) = after[1..].find(quote) {
            values.entry(name).or_insert(&after[1..1 + end]);
        }
    }
    if values.is_empty() {
        return 0;
    }
    // The expanded length of each entity, its references expanded (a loop counts as
    // unbounded: the parser refuses it anyway).
    fn length<'a>(
        name: &'a str,
        values: &std::collections::HashMap<&'a str, &'a str>,
        lengths: &mut std::collections::HashMap<&'a str, usize>,
        depth: usize,
    ) -> usize {
        if let Some(&n) = lengths.get(name) {
            return n;
        }
        let Some(value) = values.get(name) else {
            return 0;
        };
        if depth > 16 {
            return usize::MAX;
        }
        let mut total = 0usize;
        for (reference, plain) in references(value) {
            total = total.saturating_add(plain);
            if let Some(r) = reference {
                total = total.saturating_add(length(r, values, lengths, depth + 1));
            }
        }
        lengths.insert(name, total);
        total
    }
    let mut lengths = std::collections::HashMap::new();
    let mut total = 0usize;
    for (reference, _) in references(&text[close..]) {
        if let Some(r) = reference {
            total = total.saturating_add(length(r, &values, &mut lengths, 0));
        }
    }
    total
}

/// The entity references `&name;` of `text`, each with the length of the plain text before it
/// (and a last item of the plain text after the last reference, without one).
fn references(text: &str) -> impl Iterator<Item = (Option<&str>, usize)> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let text = rest?;
        let Some(amp) = text.find('&') else {
            rest = None;
            return Some((None, text.len()));
        };
        let after = &text[amp + 1..];
        let name_end = after
            .find(|c: char| c == ';' || c == '&' || c.is_whitespace() || c == '<')
            .unwrap_or(after.len());
        if after[name_end..].starts_with(';') && !after.starts_with('#') {
            rest = Some(&after[name_end + 1..]);
            Some((Some(&after[..name_end]), amp))
        } else {
            rest = Some(after);
            Some((None, amp + 1))
        }
    })
}

/// Whether `node` is the SVG element `name` (in the SVG namespace or in none).
pub(crate) fn is_svg(node: &Node<'_, '_>, name: &str) -> bool {
    node.is_element()
        && node.tag_name().name() == name
        && node.tag_name().namespace().is_none_or(|ns| ns == SVG_NS)
}

/// The text of a node and its descendants, trimmed.
fn all_text(node: Node<'_, '_>) -> String {
    let text: String = node
        .descendants()
        .filter(Node::is_text)
        .filter_map(|n| n.text())
        .collect();
    text.trim().to_owned()
}

/// A finite number attribute, if present.
fn number(node: Node<'_, '_>, attribute: &str) -> Result<Option<f64>> {
    number_attribute(node, attribute, |reason| Error::SvgFont { reason })
}

/// The value of `node`'s `attribute` as a finite number, `None` without the attribute; any other
/// value is the error `error` makes of the reason (the SVG font's or the drawing's).
pub(crate) fn number_attribute(
    node: Node<'_, '_>,
    attribute: &str,
    error: fn(String) -> Error,
) -> Result<Option<f64>> {
    let Some(value) = node.attribute(attribute) else {
        return Ok(None);
    };
    match value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(error(format!(
            "<{}> attribute {attribute}=\"{value}\" is not a finite number",
            node.tag_name().name()
        ))),
    }
}

/// The single character of a `unicode` (or `u1`/`u2`) value, if it is one character.
fn single_char(value: &str) -> Option<char> {
    let mut chars = value.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) => Some(c),
        _ => None,
    }
}

/// The glyphs by character, and the number of glyphs skipped (ligatures, no `unicode`).
fn glyphs(
    font: Node<'_, '_>,
    default_advance: Option<f64>,
) -> Result<(BTreeMap<char, SourceGlyph>, usize)> {
    let mut glyphs = BTreeMap::new();
    let mut skipped = 0;
    for node in font.children().filter(|n| is_svg(n, "glyph")) {
        let Some(c) = node.attribute("unicode").and_then(single_char) else {
            skipped += 1;
            continue;
        };
        if glyphs.contains_key(&c) {
            continue;
        }
        if glyphs.len() >= MAX_GLYPHS {
            return Err(Error::TooLarge {
                what: "the number of SVG font glyphs".to_owned(),
                limit: MAX_GLYPHS,
            });
        }
        let name = node.attribute("glyph-name").map(str::to_owned);
        let label = name.clone().unwrap_or_else(|| format!("{c:?}"));
        let advance = number(node, "horiz-adv-x")?
            .or(default_advance)
            .ok_or_else(|| Error::Path {
                glyph: label.clone(),
                reason: "no horiz-adv-x on the glyph or the font".to_owned(),
            })?;
        let paths = match node.attribute("d") {
            Some(d) => pen_paths(d).map_err(|reason| Error::Path {
                glyph: label,
                reason,
            })?,
            None => Vec::new(),
        };
        glyphs.insert(
            c,
            SourceGlyph {
                name,
                advance,
                paths,
            },
        );
    }
    Ok((glyphs, skipped))
}

/// Parses SVG path data into pen paths, one per subpath, all coordinates finite and in range.
pub(crate) fn pen_paths(d: &str) -> std::result::Result<Vec<BezPath>, String> {
    if let Some((at, c)) = d
        .char_indices()
        .find(|(_, c)| !(c.is_ascii_alphanumeric() || " \t\r\n\x0c,.+-".contains(*c)))
    {
        return Err(format!(
            "unexpected character {c:?} at byte {at} of the path data"
        ));
    }
    let path = BezPath::from_svg(d).map_err(|e| format!("bad path data: {e}"))?;
    if !is_in_range(&path) {
        return Err(format!("the path data has {OUT_OF_RANGE}"));
    }
    Ok(split_subpaths(&path))
}

/// Whether every point of a path, control points included, is finite and within
/// ±[`crate::pen::MAX_COORDINATE`] (beyond, lengths and directions overflow and the pen would
/// drop the path without a word).
pub(crate) fn is_in_range(path: &BezPath) -> bool {
    let ok = |p: kurbo::Point| {
        let limit = crate::pen::MAX_COORDINATE;
        p.is_finite() && p.x.abs() <= limit && p.y.abs() <= limit
    };
    path.elements().iter().all(|el| match *el {
        PathEl::MoveTo(p) | PathEl::LineTo(p) => ok(p),
        PathEl::QuadTo(a, b) => ok(a) && ok(b),
        PathEl::CurveTo(a, b, c) => ok(a) && ok(b) && ok(c),
        PathEl::ClosePath => true,
    })
}

/// What [`is_in_range`] refuses, for messages.
pub(crate) const OUT_OF_RANGE: &str =
    "a coordinate that is not finite or beyond ±1e12 font units (MAX_COORDINATE)";

/// Splits a path into its subpaths, dropping those that draw nothing (a lone move).
pub(crate) fn split_subpaths(path: &BezPath) -> Vec<BezPath> {
    let mut paths = Vec::new();
    let mut current = BezPath::new();
    let mut flush = |current: &mut BezPath| {
        if current.elements().len() > 1 {
            paths.push(std::mem::take(current));
        } else {
            current.truncate(0);
        }
    };
    for el in path.elements() {
        if matches!(el, PathEl::MoveTo(_)) {
            flush(&mut current);
        }
        current.push(*el);
        if matches!(el, PathEl::ClosePath) {
            flush(&mut current);
        }
    }
    flush(&mut current);
    paths
}

/// Vertical extent (bottom, top) of some glyphs' paths, if they have any.
fn extent<'a>(glyphs: impl IntoIterator<Item = &'a SourceGlyph>) -> Option<(f64, f64)> {
    glyphs
        .into_iter()
        .flat_map(|g| &g.paths)
        .map(Shape::bounding_box)
        .fold(None, |acc, r| match acc {
            None => Some((r.y0, r.y1)),
            Some((lo, hi)) => Some((f64::min(lo, r.y0), f64::max(hi, r.y1))),
        })
}

/// The metrics (see the module documentation).
fn metrics(face: Option<Node<'_, '_>>, glyphs: &BTreeMap<char, SourceGlyph>) -> Result<Metrics> {
    let declared = |attribute: &str| match face {
        Some(f) => number(f, attribute),
        None => Ok(None),
    };
    let units_per_em = declared("units-per-em")?.unwrap_or(DEFAULT_UNITS_PER_EM);
    if units_per_em <= 0.0 {
        return Err(Error::SvgFont {
            reason: format!("units-per-em {units_per_em} is not positive"),
        });
    }
    let (bottom, top) = extent(glyphs.values()).unwrap_or((0.0, 0.0));
    let top_of = |c: char| glyphs.get(&c).and_then(|g| extent([g])).map(|(_, hi)| hi);
    Ok(Metrics {
        units_per_em,
        ascender: declared("ascent")?.unwrap_or(top),
        descender: declared("descent")?.map_or(bottom, |d| -d.abs()),
        x_height: top_of('x').or(declared("x-height")?),
        cap_height: top_of('H').or(declared("cap-height")?),
    })
}

/// Single-character pair kerning from `<hkern>`.
fn kerning(font: Node<'_, '_>) -> Result<BTreeMap<(char, char), f64>> {
    let mut kerning = BTreeMap::new();
    for node in font.children().filter(|n| is_svg(n, "hkern")) {
        let (Some(left), Some(right), Some(k)) = (
            node.attribute("u1").and_then(single_char),
            node.attribute("u2").and_then(single_char),
            number(node, "k")?,
        ) else {
            continue;
        };
        kerning.entry((left, right)).or_insert(-k);
    }
    Ok(kerning)
}

#[cfg(test)]
mod tests;
