//! A figure like the paper's Fig. 2–4 of a text: the Gaussians of its motor plans as ellipses,
//! the mean movement, samples of its distribution, and the speed and command profiles, laid
//! out on the page (`ductus figure`). [`ductus_render::figure_svg`] draws it.

use ductus_plan::{Extent, FigureOptions, Layout, StrokeFigure, WordFigure, word_figure};
use ductus_render::ink::{Clock, PenLift};
use ductus_render::{Figure, FigureStroke, Gaussian, Trace};
use rayon::prelude::*;

use crate::Result;

/// Most characters of a figure's text: a figure is a word or a short phrase; a long text makes
/// a figure wider than any page and its profiles unreadable.
pub const MAX_TEXT_CHARS: usize = 200;

/// Most sampled points of a figure: its samples times the time steps of its text's movement.
/// Each is a point of a gray path in the SVG (and of two profiles): 2.5 million make a figure
/// of about 65 MB, drawn in about 230 MB of memory. 200 characters allow about 200 samples, a
/// word the most there are ([`ductus_plan::MAX_FIGURE_SAMPLES`]).
pub const MAX_SAMPLED_POINTS: u64 = 2_500_000;

/// The figure of `text` laid out by `layout` (words in parallel, in order): every stroke on the
/// page in millimetres, on one time line with the default pen lifts between strokes. Give
/// `options.letter_spacing` the layout's ([`Layout::letter_spacing`]). The text is checked by
/// [`crate::text::check_short`] with the limit of [`MAX_TEXT_CHARS`], and its samples times its
/// time steps against [`MAX_SAMPLED_POINTS`], before anything is solved.
pub fn text_figure(layout: &Layout<'_>, text: &str, options: &FigureOptions) -> Result<Figure> {
    crate::text::check_short(text, MAX_TEXT_CHARS)?;
    options.validate()?;
    let set = layout.set();
    let steps = set.steps_of(text, 1.0);
    let points = steps.saturating_mul(options.samples as u64);
    if points > MAX_SAMPLED_POINTS {
        return Err(crate::Error::FigureTooLarge {
            samples: options.samples,
            steps,
            limit: MAX_SAMPLED_POINTS,
        });
    }
    let extent = Extent::of(layout, text);
    let slots: Vec<_> =
        ductus_plan::place(layout, text, 0.0, 0.0, extent.block(layout), None).collect();
    let words: Vec<WordFigure> = slots
        .par_iter()
        .map(|slot| word_figure(set, &slot.chars, slot.index, options))
        .collect::<ductus_plan::Result<_>>()?;
    let scale = layout.scale();
    let mut clock = Clock::new(PenLift::default());
    let mut strokes = Vec::new();
    for (slot, word) in slots.iter().zip(&words) {
        for stroke in &word.strokes {
            let page = |p: [f64; 2]| [slot.x + scale * p[0], slot.baseline - scale * p[1]];
            let figure = on_page(stroke, scale, page);
            let (first, last) = match (figure.mean.points.first(), figure.mean.points.last()) {
                (Some(a), Some(b)) => (*a, *b),
                _ => continue,
            };
            let duration = figure.mean.points.len().saturating_sub(1) as f64 * stroke.dt;
            let start = clock.start(first, last, duration);
            strokes.push(FigureStroke { start, ..figure });
        }
    }
    let order = set.dynamics.order;
    Ok(Figure {
        title: text.replace('\n', " "),
        strokes,
        command_label: format!("command ({}) |u|", derivative_name(order)),
        command_unit: format!("mm/s{}", superscript(order)),
    })
}

