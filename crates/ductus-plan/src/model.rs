//! The motor-plan model: a glyph set of characters made of strokes made of Gaussian targets.
//!
//! All lengths are in the set's font units (y up, baseline at 0), times in seconds at speed 1.
//! The on-disk form is this model as JSON (see `docs/plan-format.md`); [`crate::format`] reads
//! and validates it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Whether a stroke belongs to the letter body or is written after the word (`"main"`,
/// `"delayed"` in the JSON): the plan format's own, from the pen strokes' [`ductus_font::StrokeKind`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrokeKind {
    /// Part of the letter body, written in order.
    #[default]
    Main,
    /// A small mark (i/j dot, t/f bar, accent) written after the word body.
    Delayed,
}

impl From<ductus_font::StrokeKind> for StrokeKind {
    fn from(kind: ductus_font::StrokeKind) -> Self {
        match kind {
            ductus_font::StrokeKind::Main => StrokeKind::Main,
            ductus_font::StrokeKind::Delayed => StrokeKind::Delayed,
        }
    }
}

/// The `format` tag of every glyph-set file.
pub const FORMAT: &str = "ductus-glyph-set";

/// The version of the format this crate writes (it reads 1 and 2).
///
/// Version 2 starts the pen at rest at each stroke's `entry` point, so that every target is the
/// aim of a sub-movement, and brakes to rest after the last target for
/// [`SETTLE_TIME`](crate::SETTLE_TIME), so that a target's duration is its sub-movement's time
/// whether or not the stroke ends there. In version 1 the pen started at rest on the first
/// target's mean (which fitted plans put at the entry point: a target that only held the pen
/// still) and stopped within the last target's duration. Version 1 files are read by moving each
/// stroke's entry point to its first mean and shortening its last target by the settle time,
/// which keeps their movement.
pub const VERSION: u32 = 2;

/// A set of glyph plans: what ductus writes with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GlyphSet {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`] for files this crate writes.
    pub version: u32,
    /// Human name of the set, e.g. "Hershey Script Simplex".
    pub name: String,
    /// Where the glyphs come from (file, font name, generator).
    pub source: String,
    /// The licence of the source glyphs (the plans are derived works).
    pub licence: String,
    /// Font units per em: the size every length is relative to.
    pub units_per_em: f64,
    /// Vertical metrics, font units.
    pub metrics: Metrics,
    /// The dynamical system and control weight the plans were fitted for.
    pub dynamics: Dynamics,
    /// Glyph plans by character (a character given twice in a file is refused).
    #[serde(deserialize_with = "unique_keys")]
    pub glyphs: BTreeMap<char, GlyphPlan>,
}

/// Vertical metrics in font units, y up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metrics {
    /// Top of the tallest letters (positive).
    pub ascender: f64,
    /// Bottom of descenders (negative).
    pub descender: f64,
    /// Lower-case height, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_height: Option<f64>,
    /// Capital height, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cap_height: Option<f64>,
}

/// The pen's dynamics: a chain of `order` integrators per axis sampled every `dt` seconds, and the
/// control weight of eq. 10 from a maximum displacement.
///
/// Fitted means reproduce their strokes under these dynamics; other dynamics give other (smoother
/// or stiffer) letters from the same plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dynamics {
    /// Order of the integrator chain (4 in the paper's examples: the control is snap).
    pub order: usize,
    /// Time step in seconds.
    pub dt: f64,
    /// The maximum displacement `d` of eq. 10, font units.
    pub max_displacement: f64,
    /// The sub-movement duration `T_s` of eq. 10 (ω = 2π/T_s), seconds.
    pub segment_time: f64,
}

/// The plan of one character.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GlyphPlan {
    /// Horizontal advance, font units.
    pub advance: f64,
    /// Kerning after this glyph when followed by the key character, font units.
    #[serde(
        default,
        skip_serializing_if = "BTreeMap::is_empty",
        deserialize_with = "unique_keys"
    )]
    pub kerning: BTreeMap<char, f64>,
    /// Strokes in writing order (main strokes first, then delayed ones).
    pub strokes: Vec<StrokePlan>,
}

