//! The one error type of the renderers.

/// What can go wrong writing an SVG or rendering one to pixels.
///
/// Stroke and point indices count from 0 in the order of the calls (the order of the file).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The underlying writer failed; what was written so far is incomplete. (The I/O error is
    /// in the message, so it is not also the error's `source`.)
    #[error("cannot write: {0}")]
    Io(std::io::Error),
    /// A page size that is not a positive finite size up to [`crate::svg::MAX_PAGE_SIZE`].
    #[error("page {width} × {height} mm: {reason}")]
    Page {
        /// The width asked for, mm.
        width: f64,
        /// The height asked for, mm.
        height: f64,
        /// Why it is refused.
        reason: String,
    },
    /// An option out of range (SVG precision, tolerance, stroke width or colour; PNG dpi).
    #[error("option `{name}`: {reason}")]
    Option {
        /// The option.
        name: &'static str,
        /// Why its value is refused.
        reason: String,
    },
    /// A stroke with no points: a pen-down polyline needs at least one.
    #[error("stroke {stroke}: no points (a stroke needs at least one)")]
    EmptyStroke {
        /// The stroke.
        stroke: usize,
    },
    /// A point that is NaN, infinite or beyond [`crate::svg::MAX_COORDINATE`].
    #[error("stroke {stroke}, point {point}: ({x}, {y}) mm {reason}")]
    Point {
        /// The stroke.
        stroke: usize,
        /// The point within the stroke.
        point: usize,
        /// Its x, mm.
        x: f64,
        /// Its y, mm.
        y: f64,
        /// Why it is refused.
        reason: &'static str,
    },
    /// A timed stroke whose samples do not fit together ([`crate::ink::validate`]).
    #[error("stroke {stroke}: {reason}")]
    Samples {
        /// The stroke.
        stroke: usize,
        /// What is wrong.
        reason: String,
    },
    /// A filled contour that cannot be written ([`crate::SvgWriter::fill`]): a point that is
    /// NaN, infinite or beyond [`crate::svg::MAX_COORDINATE`].
    #[error("filled path {path}, contour {contour}, point {point}: {reason}")]
    Contour {
        /// The path (counted with the strokes, in call order).
        path: usize,
        /// The contour within the path.
        contour: usize,
        /// The point within the contour.
        point: usize,
        /// Why it is refused.
        reason: &'static str,
    },
    /// Calls in an order that does not make a well-formed file (a layer inside a layer,
    /// ending a layer that was never begun).
    #[error("{0}")]
    Layer(&'static str),
    /// Bytes that usvg cannot read as an SVG document.
    #[error("invalid SVG: {0}")]
    Svg(String),
    /// An image beyond [`crate::png::MAX_PIXELS`].
    #[error(
        "image of {width} × {height} px at {dpi} dpi is beyond the limit of {limit} pixels; \
         lower the dpi"
    )]
    TooManyPixels {
        /// Width, px.
        width: u64,
        /// Height, px.
        height: u64,
        /// The resolution asked for.
        dpi: f64,
        /// [`crate::png::MAX_PIXELS`].
        limit: u64,
    },
    /// Figure data that cannot be drawn ([`crate::figure::figure_svg`]): profiles that do not
    /// match their points, a covariance that is not positive definite, a bad time.
    #[error("figure, stroke {stroke}: {reason}")]
    Figure {
        /// The stroke.
        stroke: usize,
        /// What is wrong.
        reason: String,
    },
    /// A brush or nib outline too crowded to union: its estimated work beyond
    /// [`crate::brush::MAX_UNION_WORK`], as letters far smaller than the brush make.
    #[error(
        "the brush outline of a word is too crowded to union (estimated work {work}, beyond \
         the limit of {limit}): the letters are too small for the brush; write larger, or with \
         a narrower brush"
    )]
    Crowded {
        /// The work estimated.
        work: u64,
        /// [`crate::brush::MAX_UNION_WORK`].
        limit: u64,
    },
    /// The PNG encoder failed.
    #[error("encoding the PNG: {0}")]
    Png(String),
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e)
    }
}
