//! Command-line values of the library's enums, with their help.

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

value_enum! {
    /// `--format`: a [`Format`], by its name ([`Format::name`]).
    FormatArg => Format {
        /// Plotter SVG: single-line paths in writing order, one layer per variant
        Plotter,
        /// Brush SVG: filled outlines, wide where the pen is slow and thin where it is fast,
        /// tapered at both ends (--brush-width)
        Brush,
        /// Broad-nib SVG: filled outlines of an italic nib held at --nib-angle (--nib-width)
        Nib,
        /// Animated SVG: each stroke drawn at the speed of the pen, pausing at lifts (SMIL; plays
        /// in browsers, shows the finished writing elsewhere)
        Animated,
        /// InkML (W3C): channels X, Y (mm) and T (ms), and F with --pressure; a trace group per
        /// variant
        Inkml,
        /// JSON ("ductus-ink"): every sample's time, position, velocity and acceleration
        Json,
        /// CSV: a row per sample (variant, stroke, pen, t, x, y, vx, vy, ax, ay) and a pen-up row
        /// after each stroke
        Csv,
        /// PNG pictures through resvg (--dpi); the variants of one file side by side in a
        /// contact sheet
        Png,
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

#[cfg(test)]
mod tests {
    use clap::ValueEnum;

    use super::*;

    /// `--format` takes every format by the library's own name for it, in its order.
    #[test]
    fn format_values_are_the_library_names() {
        let names: Vec<String> = FormatArg::value_variants()
            .iter()
            .map(|v| v.to_possible_value().unwrap().get_name().to_owned())
            .collect();
        let library: Vec<&str> = Format::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(names, library);
        for v in FormatArg::value_variants() {
            assert_eq!(v.to_possible_value().unwrap().get_name(), Format::from(*v).name());
        }
    }
}
