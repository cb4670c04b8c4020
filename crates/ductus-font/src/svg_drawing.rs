//! SVG drawings: an alphabet drawn by hand (in Inkscape or any editor), one path per pen
//! stroke.
//!
//! The geometry comes from usvg, so every shape (`path`, `line`, `polyline`, `rect`, `circle`,
//! …), `use` and transform is resolved. Each subpath of each shape is one pen stroke, in the
//! order and direction it was drawn. Text, images, elements usvg does not render (inside
//! `<defs>`, `display="none"`) and invisible paths (`visibility="hidden"`, or neither fill nor
//! stroke) are ignored.
//!
//! # Which glyph a path belongs to
//!
//! A path belongs to the glyph named by the nearest element, itself or an ancestor, that names
//! one. An element names a glyph when
//!
//! 1. it is an Inkscape layer (`<g inkscape:groupmode="layer">`) whose `inkscape:label` is a
//!    glyph name, or
//! 2. its `id` is a glyph name.
//!
//! A glyph name is one character (`a`), `glyph-` and one character (`glyph-a`), or `u` and four
//! to six hexadecimal digits (`u0061`). Layer labels such as "Layer 1" and ids such as `path12`
//! are not names. Every drawn path must belong to a glyph: otherwise the reader fails and lists
//! the ids of the unnamed paths. Several elements naming the same character add up to one glyph.
//!
//! usvg drops the Inkscape attributes but keeps the ids of groups and paths, so the names are
//! read with roxmltree from the same text and matched to usvg's nodes by id; a layer without an
//! id still names the paths inside it as long as they have ids (Inkscape always writes both).
//!
//! # Coordinates
//!
//! All lengths are in the drawing's user units (the `viewBox` units, or px without a viewBox),
//! whatever its `width` and `height`. SVG y grows downwards: the reader flips it, y' = b − y,
//! with the baseline b taken from, in order:
//!
//! 1. a `data-baseline` attribute on the element that names the glyph (for alphabets laid out
//!    in rows),
//! 2. a `data-baseline` attribute on the root `<svg>`,
//! 3. a guide: the element with `id="baseline"` (a horizontal `<line>` or path; its mid-height
//!    is taken; it is not part of any glyph),
//! 4. by convention, the lowest point of the letters without descenders or overshoot below the
//!    line (`a b d e f h i k l m n r s t u v w x z`, capitals other than `J Q`, digits) that are
//!    drawn, else the lowest point of all glyphs.
//!
//! Each glyph is shifted so that its left edge lies one side bearing right of x = 0; its
//! advance is a `data-advance` attribute on the naming element, or its width plus two side
//! bearings. The side bearing is the root's `data-side-bearing`, else
//! [`DEFAULT_SIDE_BEARING_EM`] of an em. Units per em are the root's `data-units-per-em`, else
//! the viewBox height. The ascender and descender are the highest and lowest points of all
//! glyphs, x-height and cap height the tops of `x` and `H` when drawn. The name is the root's
//! `<title>`, else "SVG drawing"; the licence the text of a Dublin Core `<dc:rights>`, if any.
//!
//! ```
//! let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"
//!   data-baseline="80" data-units-per-em="100">
//!   <g id="l" transform="translate(10 0)"><path d="M 0 10 L 0 80"/></g>
//! </svg>"#;
//! let font = ductus_font::svg_drawing::read(svg)?;
//! let l = font.glyph('l').unwrap();
//! assert_eq!(l.paths.len(), 1);
//! assert_eq!(l.advance, 10.0); // width 0 + 2 × 0.05 em
//! # Ok::<(), ductus_font::Error>(())
//! ```

use std::collections::{BTreeMap, HashMap};

use kurbo::{Affine, BezPath, Point, Rect, Shape};
use roxmltree::{Document, Node as XmlNode};

use crate::svg_font::{
    OUT_OF_RANGE, is_in_range, is_svg, number_attribute, parse_xml, split_subpaths,
};
use crate::{Error, GlyphSource, MAX_GLYPHS, Metrics, Result, SourceFormat, SourceGlyph};

/// The side bearing (each side of a glyph) when the drawing does not give one, in ems.
pub const DEFAULT_SIDE_BEARING_EM: f64 = 0.05;

