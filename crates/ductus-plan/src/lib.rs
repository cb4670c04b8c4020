//! Motor plans: the glyph-set model, its JSON format, stroke → plan fitting, plan → LQT problem.
//!
//! A [`GlyphSet`] holds, per character, strokes of Gaussian [`Target`]s (the minimal-intervention
//! formulation of the paper, [4.1]) and the [`Dynamics`] they were made for. It is read and
//! written as JSON ([`GlyphSet::from_json`], [`GlyphSet::to_json`]; `docs/plan-format.md`),
//! fitted to the pen strokes of a font ([`fit_source`], [`fit_stroke`]; the paper's Fig. 10 done
//! automatically), and turned into an LQT problem whose solution is the pen's movement
//! ([`stroke_problem`]).
//!
//! ```
//! use ductus_font::SourceFormat;
//! use ductus_plan::{FitOptions, fit_source};
//!
//! // A Hershey glyph: the letter "l" of a one-glyph JHF file (a vertical stroke).
//! let jhf = "12345  3KYPFPY\n";
//! let mut text = String::new();
//! for c in ' '..='l' {
//!     text.push_str(if c == 'l' { jhf } else { "12345  1JZ\n" });
//! }
//! let source = ductus_font::read(text.as_bytes(), SourceFormat::Jhf)?;
//! let fit = fit_source(&source, Some(&['l']), &FitOptions::default())?;
//! let stroke = &fit.set.glyphs[&'l'].strokes[0];
//! // The regenerated movement of the plan, in font units (y up), follows the stroke from its
//! // entry to its exit within the fit's tolerance (Hausdorff distance).
//! let motion = ductus_plan::stroke_problem(stroke, &fit.set.dynamics, fit.set.units_per_em, 1.0)?
//!     .mean()?;
//! let movement: Vec<kurbo::Point> = motion.positions.iter().map(|p| (p[0], p[1]).into()).collect();
//! let (entry, exit) = (stroke.entry.point, stroke.exit.point);
//! let source = [(entry[0], entry[1]).into(), (exit[0], exit[1]).into()];
//! let tolerance = FitOptions::default().tolerance() * fit.set.units_per_em;
//! assert!(ductus_plan::measure::hausdorff(&movement, &source) <= tolerance);
//! // And the set survives its file format.
//! let again = ductus_plan::GlyphSet::from_json(&fit.set.to_json())?;
//! assert_eq!(again, fit.set);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod figure_data;
pub mod fit;
pub mod format;
pub mod forms;
pub mod hand;
pub mod layout;
pub mod measure;
mod model;
mod solve;
pub mod stream;
pub mod word;
pub mod writer;

pub use error::{Error, Result};
pub use figure_data::{
    FigureOptions, MAX_FIGURE_SAMPLES, MAX_FIGURE_VARIABILITY, Profile, StrokeFigure, TargetFigure,
    WordFigure, glyph_figure, word_figure,
};
pub use fit::{
    FitOptions, GlyphFit, SetFit, StrokeFit, fit_char, fit_glyph, fit_source,
    fit_source_with_progress, fit_stroke,
};
pub use forms::{FontJoins, Form, PairMovement};
pub use hand::{DEFAULT_NEATNESS, Variation};
pub use layout::{Align, Layout, LayoutOptions, Line, PlacedWord, Size};
pub use model::{
    Anchor, Dynamics, Ellipse, FORMAT, GlyphPlan, GlyphSet, Metrics, StrokeKind, StrokePlan,
    Target, VERSION, VelocityTarget,
};
pub use solve::{
    JUNCTION_PRECISION, Junction, Motion, SETTLE_TIME, StrokeEnds, StrokeProblem, stroke_problem,
    stroke_problem_with_ends,
};
pub use stream::{Event, PageSide, Pages, Stream};
pub use word::{Join, WordPlan, WordStroke, auto_join_distance, word_plan};
pub use writer::{
    Extent, Hand, InkStroke, MAX_CACHED_WORDS, PageTarget, PreparedWord, WordCache, WordSlot,
    WriteOptions, Writer, place,
};

#[cfg(test)]
mod tests;
