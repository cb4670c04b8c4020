//! The one error type of the facade: what each stage refused, and where.

use std::path::PathBuf;

/// What went wrong, from any stage of the pipeline.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Reading a glyph source (font, SVG, Hershey file).
    #[error(transparent)]
    Font(#[from] ductus_font::Error),
    /// The optimal controller (solving a stroke's problem).
    #[error(transparent)]
    Solver(#[from] ductus_mpc::Error),
    /// Glyph sets, fitting, layout and writing.
    #[error(transparent)]
    Plan(#[from] ductus_plan::Error),
    /// Drawing and encoding the outputs (writing to the output included).
    #[error(transparent)]
    Render(#[from] ductus_render::Error),
    /// Encoding a font ([`crate::typeface`]).
    #[error(transparent)]
    OpenType(#[from] ductus_opentype::Error),
    /// A font option out of range ([`crate::typeface::FontOptions`]).
    #[error("font {name} {reason}")]
    FontOption {
        /// The option.
        name: &'static str,
        /// Why.
        reason: String,
    },
    /// Characters asked of a font that its glyph set lacks.
    #[error("the glyph set has no glyph for {chars}")]
    FontMissing {
        /// The characters, labelled.
        chars: String,
    },
    /// A font name that holds a Reserved Font Name of the source's licence (SIL OFL 1.1,
    /// condition 3: a modified font may not use it).
    #[error(
        "the name \"{name}\" holds \"{reserved}\", a Reserved Font Name of the source's \
         licence: a font derived from it must be named otherwise"
    )]
    ReservedFontName {
        /// The name asked for.
        name: String,
        /// The reserved name it holds.
        reserved: String,
    },
    /// An error of the file, set or stream named `at` (a path, "standard input", "embedded
    /// glyphs/hershey-scripts.json").
    #[error("{at}: {error}")]
    At {
        /// What was being read or written.
        at: String,
        /// What went wrong there.
        error: Box<Error>,
    },
    /// Bytes that should be UTF-8 text and are not.
    #[error("not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        /// The first invalid byte.
        offset: usize,
    },
    /// Writing to the output failed; what was written so far is incomplete. (The I/O error is
    /// in the message, so it is not also the error's `source`.)
    #[error("cannot write: {0}")]
    Write(std::io::Error),
    /// A file that could not be read or written.
    #[error("{}: {action}: {error}", .path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What failed: "cannot open", "cannot read", "cannot write", "cannot move the
        /// finished file".
        action: &'static str,
        /// Why.
        error: std::io::Error,
    },
    /// A stream (standard input) that could not be read.
    #[error("{action}: {error}")]
    Stream {
        /// What failed: "cannot read".
        action: &'static str,
        /// Why.
        error: std::io::Error,
    },
    /// A stream longer than the limit of what it should hold.
    #[error("{what} exceeds the limit of {limit} bytes")]
    StreamTooLarge {
        /// What it should hold ("a text", "a glyph set").
        what: &'static str,
        /// The limit, bytes.
        limit: usize,
    },
    /// One path given for two outputs of a run.
    #[error("{}: given as two different outputs", .path.display())]
    SameOutput {
        /// The path.
        path: PathBuf,
    },
    /// A file over the size limit of what it should hold.
    #[error("{}: {what} of {bytes} bytes exceeds the limit of {limit} bytes", .path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What it should hold ("a glyph set", "a source file").
        what: &'static str,
        /// Its size (at least), bytes.
        bytes: u64,
        /// The limit, bytes.
        limit: usize,
    },
    /// A licence file that is not UTF-8 text ([`crate::planning::read_licence`]).
    #[error("not UTF-8 text: {0}")]
    LicenceNotUtf8(std::string::FromUtf8Error),
    /// A licence file with nothing but whitespace.
    #[error("the licence file is empty")]
    EmptyLicence,
    /// An output of a run that is the run's source file, refused before anything is written
    /// ([`crate::files::refuse_source`]).
    #[error("{}: is the source; refusing to overwrite it", .path.display())]
    IsTheSource {
        /// The output.
        path: PathBuf,
    },
    /// A variation-axis setting that is not `TAG=VALUE` ([`crate::glyphs::parse_axis`]).
    #[error("expected TAG=VALUE (e.g. wght=700), found `{found}`")]
    AxisSyntax {
        /// What was given.
        found: String,
    },
    /// A variation-axis tag that is not four ASCII characters.
    #[error("the axis tag `{tag}` is not four ASCII characters (e.g. wght, wdth, slnt)")]
    AxisTag {
        /// The tag given.
        tag: String,
    },
    /// A variation-axis value that is not a number.
    #[error("the value `{value}` of axis `{tag}`: {reason}")]
    AxisValue {
        /// The axis.
        tag: String,
        /// The value given.
        value: String,
        /// Why it is not a number.
        reason: String,
    },
    /// A variation-axis value that is not finite.
    #[error("the value of axis `{tag}` must be finite")]
    AxisNotFinite {
        /// The axis.
        tag: String,
    },
    /// A face index or variations given for a source that is not an OpenType font.
    #[error("a face and variations apply to OpenType fonts only, and this is {format}")]
    NotOpenType {
        /// The source's format.
        format: String,
    },
    /// A page margin out of range.
    #[error(
        "margin must be between 0 and {} mm, found {margin}",
        crate::job::MAX_MARGIN
    )]
    Margin {
        /// The margin asked for, mm.
        margin: f64,
    },
    /// A page with no room for writing inside its margins.
    #[error("page {} × {} mm has no room inside the {margin} mm margins", .page.width, .page.height)]
    NoRoom {
        /// The page.
        page: ductus_render::svg::Page,
        /// Its margin, mm.
        margin: f64,
    },
    /// A layout wider than the page it is written on.
    #[error("width is wider than the page inside its margins")]
    WiderThanThePage,
    /// A text of several pages in several variants, asked into one file
    /// ([`crate::Job::write_to_file`]): they need a file per variant and page.
    #[error(
        "the text fills {pages} pages: its {variants} variants need a file per variant and page"
    )]
    PagesOfVariants {
        /// The pages of the text.
        pages: u64,
        /// The variants.
        variants: u64,
    },
    /// A run of a file per variant and page stopped by its flag ([`crate::Job::cancel_on`]):
    /// the files complete by then stay; no other file was left.
    #[error("interrupted: {}", interrupted(*.files))]
    Interrupted {
        /// The files complete before the interruption.
        files: u64,
    },
    /// One document of more pen samples than [`crate::job::MAX_FILE_SAMPLES`].
    #[error(
        "its variants would be about {samples} samples of the pen in one file, beyond the \
         limit of {limit} (a file of gigabytes)"
    )]
    FileTooLarge {
        /// The samples, about.
        samples: u64,
        /// The limit.
        limit: u64,
    },
    /// A part of a run that is not one ([`crate::Shard`]).
    #[error("shard: {reason}")]
    Shard {
        /// Why.
        reason: String,
    },
    /// A run's manifest that cannot be read as one ([`crate::manifest`]).
    #[error("not a ductus manifest: {reason}")]
    Manifest {
        /// Why.
        reason: String,
    },
    /// A text with nothing to write: empty, or only whitespace.
    #[error("nothing to write: the text is empty")]
    EmptyText,
    /// A text longer than the limit of what writes it ([`crate::figure::MAX_TEXT_CHARS`],
    /// [`crate::trajectory::MAX_TEXT_CHARS`]).
    #[error("a text of {chars} characters is beyond the limit of {limit}")]
    TextTooLong {
        /// Its characters.
        chars: usize,
        /// The limit.
        limit: usize,
    },
    /// A movement of more time steps than its limit ([`crate::trajectory::MAX_GLYPH_STEPS`],
    /// [`crate::trajectory::MAX_TRAJECTORY_STEPS`]), refused before it is solved.
    #[error("{what} takes {steps} time steps, beyond the limit of {limit}")]
    TooManySteps {
        /// What ("glyph 'a'", "the text's trajectory").
        what: String,
        /// Its steps.
        steps: u64,
        /// The limit.
        limit: u64,
    },
    /// A trajectory's one line longer than page coordinates go
    /// ([`ductus_render::svg::MAX_COORDINATE`]).
    #[error(
        "the line would be {:.0} m long, beyond the {:.0} m page coordinates go: write a \
         shorter text or at a smaller size",
        .mm / 1000.0,
        .limit / 1000.0
    )]
    LineTooLong {
        /// Its length, mm.
        mm: f64,
        /// The limit, mm.
        limit: f64,
    },
    /// A figure of more sampled points than [`crate::figure::MAX_SAMPLED_POINTS`].
    #[error(
        "{samples} samples of a movement of {steps} time steps are {} points, beyond the \
         limit of {limit}: draw fewer samples or a shorter text",
        (*.samples as u64).saturating_mul(*.steps)
    )]
    FigureTooLarge {
        /// Samples asked for.
        samples: usize,
        /// Time steps of the text's movement.
        steps: u64,
        /// The limit of samples × steps.
        limit: u64,
    },
    /// A format asked of a writer of timed ink that is not one (`ductus trajectory`).
    #[error("{format} is not a timed-ink format (inkml, json, csv)")]
    NotTimedInk {
        /// The format's name.
        format: &'static str,
    },
    /// A glyph-set name that is not one of the embedded sets.
    #[error(
        "no embedded glyph set `{name}` (there are: {})",
        crate::glyphs::names()
    )]
    UnknownSet {
        /// The name asked for.
        name: String,
    },
    /// A source with none of the characters asked for.
    #[error("{}: has none of the text's characters", .path.display())]
    NoneOfTheChars {
        /// The source.
        path: PathBuf,
    },
    /// A control character in a text, other than a line break or a tab ([`crate::text::check`]).
    #[error(
        "line {}, column {}: control character U+{:04X} (only newlines and tabs are allowed)",
        .0.line,
        .0.column,
        u32::from(.0.char)
    )]
    ControlCharacter(ductus_plan::layout::ControlCharacter),
    /// Characters of a text that its glyph set lacks, refused ([`crate::text::Missing::Fail`]).
    #[error("{set}: {}", no_glyph_for(.chars))]
    MissingGlyphs {
        /// The set, as shown in messages.
        set: String,
        /// The characters it lacks, each once.
        chars: Vec<char>,
    },
    /// Characters to take from a fallback set ([`crate::text::Missing::Fallback`]) when none
    /// was given.
    #[error("characters are missing and there is no fallback set to take them from")]
    NoFallback,
    /// A picture beyond the renderer's pixel limit ([`ductus_render::MAX_PIXELS`]).
    #[error(
        "a picture of {width:.0} × {height:.0} mm at {dpi} dpi is {columns} × {rows} pixels, \
         beyond the limit of {limit} (MAX_PIXELS)"
    )]
    TooManyPixels {
        /// Width of the picture, mm.
        width: f64,
        /// Height, mm.
        height: f64,
        /// Resolution, dots per inch.
        dpi: f64,
        /// Pixels across.
        columns: u64,
        /// Pixels down.
        rows: u64,
        /// The limit.
        limit: u64,
    },
    /// An edit the editor refuses (`ductus edit`): a malformed request or glyph.
    #[error("{0}")]
    Edit(String),
    /// The editor has no file to save to (it opened an embedded set or a font).
    #[error("no file to save to: open a plan file, or start the editor with -o PLAN.json")]
    NoSavePath,
    /// A resolution that is not positive and at most [`ductus_render::MAX_DPI`].
    #[error("dpi {dpi}: the resolution must be positive and at most {limit} (MAX_DPI)")]
    Dpi {
        /// The resolution asked for.
        dpi: f64,
        /// The limit.
        limit: f64,
    },
}

