//! The targets of the readers: glyph sources (TrueType/OpenType, SVG font, SVG drawing, JHF)
//! through the source model into pen strokes, and glyph-set JSON.

use ductus::GlyphSet;
use ductus::font::{
    CenterlineOptions, GLYPH_WORK_LIMIT, GlyphSource, PenStroke, SourceFormat,
    default_centerline_options, glyph_strokes, pen_strokes, ttf,
};
use kurbo::{BezPath, PathEl, Point};

/// Most glyphs of one source turned into pen strokes per input: the readers read every glyph,
/// the pen strokes of a few show what they made of them.
const STROKED_GLYPHS: usize = 32;

/// Most glyphs of a filled font traced to their centerlines per input.
const TRACED_GLYPHS: usize = 2;

/// The centerline work limit of the fuzz targets: a fiftieth of [`GLYPH_WORK_LIMIT`], so that
/// an input ends in milliseconds. The limit itself is a count checked as the work goes (its
/// tests are the library's); the fuzzer looks for what breaks before it.
const FUZZ_WORK_LIMIT: u64 = GLYPH_WORK_LIMIT / 50;

/// TrueType / OpenType bytes: detected, read (the first face, and the second of a
/// collection), each glyph checked, a few glyphs made into pen strokes or traced.
pub fn opentype(data: &[u8]) {
    let _ = SourceFormat::detect(None, data);
    if let Ok(source) = ductus::font::read(data, SourceFormat::OpenType) {
        check_source(&source);
    }
    if data.starts_with(b"ttcf") {
        let options = ttf::Options {
            index: 1,
            ..ttf::Options::default()
        };
        if let Ok(source) = ttf::read(data, &options) {
            check_source(&source);
        }
    }
}

/// An SVG font's text.
pub fn svg_font(data: &[u8]) {
    source_of(data, SourceFormat::SvgFont);
}

/// An SVG drawing's text.
pub fn svg_drawing(data: &[u8]) {
    source_of(data, SourceFormat::SvgDrawing);
}

/// A Hershey `.jhf` text.
pub fn jhf(data: &[u8]) {
    source_of(data, SourceFormat::Jhf);
}

/// Glyph-set JSON: read and validated; a set read is written and read back the same.
pub fn plan_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(set) = GlyphSet::from_json(text) else {
        return;
    };
    let written = set.to_json();
    match GlyphSet::from_json(&written) {
        Ok(again) => assert!(again == set, "a set read back differs from the set written"),
        Err(e) => panic!("a set written does not read back: {e}\n{written}"),
    }
}

/// `data` read as `format` (and its format detected as an `.svg` file's would be).
fn source_of(data: &[u8], format: SourceFormat) {
    let _ = SourceFormat::detect(Some("svg"), data);
    if let Ok(source) = ductus::font::read(data, format) {
        check_source(&source);
    }
}

/// What a reader gives is usable: finite metrics with a positive em, finite advances and
/// paths, and pen strokes (or centerlines) of its first glyphs that are finite too.
fn check_source(source: &GlyphSource) {
    let m = &source.metrics;
    assert!(
        m.units_per_em.is_finite() && m.units_per_em > 0.0,
        "units per em {}",
        m.units_per_em
    );
    for v in [m.ascender, m.descender]
        .into_iter()
        .chain(m.x_height)
        .chain(m.cap_height)
    {
        assert!(v.is_finite(), "metric {v}");
    }
    for (c, glyph) in &source.glyphs {
        assert!(
            glyph.advance.is_finite(),
            "{c:?}: advance {}",
            glyph.advance
        );
        for path in &glyph.paths {
            assert!(finite_path(path), "{c:?}: a path with a non-finite point");
        }
    }
    for k in source.kerning.values() {
        assert!(k.is_finite(), "kerning {k}");
    }
    let options = CenterlineOptions {
        work_limit: Some(FUZZ_WORK_LIMIT),
        ..default_centerline_options()
    };
    let glyphs = source.glyphs.iter().take(STROKED_GLYPHS);
    for (i, (c, glyph)) in glyphs.enumerate() {
        let strokes = if source.filled {
            if i >= TRACED_GLYPHS {
                // The filled outline's own paths as pen paths: what the fit of a
                // single-line font would take.
                pen_strokes(glyph, &source.metrics)
            } else {
                match glyph_strokes(source, glyph, &options) {
                    Ok(strokes) => strokes,
                    Err(_) => continue,
                }
            }
        } else {
            pen_strokes(glyph, &source.metrics)
        };
        for stroke in &strokes {
            assert!(finite_stroke(stroke), "{c:?}: a non-finite pen stroke");
        }
    }
}

fn finite_point(p: Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

fn finite_path(path: &BezPath) -> bool {
    path.elements().iter().all(|el| match *el {
        PathEl::MoveTo(p) | PathEl::LineTo(p) => finite_point(p),
        PathEl::QuadTo(a, b) => finite_point(a) && finite_point(b),
        PathEl::CurveTo(a, b, c) => finite_point(a) && finite_point(b) && finite_point(c),
        PathEl::ClosePath => true,
    })
}

fn finite_stroke(stroke: &PenStroke) -> bool {
    finite_path(&stroke.path)
        && finite_point(stroke.entry)
        && finite_point(stroke.exit)
        && stroke.entry_tangent.is_finite()
        && stroke.exit_tangent.is_finite()
        && stroke.width.is_none_or(f64::is_finite)
}