/// The id of the baseline guide.
pub const BASELINE_ID: &str = "baseline";

/// The Inkscape namespace (layers and their labels).
const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

/// The Dublin Core namespace (`dc:rights`).
const DC_NS: &str = "http://purl.org/dc/elements/1.1/";

/// Letters that sit on the baseline without descending or overshooting: the convention for
/// the baseline when the drawing gives none.
const FLAT_BOTTOMED: &str = "abdefhiklmnrstuvwxzABCDEFGHIKLMNPRTUVWXYZ0123456789";

/// Most unnamed path ids listed in an error: enough to find them, short enough to read.
const MAX_LISTED_IDS: usize = 10;

/// Reads an SVG drawing into glyphs (see the module documentation for the rules).
///
/// Errors: [`Error::Svg`] when the text is not an SVG document, has no paths, has paths that no
/// element names, or has unreadable `data-*` numbers; [`Error::Path`] for non-finite geometry;
/// [`Error::TooLarge`] beyond [`MAX_GLYPHS`] glyphs.
pub fn read(text: &str) -> Result<GlyphSource> {
    let svg_err = |reason: String| Error::Svg { reason };
    let doc = parse_xml(text).map_err(svg_err)?;
    let root = doc.root_element();
    if !is_svg(&root, "svg") {
        return Err(svg_err(format!(
            "the root element is <{}>, not <svg>",
            root.tag_name().name()
        )));
    }
    let tree = usvg::Tree::from_xmltree(&doc, &usvg::Options::default())
        .map_err(|e| svg_err(format!("usvg cannot read it: {e}")))?;
    let to_user = view_box_transform(root, tree.size())?.inverse();
    let names = glyph_names(&doc)?;
    let mut drawn = Drawn::default();
    collect(tree.root(), None, to_user, &names, &mut drawn)?;
    if drawn.paths == 0 {
        return Err(svg_err("the drawing has no paths".to_owned()));
    }
    if !drawn.unnamed.is_empty() {
        return Err(svg_err(unnamed_message(&drawn.unnamed)));
    }
    let settings = Settings::from_root(root, tree.size())?;
    let default_baseline = settings
        .baseline
        .or(drawn.baseline_guide.map(|r| r.center().y))
        .unwrap_or_else(|| conventional_baseline(&drawn.glyphs));
    let mut glyphs = BTreeMap::new();
    for (c, raw) in drawn.glyphs {
        let baseline = raw.name.baseline.unwrap_or(default_baseline);
        glyphs.insert(c, raw.place(baseline, settings.side_bearing));
    }
    let metrics = metrics(settings.units_per_em, &glyphs);
    Ok(GlyphSource {
        name: title(root).unwrap_or_else(|| "SVG drawing".to_owned()),
        format: SourceFormat::SvgDrawing,
        licence: rights(&doc),
        metrics,
        glyphs,
        kerning: BTreeMap::new(),
        filled: false,
    })
}

/// What an element that names a glyph says about it.
#[derive(Clone, Debug, PartialEq)]
struct GlyphName {
    /// The character.
    c: char,
    /// The label or id it was read from.
    label: String,
    /// Its `data-advance`, in user units.
    advance: Option<f64>,
    /// Its `data-baseline`, in user units (y down).
    baseline: Option<f64>,
}

/// A glyph as drawn: user units, y down, not yet placed.
#[derive(Debug)]
struct RawGlyph {
    /// The first element that named it.
    name: GlyphName,
    /// Its pen paths.
    paths: Vec<BezPath>,
}

/// Everything collected from the usvg tree.
#[derive(Debug, Default)]
struct Drawn {
    /// Glyphs by character.
    glyphs: BTreeMap<char, RawGlyph>,
    /// The bounding box of the baseline guide, if drawn.
    baseline_guide: Option<Rect>,
    /// Ids of paths no element names (empty for paths without id).
    unnamed: Vec<String>,
    /// Paths seen (named or not, guide excluded).
    paths: usize,
}

/// The settings on the root `<svg>`.
#[derive(Debug)]
struct Settings {
    /// Units per em.
    units_per_em: f64,
    /// The side bearing, user units.
    side_bearing: f64,
    /// The root `data-baseline`.
    baseline: Option<f64>,
}

