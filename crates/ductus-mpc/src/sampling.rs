//! Two samplers of the trajectory distribution.
//!
//! - [`ExactSampler`]: draws `u_t | ξ_t ~ N(k_t − K_t ξ_t, σ S_t⁻¹)` forward in time with the gains of
//!   one shared Riccati pass. Because the density of the controls is `exp(−J(u)/2σ)` and dynamic
//!   programming factors `J` step by step, this is exactly the batch distribution
//!   `N(μ_ξ, σ S_u H⁻¹ S_uᵀ)`, at O(N) per sample instead of O(N²).
//! - [`EigenSampler`]: the paper's sampler [App. C, eq. 23], from the top-k eigenpairs of the
//!   position covariance, found by Lanczos iteration with full reorthogonalisation on the factored
//!   covariance (never formed).

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{ComputeEigenvectors, self_adjoint_evd, self_adjoint_evd_scratch};
use faer::{Mat, Par};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::distribution::{TrajectoryDistribution, check_sigma, residual_variance};
use crate::error::{Error, Result};
use crate::iterative::Riccati;
use crate::matrix::dot;
use crate::problem::Problem;
use crate::rng::seeded_rng;
use crate::trajectory::Trajectory;

/// Exact O(N) sampler of the trajectory distribution, built on one backward Riccati pass.
#[derive(Debug, Clone)]
pub struct ExactSampler {
    riccati: Riccati,
    mean: Trajectory,
    cost: f64,
    sigma: f64,
}

impl ExactSampler {
    /// Solves `problem` iteratively and prepares sampling with `σ = variability · J*/(D·N)`, the
    /// same scale as [`TrajectoryDistribution::new`].
    pub fn new(problem: &Problem, variability: f64) -> Result<Self> {
        let riccati = Riccati::new(problem)?;
        let mean = riccati.rollout();
        let cost = riccati.optimal_cost();
        let sigma = variability * residual_variance(cost, &mean);
        Self::from_riccati(riccati, sigma)
    }

    /// A sampler with an explicit covariance scale σ from an existing backward pass.
    pub fn from_riccati(riccati: Riccati, sigma: f64) -> Result<Self> {
        check_sigma(sigma)?;
        let mean = riccati.rollout();
        let cost = riccati.optimal_cost();
        Ok(Self {
            riccati,
            mean,
            cost,
            sigma,
        })
    }

    /// The mean trajectory (the iterative optimum).
    pub fn mean(&self) -> &Trajectory {
        &self.mean
    }

    /// The optimal cost J*.
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// The scale σ of the covariance.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The shared backward pass.
    pub fn riccati(&self) -> &Riccati {
        &self.riccati
    }

    /// Draws one trajectory.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Trajectory {
        let mut out = self.riccati.empty_trajectory();
        self.sample_into(rng, &mut out);
        out
    }

    /// Draws one trajectory into `out` (which must come from [`ExactSampler::mean`]'s shape, e.g.
    /// a clone of it), without allocating.
    pub fn sample_into<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut Trajectory) {
        let nu = self.riccati.system().control_dim();
        let scale = self.sigma.sqrt();
        let mut z = [0.0; crate::system::MAX_DIMENSION];
        self.riccati.rollout_into(out, |t, u| {
            let z = &mut z[..nu];
            z.iter_mut().for_each(|v| *v = StandardNormal.sample(rng));
            let noise = self.riccati.input_noise(t);
            for (i, u) in u.iter_mut().enumerate() {
                *u += scale * dot(&noise[i * nu..(i + 1) * nu], z);
            }
        });
    }
}

/// Iterations of Lanczos at most, whatever the dimension. Where the top eigenvalues are separated
/// the top 9 converge in a few dozen; where the position covariance is nearly white (order 2, tight
/// targets, long horizons: a plateau of thousands of almost equal eigenvalues) no number of
/// iterations singles them out, and the sampler reports it instead of returning arbitrary vectors.
pub const MAX_LANCZOS_ITERATIONS: usize = 400;

/// Relative residual `‖Σv − λv‖ / λ_max` under which a Ritz pair counts as converged.
const LANCZOS_TOLERANCE: f64 = 1e-10;

