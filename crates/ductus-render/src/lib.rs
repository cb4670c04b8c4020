//! The output side of ductus: pen polylines (millimetres, y down) to plotter SVG and PNG.
//!
//! [`SvgWriter`] streams strokes into an SVG that follows plotter conventions (real units,
//! `fill="none"` single-line paths, one Inkscape layer per pen or variant, writing order kept,
//! fixed-precision coordinates); [`svg_to_png`] and [`svg_to_gray`] draw any SVG on white paper
//! at a given resolution; [`AnimatedSvgWriter`] writes timed strokes ([`ink::InkStroke`]) as an
//! SVG that a browser plays at the speed of the movement. The crate knows nothing of fonts or
//! plans: it takes plain points.
//!
//! Timed strokes ([`ink::InkStroke`], the one ink type of `ductus-ink`: positions, velocities, accelerations every `dt`) go to
//! InkML ([`InkmlWriter`]), JSON ([`JsonInkWriter`]) or CSV ([`CsvInkWriter`]), each variant
//! on its own time line with pen lifts between strokes ([`timed`], [`TimedInkWriter`]). The
//! sheet of a set's plans ([`sheet::plan_sheet`]) and the paper's figures ([`figure_svg`]) are
//! drawn from plain data too: paths, Gaussians and points.
//!
//! ```
//! use ductus_render::{Page, SvgOptions, SvgWriter};
//!
//! let mut svg = SvgWriter::new(Vec::new(), Page::A4, &SvgOptions::default(), Some("hello"), None)?;
//! svg.begin_layer("variant 1")?;
//! // A 10 mm horizontal stroke, 100 mm from the top; its 11 points are on one line, so two
//! // remain after simplification.
//! let stroke: Vec<[f64; 2]> = (0..=10).map(|i| [20.0 + f64::from(i), 100.0]).collect();
//! svg.stroke(&stroke)?;
//! let text = String::from_utf8(svg.finish()?)?;
//! assert!(text.contains(r#"width="210mm" height="297mm" viewBox="0 0 210 297""#));
//! assert!(text.contains(r#"<path d="M 20.00,100.00 L 30.00,100.00"/>"#));
//!
//! // And on paper, at 300 dpi: an A4 page of 2480 × 3508 pixels.
//! let image = ductus_render::svg_to_gray(text.as_bytes(), 300.0)?;
//! assert_eq!((image.width, image.height), (2480, 3508));
//! let row = (100.0 / 25.4 * 300.0) as u32;
//! let x = (25.0 / 25.4 * 300.0) as u32;
//! assert!(image.get(x, row).is_some_and(|luma| luma < 128));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod animate;
pub mod brush;
mod error;
pub mod figure;
pub mod ink;
pub mod inkml;
pub mod png;
pub mod samples;
pub mod sheet;
pub mod svg;
pub mod text;
pub mod timed;

pub use animate::{AnimatedSvgWriter, AnimationOptions};
pub use brush::{Brush, Nib, SpeedBrush, outline};
pub use error::{Error, Result};
pub use figure::{Figure, FigureOptions, FigureStroke, Gaussian, Trace, figure_svg};
pub use inkml::InkmlWriter;
pub use png::{GrayImage, MAX_DPI, MAX_PIXELS, svg_to_gray, svg_to_png};
pub use samples::{CsvInkWriter, JsonInkWriter};
pub use svg::{
    MAX_COLOUR_LEN, MAX_COORDINATE, MAX_PAGE_SIZE, MAX_PRECISION, MAX_STROKE_WIDTH, Page,
    SvgOptions, SvgWriter, simplify,
};
pub use timed::{InkOptions, Pressure, TimedInkWriter};
