//! The plans' own movement (`ductus trajectory`): the mean pen movement of every glyph of a
//! text, each stroke solved on its own from the plan's timing (letters not joined, no
//! variability), laid glyph by glyph along one line and written as timed ink — InkML, the
//! "ductus-ink" JSON or CSV, the formats of `ductus write`. Each glyph is a word of the
//! document (its truth the character), its strokes in the glyph's order (dots right after
//! their letter).

use std::io::Write;
use std::path::Path;

use ductus_ink::{Affine, InkStroke, map_point, map_vector};
use ductus_plan::{GlyphSet, Layout, Motion, StrokeKind, stroke_problem};
use ductus_render::ink::PenLift;
use ductus_render::inkml::InkmlWriter;
use ductus_render::samples::{CsvInkWriter, JsonInkWriter};
use ductus_render::timed::{InkOptions, Pressure, TimedInkWriter};
use rayon::prelude::*;

use crate::{Error, Format, Result, label};

/// Most characters of one text: one run writes at most this many glyphs (a long novel chapter).
pub const MAX_TEXT_CHARS: usize = 100_000;

/// The label of the document's one variant: the mean movement.
pub const VARIANT_LABEL: &str = "mean";

/// The format of a trajectory written to `path`: `asked` when given, else the timed-ink format
/// the extension of `path` names (`.inkml`, `.json`, `.csv`), else CSV.
pub fn format_of(asked: Option<Format>, path: Option<&Path>) -> Format {
    let named = || path.and_then(Format::of_path).filter(|f| f.is_timed_ink());
    asked.or_else(named).unwrap_or(Format::Csv)
}

/// The solved strokes of one character of the text.
#[derive(Clone, Debug)]
pub struct GlyphMotion {
    /// Its index in the text (characters, spaces included).
    pub index: usize,
    /// The character.
    pub c: char,
    /// Its strokes in order: their kind and mean movement.
    pub strokes: Vec<(StrokeKind, Motion)>,
}

/// The mean movement of every stroke of every character, in text order (strokes solved in
/// parallel, results in order).
pub fn mean_motions(set: &GlyphSet, text: &[char], speed: f64) -> Result<Vec<GlyphMotion>> {
    let jobs: Vec<(usize, char, usize)> = text
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            let n = set.glyphs.get(c).map_or(0, |g| g.strokes.len());
            (0..n).map(move |s| (i, *c, s))
        })
        .collect();
    let solved: Vec<Result<Motion>> = jobs
        .par_iter()
        .map(|&(i, c, s)| {
            let stroke = &set.glyphs[&c].strokes[s];
            stroke_problem(stroke, &set.dynamics, set.units_per_em, speed)
                .and_then(|p| p.mean())
                .map_err(|e| {
                    Error::from(e).at(format!("glyph {} (text index {i}), stroke {s}", label(c)))
                })
        })
        .collect();
    let mut glyphs: Vec<GlyphMotion> = text
        .iter()
        .enumerate()
        .map(|(index, &c)| GlyphMotion {
            index,
            c,
            strokes: Vec::new(),
        })
        .collect();
    for ((i, c, s), motion) in jobs.into_iter().zip(solved) {
        let kind = set.glyphs[&c].strokes[s].kind;
        glyphs[i].strokes.push((kind, motion?));
    }
    Ok(glyphs)
}

/// The strokes of `glyphs` on the page, in mm with y down: glyph after glyph along one line
/// at the layout's size, by their advances, kerning and letter spacing (a whitespace
/// character advances by the layout's space), the first glyph's origin at x = 0 and the
/// baseline at y = 0. One map of the plane ([`Affine`]) per glyph takes the points, and its
/// linear part the velocities and accelerations.
pub fn on_page(layout: &Layout<'_>, glyphs: &[GlyphMotion]) -> Vec<Vec<InkStroke>> {
    let set = layout.set();
    let scale = layout.scale();
    let mut x = 0.0;
    let mut placed = Vec::with_capacity(glyphs.len());
    for (i, g) in glyphs.iter().enumerate() {
        let page = Affine::new([scale, 0.0, 0.0, -scale, x * scale, 0.0]);
        placed.push(
            g.strokes
                .iter()
                .map(|(kind, motion)| ink(&page, *kind, motion))
                .collect(),
        );
        x += match set.glyphs.get(&g.c) {
            Some(glyph) => {
                let next = glyphs.get(i + 1).map(|n| n.c);
                let kerning = next.and_then(|n| glyph.kerning.get(&n)).copied();
                glyph.advance + kerning.unwrap_or(0.0) + layout.letter_spacing()
            }
            None => layout.space(),
        };
    }
    placed
}

