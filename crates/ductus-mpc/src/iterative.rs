//! The iterative solution [B.2]: a backward Riccati recursion with an affine (tracking) term, then
//! a forward rollout of the feedback law `u_t = k_t − K_t ξ_t`.
//!
//! The paper writes the tracking problem as a regulation problem on an augmented state with the
//! inverse of eq. 20, which does not exist when `Q_t` is singular (every step of a position-only
//! stepwise reference). The affine form below needs no inverse of `Q_t`:
//!
//! ```text
//! P_{N−1} = Q_{N−1},  p_{N−1} = Q_{N−1} ξ̂_{N−1}
//! S_t = R_t + Bᵀ P_{t+1} B
//! K_t = S_t⁻¹ Bᵀ P_{t+1} A,  k_t = S_t⁻¹ Bᵀ p_{t+1}
//! P_t = Q_t + Aᵀ P_{t+1} A − K_tᵀ S_t K_t,  p_t = Q_t ξ̂_t + Aᵀ p_{t+1} − K_tᵀ Bᵀ p_{t+1}
//! ```
//!
//! The gains use `P_{t+1}`, the cost-to-go of the state the control leads to.

use crate::error::{Error, Result};
use crate::matrix::dot;
use crate::problem::Problem;
use crate::system::LinearSystem;
use crate::trajectory::{Solution, Trajectory};

/// The result of the backward pass: the time-varying feedback law and the value function at the
/// first step. One backward pass serves the mean and every exact sample of a problem.
#[derive(Debug, Clone)]
pub struct Riccati {
    system: LinearSystem,
    steps: usize,
    initial_state: Vec<f64>,
    /// `K_t`, `nu × nx` each, row-major, for `t < N − 1`.
    gains: Vec<f64>,
    /// `k_t`, `nu` each.
    offsets: Vec<f64>,
    /// Lower Cholesky factor of `S_t = R_t + Bᵀ P_{t+1} B`, `nu × nu` each: the precision of
    /// `u_t | ξ_t` up to the factor σ.
    input_factors: Vec<f64>,
    /// `P_0`, `p_0` and `c_0` of the value function `V_0(ξ) = ξᵀP_0ξ − 2p_0ᵀξ + c_0`.
    value_quadratic: Vec<f64>,
    value_linear: Vec<f64>,
    value_constant: f64,
}

/// Scratch space of one backward pass, allocated once before the loop.
struct Scratch {
    p: Vec<f64>,
    p_next: Vec<f64>,
    pb: Vec<f64>,
    pa: Vec<f64>,
    btpa: Vec<f64>,
    s: Vec<f64>,
    q: Vec<f64>,
    q_next: Vec<f64>,
    btp: Vec<f64>,
}