/// Relative change of the top Ritz values over 5 iterations under which they count as settled: the
/// sampler's variances are then right to about this fraction even where a plateau of equal
/// eigenvalues keeps the individual vectors from converging (any basis of the plateau samples the
/// same distribution).
const SETTLED_TOLERANCE: f64 = 1e-7;

/// The paper's sampler [eq. 23]: positions `x = μ_x + V_k Λ_k^{1/2} z` from the top `k` eigenpairs of
/// the position covariance.
#[derive(Debug, Clone)]
pub struct EigenSampler {
    position_dim: usize,
    steps: usize,
    dt: f64,
    mean: Vec<f64>,
    /// Eigenvalues, largest first.
    values: Vec<f64>,
    /// Orthonormal eigenvectors, one row of `N·D` per eigenvalue.
    vectors: Vec<f64>,
}

impl EigenSampler {
    /// The top `k` eigenpairs of the position covariance of `distribution`.
    pub fn new(distribution: &TrajectoryDistribution, k: usize) -> Result<Self> {
        let mean = distribution.mean();
        let (d, n) = (distribution.position_dim(), mean.steps());
        let dim = n * d;
        if k == 0 || k > dim {
            return Err(Error::InvalidParameter {
                name: "eigenpair count",
                reason: format!("k must be between 1 and the {dim} position components, got {k}"),
            });
        }
        let mean_positions: Vec<f64> = mean.positions().flatten().copied().collect();
        let (values, vectors) = lanczos(
            dim,
            k,
            |v, y, w| distribution.apply_position_covariance(v, y, w),
            distribution,
        )?;
        Ok(Self {
            position_dim: d,
            steps: n,
            dt: mean.dt(),
            mean: mean_positions,
            values,
            vectors,
        })
    }

    /// The eigenvalues, largest first.
    pub fn eigenvalues(&self) -> &[f64] {
        &self.values
    }

    /// Eigenvector `i` (unit length, `N·D` components ordered step by step).
    pub fn eigenvector(&self, i: usize) -> &[f64] {
        let m = self.mean.len();
        &self.vectors[i * m..(i + 1) * m]
    }

    /// The mean positions, `N·D` values.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// Number of position components D.
    pub fn position_dim(&self) -> usize {
        self.position_dim
    }

    /// Number of steps N.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Draws the positions of one trajectory (`N·D` values, step by step).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Vec<f64> {
        let mut out = vec![0.0; self.mean.len()];
        self.sample_into(rng, &mut out);
        out
    }

    /// Draws the positions of one trajectory into `out` (`N·D` values).
    pub fn sample_into<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        out.copy_from_slice(&self.mean);
        for (i, &lambda) in self.values.iter().enumerate() {
            let z: f64 = StandardNormal.sample(rng);
            let c = lambda.max(0.0).sqrt() * z;
            for (o, v) in out.iter_mut().zip(self.eigenvector(i)) {
                *o += c * v;
            }
        }
    }
}

