//! The one error type of motor plans.

/// What can go wrong reading, validating, fitting or solving a plan.
///
/// `path` is the place in the JSON document (`glyphs.a.strokes[0].targets[2].ellipse.b`); the CLI
/// adds the file name.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The text is not JSON, or not the shape of a glyph set (unknown field, wrong type).
    #[error("at `{path}`: {reason}")]
    Json {
        /// Where in the document.
        path: String,
        /// What serde said.
        reason: String,
    },
    /// A value that parses but is not allowed (NaN, negative duration, singular covariance…).
    #[error("at `{path}`: {reason}")]
    Invalid {
        /// Where in the document.
        path: String,
        /// Why it is not allowed.
        reason: String,
    },
    /// Characters the glyph set or source does not have.
    #[error("no glyph for {}", list_chars(.chars))]
    MissingGlyphs {
        /// The missing characters, each once, in order of appearance.
        chars: Vec<char>,
    },
    /// An option out of range: of the fit (fidelity), the layout (letter spacing), the
    /// variability (neatness) or the writer (tempo, join distance).
    #[error("option `{name}`: {reason}")]
    Option {
        /// The option.
        name: &'static str,
        /// Why.
        reason: String,
    },
    /// A stroke too long to be part of a glyph.
    #[error(
        "glyph {glyph:?}, stroke {stroke}: {length:.1} em long, beyond the limit of {limit} em"
    )]
    StrokeTooLong {
        /// The character (`'\0'` when fitting a lone stroke).
        glyph: char,
        /// The stroke index within the glyph.
        stroke: usize,
        /// Its length, em.
        length: f64,
        /// [`crate::fit::MAX_STROKE_LENGTH`].
        limit: f64,
    },
    /// The centerlines of a filled glyph could not be recovered (a non-finite or absurd outline,
    /// the per-glyph time limit).
    #[error("glyph {}: its centerlines: {error}", list_chars(&[*.glyph]))]
    Centerline {
        /// The character.
        glyph: char,
        /// What went wrong (in the message, so not also the error's `source`).
        error: ductus_font::CenterlineError,
    },
    /// The solver refused a stroke's problem.
    #[error("glyph {glyph:?}, stroke {stroke}: {error}")]
    Solver {
        /// The character.
        glyph: char,
        /// The stroke index within the glyph.
        stroke: usize,
        /// What the solver said (in the message, so not also the error's `source`).
        error: ductus_mpc::Error,
    },
    /// A page too small for the text ([`crate::stream::Pages::fit`]).
    #[error("{}", page_too_small(*.side, *.needed, *.available))]
    PageTooSmall {
        /// The side that does not fit.
        side: crate::stream::PageSide,
        /// What the text needs on that side, mm.
        needed: f64,
        /// What the page has inside its margins, mm.
        available: f64,
    },
    /// A text that fills more pages than [`crate::stream::MAX_PAGES`].
    #[error("the text needs {pages} pages, more than the limit of {limit}")]
    TooManyPages {
        /// The pages it needs.
        pages: u64,
        /// The limit.
        limit: u64,
    },
    /// More variants than [`crate::stream::MAX_VARIANTS`].
    #[error("{variants} variants is more than the limit of {limit}")]
    TooManyVariants {
        /// The variants asked for.
        variants: u64,
        /// The limit.
        limit: u64,
    },
    /// A text longer than [`crate::stream::MAX_TEXT_BYTES`].
    #[error("the text is longer than the limit of {limit} bytes")]
    TextTooLong {
        /// Its length, bytes.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// Writing was cancelled (the flag of [`crate::stream::Stream::cancel_on`] raised).
    #[error("interrupted")]
    Cancelled,
}

fn page_too_small(side: crate::stream::PageSide, needed: f64, available: f64) -> String {
    match side {
        crate::stream::PageSide::Height => format!(
            "too small for the text: a line at this size is {needed:.1} mm from ascender to \
             descender, and the page has {available:.1} mm inside its margins"
        ),
        crate::stream::PageSide::Width => format!(
            "too small for the text: its widest line (a word longer than the page is wide) is \
             {needed:.1} mm, and the page has {available:.1} mm inside its margins"
        ),
    }
}

/// `'a', 'b' and U+0301` style list of characters for messages.
pub(crate) fn list_chars(chars: &[char]) -> String {
    let shown: Vec<String> = chars
        .iter()
        .map(|c| {
            if c.is_control() || c.is_whitespace() {
                format!("U+{:04X}", u32::from(*c))
            } else {
                format!("'{c}' (U+{:04X})", u32::from(*c))
            }
        })
        .collect();
    shown.join(", ")
}

/// Result with the plan [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
