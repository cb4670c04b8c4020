//! TrueType / OpenType fonts and collections through ttf-parser.

use crate::{Error, GlyphSource, Result};

/// How to read a font file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// Face index in a collection (0 for a single font).
    pub index: u32,
    /// Variation axis values, e.g. `("wght", 700.0)`, for variable fonts.
    pub variations: Vec<(String, f32)>,
}

/// Reads a TrueType/OpenType font or collection.
pub fn read(data: &[u8], options: &Options) -> Result<GlyphSource> {
    let _ = (data, options);
    Err(Error::Font {
        reason: "not implemented yet".to_owned(),
    })
}
