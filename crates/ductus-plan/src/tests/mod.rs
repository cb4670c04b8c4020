//! Tests of plans against real glyph sources and of the format against bad documents.

mod corpus;
mod fidelity;
mod figure;
mod format;
mod forms;
mod layout;
mod motion;
mod no_panic;
mod word;
mod writer;

/// A font of `tests/fonts` (path relative to it), read.
fn font(relative: &str) -> ductus_font::GlyphSource {
    let path = format!(
        "{}/../../tests/fonts/{relative}",
        env!("CARGO_MANIFEST_DIR")
    );
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let ext = relative.rsplit('.').next();
    let format = ductus_font::SourceFormat::detect(ext, &data).unwrap();
    ductus_font::read(&data, format).unwrap()
}
