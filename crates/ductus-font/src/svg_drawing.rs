//! Reader stub.

use crate::{Error, GlyphSource, Result};

/// Reads the source.
pub fn read(text: &str) -> Result<GlyphSource> {
    let _ = text;
    Err(Error::NoGlyphs {
        reason: "not implemented yet".to_owned(),
    })
}
