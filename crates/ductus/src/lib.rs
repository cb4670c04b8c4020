//! ductus: natural, connected handwriting from font outlines.
//!
//! The pipeline, one crate per representation, each re-exported here:
//!
//! ```text
//! font outlines ──ductus_font──▶ pen strokes ──ductus_plan::fit──▶ motor plans (GlyphSet)
//!     ──ductus_plan::Writer──▶ pen movements on the page ──ductus_render──▶ SVG, PNG, timed ink
//!                 (ductus_mpc: the optimal controller under every movement)
//! ```
//!
//! This crate is the front door: [`glyphs::load`] gives a glyph set by name, plan file or font
//! (fitted in parallel), a [`Job`] writes a text's variants as a [`Document`] in any [`Format`]
//! to any [`std::io::Write`] — the bytes `ductus write` writes, since the command line is this
//! crate's thin client.
//!
//! ```
//! use ductus::{Format, Job, JobOptions, Layout, LayoutOptions, OutputOptions, Writer, WriteOptions};
//!
//! # fn main() -> Result<(), ductus::Error> {
//! let set = ductus::glyphs::load("scripts", None)?.set;
//! let layout = Layout::new(&set, LayoutOptions::default())?;
//! let writer = Writer::new(layout, WriteOptions { seed: 7, ..WriteOptions::default() })?;
//! let output = OutputOptions { format: Format::Brush, guides: true, ..OutputOptions::default() };
//! let job = Job::new(&writer, "minimum", JobOptions { output, ..JobOptions::default() })?;
//! let svg = String::from_utf8(job.write_document(Vec::new())?).unwrap();
//! assert!(svg.starts_with("<?xml") && svg.contains("% guides"));
//! # Ok(())
//! # }
//! ```

/// The Rust examples of the README, run as tests so that they cannot drift.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeExamples;

/// The Rust example of docs/scale-out.md, run as a test.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/scale-out.md")]
pub struct ScaleOutExamples;

mod destination;
mod document;
pub mod edit;
mod error;
pub mod figure;
pub mod files;
pub mod glyphs;
mod job;
pub mod manifest;
pub mod planning;
pub mod preview;
mod shard;
#[cfg(test)]
mod test_util;
pub mod text;
pub mod trajectory;
pub mod typeface;

pub use destination::Written;
pub use document::{Document, Format, GUIDE_SDS, GuideOptions, Metadata, OutputOptions, PngPen};
pub use error::{Error, Result};
pub use job::{
    Job, JobOptions, MAX_FILE_SAMPLES, MAX_MARGIN, OutputFiles, description, page_for, title_of,
    wrap_width,
};
pub use shard::Shard;

pub use ductus_font as font;
pub use ductus_mpc as mpc;
pub use ductus_opentype as opentype;
pub use ductus_plan as plan;
pub use ductus_render as render;

pub use ductus_plan::{
    Align, FitOptions, GlyphSet, InkStroke, Join, Layout, LayoutOptions, Size, Variation, WordSlot,
    WriteOptions, Writer,
};
pub use ductus_render::svg::Page;

/// A character for messages: printable ones quoted (`'a'`), others as `U+XXXX`.
pub fn label(c: char) -> String {
    if c.is_control() || c.is_whitespace() {
        format!("U+{:04X}", u32::from(c))
    } else {
        format!("'{c}'")
    }
}

/// Characters for messages, each as [`label`] shows it, joined by `, `.
pub fn labels(chars: &[char]) -> String {
    let shown: Vec<String> = chars.iter().map(|c| label(*c)).collect();
    shown.join(", ")
}

/// `n` things, for messages: "1 word", "2 words".
pub fn counted(n: u64, thing: &str) -> String {
    format!("{n} {thing}{}", if n == 1 { "" } else { "s" })
}

#[cfg(test)]
mod tests {
    /// Printable characters quoted, the others by code point; lists joined by commas.
    #[test]
    fn characters_are_labelled_for_messages() {
        assert_eq!(super::label('é'), "'é'");
        assert_eq!(super::label('\u{a0}'), "U+00A0");
        assert_eq!(super::labels(&['a', '\t', '☃']), "'a', U+0009, '☃'");
        assert_eq!(super::counted(1, "word"), "1 word");
        assert_eq!(super::counted(0, "line"), "0 lines");
        assert_eq!(super::labels(&[]), "");
    }
}
