//! What the examples and the benchmarks share: reading the fonts of `tests/fonts`.

use ductus_font::{GlyphSource, SourceFormat};

/// The glyph source of `tests/fonts/{relative}`, its format detected from its extension and
/// content.
pub(crate) fn font(relative: &str) -> GlyphSource {
    let path = format!(
        "{}/../../tests/fonts/{relative}",
        env!("CARGO_MANIFEST_DIR")
    );
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let ext = relative.rsplit('.').next();
    ductus_font::read(&data, SourceFormat::detect(ext, &data).unwrap()).unwrap()
}
