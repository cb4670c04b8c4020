//! Fuzz targets for ductus: one function per reader and one for the writer, each taking the
//! fuzzer's bytes, and [`mutate`], a seeded mutation fuzzer that runs them in an ordinary test
//! build.
//!
//! Every target holds the library to two promises: it never panics on input (a bad input is an
//! `Err`), and what it accepts is usable (finite coordinates, finite ink). A target panics only
//! when one of them is broken, so any panic a fuzzer reports is a bug in the library (or, for
//! [`write_plan`], in the plan this crate built: it builds only valid plans).
//!
//! Two drivers run the same functions (`docs/fuzzing.md`):
//!
//! - coverage-guided, libFuzzer through `cargo fuzz` in `crates/ductus-fuzz/fuzz/` (its own
//!   workspace, not built by `cargo test`), for the long runs;
//! - [`mutate::fuzz`] in `tests/fuzz.rs`, the test build `cargo test` already makes: every
//!   corpus file once in every `cargo test`, and a timed mutation run per target in CI.
//!
//! Seeds come from the repository's own files (see [`Target::seeds`]) and from
//! `crates/ductus-fuzz/corpus/<target>/`, which holds small hand-made seeds and every input a
//! fuzzer found a bug with.

pub mod mutate;
mod readers;
mod text;
mod write;

pub use readers::{jhf, opentype, plan_json, svg_drawing, svg_font};
pub use text::{MAX_TEXT_INPUT, text};
pub use write::write_plan;

/// One fuzz target: its name (the file name of its `cargo fuzz` target and of its corpus folder),
/// the function and where its seeds are.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// The name: `cargo fuzz run <name>`, `corpus/<name>/`.
    pub name: &'static str,
    /// The target function; it panics only on a bug.
    pub run: fn(&[u8]),
    /// Folders of seed files, relative to the repository's root, besides `corpus/<name>/`.
    pub seeds: &'static [&'static str],
    /// Longest input worth trying, bytes (libFuzzer's `-max_len`; longer seeds are cut).
    pub max_len: usize,
    /// Words worth splicing into an input (tags, keywords, numbers of the format).
    pub tokens: &'static [&'static str],
}

/// The resolution of the PNGs the writing targets make, dpi: a sixth of the default 300. A
/// PNG's time is its pixels' (filtered and deflated, bounded by the library's
/// `ductus::render::png::MAX_PIXELS`), and under the fuzzers' instrumentation a 300 dpi page
/// alone took a second; the drawing before the pixels is the same at any resolution.
pub const PNG_DPI: f64 = 50.0;

/// Writes `text` with `writer` as one document in `format` (PNGs at [`PNG_DPI`]) on `page`
/// inside `margin` (the size of the text for `None`): a document written is never empty.
fn check_document(
    writer: &ductus::Writer<'_>,
    text: &str,
    format: ductus::Format,
    page: Option<ductus::Page>,
    margin: f64,
) {
    let options = ductus::JobOptions {
        page,
        margin,
        output: ductus::OutputOptions {
            format,
            dpi: PNG_DPI,
            ..ductus::OutputOptions::default()
        },
        ..ductus::JobOptions::default()
    };
    if let Ok(job) = ductus::Job::new(writer, text, options)
        && let Ok(bytes) = job.write_document(Vec::new())
    {
        assert!(!bytes.is_empty(), "an empty {format:?} document");
    }
}

/// Numbers that reach the edges of every numeric check.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "NaN",
    "inf",
    "65535",
    "4294967296",
    "0.5",
    "1e9",
    "-9999999999",
];

/// Every target.
pub const TARGETS: &[Target] = &[
    Target {
        name: "opentype",
        run: opentype,
        seeds: &["tests/fonts/outline", "tests/fonts/broken"],
        max_len: 64 << 10,
        tokens: &[
            "glyf",
            "loca",
            "cmap",
            "head",
            "hhea",
            "hmtx",
            "maxp",
            "name",
            "CFF ",
            "CFF2",
            "fvar",
            "gvar",
            "GPOS",
            "kern",
            "OTTO",
            "ttcf",
            "\0\x01\0\0",
        ],
    },
    Target {
        name: "svg_font",
        run: svg_font,
        seeds: &["tests/fonts/svg-fonts", "tests/fonts/broken"],
        max_len: 72 << 10,
        tokens: &[
            "<font",
            "</font>",
            "<glyph",
            "<missing-glyph",
            "<font-face",
            "unicode=\"",
            "horiz-adv-x=\"",
            "units-per-em=\"",
            "ascent=\"",
            "descent=\"",
            " d=\"",
            "M",
            "L",
            "C",
            "Q",
            "A",
            "Z",
            "&#x",
            ";",
            "\"",
            "/>",
        ],
    },
    Target {
        name: "svg_drawing",
        run: svg_drawing,
        seeds: &["tests/fonts/drawings", "tests/fonts/broken"],
        max_len: 16 << 10,
        tokens: &[
            "<g",
            "</g>",
            "<path",
            "<line",
            "<polyline",
            "<use",
            "inkscape:label=\"",
            "inkscape:groupmode=\"layer\"",
            "transform=\"",
            "matrix(",
            "scale(",
            "rotate(",
            "data-advance=\"",
            "data-baseline=\"",
            "viewBox=\"",
            "id=\"",
            " d=\"",
            "<!ENTITY",
            "/>",
        ],
    },
    Target {
        name: "jhf",
        run: jhf,
        seeds: &["tests/fonts/hershey", "tests/fonts/broken"],
        max_len: 16 << 10,
        tokens: &[" R", "RR", "\n", "    1", "99999", " -1", "  "],
    },
    Target {
        name: "plan_json",
        run: plan_json,
        seeds: &["tests/plans", "tests/plans/broken"],
        max_len: 16 << 10,
        tokens: &[
            "\"glyphs\"",
            "\"strokes\"",
            "\"targets\"",
            "\"ellipse\"",
            "\"covariance\"",
            "\"velocity\"",
            "\"kerning\"",
            "\"duration\"",
            "\"version\"",
            "\"order\"",
            "\"dt\"",
            "\"kind\": \"delayed\"",
            "\"width\"",
            "\"\\ud800\"",
            "[",
            "]",
            "{",
            "}",
            ",",
            ":",
            "null",
        ],
    },
    Target {
        name: "text",
        run: text,
        seeds: &[],
        max_len: MAX_TEXT_INPUT,
        tokens: &[
            "\n", "\r\n", "\r", "\t", "\u{2028}", "\u{2029}", "\u{a0}", "\u{3000}", "\u{2009}",
            "\u{202f}", "\u{feff}", "\u{301}", "ï", "☃", "𝔸", "\u{7}", "fi", "  ",
        ],
    },
    Target {
        name: "write_plan",
        run: write_plan,
        seeds: &[],
        max_len: 4 << 10,
        tokens: &[],
    },
];

impl Target {
    /// The target called `name`.
    pub fn named(name: &str) -> Option<&'static Target> {
        TARGETS.iter().find(|t| t.name == name)
    }

    /// The words the mutator splices in: the target's own and the numbers.
    pub fn dictionary(&self) -> Vec<&'static str> {
        self.tokens.iter().chain(NUMBERS).copied().collect()
    }
}