/// Top-`k` eigenpairs of a symmetric positive semidefinite operator of size `dim` by Lanczos with
/// full reorthogonalisation, from a fixed pseudo-random start (deterministic).
fn lanczos(
    dim: usize,
    k: usize,
    mut op: impl FnMut(&[f64], &mut [f64], &mut crate::distribution::CovarianceWork),
    distribution: &TrajectoryDistribution,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let mut work = distribution.covariance_work();
    let max_iter = dim.min(MAX_LANCZOS_ITERATIONS);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(max_iter + 1);
    let mut alphas = Vec::with_capacity(max_iter);
    let mut betas: Vec<f64> = Vec::with_capacity(max_iter);
    let mut rng = seeded_rng(0, &[0x006c_616e_637a_6f73]); // "lanczos"
    let mut start: Vec<f64> = (0..dim).map(|_| StandardNormal.sample(&mut rng)).collect();
    normalize(&mut start);
    basis.push(start);
    let mut w = vec![0.0; dim];
    let mut scale = 0.0f64;
    let mut previous: Vec<f64> = Vec::new();
    let mut result = None;
    for j in 0..max_iter {
        op(&basis[j], &mut w, &mut work);
        let alpha = dot(&w, &basis[j]);
        alphas.push(alpha);
        scale = scale.max(alpha.abs());
        // Full reorthogonalisation, twice ("twice is enough").
        for _ in 0..2 {
            for q in &basis {
                let c = dot(&w, q);
                w.iter_mut().zip(q).for_each(|(w, q)| *w -= c * q);
            }
        }
        let beta = dot(&w, &w).sqrt();
        let m = j + 1;
        // The Krylov space is exhausted when it is invariant (β ≈ 0) or spans the whole space.
        let invariant = beta <= 1e-14 * scale.max(f64::MIN_POSITIVE) || m == dim;
        let exhausted = invariant || m == max_iter;
        if m >= k && (m % 5 == 0 || exhausted) {
            let (values, vectors) = tridiagonal_eigen(&alphas, &betas)?;
            // Top k: the eigenvalues come in ascending order.
            let top: Vec<usize> = (0..m).rev().take(k).collect();
            let lambda_max = values[m - 1].abs().max(f64::MIN_POSITIVE);
            let converged = top
                .iter()
                .all(|&i| (beta * vectors[(m - 1, i)]).abs() <= LANCZOS_TOLERANCE * lambda_max);
            // A plateau of nearly equal top eigenvalues (common: many directions equally free)
            // leaves the individual vectors ill-determined while the Ritz values and the subspace
            // settle; stop when the top k values no longer move.
            let values_now: Vec<f64> = top.iter().map(|&i| values[i]).collect();
            let settled = previous.len() == k
                && values_now
                    .iter()
                    .zip(&previous)
                    .all(|(a, b)| (a - b).abs() <= SETTLED_TOLERANCE * lambda_max);
            previous = values_now;
            if converged || settled || invariant {
                result = Some((
                    top.iter().map(|&i| values[i]).collect::<Vec<_>>(),
                    top,
                    vectors,
                ));
                break;
            }
        }
        if exhausted {
            break;
        }
        betas.push(beta);
        let mut next = w.clone();
        next.iter_mut().for_each(|v| *v /= beta);
        basis.push(next);
    }
    let Some((values, top, y)) = result else {
        return Err(Error::InvalidParameter {
            name: "eigenpair count",
            reason: format!(
                "Lanczos did not converge to {k} eigenpairs in {} iterations; ask for fewer",
                alphas.len()
            ),
        });
    };
    let m = alphas.len();
    let mut vectors = vec![0.0; k * dim];
    for (r, &i) in top.iter().enumerate() {
        let out = &mut vectors[r * dim..(r + 1) * dim];
        for (b, q) in basis.iter().take(m).enumerate() {
            let c = y[(b, i)];
            out.iter_mut().zip(q).for_each(|(o, q)| *o += c * q);
        }
        normalize(out);
    }
    Ok((values, vectors))
}

/// Eigen-decomposition of the symmetric tridiagonal matrix with diagonal `alphas` and
/// off-diagonal `betas`, with faer's self-adjoint eigensolver (ascending eigenvalues).
fn tridiagonal_eigen(alphas: &[f64], betas: &[f64]) -> Result<(Vec<f64>, Mat<f64>)> {
    let m = alphas.len();
    let t = Mat::<f64>::from_fn(m, m, |i, j| {
        if i == j {
            alphas[i]
        } else if i == j + 1 {
            betas[j]
        } else if j == i + 1 {
            betas[i]
        } else {
            0.0
        }
    });
    let mut s = Diag::<f64>::zeros(m);
    let mut u = Mat::<f64>::zeros(m, m);
    let par = Par::Seq;
    let mut buffer = MemBuffer::new(self_adjoint_evd_scratch::<f64>(
        m,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    ));
    self_adjoint_evd(
        t.as_ref(),
        s.as_mut(),
        Some(u.as_mut()),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|_| Error::InvalidParameter {
        name: "eigen decomposition",
        reason: "the tridiagonal eigensolver did not converge".into(),
    })?;
    let s = s.column_vector();
    let values = (0..m).map(|i| s[i]).collect();
    Ok((values, u))
}

fn normalize(v: &mut [f64]) {
    let n = dot(v, v).sqrt();
    if n > 0.0 {
        v.iter_mut().for_each(|x| *x /= n);
    }
}
