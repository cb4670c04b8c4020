//! The trajectory distribution of the batch solution [4.1.1, App. C]:
//! `ξ ~ N(μ_ξ, σ S_u H⁻¹ S_uᵀ)` with `H = S_uᵀ Q S_u + R`.
//!
//! It is kept in factored form (the Cholesky factor of `H`): the dense covariance of all states has
//! `(nD·N)²` entries, while every use — samples, the covariance of chosen components, the top
//! eigenpairs — needs only products with `S_u`, which are O(N) recursions.

use faer::Mat;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::batch::{Batch, rollout};
use crate::error::{Error, Result};
use crate::matrix::Matrix;
use crate::trajectory::Trajectory;

/// The distribution of trajectories around the batch optimum.
#[derive(Debug, Clone)]
pub struct TrajectoryDistribution {
    batch: Batch,
    sigma: f64,
}

impl TrajectoryDistribution {
    /// The distribution of a solved batch problem, with `σ = variability · J* / (D·N)`: the mean
    /// squared residual of the least-squares fit [App. C] times the user's variability factor.
    pub fn new(batch: Batch, variability: f64) -> Result<Self> {
        let sigma =
            variability * residual_variance(batch.solution.cost, &batch.solution.trajectory);
        Self::with_sigma(batch, sigma)
    }

    /// The distribution with an explicit scale σ of the covariance.
    pub fn with_sigma(batch: Batch, sigma: f64) -> Result<Self> {
        check_sigma(sigma)?;
        Ok(Self { batch, sigma })
    }

    /// The mean trajectory μ_ξ (the batch optimum).
    pub fn mean(&self) -> &Trajectory {
        &self.batch.solution.trajectory
    }

    /// The optimal cost J*.
    pub fn cost(&self) -> f64 {
        self.batch.solution.cost
    }

    /// The scale σ of the covariance.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The covariance of the controls, `σ H⁻¹`.
    pub fn control_covariance(&self) -> Matrix {
        let k = self.unknowns();
        let mut inv = Mat::<f64>::identity(k, k);
        crate::batch::cholesky_solve(&self.batch.factor, &mut inv);
        let scale = self.sigma * self.batch.alpha;
        let data = (0..k)
            .flat_map(|i| (0..k).map(move |j| (i, j)))
            .map(|(i, j)| inv[(i, j)] * scale);
        Matrix::from_row_major(k, k, data.collect()).expect("sizes match")
    }

    /// The covariance of all positions, `(N·D) × (N·D)`, ordered step by step.
    pub fn position_covariance(&self) -> Matrix {
        let d = self.batch.system.position_dim();
        self.covariance_of(&(0..d).collect::<Vec<_>>())
    }

    /// The covariance of all states, `(N·nx) × (N·nx)`, ordered step by step.
    pub fn state_covariance(&self) -> Matrix {
        let nx = self.batch.system.state_dim();
        self.covariance_of(&(0..nx).collect::<Vec<_>>())
    }

    /// The covariance of the state components `components` at every step: `σ G H⁻¹ Gᵀ` with `G`
    /// the rows of `S_u` for those components. Dense; meant for analysis and tests.
    fn covariance_of(&self, components: &[usize]) -> Matrix {
        let (n, c) = (self.batch.steps(), components.len());
        let (nx, nu) = (
            self.batch.system.state_dim(),
            self.batch.system.control_dim(),
        );
        let k = self.unknowns();
        // X = L⁻¹ Gᵀ, so that G H'⁻¹ Gᵀ = Xᵀ X.
        let mut x = Mat::<f64>::zeros(k, n * c);
        for t in 1..n {
            for j in 0..t {
                let p = self.batch.psi(t - 1 - j);
                for (ci, &comp) in components.iter().enumerate() {
                    for l in 0..nu {
                        x[(j * nu + l, t * c + ci)] = p[comp * nu + l];
                    }
                }
            }
        }
        debug_assert!(components.iter().all(|&i| i < nx));
        solve_lower_triangular_in_place(self.batch.factor.as_ref(), x.as_mut(), faer::Par::Seq);
        let mut gram = Mat::<f64>::zeros(n * c, n * c);
        faer::linalg::matmul::matmul(
            gram.as_mut(),
            faer::Accum::Replace,
            x.transpose(),
            x.as_ref(),
            1.0,
            faer::Par::Seq,
        );
        let scale = self.sigma * self.batch.alpha;
        let m = n * c;
        let data = (0..m)
            .flat_map(|i| (0..m).map(move |j| (i, j)))
            .map(|(i, j)| gram[(i, j)] * scale);
        Matrix::from_row_major(m, m, data.collect()).expect("sizes match")
    }

