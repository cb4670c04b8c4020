//! Helpers the readers' tests share.

use kurbo::{PathEl, Point};

use crate::GlyphSource;

/// The text of a file of `tests/fonts/broken/`.
pub(crate) fn broken(name: &str) -> String {
    let path = format!(
        "{}/../../tests/fonts/broken/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The on-curve points of path `path` of the glyph of `c`.
pub(crate) fn points(font: &GlyphSource, c: char, path: usize) -> Vec<Point> {
    font.glyph(c).unwrap().paths[path]
        .elements()
        .iter()
        .filter_map(PathEl::end_point)
        .collect()
}
