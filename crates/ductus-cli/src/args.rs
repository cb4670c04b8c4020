//! Command-line values of the library's enums, with their help.

use std::sync::LazyLock;

use clap::ValueEnum;
use clap::builder::PossibleValue;
use ductus::{Format, Join, PngPen};

/// `--format`: a [`Format`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FormatArg(pub(crate) Format);

impl ValueEnum for FormatArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: LazyLock<[FormatArg; 8]> = LazyLock::new(|| Format::ALL.map(FormatArg));
        &*ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        let help = match self.0 {
            Format::Plotter => {
                "Plotter SVG: single-line paths in writing order, one layer per variant"
            }
            Format::Brush => {
                "Brush SVG: filled outlines, wide where the pen is slow and thin where it is \
                 fast, tapered at both ends (--brush-width)"
            }
            Format::Nib => {
                "Broad-nib SVG: filled outlines of an italic nib held at --nib-angle (--nib-width)"
            }
            Format::Animated => {
                "Animated SVG: each stroke drawn at the speed of the pen, pausing at lifts (SMIL; \
                 plays in browsers, shows the finished writing elsewhere)"
            }
            Format::Inkml => {
                "InkML (W3C): channels X, Y (mm) and T (ms), and F with --pressure; a trace group \
                 per variant"
            }
            Format::Json => {
                "JSON (\"ductus-ink\"): every sample's time, position, velocity and acceleration"
            }
            Format::Csv => {
                "CSV: a row per sample (variant, stroke, pen, t, x, y, vx, vy, ax, ay) and a \
                 pen-up row after each stroke"
            }
            Format::Png => {
                "PNG pictures through resvg (--dpi); the variants of one file side by side in a \
                 contact sheet"
            }
        };
        Some(PossibleValue::new(self.0.name()).help(help))
    }
}

/// `--pen`: a [`PngPen`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct PngPenArg(pub(crate) PngPen);

impl ValueEnum for PngPenArg {
    fn value_variants<'a>() -> &'a [Self] {
        &[
            PngPenArg(PngPen::Line),
            PngPenArg(PngPen::Brush),
            PngPenArg(PngPen::Nib),
        ]
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(match self.0 {
            PngPen::Line => PossibleValue::new("line")
                .help("Single lines of --stroke-width, as the plotter SVG"),
            PngPen::Brush => PossibleValue::new("brush").help("The brush of --format brush"),
            PngPen::Nib => PossibleValue::new("nib").help("The broad nib of --format nib"),
        })
    }
}

/// `--join`: a [`Join`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum JoinArg {
    /// Join a letter to the next when the pen's exit and entry are close (cursive sets).
    Auto,
    /// Join every letter of a word.
    Always,
    /// Lift the pen after every stroke.
    Never,
}

impl From<JoinArg> for Join {
    fn from(arg: JoinArg) -> Join {
        match arg {
            JoinArg::Auto => Join::Auto,
            JoinArg::Always => Join::Always,
            JoinArg::Never => Join::Never,
        }
    }
}
