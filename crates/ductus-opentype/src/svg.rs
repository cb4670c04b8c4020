//! The `SVG ` table (OpenType-SVG): glyphs drawn as SVG, beside their `glyf` outlines, which
//! renderers without SVG support draw instead.
//!
//! A single-line font (the Relief SingleLine convention) keeps the pen's open paths here, as
//! stroked SVG paths for plotters, cutters and engravers, and a filled outline of the same
//! line in `glyf`. Each glyph with a drawing gets a document of its own, in glyph order:
//! `<svg xmlns="http://www.w3.org/2000/svg" version="1.1"><g id="glyphN">…</g></svg>`, in the
//! table's coordinate system (font units, y *down*, the origin on the baseline at the glyph's
//! origin). Documents are stored uncompressed.

use crate::{Error, Glyph, Result};

/// Most bytes of one glyph's SVG drawing: 1 MiB, a thousand times a handwritten letter's
/// path.
pub const MAX_SVG_BYTES: usize = 1 << 20;

/// Most bytes of the whole table: 1 GiB, within its 32-bit offsets.
pub const MAX_SVG_TABLE_BYTES: usize = 1 << 30;

/// The document of glyph `id` with the drawing `svg`.
fn document(id: usize, svg: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"><g id=\"glyph{id}\">{svg}</g></svg>"
    )
}

/// Checks the drawings: each within [`MAX_SVG_BYTES`], a well-formed XML fragment, all
/// together within [`MAX_SVG_TABLE_BYTES`].
pub(crate) fn check(glyphs: &[Glyph]) -> Result<()> {
    let mut total = 0usize;
    for (id, glyph) in glyphs.iter().enumerate() {
        let Some(svg) = &glyph.svg else { continue };
        let error = |reason: String| {
            Err(Error::Glyph {
                name: glyph.name.clone(),
                reason,
            })
        };
        if svg.len() > MAX_SVG_BYTES {
            return error(format!(
                "its SVG drawing has {} bytes, at most {MAX_SVG_BYTES}",
                svg.len()
            ));
        }
        let doc = document(id, svg);
        if let Err(e) = roxmltree::Document::parse(&doc) {
            return error(format!("its SVG drawing is not well-formed XML: {e}"));
        }
        total += doc.len() + 12;
    }
    if total > MAX_SVG_TABLE_BYTES {
        return Err(Error::Spec(format!(
            "the SVG drawings take {total} bytes, at most {MAX_SVG_TABLE_BYTES}"
        )));
    }
    Ok(())
}

/// The table of the glyphs' drawings (already checked); `None` when no glyph has one.
pub(crate) fn table(glyphs: &[Glyph]) -> Option<Vec<u8>> {
    let docs: Vec<(u16, String)> = glyphs
        .iter()
        .enumerate()
        .filter_map(|(id, g)| Some((id as u16, document(id, g.svg.as_deref()?))))
        .collect();
    if docs.is_empty() {
        return None;
    }
    // Header: version 0, the document list's offset (right after the header), reserved.
    let mut out = Vec::new();
    out.extend(0u16.to_be_bytes());
    out.extend(10u32.to_be_bytes());
    out.extend(0u32.to_be_bytes());
    // The document list: its entries (one glyph each), then the documents; offsets count
    // from the start of the list.
    out.extend((docs.len() as u16).to_be_bytes());
    let mut offset = 2 + 12 * docs.len();
    for (id, doc) in &docs {
        out.extend(id.to_be_bytes());
        out.extend(id.to_be_bytes());
        out.extend((offset as u32).to_be_bytes());
        out.extend((doc.len() as u32).to_be_bytes());
        offset += doc.len();
    }
    for (_, doc) in &docs {
        out.extend(doc.as_bytes());
    }
    Some(out)
}