impl Settings {
    /// Reads the `data-*` settings of the root, with their defaults.
    fn from_root(root: XmlNode<'_, '_>, size: usvg::Size) -> Result<Self> {
        let view_box_height = view_box(root)?.map_or(f64::from(size.height()), |r| r.height());
        let units_per_em = number(root, "data-units-per-em")?.unwrap_or(view_box_height);
        if units_per_em <= 0.0 {
            return Err(Error::Svg {
                reason: format!("units per em {units_per_em} is not positive"),
            });
        }
        let side_bearing =
            number(root, "data-side-bearing")?.unwrap_or(DEFAULT_SIDE_BEARING_EM * units_per_em);
        Ok(Self {
            units_per_em,
            side_bearing,
            baseline: number(root, "data-baseline")?,
        })
    }
}

impl RawGlyph {
    /// Flips y about `baseline` and shifts x so the left edge is `side_bearing` right of 0.
    fn place(self, baseline: f64, side_bearing: f64) -> SourceGlyph {
        let bbox = self
            .paths
            .iter()
            .map(Shape::bounding_box)
            .reduce(|a, b| a.union(b));
        let (left, width) = bbox.map_or((0.0, 0.0), |r| (r.x0, r.width()));
        let placement = Affine::new([1.0, 0.0, 0.0, -1.0, side_bearing - left, baseline]);
        let paths = self
            .paths
            .into_iter()
            .map(|mut p| {
                p.apply_affine(placement);
                p
            })
            .collect();
        SourceGlyph {
            name: Some(self.name.label),
            advance: self.name.advance.unwrap_or(width + 2.0 * side_bearing),
            paths,
        }
    }
}

/// A finite number attribute, if present.
fn number(node: XmlNode<'_, '_>, attribute: &str) -> Result<Option<f64>> {
    number_attribute(node, attribute, |reason| Error::Svg { reason })
}

/// The glyph character a label or id names, by the rules of the module documentation.
fn glyph_char(name: &str) -> Option<char> {
    let one = |s: &str| {
        let mut chars = s.chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) => Some(c),
            _ => None,
        }
    };
    if let Some(c) = one(name) {
        return Some(c);
    }
    if let Some(rest) = name.strip_prefix("glyph-") {
        return one(rest);
    }
    let hex = name.strip_prefix('u')?;
    if (4..=6).contains(&hex.len()) && hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return u32::from_str_radix(hex, 16).ok().and_then(char::from_u32);
    }
    None
}

/// The glyph an element names itself, if any.
fn own_name(node: XmlNode<'_, '_>) -> Result<Option<GlyphName>> {
    if !node.is_element() {
        return Ok(None);
    }
    let is_layer = node.attribute((INKSCAPE_NS, "groupmode")) == Some("layer");
    let label = is_layer
        .then(|| node.attribute((INKSCAPE_NS, "label")))
        .flatten()
        .filter(|l| glyph_char(l).is_some());
    let Some(label) = label.or_else(|| node.attribute("id").filter(|i| glyph_char(i).is_some()))
    else {
        return Ok(None);
    };
    let Some(c) = glyph_char(label) else {
        return Ok(None);
    };
    Ok(Some(GlyphName {
        c,
        label: label.to_owned(),
        advance: number(node, "data-advance")?,
        baseline: number(node, "data-baseline")?,
    }))
}

/// For every element with an id, the glyph named by it or its nearest naming ancestor.
fn glyph_names(doc: &Document<'_>) -> Result<HashMap<String, GlyphName>> {
    let mut names = HashMap::new();
    for node in doc.descendants().filter(XmlNode::is_element) {
        let Some(id) = node.attribute("id").filter(|id| !id.is_empty()) else {
            continue;
        };
        let mut found = None;
        for ancestor in node.ancestors() {
            if let Some(name) = own_name(ancestor)? {
                found = Some(name);
                break;
            }
        }
        if let Some(name) = found {
            names.entry(id.to_owned()).or_insert(name);
        }
    }
    Ok(names)
}

