//! The ink of ductus: timed pen strokes on the page.
//!
//! An [`InkStroke`] is one pen-down movement as the writer regenerated it — positions,
//! velocities and accelerations every `dt` seconds, in millimetres with y down — with the
//! Gaussian targets it was written for ([`PageTarget`]). The writer (`ductus-plan`) makes
//! them and every renderer (`ductus-render`) takes them: one type, so that nothing converts
//! between the two. The crate holds the ink's geometry too: the pen's path between samples
//! ([`InkStroke::curve`]) and the map onto the page ([`map_point`], [`map_vector`],
//! [`map_covariance`]: one [`Affine`] for points, derivatives and covariances).
//!
//! ```
//! use ductus_ink::InkStroke;
//!
//! let stroke = InkStroke::new(
//!     vec![[0.0, 0.0], [1.0, 0.0]],
//!     vec![[100.0, 0.0], [100.0, 0.0]],
//!     vec![[0.0, 0.0], [0.0, 0.0]],
//!     0.01,
//! );
//! assert_eq!(stroke.duration(), 0.01);
//! assert_eq!(stroke.speed(1), 100.0);
//! assert_eq!(stroke.curve_points(0.005).len(), 2); // a straight line needs no more points
//! ```

pub use kurbo::Affine;

/// Most pieces [`InkStroke::curve`] cuts one step into: enough for a hundredth of a millimetre at
/// the speeds of handwriting; a bound on the output of accelerations out of scale.
pub const MAX_PIECES: usize = 64;

/// Tolerance of [`InkStroke::curve`] the writers use by default, mm: 5 µm, far below a pen's width,
/// and four times finer than the plotter SVG's simplification.
pub const CURVE_TOLERANCE: f64 = 0.005;

/// One pen-down stroke on the page with its derivatives, sampled every `dt` seconds, and the
/// Gaussian targets it was written for.
///
/// The three sample vectors have the same length, one entry per sample: sample `i` is at time
/// `i·dt` from the stroke's start. Units are mm, mm/s and mm/s², x right and y down (the
/// SVG's axes).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InkStroke {
    /// Pen positions, mm.
    pub points: Vec<[f64; 2]>,
    /// Pen velocities, mm/s (the solver's state, not finite differences).
    pub velocities: Vec<[f64; 2]>,
    /// Pen accelerations, mm/s².
    pub accelerations: Vec<[f64; 2]>,
    /// Time step, seconds.
    pub dt: f64,
    /// The stroke's Gaussian targets as the variant drew them, on the page (may be empty).
    pub targets: Vec<PageTarget>,
    /// Whether the stroke is a delayed mark (an i's dot, a t's bar, an accent), written after
    /// its word's body.
    pub delayed: bool,
}

/// A Gaussian target on the page: mean and covariance in mm (y down).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PageTarget {
    /// Mean, mm.
    pub mean: [f64; 2],
    /// Covariance, mm².
    pub covariance: [[f64; 2]; 2],
}

impl InkStroke {
    /// A body stroke of these samples, without targets.
    pub fn new(
        points: Vec<[f64; 2]>,
        velocities: Vec<[f64; 2]>,
        accelerations: Vec<[f64; 2]>,
        dt: f64,
    ) -> Self {
        Self {
            points,
            velocities,
            accelerations,
            dt,
            targets: Vec::new(),
            delayed: false,
        }
    }

    /// Time from the first sample to the last, seconds.
    pub fn duration(&self) -> f64 {
        self.points.len().saturating_sub(1) as f64 * self.dt
    }