/// Result with the facade's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// "no glyph for 'a' (U+0061), …", as [`ductus_plan::Error::MissingGlyphs`] says it.
fn no_glyph_for(chars: &[char]) -> String {
    let chars = chars.to_vec();
    ductus_plan::Error::MissingGlyphs { chars }.to_string()
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Write(e)
    }
}

impl Error {
    /// Whether this is, at bottom, a write to a pipe whose reader has gone (`ductus … | head`):
    /// for a command, the end of its output rather than a failure.
    pub fn is_broken_pipe(&self) -> bool {
        match self {
            Error::Write(e)
            | Error::Render(ductus_render::Error::Io(e))
            | Error::File { error: e, .. } => e.kind() == std::io::ErrorKind::BrokenPipe,
            Error::At { error, .. } => error.is_broken_pipe(),
            _ => false,
        }
    }

    /// This error, said to have happened at `at` (a file name, "standard input").
    pub fn at(self, at: impl Into<String>) -> Self {
        Error::At {
            at: at.into(),
            error: Box::new(self),
        }
    }
}

/// What an interrupted run left: "no file written", "3 files complete, kept".
fn interrupted(files: u64) -> String {
    match files {
        0 => "no file written".to_owned(),
        n => format!(
            "{} complete before it, kept; no other file written",
            crate::counted(n, "file")
        ),
    }
}
