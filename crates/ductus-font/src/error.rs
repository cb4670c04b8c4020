//! The one error type of the readers.

/// What can go wrong reading a glyph source.
///
/// Messages name the reason; the caller (the CLI) adds the file name.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The bytes are not a TrueType/OpenType font or collection ttf-parser can read.
    #[error("not a readable TrueType/OpenType font: {reason}")]
    Font {
        /// What the parser said.
        reason: String,
    },
    /// A face index beyond the collection.
    #[error("face index {index} does not exist: the collection has {count} face(s)")]
    FaceIndex {
        /// The index asked for.
        index: u32,
        /// Faces in the file.
        count: u32,
    },
    /// A variation axis the font does not have, or a font that is not variable.
    #[error("variation axis `{tag}` does not exist in this font (axes: {available})")]
    UnknownAxis {
        /// The axis tag asked for.
        tag: String,
        /// The font's axes, comma separated, or "none".
        available: String,
    },
    /// A malformed SVG font.
    #[error("not a usable SVG font: {reason}")]
    SvgFont {
        /// What is wrong.
        reason: String,
    },
    /// A malformed SVG drawing.
    #[error("not a usable SVG drawing: {reason}")]
    Svg {
        /// What is wrong.
        reason: String,
    },
    /// A malformed line of a Hershey `.jhf` file.
    #[error("line {line}: {reason}")]
    Jhf {
        /// 1-based line number in the file.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A glyph whose path data cannot be read or is not finite.
    #[error("glyph {glyph}: {reason}")]
    Path {
        /// The glyph's name or character.
        glyph: String,
        /// What is wrong.
        reason: String,
    },
    /// The source has no glyph ductus can use.
    #[error("no usable glyphs: {reason}")]
    NoGlyphs {
        /// Why none.
        reason: String,
    },
    /// The format of the source could not be told from its name or content.
    #[error("unknown source format: {reason}")]
    UnknownFormat {
        /// What was seen.
        reason: String,
    },
    /// A named limit was exceeded.
    #[error("{what} exceeds the limit of {limit}")]
    TooLarge {
        /// What is too large.
        what: String,
        /// The limit.
        limit: usize,
    },
}

/// Result with the reader [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
