//! Glyph sources for ductus: fonts and drawings read into pen strokes.
//!
//! Every reader turns one kind of source into a [`GlyphSource`]: metrics, and per character an
//! advance width and the glyph's **pen paths** as [`kurbo::BezPath`]s in font units, y up, baseline
//! at y = 0. [`pen_strokes`] then gives the paths of one glyph a writing order and direction, marks
//! small marks (i/j dots, t bars, accents) as [`StrokeKind::Delayed`] and records where each stroke
//! enters and leaves, for joining letters later.
//!
//! Filled fonts draw each stroke as an outline; [`centerlines`] recovers their pen paths (the
//! medial axis of the filled region, split into strokes as a writer draws them, with the local
//! stroke width).
//!
//! | Source | Reader |
//! |---|---|
//! | TrueType / OpenType (glyf or CFF/CFF2), TrueType collections, variable fonts | [`ttf::read`] |
//! | SVG 1.1 fonts (`<font>` / `<glyph>`, the Hershey Text and EMS fonts) | [`svg_font::read`] |
//! | Hershey `.jhf` stroke fonts | [`jhf::read`] |
//! | SVG drawings (one path per stroke, glyphs named by id or Inkscape layer) | [`svg_drawing::read`] |
//!
//! [`read`] picks the reader from a [`SourceFormat`]. Readers never panic on input: corrupt,
//! truncated or random bytes give an [`Error`] that says what is wrong.

mod error;
mod glyph_strokes;
mod source;

pub mod centerline;
pub mod jhf;
pub mod pen;
pub mod svg_drawing;
pub mod svg_font;
pub mod ttf;

#[cfg(test)]
mod corpus_tests;
#[cfg(test)]
mod test_support;

pub use centerline::{Centerline, CenterlineError, CenterlineOptions, centerlines};
pub use error::{Error, Result};
pub use glyph_strokes::{GLYPH_WORK_LIMIT, default_centerline_options, glyph_strokes};
pub use pen::{PenStroke, StrokeKind, pen_strokes};
pub use source::{
    GlyphSource, MAX_GLYPHS, MAX_SOURCE_BYTES, Metrics, SourceFormat, SourceGlyph, missing_chars,
    read,
};
