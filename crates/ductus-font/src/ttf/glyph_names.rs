//! Glyph names without the quadratic cost of looking them up one by one.
//!
//! `Face::glyph_name` finds a custom `post` (version 2) name by walking the table's Pascal
//! strings from the start, so naming every glyph of a large font is quadratic (about 0.2 s for
//! DejaVu Sans's 6 253 glyphs). [`GlyphNames`] reads the strings once and indexes them.

use ttf_parser::{Face, GlyphId, Tag};

/// Names in the Macintosh standard order that `post` version 2 indices below this refer to.
const STANDARD_NAMES: u16 = 258;

/// Glyph names of one face, from `post` (version 2 indexed once) or CFF.
#[derive(Debug)]
pub(crate) struct GlyphNames<'a> {
    /// The big-endian `glyphNameIndex` array of a version 2 `post` table.
    indexes: &'a [u8],
    /// The table's own names, in order.
    custom: Vec<&'a str>,
}

impl<'a> GlyphNames<'a> {
    /// Indexes the names of `face`.
    pub(crate) fn new(face: &Face<'a>) -> Self {
        let indexes = face
            .raw_face()
            .table(Tag::from_bytes(b"post"))
            .and_then(post_v2_indexes)
            .unwrap_or_default();
        let custom = face
            .tables()
            .post
            .map(|post| post.names().collect())
            .unwrap_or_default();
        Self { indexes, custom }
    }

    /// The name of glyph `id`, if the font has one.
    pub(crate) fn get<'f>(&self, face: &'f Face<'a>, id: GlyphId) -> Option<&'f str>
    where
        'a: 'f,
    {
        let at = usize::from(id.0) * 2;
        match self.indexes.get(at..at + 2) {
            Some(&[hi, lo]) => {
                let index = u16::from_be_bytes([hi, lo]);
                match index.checked_sub(STANDARD_NAMES) {
                    Some(custom) => self.custom.get(usize::from(custom)).copied(),
                    // Standard names are a constant-time lookup in ttf-parser.
                    None => face.glyph_name(id),
                }
            }
            _ => face.glyph_name(id),
        }
    }
}

/// The index array of a version 2.0 `post` table: a u16 count at offset 32, then the indices.
fn post_v2_indexes(post: &[u8]) -> Option<&[u8]> {
    const VERSION_2: [u8; 4] = [0, 2, 0, 0];
    const HEADER: usize = 32;
    if post.get(..4)? != VERSION_2 {
        return None;
    }
    let count = usize::from(u16::from_be_bytes([
        *post.get(HEADER)?,
        *post.get(HEADER + 1)?,
    ]));
    post.get(HEADER + 2..HEADER + 2 + 2 * count)
}
