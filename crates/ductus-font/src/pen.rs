//! Pen strokes: the paths of one glyph in writing order and direction.

use kurbo::{BezPath, Point, Vec2};
use serde::{Deserialize, Serialize};

use crate::{Metrics, SourceGlyph};

/// Whether a stroke belongs to the letter body or is written after the word.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrokeKind {
    /// Part of the letter body, written in order.
    #[default]
    Main,
    /// A small mark (i/j dot, t/f bar, accent) written after the word body.
    Delayed,
}

/// One stroke of a glyph, oriented in writing direction.
#[derive(Clone, Debug, PartialEq)]
pub struct PenStroke {
    /// The pen path (one subpath) in font units, y up, starting where the pen goes down.
    pub path: BezPath,
    /// Main or delayed.
    pub kind: StrokeKind,
    /// Where the pen goes down.
    pub entry: Point,
    /// Unit direction of travel at the entry.
    pub entry_tangent: Vec2,
    /// Where the pen lifts.
    pub exit: Point,
    /// Unit direction of travel at the exit.
    pub exit_tangent: Vec2,
}

/// Orders and orients the paths of one glyph like a writer.
pub fn pen_strokes(glyph: &SourceGlyph, metrics: &Metrics) -> Vec<PenStroke> {
    let _ = (glyph, metrics);
    Vec::new()
}