/// A stroke of font units (y up) on the page: positions through `page`, lengths times `scale`
/// mm per font unit, covariances mirrored (y down).
fn on_page(stroke: &StrokeFigure, scale: f64, page: impl Fn([f64; 2]) -> [f64; 2]) -> FigureStroke {
    let trace = |p: &ductus_plan::Profile| Trace {
        points: p.positions.iter().map(|&q| page(q)).collect(),
        speeds: p.speeds.iter().map(|v| v * scale).collect(),
        commands: p.commands.iter().map(|v| v * scale).collect(),
    };
    let s2 = scale * scale;
    FigureStroke {
        start: 0.0,
        dt: stroke.dt,
        gaussians: stroke
            .targets
            .iter()
            .map(|t| {
                let [[a, b], [c, d]] = t.covariance;
                Gaussian {
                    mean: page(t.mean),
                    covariance: [[a * s2, -b * s2], [-c * s2, d * s2]],
                    start: t.start,
                    end: t.end,
                }
            })
            .collect(),
        mean: trace(&stroke.mean),
        samples: stroke.samples.iter().map(trace).collect(),
    }
}

/// The name of the n-th derivative of position (the command of a chain of order n).
fn derivative_name(order: usize) -> &'static str {
    match order {
        1 => "velocity",
        2 => "acceleration",
        3 => "jerk",
        4 => "snap",
        5 => "crackle",
        6 => "pop",
        _ => "derivative",
    }
}

/// `n` in superscript digits (`⁴`; nothing for 1).
fn superscript(n: usize) -> String {
    if n == 1 {
        return String::new();
    }
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string()
        .bytes()
        .map(|b| DIGITS[usize::from(b - b'0')])
        .collect()
}

#[cfg(test)]
mod tests {
    use ductus_plan::Join;

    use super::*;
    use crate::Error;

    /// A word's figure has its strokes one after the other in time, its Gaussians on the page;
    /// a text over the limit is refused before anything is computed.
    #[test]
    fn a_word_is_a_figure_and_a_long_text_is_refused() {
        let set = crate::test_util::scripts();
        let layout = crate::test_util::default_layout(&set);
        let options = FigureOptions {
            join: Join::Auto,
            letter_spacing: layout.letter_spacing(),
            samples: 2,
            variability: 1.0,
            seed: 0,
        };
        let figure = text_figure(&layout, "n", &options).unwrap();
        assert_eq!(figure.title, "n");
        assert_eq!(figure.strokes.len(), 1);
        assert_eq!(figure.strokes[0].samples.len(), 2);
        assert!(!figure.strokes[0].gaussians.is_empty());
        assert_eq!(figure.command_label, "command (snap) |u|");
        let long = "n".repeat(MAX_TEXT_CHARS + 1);
        let e = text_figure(&layout, &long, &options).unwrap_err();
        assert!(
            matches!(
                e,
                Error::TextTooLong {
                    chars: 201,
                    limit: 200
                }
            ),
            "{e}"
        );
        // Samples times steps beyond the limit: refused at once, with the numbers. The steps
        // are those of the glyphs' strokes each on its own, close to the joined movement's.
        let long = "minimum ".repeat(25);
        let steps = set.steps_of(&long, 1.0);
        let most = (MAX_SAMPLED_POINTS / steps) as usize;
        assert!((2..1000).contains(&most), "{steps}");
        let many = FigureOptions {
            samples: most + 1,
            ..options
        };
        let e = text_figure(&layout, &long, &many).unwrap_err();
        assert!(
            matches!(e, Error::FigureTooLarge { steps: s, limit: MAX_SAMPLED_POINTS, .. } if s == steps),
            "{e}"
        );
        let few = FigureOptions {
            samples: 2,
            ..options
        };
        let sampled = text_figure(&layout, &long, &few).unwrap();
        let points: usize = sampled
            .strokes
            .iter()
            .flat_map(|s| &s.samples)
            .map(|s| s.points.len())
            .sum();
        let ratio = points as f64 / (2 * steps) as f64;
        assert!(
            (0.8..=1.05).contains(&ratio),
            "{points} points of {steps} steps"
        );
        for (text, what) in [(" \n ", "nothing to write"), ("n\u{1b}", "U+001B")] {
            let e = text_figure(&layout, text, &options).unwrap_err();
            assert!(e.to_string().contains(what), "{text:?}: {e}");
        }
    }
}
