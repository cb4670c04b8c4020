//! Command-line values of the library's enums, with their help.

use std::sync::LazyLock;

use clap::ValueEnum;
use clap::builder::PossibleValue;
use ductus::text::Missing;
use ductus::typeface::FontPen;
use ductus::{Align, Format, Join, PngPen};

/// Declares a command-line value enum (clap's `ValueEnum`: each variant's doc comment is its
/// help, its name in kebab case its value) mirroring the library enum `$lib` variant for
/// variant, and its conversion into it.
macro_rules! value_enum {
    ($(#[$attr:meta])* $name:ident => $lib:ident { $($(#[$doc:meta])* $variant:ident,)* }) => {
        $(#[$attr])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
        pub(crate) enum $name {
            $($(#[$doc])* $variant,)*
        }

        impl From<$name> for $lib {
            fn from(arg: $name) -> $lib {
                match arg {
                    $($name::$variant => $lib::$variant,)*
                }
            }
        }
    };
}

/// `--format`: a [`Format`], by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FormatArg(pub(crate) Format);

/// The help of each `--format` value, in the order of [`Format::ALL`].
const FORMAT_HELP: [&str; 8] = [
    "Plotter SVG: single-line paths in writing order, one layer per variant",
    "Brush SVG: filled outlines, wide where the pen is slow and thin where it is fast, tapered at \
     both ends (--brush-width)",
    "Broad-nib SVG: filled outlines of an italic nib held at --nib-angle (--nib-width)",
    "Animated SVG: each stroke drawn at the speed of the pen, pausing at lifts (SMIL; plays in \
     browsers, shows the finished writing elsewhere)",
    "InkML (W3C): channels X, Y (mm) and T (ms), and F with --pressure; a trace group per variant",
    "JSON (\"ductus-ink\"): every sample's time, position, velocity and acceleration",
    "CSV: a row per sample (variant, stroke, pen, t, x, y, vx, vy, ax, ay) and a pen-up row after \
     each stroke",
    "PNG pictures through resvg (--dpi); the variants of one file side by side in a contact sheet",
];

impl ValueEnum for FormatArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: LazyLock<[FormatArg; 8]> = LazyLock::new(|| Format::ALL.map(FormatArg));
        &*ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        let i = Format::ALL.iter().position(|f| *f == self.0)?;
        Some(PossibleValue::new(self.0.name()).help(*FORMAT_HELP.get(i)?))
    }
}

value_enum! {
    /// `--pen`: a [`PngPen`].
    #[derive(Default)]
    PngPenArg => PngPen {
        /// Single lines of --stroke-width, as the plotter SVG
        #[default]
        Line,
        /// The brush of --format brush
        Brush,
        /// The broad nib of --format nib
        Nib,
    }
}

value_enum! {
    /// `--join`: a [`Join`].
    JoinArg => Join {
        /// Join a letter to the next when the pen's exit and entry are close (cursive sets).
        Auto,
        /// Join every letter of a word.
        Always,
        /// Lift the pen after every stroke.
        Never,
    }
}

value_enum! {
    /// `--align`: an [`Align`].
    AlignArg => Align {
        Left,
        Center,
        Right,
    }
}

value_enum! {
    /// `--missing`: a [`Missing`].
    MissingArg => Missing {
        /// Leave the character out, with a warning naming it.
        Skip,
        /// Stop with an error naming every missing character.
        Fail,
        /// Take it from the --fallback set (required), and skip what that lacks too.
        Fallback,
    }
}

value_enum! {
    /// `ductus trajectory --format`: a [`Format`] of timed ink.
    InkFormat => Format {
        /// CSV: a row per sample (variant, stroke, pen, t, x, y, vx, vy, ax, ay) and a pen-up row
        /// after each stroke.
        Csv,
        /// JSON ("ductus-ink"): every sample, each stroke with its glyph as its word.
        Json,
        /// InkML (W3C): a trace group per glyph, its character as the truth.
        Inkml,
    }
}

value_enum! {
    /// `ductus font --pen`: a [`FontPen`].
    FontPenArg => FontPen {
        /// Speed brush: wide where the pen is slow, thin where it is fast, tapered ends.
        Brush,
        /// Broad italic nib held at 35°.
        Nib,
        /// Round pen of constant width: a monoline font.
        Line,
        /// The pen's open paths in an OpenType-SVG table, with the line pen's outline as fallback.
        SingleLine,
    }
}
