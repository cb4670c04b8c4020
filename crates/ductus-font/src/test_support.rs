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

/// The vendored filled font of `tests/fonts/outline/` named `name`, read with the default
/// options.
pub(crate) fn outline_font(name: &str) -> GlyphSource {
    let path = format!(
        "{}/../../tests/fonts/outline/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    crate::ttf::read(&data, &crate::ttf::Options::default()).unwrap()
}

/// The on-curve points of path `path` of the glyph of `c`.
pub(crate) fn points(font: &GlyphSource, c: char, path: usize) -> Vec<Point> {
    font.glyph(c).unwrap().paths[path]
        .elements()
        .iter()
        .filter_map(PathEl::end_point)
        .collect()
}