    /// The stroke's path between its samples: from each sample to the next, the cubic with their
    /// positions and velocities at its ends (Hermite interpolation of the solver's state), cut
    /// into pieces short enough that no chord strays from it by more than `tolerance` mm — the
    /// pen's smooth movement instead of the polygon of its samples, which shows its corners where
    /// the pen is fast. Each point comes with its time from the stroke's start, seconds. A
    /// `tolerance` that is not positive keeps the samples as they are.
    pub fn curve(&self, tolerance: f64) -> Vec<(f64, [f64; 2])> {
        let n = self.points.len();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            if i > 0 {
                let (p0, p1) = (self.points[i - 1], self.points[i]);
                let (v0, v1) = (self.velocities[i - 1], self.velocities[i]);
                let h = self.dt;
                // A chord of a curve of curvature-scale |x''| ≤ A over time τ strays A τ² / 8.
                let a = self.accelerations[i - 1]
                    .iter()
                    .chain(&self.accelerations[i])
                    .fold(0.0f64, |m, v| m.max(v.abs()))
                    * std::f64::consts::SQRT_2;
                let pieces = if tolerance > 0.0 && a.is_finite() {
                    ((h * (a / (8.0 * tolerance)).sqrt()).ceil() as usize).clamp(1, MAX_PIECES)
                } else {
                    1
                };
                for k in 1..pieces {
                    let u = k as f64 / pieces as f64;
                    let (h00, h10, h01, h11) = (
                        (1.0 + 2.0 * u) * (1.0 - u) * (1.0 - u),
                        u * (1.0 - u) * (1.0 - u),
                        u * u * (3.0 - 2.0 * u),
                        u * u * (u - 1.0),
                    );
                    let at =
                        |c: usize| h00 * p0[c] + h10 * h * v0[c] + h01 * p1[c] + h11 * h * v1[c];
                    out.push(((i as f64 - 1.0 + u) * h, [at(0), at(1)]));
                }
            }
            out.push((i as f64 * self.dt, self.points[i]));
        }
        out
    }

    /// The points of [`InkStroke::curve`].
    pub fn curve_points(&self, tolerance: f64) -> Vec<[f64; 2]> {
        self.curve(tolerance).into_iter().map(|(_, p)| p).collect()
    }

    /// Pen speed at sample `i`, mm/s (0 past the end).
    pub fn speed(&self, i: usize) -> f64 {
        self.velocities
            .get(i)
            .map_or(0.0, |[x, y]| ductus_maths::hypot(*x, *y))
    }
}

/// `page` applied to a point.
pub fn map_point(page: &Affine, p: [f64; 2]) -> [f64; 2] {
    let q = *page * kurbo::Point::new(p[0], p[1]);
    [q.x, q.y]
}

/// The linear part of `page` applied to a vector (a velocity, an acceleration, a difference of
/// points): the translation does not move it.
pub fn map_vector(page: &Affine, v: [f64; 2]) -> [f64; 2] {
    let [a, b, c, d, _, _] = page.as_coeffs();
    [a * v[0] + c * v[1], b * v[0] + d * v[1]]
}