impl Riccati {
    /// Runs the backward pass of `problem`.
    pub fn new(problem: &Problem) -> Result<Self> {
        let system = problem.system();
        let (nx, nu, n) = (system.state_dim(), system.control_dim(), problem.steps());
        let mut gains = vec![0.0; (n - 1) * nu * nx];
        let mut offsets = vec![0.0; (n - 1) * nu];
        let mut input_factors = vec![0.0; (n - 1) * nu * nu];
        let mut w = Scratch {
            p: vec![0.0; nx * nx],
            p_next: vec![0.0; nx * nx],
            pb: vec![0.0; nx * nu],
            pa: vec![0.0; nx * nx],
            btpa: vec![0.0; nu * nx],
            s: vec![0.0; nu * nu],
            q: vec![0.0; nx],
            q_next: vec![0.0; nx],
            btp: vec![0.0; nu],
        };
        let mut constant = 0.0;
        if let Some(stage) = problem.stage(n - 1) {
            w.p.copy_from_slice(stage.precision.as_slice());
            w.q.copy_from_slice(&stage.linear);
            constant = stage.constant;
        }
        let (a, b) = (&system.a_sparse, &system.b_sparse);
        for t in (0..n - 1).rev() {
            // S = R_t + Bᵀ P B
            b.right_mul(&w.p, nx, &mut w.pb);
            b.transpose_left_mul(&w.pb, nu, &mut w.s);
            let r = problem.control_weight(t).as_slice();
            w.s.iter_mut().zip(r).for_each(|(s, r)| *s += r);
            let factor = &mut input_factors[t * nu * nu..(t + 1) * nu * nu];
            if !cholesky_into(&w.s, nu, factor) {
                return Err(Error::NotPositiveDefinite {
                    what: format!("R_t + BᵀP_(t+1)B at step {t}"),
                });
            }
            // Bᵀ P A = (P B)ᵀ A, column by column of A's non-zeros.
            w.btpa.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..nx {
                for &(k, akj) in a.col(j) {
                    let pb_row = &w.pb[k * nu..(k + 1) * nu];
                    for (i, pbki) in pb_row.iter().enumerate() {
                        w.btpa[i * nx + j] += pbki * akj;
                    }
                }
            }
            // K = S⁻¹ Bᵀ P A and k = S⁻¹ Bᵀ p.
            let gain = &mut gains[t * nu * nx..(t + 1) * nu * nx];
            gain.copy_from_slice(&w.btpa);
            solve_columns(factor, nu, gain, nx);
            b.mul_transpose_vec(&w.q, &mut w.btp);
            let offset = &mut offsets[t * nu..(t + 1) * nu];
            offset.copy_from_slice(&w.btp);
            solve_columns(factor, nu, offset, 1);
            constant -= dot(offset, &w.btp);

            // P_t = Q_t + Aᵀ P A − (Bᵀ P A)ᵀ K, symmetrised.
            a.right_mul(&w.p, nx, &mut w.pa);
            a.transpose_left_mul(&w.pa, nx, &mut w.p_next);
            for i in 0..nx {
                for j in i..nx {
                    let mut v = w.p_next[i * nx + j];
                    for l in 0..nu {
                        v -= w.btpa[l * nx + i] * gain[l * nx + j];
                    }
                    w.p_next[i * nx + j] = v;
                }
            }
            for i in 0..nx {
                for j in 0..i {
                    w.p_next[i * nx + j] = w.p_next[j * nx + i];
                }
            }
            // p_t = q_t + Aᵀ p − Kᵀ Bᵀ p.
            a.mul_transpose_vec(&w.q, &mut w.q_next);
            for l in 0..nu {
                let btp = w.btp[l];
                for (q, k) in w.q_next.iter_mut().zip(&gain[l * nx..(l + 1) * nx]) {
                    *q -= k * btp;
                }
            }
            if let Some(stage) = problem.stage(t) {
                w.p_next
                    .iter_mut()
                    .zip(stage.precision.as_slice())
                    .for_each(|(p, q)| *p += q);
                w.q_next
                    .iter_mut()
                    .zip(&stage.linear)
                    .for_each(|(p, q)| *p += q);
                constant += stage.constant;
            }
            std::mem::swap(&mut w.p, &mut w.p_next);
            std::mem::swap(&mut w.q, &mut w.q_next);
        }
        if !(w.p.iter().chain(&w.q).all(|v| v.is_finite()) && constant.is_finite()) {
            return Err(Error::NotFinite {
                what: "the Riccati recursion (overflow)".into(),
            });
        }
        Ok(Self {
            system: system.clone(),
            steps: n,
            initial_state: problem.initial_state().to_vec(),
            gains,
            offsets,
            input_factors,
            value_quadratic: w.p,
            value_linear: w.q,
            value_constant: constant,
        })
    }

    /// The number of states of the problem.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The system the gains were computed for.
    pub fn system(&self) -> &LinearSystem {
        &self.system
    }

    /// The feedback gain `K_t` (row-major `nu × nx`) of step `t < N − 1`.
    pub fn gain(&self, t: usize) -> &[f64] {
        let (nx, nu) = (self.system.state_dim(), self.system.control_dim());
        &self.gains[t * nu * nx..(t + 1) * nu * nx]
    }

    /// The feed-forward term `k_t` of step `t < N − 1`.
    pub fn offset(&self, t: usize) -> &[f64] {
        let nu = self.system.control_dim();
        &self.offsets[t * nu..(t + 1) * nu]
    }

