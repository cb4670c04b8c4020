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

/// Most time steps of one glyph's strokes together, as `ductus write` allows a glyph (it solves
/// a glyph's movement as one problem of at most [`ductus_mpc::MAX_STEPS`]): a glyph beyond it
/// is no letter but a plan of hour-long targets.
pub const MAX_GLYPH_STEPS: u64 = ductus_mpc::MAX_STEPS as u64;

/// Most time steps of a text's trajectory in all (a sample each): 100 000 characters of the
/// embedded sets take about 10 million; 25 million samples are about 1.5 GB of CSV.
pub const MAX_TRAJECTORY_STEPS: u64 = 25_000_000;

/// Time steps solved and written at a time: what bounds the memory of a trajectory (about
/// 100 bytes a step, movement and page coordinates), whatever the text's length.
const CHUNK_STEPS: u64 = 200_000;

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
    mean_motions_from(set, text, 0, speed)
}

/// [`mean_motions`] of the characters `text`, which begin at index `first` of the whole text.
fn mean_motions_from(
    set: &GlyphSet,
    text: &[char],
    first: usize,
    speed: f64,
) -> Result<Vec<GlyphMotion>> {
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
                    let i = first + i;
                    Error::from(e).at(format!("glyph {} (text index {i}), stroke {s}", label(c)))
                })
        })
        .collect();
    let mut glyphs: Vec<GlyphMotion> = text
        .iter()
        .enumerate()
        .map(|(index, &c)| GlyphMotion {
            index: first + index,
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

/// The time steps of each character of `text` (0 for one without strokes), each checked
/// against [`MAX_GLYPH_STEPS`] and their sum against [`MAX_TRAJECTORY_STEPS`]: refused before
/// any stroke is solved.
fn steps_of(set: &GlyphSet, text: &[char], speed: f64) -> Result<Vec<u64>> {
    let mut steps_of_glyph = std::collections::HashMap::new();
    let mut total: u64 = 0;
    let mut out = Vec::with_capacity(text.len());
    for &c in text {
        let steps = *steps_of_glyph.entry(c).or_insert_with(|| {
            set.glyphs
                .get(&c)
                .map_or(0, |g| g.steps(set.dynamics.dt, speed))
        });
        if steps > MAX_GLYPH_STEPS {
            return Err(Error::TooManySteps {
                what: format!("glyph {}", label(c)),
                steps,
                limit: MAX_GLYPH_STEPS,
            });
        }
        total = total.saturating_add(steps);
        out.push(steps);
    }
    if total > MAX_TRAJECTORY_STEPS {
        return Err(Error::TooManySteps {
            what: "the text's trajectory".into(),
            steps: total,
            limit: MAX_TRAJECTORY_STEPS,
        });
    }
    Ok(out)
}

/// The strokes of `glyphs` on the page, in mm with y down: glyph after glyph along one line
/// at the layout's size, by their advances, kerning and letter spacing (a whitespace
/// character advances by the layout's space), the first glyph's origin at x = 0 and the
/// baseline at y = 0. One map of the plane ([`Affine`]) per glyph takes the points, and its
/// linear part the velocities and accelerations.
pub fn on_page(layout: &Layout<'_>, glyphs: &[GlyphMotion]) -> Vec<Vec<InkStroke>> {
    place(layout, glyphs, None, &mut 0.0)
}

/// [`on_page`] of a run of glyphs that starts at `x` (em, moved on past them) and that the
/// character `next` follows (for its kerning).
fn place(
    layout: &Layout<'_>,
    glyphs: &[GlyphMotion],
    next: Option<char>,
    x: &mut f64,
) -> Vec<Vec<InkStroke>> {
    let scale = layout.scale();
    let mut placed = Vec::with_capacity(glyphs.len());
    for (i, g) in glyphs.iter().enumerate() {
        let page = Affine::new([scale, 0.0, 0.0, -scale, *x * scale, 0.0]);
        placed.push(
            g.strokes
                .iter()
                .map(|(kind, motion)| ink(&page, *kind, motion))
                .collect(),
        );
        *x += advance(layout, g.c, glyphs.get(i + 1).map(|n| n.c).or(next));
    }
    placed
}

/// How far the pen moves on after the character `c` when `next` follows it, em: its advance,
/// its kerning with `next` and the letter spacing (a character without a glyph, whitespace,
/// advances by the layout's space).
fn advance(layout: &Layout<'_>, c: char, next: Option<char>) -> f64 {
    match layout.set().glyphs.get(&c) {
        Some(glyph) => {
            let kerning = next.and_then(|n| glyph.kerning.get(&n)).copied();
            glyph.advance + kerning.unwrap_or(0.0) + layout.letter_spacing()
        }
        None => layout.space(),
    }
}

/// Refuses a line longer than the page coordinates the writers accept
/// ([`ductus_render::svg::MAX_COORDINATE`]), before any stroke is solved.
fn check_length(layout: &Layout<'_>, text: &[char]) -> Result<()> {
    let ems: f64 = (0..text.len())
        .map(|i| advance(layout, text[i], text.get(i + 1).copied()))
        .sum();
    // An em of room for the strokes of the last glyph beyond its advance.
    let mm = (ems.abs() + 1.0) * layout.scale();
    let limit = ductus_render::svg::MAX_COORDINATE;
    if mm > limit {
        return Err(Error::LineTooLong { mm, limit });
    }
    Ok(())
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
///
/// The text is solved and written [`CHUNK_STEPS`] at a time, so memory stays bounded however
/// long it is; before any is solved, every glyph's steps are checked against
/// [`MAX_GLYPH_STEPS`], all of them against [`MAX_TRAJECTORY_STEPS`], and the line's length
/// against the page's limit ([`Error::LineTooLong`]).
pub fn write_text<W: Write>(
    out: W,
    layout: &Layout<'_>,
    text: &str,
    options: &TrajectoryOptions,
) -> Result<W> {
    write_in_chunks(out, layout, text, options, CHUNK_STEPS)
}

/// [`write_text`], solving and writing `chunk_steps` steps at a time.
fn write_in_chunks<W: Write>(
    out: W,
    layout: &Layout<'_>,
    text: &str,
    options: &TrajectoryOptions,
    chunk_steps: u64,
) -> Result<W> {
    crate::text::check_short(text, MAX_TEXT_CHARS)?;
    let chars: Vec<char> = text.chars().collect();
    check_length(layout, &chars)?;
    let steps = steps_of(layout.set(), &chars, options.speed)?;
    let ink = InkOptions {
        lift: PenLift::at_tempo(options.speed),
        pressure: options.pressure,
        ..InkOptions::default()
    };
    let chunks = Chunks {
        layout,
        chars: &chars,
        steps: &steps,
        speed: options.speed,
        chunk_steps,
    };
    match options.format {
        Format::Inkml => chunks.write(InkmlWriter::new(out, &ink, Some(text))?),
        Format::Json => chunks.write(JsonInkWriter::new(out, &ink, Some(text))?),
        Format::Csv => chunks.write(CsvInkWriter::new(out, &ink, Some(text))?),
        other => Err(Error::NotTimedInk {
            format: other.name(),
        }),
    }
}

/// A text's characters, solved and written a chunk of about `chunk_steps` at a time.
struct Chunks<'a> {
    layout: &'a Layout<'a>,
    chars: &'a [char],
    /// The steps of each character.
    steps: &'a [u64],
    speed: f64,
    chunk_steps: u64,
}

impl Chunks<'_> {
    fn write<I: TimedInkWriter>(&self, mut ink: I) -> Result<I::Output> {
        ink.begin_variant(VARIANT_LABEL)?;
        let (mut start, mut x) = (0, 0.0);
        while start < self.chars.len() {
            let mut end = start;
            let mut steps = 0;
            while end < self.chars.len()
                && (end == start || steps + self.steps[end] <= self.chunk_steps)
            {
                steps += self.steps[end];
                end += 1;
            }
            let set = self.layout.set();
            let glyphs = mean_motions_from(set, &self.chars[start..end], start, self.speed)?;
            let next = self.chars.get(end).copied();
            let placed = place(self.layout, &glyphs, next, &mut x);
            write_words(&mut ink, &glyphs, &placed)?;
            start = end;
        }
        ink.end_variant()?;
        Ok(ink.finish()?)
    }
}

/// Each glyph with strokes as a word of `ink`, its truth the character.
fn write_words<I: TimedInkWriter>(
    ink: &mut I,
    glyphs: &[GlyphMotion],
    placed: &[Vec<InkStroke>],
) -> Result<()> {
    for (g, strokes) in glyphs.iter().zip(placed) {
        if strokes.is_empty() {
            continue;
        }
        ink.begin_word(&g.c.to_string())?;
        strokes.iter().try_for_each(|s| ink.stroke(s))?;
        ink.end_word()?;
    }
    Ok(())
}

fn write_ink<I: TimedInkWriter>(
    mut ink: I,
    glyphs: &[GlyphMotion],
    placed: &[Vec<InkStroke>],
) -> Result<I::Output> {
    ink.begin_variant(VARIANT_LABEL)?;
    write_words(&mut ink, glyphs, placed)?;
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

    /// A text of several chunks streams through in bounded pieces and writes, byte for byte,
    /// what the whole text solved at once writes; kerning across a chunk's end included.
    #[test]
    fn a_long_text_streams_to_the_same_bytes() {
        let mut set = crate::test_util::scripts();
        for (a, b) in [('W', 'a'), ('A', 'V'), ('T', 'y'), ('.', ' ')] {
            let kerning = &mut set.glyphs.get_mut(&a).unwrap().kerning;
            kerning.insert(b, -80.0);
        }
        let layout = crate::test_util::default_layout(&set);
        let text = "Wave to AV, Ty. ".repeat(5);
        let chars: Vec<char> = text.chars().collect();
        let steps: u64 = steps_of(&set, &chars, 1.0).unwrap().iter().sum();
        // Every character a chunk of its own: each kerned pair is split between two.
        let chunk = 1;
        assert!(steps > 1000, "{steps} steps");
        let options = TrajectoryOptions {
            format: Format::Inkml,
            speed: 1.0,
            pressure: None,
        };
        let streamed = write_in_chunks(Vec::new(), &layout, &text, &options, chunk).unwrap();
        assert!(streamed == write_text(Vec::new(), &layout, &text, &options).unwrap());
        let glyphs = mean_motions(&set, &chars, 1.0).unwrap();
        let ink = InkOptions {
            lift: PenLift::at_tempo(1.0),
            ..InkOptions::default()
        };
        let whole = write(Vec::new(), Format::Inkml, &ink, &layout, &text, &glyphs).unwrap();
        assert!(streamed == whole, "the streamed trajectory differs");
    }

    /// A glyph of more steps than a glyph may take, a text of more steps in all, and a line
    /// longer than page coordinates go are refused before anything is solved.
    #[test]
    fn oversized_trajectories_are_refused_before_the_work() {
        let options = TrajectoryOptions {
            format: Format::Csv,
            speed: 1.0,
            pressure: None,
        };
        let refused = |text: &str, layout: &Layout<'_>| match write_text(
            Vec::new(),
            layout,
            text,
            &options,
        ) {
            Ok(_) => panic!("{} characters written", text.len()),
            Err(e) => e,
        };
        let mut set = crate::test_util::scripts();
        {
            let layout = crate::test_util::default_layout(&set);
            let e = refused(&"m".repeat(30_000), &layout);
            assert!(
                matches!(e, Error::LineTooLong { mm, limit } if mm > limit),
                "{e}"
            );
        }
        let chars: Vec<char> = "l".repeat(20_000).chars().collect();
        let steps = steps_of(&set, &chars, 0.01).unwrap_err();
        assert!(
            matches!(&steps, Error::TooManySteps { what, limit: MAX_TRAJECTORY_STEPS, .. } if what == "the text's trajectory"),
            "{steps}"
        );
        // One glyph of 256 strokes of four minutes each.
        let l = set.glyphs.get_mut(&'l').unwrap();
        let stroke = l.strokes[0].clone();
        l.strokes = vec![stroke; 256];
        for stroke in &mut l.strokes {
            for target in &mut stroke.targets {
                target.duration = 59.0;
            }
        }
        let layout = crate::test_util::default_layout(&set);
        let e = refused("l", &layout).to_string();
        assert!(
            e.starts_with("glyph 'l' takes ") && e.ends_with("beyond the limit of 1000000"),
            "{e}"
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