/// One pen-down movement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrokePlan {
    /// Written with the letter body, or after the word.
    pub kind: StrokeKind,
    /// Where the pen goes down — it starts there at rest — and its direction there (for
    /// joining).
    pub entry: Anchor,
    /// Where the pen lifts and its direction there.
    pub exit: Anchor,
    /// The targets in order: target `i` is the aim of the pen's `i`-th sub-movement, from the
    /// entry point (at rest) to the last target, where the pen comes to rest.
    pub targets: Vec<Target>,
    /// The pen's width along the stroke (font units), where the source gives one: the median
    /// stroke width of a filled outline the stroke is the centerline of.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
}

/// A point and a unit tangent.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Anchor {
    /// Position, font units.
    pub point: [f64; 2],
    /// Unit direction of travel.
    pub tangent: [f64; 2],
}

/// A Gaussian target of the minimal-intervention formulation [4.1]: the pen is drawn towards
/// `mean` for `duration` seconds with precision `Σ⁻¹`.
///
/// The covariance is given either as an `ellipse` (eq. 8–9) or as a full `covariance` matrix;
/// exactly one of the two.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Mean position, font units.
    pub mean: [f64; 2],
    /// Covariance as an ellipse.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ellipse: Option<Ellipse>,
    /// Covariance as a symmetric positive-definite matrix, font units².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub covariance: Option<[[f64; 2]; 2]>,
    /// How long the pen follows this target, seconds at speed 1.
    pub duration: f64,
    /// An optional velocity target over the same steps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<VelocityTarget>,
}

/// A covariance `Σ = Θ S² Θᵀ` from the angle θ of the major axis and the standard deviations
/// along (`a`) and across (`b`) it (eq. 8–9).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ellipse {
    /// Angle of the `a` axis from +x, radians, counter-clockwise (y up).
    pub theta: f64,
    /// Standard deviation along θ, font units.
    pub a: f64,
    /// Standard deviation across θ, font units.
    pub b: f64,
}

/// A derivative target: the pen's velocity drawn towards `mean` with isotropic standard
/// deviation `sd`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VelocityTarget {
    /// Mean velocity, font units per second.
    pub mean: [f64; 2],
    /// Standard deviation, font units per second.
    pub sd: f64,
}

impl Target {
    /// The covariance matrix `[[xx, xy], [xy, yy]]`, from the ellipse or the matrix.
    pub fn covariance_matrix(&self) -> [[f64; 2]; 2] {
        match (self.ellipse, self.covariance) {
            (_, Some(c)) => c,
            (Some(e), None) => e.covariance(),
            (None, None) => [[1.0, 0.0], [0.0, 1.0]],
        }
    }
}

impl Ellipse {
    /// `Θ S² Θᵀ`.
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        let (s, c) = ductus_maths::sin_cos(self.theta);
        let (a2, b2) = (self.a * self.a, self.b * self.b);
        let xy = (a2 - b2) * s * c;
        [[a2 * c * c + b2 * s * s, xy], [xy, a2 * s * s + b2 * c * c]]
    }
}

impl GlyphSet {
    /// The characters of `text` the set has no plan for, each once, in order.
    pub fn missing(&self, text: &str) -> Vec<char> {
        ductus_font::missing_chars(text, |c| self.glyphs.contains_key(&c))
    }

    /// The time steps of the glyphs of `text` ([`GlyphPlan::steps`] at the set's time step),
    /// characters without a plan none: about the samples the text's movement has.
    pub fn steps_of(&self, text: &str, speed: f64) -> u64 {
        text.chars()
            .filter_map(|c| self.glyphs.get(&c))
            .map(|g| g.steps(self.dynamics.dt, speed))
            .fold(0, u64::saturating_add)
    }
}

