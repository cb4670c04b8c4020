//! Variability: how one variant of a text differs from another, each knob on its own and one
//! master, [`Variation::from_neatness`].
//!
//! Four sources, all drawn from seeded streams ([`ductus_mpc::seeded_rng`]):
//! 1. the trajectory distribution of each stroke [4.1.1], drawn with the exact O(N) sampler and
//!    a variability factor on its scale;
//! 2. the target means, moved in proportion to their covariances (Fig. 8): a target whose
//!    ellipse is long along the path may slide along it, one that is tight across it stays;
//! 3. the page: per-word baseline jitter, size and word spacing, per-letter spacing, per-line
//!    baseline drift and slant change, a per-variant slant and size;
//! 4. the smoothness of the pen (the maximum displacement `d` of eq. 10), per variant.

use crate::{Error, Result};

/// The spread of every source of variability. Zero everywhere ([`Variation::NONE`]) writes the
/// mean movement of the plans: every variant is then the same.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variation {
    /// Factor on the sampler's covariance scale `σ = J*/(D·N)` of each stroke.
    pub sampling: f64,
    /// Target means move by `targets · L z` (`Σ = L Lᵀ`, `z` standard normal).
    pub targets: f64,
    /// Standard deviation of each word's baseline offset, x-heights.
    pub baseline: f64,
    /// Standard deviation of each line's baseline slope, degrees.
    pub drift: f64,
    /// Standard deviation of the slant of each line and of each variant, degrees.
    pub slant: f64,
    /// Standard deviation of the spacing after each letter and between words, em.
    pub spacing: f64,
    /// Standard deviation of each word's and each variant's size, relative.
    pub size: f64,
    /// Standard deviation of the logarithm of each variant's maximum displacement `d`.
    pub smoothness: f64,
}

/// The default neatness: careful handwriting.
pub const DEFAULT_NEATNESS: f64 = 0.7;

/// Largest value of each knob accepted: beyond it the writing stops being handwriting (letters
/// fly off the line, strokes tangle).
const LIMITS: Variation = Variation {
    sampling: 100.0,
    targets: 3.0,
    baseline: 1.0,
    drift: 10.0,
    slant: 30.0,
    spacing: 0.5,
    size: 0.5,
    smoothness: 1.0,
};

/// The knobs at neatness 0: messy but legible. The sampler's scale, `J*/(D·N)`, is that of the
/// plans' own tracking cost, which sparse plans with their targets beyond the path make large:
/// 0.1 gives a tremor of about 0.05 mm (mean distance from the mean movement at 4 mm x-height)
/// at the default neatness.
const MESSY: Variation = Variation {
    sampling: 0.1,
    targets: 1.5,
    baseline: 0.12,
    drift: 1.2,
    slant: 4.0,
    spacing: 0.04,
    size: 0.06,
    smoothness: 0.35,
};

impl Variation {
    /// No variability: the mean movement of every plan.
    pub const NONE: Variation = Variation {
        sampling: 0.0,
        targets: 0.0,
        baseline: 0.0,
        drift: 0.0,
        slant: 0.0,
        spacing: 0.0,
        size: 0.0,
        smoothness: 0.0,
    };

    /// Every knob from one master: `neatness` 1 is [`Variation::NONE`], 0 is messy but legible,
    /// and each knob scales with `1 − neatness` (the sampler's scale with its square, being a
    /// variance).
    pub fn from_neatness(neatness: f64) -> Result<Self> {
        if !(neatness.is_finite() && (0.0..=1.0).contains(&neatness)) {
            return Err(Error::Option {
                name: "neatness",
                reason: format!("must be between 0 and 1, found {neatness}"),
            });
        }
        let m = 1.0 - neatness;
        Ok(Self {
            sampling: MESSY.sampling * m * m,
            targets: MESSY.targets * m,
            baseline: MESSY.baseline * m,
            drift: MESSY.drift * m,
            slant: MESSY.slant * m,
            spacing: MESSY.spacing * m,
            size: MESSY.size * m,
            smoothness: MESSY.smoothness * m,
        })
    }

    /// Checks every knob: finite, non-negative, within its limit.
    pub fn validate(&self) -> Result<()> {
        for (name, value, limit) in [
            ("sampling", self.sampling, LIMITS.sampling),
            ("targets", self.targets, LIMITS.targets),
            ("baseline", self.baseline, LIMITS.baseline),
            ("drift", self.drift, LIMITS.drift),
            ("slant", self.slant, LIMITS.slant),
            ("spacing", self.spacing, LIMITS.spacing),
            ("size", self.size, LIMITS.size),
            ("smoothness", self.smoothness, LIMITS.smoothness),
        ] {
            if !(value.is_finite() && (0.0..=limit).contains(&value)) {
                return Err(Error::Option {
                    name,
                    reason: format!("variability must be between 0 and {limit}, found {value}"),
                });
            }
        }
        Ok(())
    }
}

impl Default for Variation {
    fn default() -> Self {
        Self::from_neatness(DEFAULT_NEATNESS).unwrap_or(Self::NONE)
    }
}
