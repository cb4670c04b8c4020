//! The target of plan → write: a random but valid glyph set built from the fuzzer's bytes (a
//! few glyphs of a few strokes of a few targets, bounded durations), a word or two written with
//! it by the library's writer, and the ink checked finite.

use std::collections::BTreeMap;

use ductus::plan::writer::{MAX_TEMPO, MIN_TEMPO, place};
use ductus::plan::{
    Anchor, Dynamics, Ellipse, GlyphPlan, Metrics, StrokeKind, StrokePlan, Target, VelocityTarget,
};
use ductus::{
    Align, Format, GlyphSet, InkStroke, JobOptions, Join, Layout, LayoutOptions, Size, Variation,
    WriteOptions, Writer,
};

/// The characters a random set draws its glyphs from (letters, so that joining applies).
const CHARS: [char; 8] = ['a', 'e', 'i', 'l', 'n', 'o', 't', 'x'];

/// Bounds of a random set: at most this many glyphs, strokes per glyph, targets per stroke.
const GLYPHS: usize = 4;
const STROKES: usize = 3;
const TARGETS: usize = 6;

/// Longest random target, seconds: a stroke then takes at most a few thousand steps.
const MAX_DURATION: f64 = 1.0;

/// The time steps a random set is sampled at, seconds.
const STEPS: [f64; 4] = [0.005, 0.01, 0.02, 0.05];

/// The fuzzer's bytes, read as numbers; zeros once they run out.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    /// A count in `1..=max`.
    fn count(&mut self, max: usize) -> usize {
        1 + usize::from(self.byte()) % max
    }

    /// A number in `[lo, hi]`, in 65 536 steps.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        let v = u16::from_le_bytes([self.byte(), self.byte()]);
        lo + (hi - lo) * f64::from(v) / f64::from(u16::MAX)
    }

    /// A number in `[lo, hi]` on a logarithmic scale (`lo > 0`).
    fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        ductus_maths::exp(self.range(ductus_maths::ln(lo), ductus_maths::ln(hi)))
    }

    fn point(&mut self, em: f64) -> [f64; 2] {
        [
            self.range(-0.5 * em, 1.5 * em),
            self.range(-0.5 * em, 1.5 * em),
        ]
    }

    fn unit(&mut self) -> [f64; 2] {
        let (s, c) = ductus_maths::sin_cos(self.range(0.0, std::f64::consts::TAU));
        [c, s]
    }
}

/// A random valid set from `b`.
fn random_set(b: &mut Bytes<'_>) -> GlyphSet {
    let em = [1.0, 100.0, 1000.0, 2048.0, 1e5][usize::from(b.byte()) % 5];
    let dt = STEPS[usize::from(b.byte()) % STEPS.len()];
    let dynamics = Dynamics {
        order: b.count(ductus::mpc::MAX_ORDER),
        dt,
        max_displacement: b.log_range(1e-3 * em, 2.0 * em),
        segment_time: b.range(0.05, 1.0),
    };
    let x_height = (b.byte() & 1 == 1).then(|| b.range(0.1 * em, 0.8 * em));
    let metrics = Metrics {
        ascender: b.range(0.1 * em, 1.2 * em),
        descender: -b.range(0.0, 0.5 * em),
        x_height,
        cap_height: None,
    };
    let mut glyphs = BTreeMap::new();
    for _ in 0..b.count(GLYPHS) {
        let c = CHARS[usize::from(b.byte()) % CHARS.len()];
        let glyph = random_glyph(b, em, dt);
        glyphs.insert(c, glyph);
    }
    if b.byte() & 1 == 1 {
        // A space: an advance without strokes.
        let glyph = GlyphPlan {
            advance: b.range(0.0, em),
            kerning: BTreeMap::new(),
            strokes: Vec::new(),
        };
        glyphs.insert(' ', glyph);
    }
    GlyphSet {
        format: ductus::plan::FORMAT.into(),
        version: ductus::plan::VERSION,
        name: "fuzz".into(),
        source: "ductus-fuzz".into(),
        licence: "CC0".into(),
        units_per_em: em,
        metrics,
        dynamics,
        glyphs,
    }
}

fn random_glyph(b: &mut Bytes<'_>, em: f64, dt: f64) -> GlyphPlan {
    let mut kerning = BTreeMap::new();
    if b.byte() & 3 == 0 {
        let c = CHARS[usize::from(b.byte()) % CHARS.len()];
        kerning.insert(c, b.range(-0.5 * em, 0.5 * em));
    }
    let strokes = (0..b.count(STROKES))
        .map(|_| random_stroke(b, em, dt))
        .collect();
    GlyphPlan {
        advance: b.range(0.0, 1.5 * em),
        kerning,
        strokes,
    }
}