/// A covariance through `page`: `A Σ Aᵀ` with `A` its linear part (the translation moves the
/// mean, not the spread). Symmetric when `sigma` is.
pub fn map_covariance(page: &Affine, sigma: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let [a, b, c, d, _, _] = page.as_coeffs();
    // A Σ, row by row (A = [[a, c], [b, d]]).
    let m = [
        [
            a * sigma[0][0] + c * sigma[1][0],
            a * sigma[0][1] + c * sigma[1][1],
        ],
        [
            b * sigma[0][0] + d * sigma[1][0],
            b * sigma[0][1] + d * sigma[1][1],
        ],
    ];
    let xy = m[0][0] * b + m[0][1] * d;
    [
        [m[0][0] * a + m[0][1] * c, xy],
        [xy, m[1][0] * b + m[1][1] * d],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points take the whole map, vectors its linear part, covariances `A Σ Aᵀ`: a sample of
    /// Gaussian points mapped point by point has the mapped covariance.
    #[test]
    fn points_vectors_and_covariances_share_the_map() {
        // Scale 2, y flipped, a slant, translated.
        let page = Affine::new([2.0, 0.0, 0.5, -2.0, 10.0, 20.0]);
        assert_eq!(map_point(&page, [1.0, 1.0]), [12.5, 18.0]);
        assert_eq!(map_vector(&page, [1.0, 1.0]), [2.5, -2.0]);
        // A difference of points is a vector.
        let (p, q) = ([3.0, -1.0], [0.5, 4.0]);
        let (mp, mq) = (map_point(&page, p), map_point(&page, q));
        assert_eq!(
            map_vector(&page, [q[0] - p[0], q[1] - p[1]]),
            [mq[0] - mp[0], mq[1] - mp[1]]
        );
        // Σ of x = L z (z standard normal) is L Lᵀ; A x = (A L) z has (A L)(A L)ᵀ = A Σ Aᵀ,
        // checked on the columns of L.
        let l = [[1.0, 0.0], [0.6, 0.8]];
        let sigma = [
            [
                l[0][0] * l[0][0] + l[0][1] * l[0][1],
                l[0][0] * l[1][0] + l[0][1] * l[1][1],
            ],
            [
                l[1][0] * l[0][0] + l[1][1] * l[0][1],
                l[1][0] * l[1][0] + l[1][1] * l[1][1],
            ],
        ];
        let c0 = map_vector(&page, [l[0][0], l[1][0]]);
        let c1 = map_vector(&page, [l[0][1], l[1][1]]);
        let expected = [
            [c0[0] * c0[0] + c1[0] * c1[0], c0[0] * c0[1] + c1[0] * c1[1]],
            [c0[1] * c0[0] + c1[1] * c1[0], c0[1] * c0[1] + c1[1] * c1[1]],
        ];
        let mapped = map_covariance(&page, sigma);
        for i in 0..2 {
            for j in 0..2 {
                assert!((mapped[i][j] - expected[i][j]).abs() < 1e-12, "{mapped:?}");
            }
        }
        assert_eq!(mapped[0][1], mapped[1][0]);
    }

    /// A circle sampled coarsely, with its exact velocities and accelerations: the curve keeps
    /// every sample, its times run on, and every point it adds is on the circle within the
    /// tolerance — where the chords of the samples cut it by far more.
    #[test]
    fn the_curve_follows_the_movement_between_its_samples() {
        let (r, omega, dt) = (5.0, 8.0, 0.04);
        let n = 20;
        let at = |t: f64| {
            [
                r * ductus_maths::cos(omega * t),
                r * ductus_maths::sin(omega * t),
            ]
        };
        let points: Vec<[f64; 2]> = (0..n).map(|i| at(i as f64 * dt)).collect();
        let velocities: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                [
                    -r * omega * ductus_maths::sin(omega * t),
                    r * omega * ductus_maths::cos(omega * t),
                ]
            })
            .collect();
        let accelerations: Vec<[f64; 2]> = points
            .iter()
            .map(|p| [-omega * omega * p[0], -omega * omega * p[1]])
            .collect();
        let stroke = InkStroke::new(points.clone(), velocities, accelerations, dt);
        let tolerance = 0.005;
        let curve = stroke.curve(tolerance);
        assert!(curve.len() > 2 * n, "{} points", curve.len());
        assert!(curve.windows(2).all(|w| w[1].0 > w[0].0));
        for (i, p) in points.iter().enumerate() {
            assert!(curve.iter().any(|(t, q)| *t == i as f64 * dt && q == p));
        }
        let off = |p: [f64; 2]| (ductus_maths::hypot(p[0], p[1]) - r).abs();
        let worst = curve.iter().map(|(_, p)| off(*p)).fold(0.0, f64::max);
        assert!(worst < tolerance, "{worst} mm off the circle");
        // The chords between the samples stray much further.
        let sagitta = r * (1.0 - ductus_maths::cos(0.5 * omega * dt));
        assert!(sagitta > 4.0 * tolerance, "{sagitta}");
        // No tolerance: the samples as they are.
        assert_eq!(stroke.curve_points(0.0), points);
    }
}
