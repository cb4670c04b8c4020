//! Motor plans: the glyph-set model, its JSON format, stroke → plan fitting, plan → LQT problem.

mod error;
pub mod fit;
pub mod format;
pub mod measure;
mod model;
mod solve;

pub use error::{Error, Result};
pub use fit::{FitOptions, GlyphFit, SetFit, StrokeFit, fit_glyph, fit_source, fit_stroke};
pub use model::{
    Anchor, Dynamics, Ellipse, FORMAT, GlyphPlan, GlyphSet, Metrics, StrokeKind, StrokePlan,
    Target, VERSION, VelocityTarget,
};
pub use solve::{Motion, StrokeProblem, stroke_problem};

#[cfg(test)]
mod tests;