fn random_stroke(b: &mut Bytes<'_>, em: f64, dt: f64) -> StrokePlan {
    let kind = if b.byte().is_multiple_of(4) {
        StrokeKind::Delayed
    } else {
        StrokeKind::Main
    };
    let entry = Anchor {
        point: b.point(em),
        tangent: b.unit(),
    };
    let targets = (0..b.count(TARGETS))
        .map(|_| random_target(b, em, dt))
        .collect();
    let exit = Anchor {
        point: b.point(em),
        tangent: b.unit(),
    };
    let width = (b.byte() & 1 == 1).then(|| b.log_range(1e-3 * em, 0.2 * em));
    StrokePlan {
        kind,
        entry,
        exit,
        targets,
        width,
    }
}

fn random_target(b: &mut Bytes<'_>, em: f64, dt: f64) -> Target {
    let mean = b.point(em);
    // Axes from a thousandth to a whole em, no more than a thousand to one (the format's
    // condition limit is a million squared).
    let a = b.log_range(1e-3 * em, em);
    let b_axis = (a * b.log_range(1e-3, 1e3)).clamp(1e-3 * em, em);
    let (ellipse, covariance) = if b.byte() & 1 == 0 {
        let theta = b.range(-std::f64::consts::PI, std::f64::consts::PI);
        (
            Some(Ellipse {
                theta,
                a,
                b: b_axis,
            }),
            None,
        )
    } else {
        let e = Ellipse {
            theta: b.range(-std::f64::consts::PI, std::f64::consts::PI),
            a,
            b: b_axis,
        };
        (None, Some(e.covariance()))
    };
    let velocity = (b.byte().is_multiple_of(4)).then(|| VelocityTarget {
        mean: [
            b.range(-10.0 * em, 10.0 * em),
            b.range(-10.0 * em, 10.0 * em),
        ],
        sd: b.log_range(1e-2 * em, 10.0 * em),
    });
    Target {
        mean,
        ellipse,
        covariance,
        duration: b.range(dt, MAX_DURATION),
        velocity,
    }
}

/// A random valid set (refused sets are skipped: the builder keeps within the format's
/// limits, the format's own checks decide), a text of its characters in one to three words,
/// written by [`Writer::write_block`] in one or two variants — every sample finite — and as a
/// document in one of the formats through [`Job`].
pub fn write_plan(data: &[u8]) {
    let mut b = Bytes(data);
    let set = random_set(&mut b);
    if set.validate().is_err() {
        return;
    }
    let letters: Vec<char> = set.glyphs.keys().copied().filter(|c| *c != ' ').collect();
    let mut text = String::new();
    for w in 0..b.count(3) {
        if w > 0 {
            text.push(' ');
        }
        for _ in 0..b.count(5) {
            text.push(letters[usize::from(b.byte()) % letters.len()]);
        }
    }
    let options = LayoutOptions {
        size: if b.byte() & 1 == 0 {
            Size::XHeight(b.log_range(0.1, 50.0))
        } else {
            Size::CapHeight(b.log_range(0.1, 50.0))
        },
        width: (b.byte() & 1 == 1).then(|| b.log_range(1.0, 500.0)),
        align: [Align::Left, Align::Center, Align::Right][usize::from(b.byte()) % 3],
        slant: b.range(-45.0, 45.0),
        letter_spacing: b.range(-0.2, 0.5),
        word_spacing: b.range(0.0, 3.0),
        ..LayoutOptions::default()
    };
    let Ok(layout) = Layout::new(&set, options) else {
        return;
    };
    let join = match b.byte() % 4 {
        0 => Join::Auto,
        1 => Join::Always,
        2 => Join::Never,
        _ => Join::Within(b.range(0.0, 2.0)),
    };
    let Ok(variation) = Variation::from_neatness(b.range(0.0, 1.0)) else {
        return;
    };
    let options = WriteOptions {
        join,
        variation,
        seed: u64::from(b.byte()),
        tempo: b.log_range(MIN_TEMPO, MAX_TEMPO),
    };
    let Ok(writer) = Writer::new(layout, options) else {
        return;
    };
    let slots: Vec<_> = place(writer.layout(), &text, 10.0, 10.0, 100.0, None).collect();
    let variants = 1 + u64::from(b.byte() & 1);
    if let Ok(block) = writer.write_block(&slots, 0..variants) {
        for stroke in block.iter().flatten().flatten() {
            assert!(finite_ink(stroke), "non-finite ink writing {text:?}");
        }
    }
    let format = Format::ALL[usize::from(b.byte()) % Format::ALL.len()];
    let margin = JobOptions::default().margin;
    crate::check_document(&writer, &text, format, None, margin);
}

fn finite_ink(stroke: &InkStroke) -> bool {
    let finite = |v: &[[f64; 2]]| v.iter().flatten().all(|x| x.is_finite());
    stroke.dt.is_finite()
        && finite(&stroke.points)
        && finite(&stroke.velocities)
        && finite(&stroke.accelerations)
}