/// A stroke's movement in font units mapped onto the page by `page`.
fn ink(page: &Affine, kind: StrokeKind, motion: &Motion) -> InkStroke {
    let points = |v: &[[f64; 2]]| v.iter().map(|p| map_point(page, *p)).collect();
    let vectors = |v: &[[f64; 2]]| v.iter().map(|d| map_vector(page, *d)).collect();
    InkStroke {
        delayed: kind == StrokeKind::Delayed,
        ..InkStroke::new(
            points(&motion.positions),
            vectors(&motion.velocities),
            vectors(&motion.accelerations),
            motion.dt,
        )
    }
}

/// Writes `glyphs` ([`on_page`] at `layout`'s size) to `out` in `format` — one of the timed
/// ink formats ([`Format::is_timed_ink`]) — as one variant labelled [`VARIANT_LABEL`], each glyph
/// with strokes a word whose truth is its character, and `text` as the document's text.
pub fn write<W: Write>(
    out: W,
    format: Format,
    options: &InkOptions,
    layout: &Layout<'_>,
    text: &str,
    glyphs: &[GlyphMotion],
) -> Result<W> {
    let placed = on_page(layout, glyphs);
    match format {
        Format::Inkml => write_ink(InkmlWriter::new(out, options, Some(text))?, glyphs, &placed),
        Format::Json => write_ink(
            JsonInkWriter::new(out, options, Some(text))?,
            glyphs,
            &placed,
        ),
        Format::Csv => write_ink(
            CsvInkWriter::new(out, options, Some(text))?,
            glyphs,
            &placed,
        ),
        other => Err(Error::NotTimedInk {
            format: other.name(),
        }),
    }
}

/// How `ductus trajectory` writes a text's mean movement ([`write_text`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryOptions {
    /// One of the timed-ink formats ([`Format::is_timed_ink`]).
    pub format: Format,
    /// Writing speed: every target's duration is divided by it, and the pen lifts keep pace
    /// ([`PenLift::at_tempo`]).
    pub speed: f64,
    /// Pressure derived from speed (`None`: no pressure channel).
    pub pressure: Option<Pressure>,
}

/// Writes the plans' own mean movement of `text` to `out`, as `ductus trajectory` does:
/// [`mean_motions`] of the layout's set at `options.speed`, [`write()`] at the layout's size with
/// the pen lifts at that speed. The text is checked by [`crate::text::check_short`] with the
/// limit of [`MAX_TEXT_CHARS`].
pub fn write_text<W: Write>(
    out: W,
    layout: &Layout<'_>,
    text: &str,
    options: &TrajectoryOptions,
) -> Result<W> {
    crate::text::check_short(text, MAX_TEXT_CHARS)?;
    let chars: Vec<char> = text.chars().collect();
    let glyphs = mean_motions(layout.set(), &chars, options.speed)?;
    let ink = InkOptions {
        lift: PenLift::at_tempo(options.speed),
        pressure: options.pressure,
        ..InkOptions::default()
    };
    write(out, options.format, &ink, layout, text, &glyphs)
}