/// The root's viewBox, if it has a valid one.
fn view_box(root: XmlNode<'_, '_>) -> Result<Option<Rect>> {
    let Some(value) = root.attribute("viewBox") else {
        return Ok(None);
    };
    let numbers: Vec<f64> = value
        .split(|c: char| c.is_ascii_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(str::parse)
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| Error::Svg {
            reason: format!("viewBox \"{value}\" is not four numbers"),
        })?;
    match numbers[..] {
        [x, y, w, h] if w > 0.0 && h > 0.0 && [x, y, w, h].iter().all(|v| v.is_finite()) => {
            Ok(Some(Rect::new(x, y, x + w, y + h)))
        }
        _ => Err(Error::Svg {
            reason: format!("viewBox \"{value}\" is not four finite numbers with a positive size"),
        }),
    }
}

/// The mapping usvg applies from user units to its canvas (viewBox and preserveAspectRatio),
/// so that the reader can undo it.
fn view_box_transform(root: XmlNode<'_, '_>, size: usvg::Size) -> Result<Affine> {
    let Some(vb) = view_box(root)? else {
        return Ok(Affine::IDENTITY);
    };
    let (width, height) = (f64::from(size.width()), f64::from(size.height()));
    let (sx, sy) = (width / vb.width(), height / vb.height());
    let aspect = root.attribute("preserveAspectRatio").unwrap_or("xMidYMid");
    let mut words = aspect.split_ascii_whitespace().filter(|w| *w != "defer");
    let align = words.next().unwrap_or("xMidYMid");
    if align == "none" {
        return Ok(Affine::new([sx, 0.0, 0.0, sy, -vb.x0 * sx, -vb.y0 * sy]));
    }
    let scale = if words.next() == Some("slice") {
        sx.max(sy)
    } else {
        sx.min(sy)
    };
    let offset = |key: &str, room: f64| {
        if align.contains(&format!("{key}Min")) {
            0.0
        } else if align.contains(&format!("{key}Max")) {
            room
        } else {
            room / 2.0
        }
    };
    let tx = offset("x", width - vb.width() * scale) - vb.x0 * scale;
    let ty = offset("Y", height - vb.height() * scale) - vb.y0 * scale;
    Ok(Affine::new([scale, 0.0, 0.0, scale, tx, ty]))
}

/// A tiny-skia transform as a kurbo affine map.
fn affine(t: usvg::Transform) -> Affine {
    Affine::new([t.sx, t.ky, t.kx, t.sy, t.tx, t.ty].map(f64::from))
}

/// A tiny-skia path as a kurbo path.
fn to_kurbo(path: &usvg::tiny_skia_path::Path) -> BezPath {
    use usvg::tiny_skia_path::PathSegment;
    let p = |p: usvg::tiny_skia_path::Point| Point::new(f64::from(p.x), f64::from(p.y));
    let mut out = BezPath::new();
    for segment in path.segments() {
        match segment {
            PathSegment::MoveTo(a) => out.move_to(p(a)),
            PathSegment::LineTo(a) => out.line_to(p(a)),
            PathSegment::QuadTo(a, b) => out.quad_to(p(a), p(b)),
            PathSegment::CubicTo(a, b, c) => out.curve_to(p(a), p(b), p(c)),
            PathSegment::Close => out.close_path(),
        }
    }
    out
}

/// Walks the usvg tree, sorting paths (in user units) into glyphs.
fn collect(
    group: &usvg::Group,
    inherited: Option<&GlyphName>,
    to_user: Affine,
    names: &HashMap<String, GlyphName>,
    drawn: &mut Drawn,
) -> Result<()> {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => {
                if g.id() == BASELINE_ID {
                    drawn.baseline_guide = guide_bbox(g, to_user).or(drawn.baseline_guide);
                    continue;
                }
                let name = names.get(g.id()).or(inherited);
                collect(g, name, to_user, names, drawn)?;
            }
            // Hidden paths (`visibility="hidden"`, or neither fill nor stroke) are not strokes.
            usvg::Node::Path(path) if !path.is_visible() => {}
            usvg::Node::Path(path) => {
                let mut geometry = to_kurbo(path.data());
                geometry.apply_affine(to_user * affine(path.abs_transform()));
                if path.id() == BASELINE_ID {
                    drawn.baseline_guide = Some(geometry.bounding_box());
                    continue;
                }
                drawn.paths += 1;
                let Some(name) = names.get(path.id()).or(inherited) else {
                    drawn.unnamed.push(path.id().to_owned());
                    continue;
                };
                add_path(name, geometry, drawn)?;
            }
            usvg::Node::Image(_) | usvg::Node::Text(_) => {}
        }
    }
    Ok(())
}