impl GlyphSet {
    /// This set with the glyphs of `fallback` for `chars` (those this set lacks and `fallback`
    /// has), scaled so that the two sets' x-heights match (their ems where either records none).
    /// Timing is kept; the pen's dynamics are this set's.
    pub fn with_fallback(&self, fallback: &GlyphSet, chars: &[char]) -> GlyphSet {
        let k = match (self.metrics.x_height, fallback.metrics.x_height) {
            (Some(a), Some(b)) if a > 0.0 && b > 0.0 => a / b,
            _ => self.units_per_em / fallback.units_per_em,
        };
        let mut out = self.clone();
        for c in chars {
            if out.glyphs.contains_key(c) {
                continue;
            }
            if let Some(glyph) = fallback.glyphs.get(c) {
                out.glyphs.insert(*c, glyph.scaled(k));
            }
        }
        out
    }
}

impl GlyphPlan {
    /// The time steps of its strokes' movements, each solved on its own at `speed` with time
    /// step `dt` as [`crate::stroke_problem`] poses it (the targets' durations, the settling
    /// at the end, the initial state): what a sample of each step costs, known before solving.
    pub fn steps(&self, dt: f64, speed: f64) -> u64 {
        self.strokes
            .iter()
            .map(|s| {
                let time: f64 = s.targets.iter().map(|t| t.duration).sum::<f64>();
                ((time + crate::SETTLE_TIME) / speed / dt).round() as u64 + 1
            })
            .fold(0, u64::saturating_add)
    }

    /// Every length multiplied by `k` (durations kept).
    fn scaled(&self, k: f64) -> GlyphPlan {
        let anchor = |a: Anchor| Anchor {
            point: [a.point[0] * k, a.point[1] * k],
            tangent: a.tangent,
        };
        GlyphPlan {
            advance: self.advance * k,
            kerning: self.kerning.iter().map(|(c, v)| (*c, v * k)).collect(),
            strokes: self
                .strokes
                .iter()
                .map(|s| StrokePlan {
                    kind: s.kind,
                    entry: anchor(s.entry),
                    exit: anchor(s.exit),
                    targets: s
                        .targets
                        .iter()
                        .map(|t| Target {
                            mean: [t.mean[0] * k, t.mean[1] * k],
                            ellipse: t.ellipse.map(|e| Ellipse {
                                theta: e.theta,
                                a: e.a * k,
                                b: e.b * k,
                            }),
                            covariance: t.covariance.map(|c| {
                                [
                                    [c[0][0] * k * k, c[0][1] * k * k],
                                    [c[1][0] * k * k, c[1][1] * k * k],
                                ]
                            }),
                            duration: t.duration,
                            velocity: t.velocity.map(|v| VelocityTarget {
                                mean: [v.mean[0] * k, v.mean[1] * k],
                                sd: v.sd * k,
                            }),
                        })
                        .collect(),
                    width: s.width.map(|w| w * k),
                })
                .collect(),
        }
    }
}

/// A map read from an object whose keys are each given once: JSON allows a key twice and
/// readers keep one of the two silently, so a plan file with a glyph written twice would lose
/// one without a word.
fn unique_keys<'de, D, V>(deserializer: D) -> Result<BTreeMap<char, V>, D::Error>
where
    D: serde::Deserializer<'de>,
    V: Deserialize<'de>,
{
    struct Unique<V>(std::marker::PhantomData<V>);
    impl<'de, V: Deserialize<'de>> serde::de::Visitor<'de> for Unique<V> {
        type Value = BTreeMap<char, V>;

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("an object keyed by single characters")
        }

        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut map: A,
        ) -> Result<Self::Value, A::Error> {
            let mut out = BTreeMap::new();
            while let Some((key, value)) = map.next_entry::<char, V>()? {
                if out.insert(key, value).is_some() {
                    return Err(serde::de::Error::custom(format!(
                        "the character {key:?} is given twice"
                    )));
                }
            }
            Ok(out)
        }
    }
    deserializer.deserialize_map(Unique(std::marker::PhantomData))
}
