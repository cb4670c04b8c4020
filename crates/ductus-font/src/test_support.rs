//! Helpers the readers' tests share.

use kurbo::{BezPath, PathEl, Point};

use crate::GlyphSource;

/// The text of a file of `tests/fonts/` (path relative to it), built into the test binary.
macro_rules! font_text {
    ($relative:literal) => {
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/fonts/",
            $relative
        ))
    };
}
pub(crate) use font_text;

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
    end_points(&font.glyph(c).unwrap().paths[path])
}

/// The end points of the elements of `path`, in order.
pub(crate) fn end_points(path: &BezPath) -> Vec<Point> {
    path.elements()
        .iter()
        .filter_map(PathEl::end_point)
        .collect()
}

/// `text` with the byte at `at` replaced by `byte` and cut after `cut` bytes (at least up to the
/// replaced one): the input of the readers' mutation tests.
pub(crate) fn mutated(text: &str, at: usize, byte: u8, cut: usize) -> String {
    let mut bytes = text.as_bytes().to_vec();
    bytes[at] = byte;
    bytes.truncate(cut.max(at + 1));
    String::from_utf8_lossy(&bytes).into_owned()
}