/// The bounding box of a guide drawn as a group, in user units.
fn guide_bbox(group: &usvg::Group, to_user: Affine) -> Option<Rect> {
    let bbox = group.abs_bounding_box()?;
    let r = Rect::new(
        f64::from(bbox.left()),
        f64::from(bbox.top()),
        f64::from(bbox.right()),
        f64::from(bbox.bottom()),
    );
    Some(to_user.transform_rect_bbox(r))
}

/// Adds one drawn path to its glyph.
fn add_path(name: &GlyphName, geometry: BezPath, drawn: &mut Drawn) -> Result<()> {
    if !is_in_range(&geometry) {
        return Err(Error::Path {
            glyph: name.label.clone(),
            reason: format!("the path has {OUT_OF_RANGE}"),
        });
    }
    if !drawn.glyphs.contains_key(&name.c) && drawn.glyphs.len() >= MAX_GLYPHS {
        return Err(Error::TooLarge {
            what: "the number of drawn glyphs".to_owned(),
            limit: MAX_GLYPHS,
        });
    }
    let glyph = drawn.glyphs.entry(name.c).or_insert_with(|| RawGlyph {
        name: name.clone(),
        paths: Vec::new(),
    });
    glyph.paths.extend(split_subpaths(&geometry));
    Ok(())
}

/// The error message for paths no element names.
fn unnamed_message(ids: &[String]) -> String {
    let listed: Vec<String> = ids
        .iter()
        .take(MAX_LISTED_IDS)
        .map(|id| {
            if id.is_empty() {
                "(a path without id)".to_owned()
            } else {
                format!("`{id}`")
            }
        })
        .collect();
    let more = ids.len().saturating_sub(MAX_LISTED_IDS);
    format!(
        "{} path(s) belong to no glyph: {}{}; name a glyph with an Inkscape layer label or an id \
         such as `a`, `glyph-a` or `u0061` on the path or a group around it",
        ids.len(),
        listed.join(", "),
        if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        }
    )
}

/// The lowest point (largest y) of the flat-bottomed letters drawn, else of all glyphs.
fn conventional_baseline(glyphs: &BTreeMap<char, RawGlyph>) -> f64 {
    let bottom = |g: &RawGlyph| g.paths.iter().map(|p| p.bounding_box().y1).reduce(f64::max);
    let flat = glyphs
        .iter()
        .filter(|(c, _)| FLAT_BOTTOMED.contains(**c))
        .filter_map(|(_, g)| bottom(g))
        .reduce(f64::max);
    flat.or_else(|| glyphs.values().filter_map(bottom).reduce(f64::max))
        .unwrap_or(0.0)
}

/// Metrics measured on the placed glyphs.
fn metrics(units_per_em: f64, glyphs: &BTreeMap<char, SourceGlyph>) -> Metrics {
    let bbox = |g: &SourceGlyph| {
        g.paths
            .iter()
            .map(Shape::bounding_box)
            .reduce(|a, b| a.union(b))
    };
    let all = glyphs.values().filter_map(bbox).reduce(|a, b| a.union(b));
    let top = |c: char| glyphs.get(&c).and_then(bbox).map(|r| r.y1);
    Metrics {
        units_per_em,
        ascender: all.map_or(0.0, |r| r.y1),
        descender: all.map_or(0.0, |r| r.y0.min(0.0)),
        x_height: top('x'),
        cap_height: top('H'),
    }
}

/// The text of the root's `<title>`, if any.
fn title(root: XmlNode<'_, '_>) -> Option<String> {
    root.children()
        .find(|n| is_svg(n, "title"))
        .and_then(|n| n.text())
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(str::to_owned)
}

/// The text of a Dublin Core `<dc:rights>`, if any.
fn rights(doc: &Document<'_>) -> Option<String> {
    let node = doc.descendants().find(|n| {
        n.is_element() && n.tag_name().name() == "rights" && n.tag_name().namespace() == Some(DC_NS)
    })?;
    let text: String = node
        .descendants()
        .filter(XmlNode::is_text)
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join(" ");
    let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
    (!text.is_empty()).then_some(text)
}

#[cfg(test)]
mod tests;