    /// One sample drawn exactly from the distribution: `u = u* + √(σα) L⁻ᵀ z`, rolled out. This
    /// costs O(N²) (a triangular solve); [`ExactSampler`](crate::ExactSampler) draws the same
    /// distribution in O(N).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Trajectory {
        let k = self.unknowns();
        let mut z = Mat::<f64>::zeros(k, 1);
        for i in 0..k {
            z[(i, 0)] = StandardNormal.sample(rng);
        }
        solve_upper_triangular_in_place(
            self.batch.factor.as_ref().transpose(),
            z.as_mut(),
            faer::Par::Seq,
        );
        let scale = (self.sigma * self.batch.alpha).sqrt();
        let mean = self.mean();
        let controls: Vec<f64> = (0..k)
            .map(|i| mean.controls[i] + scale * z[(i, 0)])
            .collect();
        rollout(&self.batch.system, mean.state(0), mean.steps(), &controls)
    }

    /// `y = Σ_x v` for the position covariance `Σ_x = σ C S_u H⁻¹ S_uᵀ Cᵀ`, in O(N²) without forming
    /// it: a backward recursion for `S_uᵀ Cᵀ v`, two triangular solves, a forward rollout.
    pub(crate) fn apply_position_covariance(
        &self,
        v: &[f64],
        y: &mut [f64],
        work: &mut CovarianceWork,
    ) {
        let system = &self.batch.system;
        let (nu, d, n) = (
            system.control_dim(),
            system.position_dim(),
            self.batch.steps(),
        );
        let CovarianceWork {
            mu,
            next,
            rhs,
            control,
        } = work;
        // g_j = Σ_{t>j} (A^{t−1−j} B)ᵀ Cᵀ v_t, by μ_t = Cᵀ v_t + Aᵀ μ_{t+1}, g_{t−1} = Bᵀ μ_t.
        mu.iter_mut().for_each(|x| *x = 0.0);
        for t in (1..n).rev() {
            system.a_sparse.mul_transpose_vec(mu, next);
            for i in 0..d {
                next[i] += v[t * d + i];
            }
            std::mem::swap(mu, next);
            system.b_sparse.mul_transpose_vec(mu, control);
            for l in 0..nu {
                rhs[((t - 1) * nu + l, 0)] = control[l];
            }
        }
        crate::batch::cholesky_solve(&self.batch.factor, rhs);
        let scale = self.sigma * self.batch.alpha;
        // y = C S_u w.
        mu.iter_mut().for_each(|x| *x = 0.0);
        y[..d].iter_mut().for_each(|x| *x = 0.0);
        for t in 0..n - 1 {
            system.apply_a(mu, next);
            for l in 0..nu {
                control[l] = rhs[(t * nu + l, 0)];
            }
            system.add_b(control, next);
            std::mem::swap(mu, next);
            for i in 0..d {
                y[(t + 1) * d + i] = scale * mu[i];
            }
        }
    }

    pub(crate) fn covariance_work(&self) -> CovarianceWork {
        let nx = self.batch.system.state_dim();
        CovarianceWork {
            mu: vec![0.0; nx],
            next: vec![0.0; nx],
            rhs: Mat::zeros(self.unknowns(), 1),
            control: vec![0.0; self.batch.system.control_dim()],
        }
    }

    pub(crate) fn position_dim(&self) -> usize {
        self.batch.system.position_dim()
    }

    fn unknowns(&self) -> usize {
        self.batch.factor.nrows()
    }
}

/// Scratch for [`TrajectoryDistribution::apply_position_covariance`].
#[derive(Debug)]
pub(crate) struct CovarianceWork {
    mu: Vec<f64>,
    next: Vec<f64>,
    rhs: Mat<f64>,
    control: Vec<f64>,
}

/// The mean squared residual `J* / (D·N)` of a solution [App. C].
pub(crate) fn residual_variance(cost: f64, trajectory: &Trajectory) -> f64 {
    (cost / (trajectory.position_dim() * trajectory.steps()) as f64).max(0.0)
}

pub(crate) fn check_sigma(sigma: f64) -> Result<()> {
    if sigma.is_finite() && sigma >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "variability",
            reason: format!("σ must be finite and ≥ 0, got {sigma}"),
        })
    }
}