    /// The lower Cholesky factor of `S_t = R_t + Bᵀ P_{t+1} B` (row-major `nu × nu`).
    pub(crate) fn input_factor(&self, t: usize) -> &[f64] {
        let nu = self.system.control_dim();
        &self.input_factors[t * nu * nu..(t + 1) * nu * nu]
    }

    /// The optimal cost J*: the value function at the initial state.
    pub fn optimal_cost(&self) -> f64 {
        let x = &self.initial_state;
        let nx = x.len();
        let quadratic: f64 = (0..nx)
            .map(|i| x[i] * dot(&self.value_quadratic[i * nx..(i + 1) * nx], x))
            .sum();
        quadratic - 2.0 * dot(&self.value_linear, x) + self.value_constant
    }

    /// The optimal (mean) trajectory from the initial state.
    pub fn rollout(&self) -> Trajectory {
        let mut out = self.empty_trajectory();
        self.rollout_into(&mut out, |_, _| {});
        out
    }

    /// A zero trajectory of the right shape.
    pub(crate) fn empty_trajectory(&self) -> Trajectory {
        let s = &self.system;
        Trajectory::zeros(
            self.steps,
            s.state_dim(),
            s.control_dim(),
            s.position_dim(),
            s.dt(),
        )
    }

    /// Rolls the feedback law forward into `out`; `perturb(t, u)` may add noise to `u_t` before it
    /// is applied (the exact sampler). No allocation.
    pub(crate) fn rollout_into(
        &self,
        out: &mut Trajectory,
        mut perturb: impl FnMut(usize, &mut [f64]),
    ) {
        let (nx, nu) = (self.system.state_dim(), self.system.control_dim());
        out.states[..nx].copy_from_slice(&self.initial_state);
        for t in 0..self.steps - 1 {
            let (done, rest) = out.states.split_at_mut((t + 1) * nx);
            let x = &done[t * nx..];
            let next = &mut rest[..nx];
            let u = &mut out.controls[t * nu..(t + 1) * nu];
            let gain = &self.gains[t * nu * nx..(t + 1) * nu * nx];
            for (l, ul) in u.iter_mut().enumerate() {
                *ul = self.offsets[t * nu + l] - dot(&gain[l * nx..(l + 1) * nx], x);
            }
            perturb(t, u);
            self.system.apply_a(x, next);
            self.system.add_b(u, next);
        }
    }
}

/// Solves `problem` with the iterative (Riccati) solver: the optimal trajectory and J*.
pub fn solve_iterative(problem: &Problem) -> Result<Solution> {
    let riccati = Riccati::new(problem)?;
    Ok(Solution {
        trajectory: riccati.rollout(),
        cost: riccati.optimal_cost(),
    })
}

/// Cholesky factor of the `n × n` row-major `m` into `out` (lower, zeros above); false if `m` is
/// not positive definite.
pub(crate) fn cholesky_into(m: &[f64], n: usize, out: &mut [f64]) -> bool {
    out.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            d -= out[j * n + k] * out[j * n + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        out[j * n + j] = d;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                s -= out[i * n + k] * out[j * n + k];
            }
            out[i * n + j] = s / d;
        }
    }
    true
}

/// Solves `L Lᵀ X = X` in place for the `n × cols` row-major `x`.
fn solve_columns(l: &[f64], n: usize, x: &mut [f64], cols: usize) {
    for c in 0..cols {
        for i in 0..n {
            let mut s = x[i * cols + c];
            for k in 0..i {
                s -= l[i * n + k] * x[k * cols + c];
            }
            x[i * cols + c] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = x[i * cols + c];
            for k in i + 1..n {
                s -= l[k * n + i] * x[k * cols + c];
            }
            x[i * cols + c] = s / l[i * n + i];
        }
    }
}

/// Solves `Lᵀ x = z` in place (back substitution) for a lower factor `l`: `x = L⁻ᵀ z` has
/// covariance `(L Lᵀ)⁻¹` when `z` is standard normal.
#[inline]
pub(crate) fn solve_upper_transpose(l: &[f64], n: usize, x: &mut [f64]) {
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[k * n + i] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
}