fn write_ink<I: TimedInkWriter>(
    mut ink: I,
    glyphs: &[GlyphMotion],
    placed: &[Vec<InkStroke>],
) -> Result<I::Output> {
    ink.begin_variant(VARIANT_LABEL)?;
    for (g, strokes) in glyphs.iter().zip(placed) {
        if strokes.is_empty() {
            continue;
        }
        ink.begin_word(&g.c.to_string())?;
        strokes.iter().try_for_each(|s| ink.stroke(s))?;
        ink.end_word()?;
    }
    ink.end_variant()?;
    Ok(ink.finish()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ductus_plan::{LayoutOptions, Size};

    fn set() -> GlyphSet {
        GlyphSet::from_json(
            r#"{"format":"ductus-glyph-set","version":1,"name":"n","source":"s","licence":"l",
            "units_per_em":1000,"metrics":{"ascender":800,"descender":-200,"x_height":500},
            "dynamics":{"order":4,"dt":0.01,"max_displacement":50,"segment_time":0.15},
            "glyphs":{"a":{"advance":600,"kerning":{"b":-100},"strokes":[]},
                      "b":{"advance":400,"strokes":[]}}}"#,
        )
        .unwrap()
    }

    fn glyph(index: usize, c: char, strokes: Vec<(StrokeKind, Motion)>) -> GlyphMotion {
        GlyphMotion { index, c, strokes }
    }

    /// Glyphs go along the line by advance, kerning and spacing, scaled to the x-height with y
    /// down; velocities and accelerations take the linear part only.
    #[test]
    fn glyphs_are_placed_along_one_line() {
        let set = set();
        let layout = Layout::new(
            &set,
            LayoutOptions {
                size: Size::XHeight(5.0),
                ..LayoutOptions::default()
            },
        )
        .unwrap();
        assert_eq!(layout.scale(), 0.01);
        let motion = Motion {
            dt: 0.01,
            positions: vec![[0.0, 0.0], [100.0, 500.0]],
            velocities: vec![[10.0, 20.0], [0.0, -30.0]],
            accelerations: vec![[1.0, 2.0], [3.0, 4.0]],
        };
        let strokes = |kind| vec![(kind, motion.clone())];
        let glyphs = [
            glyph(0, 'a', strokes(StrokeKind::Main)),
            glyph(1, 'b', strokes(StrokeKind::Delayed)),
            glyph(2, ' ', vec![]),
            glyph(3, 'a', strokes(StrokeKind::Main)),
        ];
        let placed = on_page(&layout, &glyphs);
        assert_eq!(
            placed.iter().map(Vec::len).collect::<Vec<_>>(),
            [1, 1, 0, 1]
        );
        let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-12;
        // a at 0; b after a's advance less the kerning; the second a after b and a space
        // (0.3 em, the set having no space glyph).
        for (strokes, x0) in [(&placed[0], 0.0), (&placed[1], 5.0), (&placed[3], 12.0)] {
            let s = &strokes[0];
            assert!(close(s.points[0], [x0, 0.0]), "{:?} vs {x0}", s.points);
            assert!(close(s.points[1], [x0 + 1.0, -5.0]), "{:?}", s.points);
            assert!(close(s.velocities[0], [0.1, -0.2]), "{:?}", s.velocities);
            assert!(
                close(s.accelerations[1], [0.03, -0.04]),
                "{:?}",
                s.accelerations
            );
            assert_eq!(s.dt, 0.01);
        }
        assert!(!placed[0][0].delayed && placed[1][0].delayed);
    }

    /// A text's trajectory is its glyphs' mean motions written as timed ink; a text over the
    /// limit is refused.
    #[test]
    fn texts_are_written_whole_or_refused() {
        let set = crate::test_util::scripts();
        let chars: Vec<char> = "l l".chars().collect();
        let glyphs = mean_motions(&set, &chars, 2.0).unwrap();
        assert_eq!(glyphs[0].strokes.len(), 1);
        let layout = crate::test_util::default_layout(&set);
        let options = TrajectoryOptions {
            format: Format::Csv,
            speed: 2.0,
            pressure: Some(Pressure::default()),
        };
        let csv = write_text(Vec::new(), &layout, "l l", &options).unwrap();
        let ink = InkOptions {
            lift: PenLift::at_tempo(2.0),
            pressure: Some(Pressure::default()),
            ..InkOptions::default()
        };
        let expected = write(Vec::new(), Format::Csv, &ink, &layout, "l l", &glyphs).unwrap();
        assert_eq!(csv, expected);
        let long = "l".repeat(MAX_TEXT_CHARS + 1);
        let e = write_text(Vec::new(), &layout, &long, &options).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "a text of {} characters is beyond the limit of {MAX_TEXT_CHARS}",
                MAX_TEXT_CHARS + 1
            )
        );
    }

    /// The extension names the format when it names one of timed ink.
    #[test]
    fn the_format_follows_the_extension() {
        let of = |p: &str| format_of(None, Some(Path::new(p)));
        assert_eq!(of("a.inkml"), Format::Inkml);
        assert_eq!(of("a.JSON"), Format::Json);
        assert_eq!(of("a.csv"), Format::Csv);
        assert_eq!(of("a.svg"), Format::Csv);
        assert_eq!(of("a"), Format::Csv);
        assert_eq!(format_of(None, None), Format::Csv);
        let asked = Some(Format::Inkml);
        assert_eq!(format_of(asked, Some(Path::new("a.json"))), Format::Inkml);
    }

    /// Each glyph with strokes is a word of the timed ink, its truth the character; a format
    /// that is not timed ink is refused.
    #[test]
    fn glyphs_are_the_words_of_the_timed_ink() {
        let set = set();
        let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
        let motion = Motion {
            dt: 0.01,
            positions: vec![[0.0, 0.0], [100.0, 0.0]],
            velocities: vec![[0.0, 0.0], [0.0, 0.0]],
            accelerations: vec![[0.0, 0.0], [0.0, 0.0]],
        };
        let glyphs = [
            glyph(0, '"', vec![(StrokeKind::Main, motion.clone())]),
            glyph(1, ' ', vec![]),
            glyph(2, 'a', vec![(StrokeKind::Delayed, motion)]),
        ];
        let options = InkOptions::default();
        let json = write(Vec::new(), Format::Json, &options, &layout, "\" a", &glyphs).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
        assert_eq!(v["format"], "ductus-ink");
        assert_eq!(v["text"], "\" a");
        let strokes = v["variants"][0]["strokes"].as_array().unwrap();
        assert_eq!(v["variants"][0]["label"], VARIANT_LABEL);
        assert_eq!(strokes.len(), 2);
        assert_eq!(strokes[0]["word"], "\"");
        assert_eq!(strokes[1]["word"], "a");
        let err = write(Vec::new(), Format::Brush, &options, &layout, "a", &glyphs).unwrap_err();
        assert!(err.to_string().contains("brush"), "{err}");
    }
}
