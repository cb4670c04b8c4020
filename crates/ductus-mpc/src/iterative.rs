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
//! P_t = Q_t + (A − BK_t)ᵀ P_{t+1} (A − BK_t) + K_tᵀ R_t K_t,  p_t = Q_t ξ̂_t + Aᵀ p_{t+1} − K_tᵀ Bᵀ p_{t+1}
//! ```
//!
//! The gains use `P_{t+1}`, the cost-to-go of the state the control leads to. `P_t` is updated in
//! Joseph form (equal to `Q_t + AᵀPA − KᵀSK` at the optimal gain, but a sum of positive
//! semidefinite terms), which keeps `S_t` positive definite when `R` is tiny against `BᵀPB`.
//!
//!
//! Over 800 lines: the one kernel, its constant-size instantiations per order and dimension and
//! their SIMD dispatch must stay side by side to stay identical.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Error, Result, all_finite, check_finite, check_len};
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
    /// `L_t⁻ᵀ` for the Cholesky factor `L_t` of `S_t = R_t + Bᵀ P_{t+1} B` (`nu × nu`, upper):
    /// `L_t⁻ᵀ z` has covariance `S_t⁻¹`, the covariance of `u_t | ξ_t` up to the factor σ.
    input_noise: Vec<f64>,
    /// `P_0`, `p_0` and `c_0` of the value function `V_0(ξ) = ξᵀP_0ξ − 2p_0ᵀξ + c_0`.
    value_quadratic: Vec<f64>,
    value_linear: Vec<f64>,
    value_constant: f64,
}

/// The feed-forward terms `k_t` and the start of a problem that shares its gains with a
/// [`Riccati`] pass but has other references ([`Riccati::feedforward`]).
#[derive(Debug, Clone)]
pub struct Feedforward {
    steps: usize,
    offsets: Vec<f64>,
    initial_state: Vec<f64>,
}

/// Runs `$body` with `$d` bound to the sizes `($nx, $nu)`: a [`Fixed`] instantiation for the
/// integrator chains of order 1–8 in 1–3 dimensions, [`Dynamic`] otherwise.
macro_rules! with_dims {
    ($nx:expr, $nu:expr, $d:ident => $body:expr) => {
        with_dims!(@arms ($nx, $nu), $d, $body;
            (1, 1) (2, 1) (3, 1) (4, 1) (5, 1) (6, 1) (7, 1) (8, 1)
            (2, 2) (4, 2) (6, 2) (8, 2) (10, 2) (12, 2) (14, 2) (16, 2)
            (3, 3) (6, 3) (9, 3) (12, 3) (15, 3) (18, 3) (21, 3) (24, 3))
    };
    (@arms $sizes:expr, $d:ident, $body:expr; $(($x:literal, $u:literal))*) => {
        match $sizes {
            $(($x, $u) => {
                let $d = Fixed::<$x, $u>;
                $body
            })*
            (nx, nu) => {
                let $d = Dynamic { nx, nu };
                $body
            }
        }
    };
}

/// The sizes of a backward pass. [`Fixed`] makes them compile-time constants, so that the same
/// kernel is unrolled and vectorised for the common integrator chains; [`Dynamic`] serves the rest.
trait Dims: Copy {
    fn nx(self) -> usize;
    fn nu(self) -> usize;
    /// [`Riccati::responses`] after its checks, on the instruction set `arch`.
    fn responses(
        self,
        arch: pulp::Arch,
        riccati: &Riccati,
        k: usize,
        linear: &[f64],
        initial: &[f64],
    ) -> Result<Vec<f64>>;
}

#[derive(Clone, Copy)]
struct Fixed<const NX: usize, const NU: usize>;

impl<const NX: usize, const NU: usize> Dims for Fixed<NX, NU> {
    #[inline(always)]
    fn nx(self) -> usize {
        NX
    }
    #[inline(always)]
    fn nu(self) -> usize {
        NU
    }
    fn responses(
        self,
        arch: pulp::Arch,
        riccati: &Riccati,
        k: usize,
        linear: &[f64],
        initial: &[f64],
    ) -> Result<Vec<f64>> {
        responses_fixed::<NX, NU>(arch, riccati, k, linear, initial)
    }
}

#[derive(Clone, Copy)]
struct Dynamic {
    nx: usize,
    nu: usize,
}

impl Dims for Dynamic {
    #[inline(always)]
    fn nx(self) -> usize {
        self.nx
    }
    #[inline(always)]
    fn nu(self) -> usize {
        self.nu
    }
    fn responses(
        self,
        _: pulp::Arch,
        riccati: &Riccati,
        k: usize,
        linear: &[f64],
        initial: &[f64],
    ) -> Result<Vec<f64>> {
        riccati.responses_general(k, linear, initial)
    }
}

/// The value function at the first step: `V_0(ξ) = ξᵀPξ − 2pᵀξ + c`.
struct Value {
    quadratic: Vec<f64>,
    linear: Vec<f64>,
    constant: f64,
}

/// Per-step outputs of the backward pass.
struct Gains {
    gains: Vec<f64>,
    offsets: Vec<f64>,
    input_noise: Vec<f64>,
}

/// Dispatches the backward pass to a kernel with constant sizes for integrator chains of order
/// 1–8 in 1–3 dimensions, and to the general kernel otherwise.
fn backward(problem: &Problem, out: &mut Gains) -> Result<Value> {
    backward_on(pulp::Arch::new(), problem, out)
}

/// The backward pass on the instruction set `arch` (the tests compare them).
fn backward_on(arch: pulp::Arch, problem: &Problem, out: &mut Gains) -> Result<Value> {
    let system = problem.system();
    let (nx, nu) = (system.state_dim(), system.control_dim());
    with_dims!(nx, nu, d => backward_with(arch, problem, out, d))
}

/// The backward pass in Joseph form: `P_t = Q_t + (A − BK_t)ᵀ P_{t+1} (A − BK_t) + K_tᵀ R_t K_t`,
/// a sum of positive semidefinite terms. It costs the same as `Q + AᵀPA − KᵀSK` here (the closed
/// loop matrix replaces `A` in the two products) and does not lose positive definiteness to
/// cancellation when `R` is tiny against `BᵀPB` (eq. 10 weights at order 6).
///
/// Each size gets its own function, which dispatches at run time to a copy compiled for the best
/// instruction set of the machine (AVX2 and FMA where present, SSE2 otherwise). Rust never contracts
/// `a * b + c` into a fused multiply-add on its own, so every copy computes the same bits.
#[inline(never)]
fn backward_with<D: Dims>(
    arch: pulp::Arch,
    problem: &Problem,
    out: &mut Gains,
    d: D,
) -> Result<Value> {
    struct Op<'a, D> {
        problem: &'a Problem,
        out: &'a mut Gains,
        d: D,
    }
    impl<D: Dims> pulp::WithSimd for Op<'_, D> {
        type Output = Result<Value>;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
            backward_kernel(self.problem, self.out, self.d)
        }
    }
    arch.dispatch(Op { problem, out, d })
}

#[inline(always)]
fn backward_kernel(problem: &Problem, out: &mut Gains, d: impl Dims) -> Result<Value> {
    let system = problem.system();
    let (nx, nu, n) = (d.nx(), d.nu(), problem.steps());
    let (a, b) = (system.a().as_slice(), system.b().as_slice());
    let mut p = vec![0.0; nx * nx];
    let mut q = vec![0.0; nx];
    let mut constant = 0.0;
    if let Some(stage) = problem.stage(n - 1) {
        p.copy_from_slice(stage.precision.as_slice());
        q.copy_from_slice(&stage.linear);
        constant = stage.constant;
    }
    let mut pb = vec![0.0; nx * nu];
    let mut s = vec![0.0; nu * nu];
    let mut l = vec![0.0; nu * nu];
    let mut l_inv = vec![0.0; nu * nu];
    let mut s_inv = vec![0.0; nu * nu];
    let mut btpa = vec![0.0; nu * nx];
    let mut btp = vec![0.0; nu];
    let mut closed = vec![0.0; nx * nx];
    let mut p_closed = vec![0.0; nx * nx];
    let mut rk = vec![0.0; nu * nx];
    let mut q_next = vec![0.0; nx];
    for t in (0..n - 1).rev() {
        let r = problem.control_weight(t).as_slice();
        // PB = P B and S = R + Bᵀ P B.
        for i in 0..nx {
            for c in 0..nu {
                pb[i * nu + c] = sum4(nx, |k| p[i * nx + k] * b[k * nu + c]);
            }
        }
        for r0 in 0..nu {
            for c in 0..nu {
                let mut v = r[r0 * nu + c];
                for k in 0..nx {
                    v += b[k * nu + r0] * pb[k * nu + c];
                }
                s[r0 * nu + c] = v;
            }
        }
        if !cholesky_into(&s, nu, &mut l) {
            return Err(Error::NotPositiveDefinite {
                what: format!("R_t + BᵀP_(t+1)B at step {t}"),
            });
        }
        // S⁻¹ = L⁻ᵀ L⁻¹, and L⁻ᵀ for the sampler.
        invert_lower(&l, nu, &mut l_inv);
        let noise = &mut out.input_noise[t * nu * nu..(t + 1) * nu * nu];
        for i in 0..nu {
            for j in 0..nu {
                noise[i * nu + j] = l_inv[j * nu + i];
                let mut v = 0.0;
                for k in i.max(j)..nu {
                    v += l_inv[k * nu + i] * l_inv[k * nu + j];
                }
                s_inv[i * nu + j] = v;
            }
        }
        // Bᵀ P A = (P B)ᵀ A; K = S⁻¹ Bᵀ P A; k = S⁻¹ Bᵀ p.
        btpa.iter_mut().for_each(|v| *v = 0.0);
        for (pbrow, arow) in pb.chunks_exact(nu).zip(a.chunks_exact(nx)) {
            for (c, out) in btpa.chunks_exact_mut(nx).enumerate() {
                let v = pbrow[c];
                for (o, a) in out.iter_mut().zip(arow) {
                    *o += v * a;
                }
            }
        }
        let gain = &mut out.gains[t * nu * nx..(t + 1) * nu * nx];
        for (srow, out) in s_inv.chunks_exact(nu).zip(gain.chunks_exact_mut(nx)) {
            out.iter_mut().for_each(|v| *v = 0.0);
            for (&sic, brow) in srow.iter().zip(btpa.chunks_exact(nx)) {
                for (o, v) in out.iter_mut().zip(brow) {
                    *o += sic * v;
                }
            }
        }
        for c in 0..nu {
            let mut v = 0.0;
            for k in 0..nx {
                v += b[k * nu + c] * q[k];
            }
            btp[c] = v;
        }
        let offset = &mut out.offsets[t * nu..(t + 1) * nu];
        for i in 0..nu {
            let mut v = 0.0;
            for c in 0..nu {
                v += s_inv[i * nu + c] * btp[c];
            }
            offset[i] = v;
            constant -= v * btp[i];
        }
        // p_t = q_t + Aᵀ p − Kᵀ Bᵀ p.
        for j in 0..nx {
            let mut v = sum4(nx, |k| a[k * nx + j] * q[k]);
            for c in 0..nu {
                v -= gain[c * nx + j] * btp[c];
            }
            q_next[j] = v;
        }
        // Closed loop A − B K, then P_t = Q + (A − BK)ᵀ P (A − BK) + Kᵀ R K.
        for ((out, arow), brow) in closed
            .chunks_exact_mut(nx)
            .zip(a.chunks_exact(nx))
            .zip(b.chunks_exact(nu))
        {
            out.copy_from_slice(arow);
            for (&bkc, grow) in brow.iter().zip(gain.chunks_exact(nx)) {
                for (o, g) in out.iter_mut().zip(grow) {
                    *o -= bkc * g;
                }
            }
        }
        // M = P (A − BK), then the upper triangle of (A − BK)ᵀ M + Kᵀ R K, accumulated in registers.
        for (prow, out) in p.chunks_exact(nx).zip(p_closed.chunks_exact_mut(nx)) {
            out.iter_mut().for_each(|v| *v = 0.0);
            for (pik, crow) in prow.iter().zip(closed.chunks_exact(nx)) {
                for (o, c) in out.iter_mut().zip(crow) {
                    *o += pik * c;
                }
            }
        }
        for (rrow, out) in r.chunks_exact(nu).zip(rk.chunks_exact_mut(nx)) {
            out.iter_mut().for_each(|v| *v = 0.0);
            for (&rc, grow) in rrow.iter().zip(gain.chunks_exact(nx)) {
                for (o, g) in out.iter_mut().zip(grow) {
                    *o += rc * g;
                }
            }
        }
        // Upper triangle only (row i from column i): P is symmetric.
        p.iter_mut().for_each(|v| *v = 0.0);
        for (crow, mrow) in closed.chunks_exact(nx).zip(p_closed.chunks_exact(nx)) {
            for (i, out) in p.chunks_exact_mut(nx).enumerate() {
                let cki = crow[i];
                for (o, m) in out[i..].iter_mut().zip(&mrow[i..]) {
                    *o += cki * m;
                }
            }
        }
        for (grow, rrow) in gain.chunks_exact(nx).zip(rk.chunks_exact(nx)) {
            for (i, out) in p.chunks_exact_mut(nx).enumerate() {
                let gi = grow[i];
                for (o, r) in out[i..].iter_mut().zip(&rrow[i..]) {
                    *o += gi * r;
                }
            }
        }
        // Mirror the upper triangle: P stays exactly symmetric.
        for i in 0..nx {
            for j in 0..i {
                p[i * nx + j] = p[j * nx + i];
            }
        }
        if let Some(stage) = problem.stage(t) {
            p.iter_mut()
                .zip(stage.precision.as_slice())
                .for_each(|(p, q)| *p += q);
            q_next
                .iter_mut()
                .zip(&stage.linear)
                .for_each(|(p, q)| *p += q);
            constant += stage.constant;
        }
        std::mem::swap(&mut q, &mut q_next);
    }
    if !(p.iter().chain(&q).all(|v| v.is_finite()) && constant.is_finite()) {
        return Err(Error::NotFinite {
            what: "the Riccati recursion (overflow)".into(),
        });
    }
    Ok(Value {
        quadratic: p,
        linear: q,
        constant,
    })
}

impl Riccati {
    /// Runs the backward pass of `problem`.
    pub fn new(problem: &Problem) -> Result<Self> {
        let system = problem.system();
        let (nx, nu, n) = (system.state_dim(), system.control_dim(), problem.steps());
        let mut out = Gains {
            gains: vec![0.0; (n - 1) * nu * nx],
            offsets: vec![0.0; (n - 1) * nu],
            input_noise: vec![0.0; (n - 1) * nu * nu],
        };
        let value = backward(problem, &mut out)?;
        Ok(Self {
            system: system.clone(),
            steps: n,
            initial_state: problem.initial_state().to_vec(),
            gains: out.gains,
            offsets: out.offsets,
            input_noise: out.input_noise,
            value_quadratic: value.quadratic,
            value_linear: value.linear,
            value_constant: value.constant,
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

    /// `L_t⁻ᵀ` (row-major `nu × nu`, upper triangular) for `S_t = R_t + Bᵀ P_{t+1} B = L_t L_tᵀ`.
    pub(crate) fn input_noise(&self, t: usize) -> &[f64] {
        let nu = self.system.control_dim();
        &self.input_noise[t * nu * nu..(t + 1) * nu * nu]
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

    /// The optimal trajectory of the problem with the same system, precisions and control weights
    /// but other references: `linear` holds `q_t = Q_t ξ̂_t` for every step (`N × nx`, row-major)
    /// and the start is `initial_state`.
    ///
    /// The mean is affine in the references and the initial state, which is how plan fitting
    /// builds its least-squares design matrix from one backward pass ([`Riccati::feedforward`]
    /// says what is recomputed).
    pub fn response(&self, linear: &[f64], initial_state: &[f64]) -> Result<Trajectory> {
        let feedforward = self.feedforward(linear, initial_state)?;
        let mut out = self.empty_trajectory();
        self.rollout_feedforward_into(&feedforward, &mut out, |_, _| {});
        Ok(out)
    }

    /// The feed-forward terms of the problem with the same system, precisions and control weights
    /// but other references (`linear`: `q_t = Q_t ξ̂_t` for every step, `N × nx` row-major) and
    /// start `initial_state`.
    ///
    /// The gains `K_t` do not depend on the references, so only the affine part of the backward
    /// pass is recomputed: `k_t = S_t⁻¹ Bᵀ p_{t+1}`, `p_t = q_t + Aᵀ p_{t+1} − K_tᵀ Bᵀ p_{t+1}`,
    /// `O(N·nx²)` without a factorisation. This is how one backward pass serves many plans that
    /// differ only in their target means (perturbed means, shifted letters).
    pub fn feedforward(&self, linear: &[f64], initial_state: &[f64]) -> Result<Feedforward> {
        let (nx, nu, n) = (
            self.system.state_dim(),
            self.system.control_dim(),
            self.steps,
        );
        check_len(linear.len(), n * nx, || {
            "linear terms of the response".into()
        })?;
        check_len(initial_state.len(), nx, || {
            "initial state of the response".into()
        })?;
        check_finite(linear, || "linear terms of the response".into())?;
        check_finite(initial_state, || "initial state of the response".into())?;
        let (a_t, b_t) = (
            self.system.a_columns.as_slice(),
            self.system.b_columns.as_slice(),
        );
        let mut offsets = vec![0.0; (n - 1) * nu];
        let mut p = linear[(n - 1) * nx..].to_vec();
        let mut next_p = vec![0.0; nx];
        let (mut bp, mut half) = (vec![0.0; nu], vec![0.0; nu]);
        for t in (0..n - 1).rev() {
            for l in 0..nu {
                bp[l] = dot(&b_t[l * nx..(l + 1) * nx], &p);
            }
            // S⁻¹ = M Mᵀ with M = L⁻ᵀ upper triangular.
            let m = self.input_noise(t);
            for j in 0..nu {
                half[j] = (0..nu).map(|i| m[i * nu + j] * bp[i]).sum();
            }
            let k = &mut offsets[t * nu..(t + 1) * nu];
            for i in 0..nu {
                k[i] = (0..nu).map(|j| m[i * nu + j] * half[j]).sum();
            }
            let gain = self.gain(t);
            for j in 0..nx {
                let feedback: f64 = (0..nu).map(|l| gain[l * nx + j] * bp[l]).sum();
                next_p[j] = linear[t * nx + j] + dot(&a_t[j * nx..(j + 1) * nx], &p) - feedback;
            }
            std::mem::swap(&mut p, &mut next_p);
        }
        if !offsets.iter().all(|v| v.is_finite()) {
            return Err(Error::NotFinite {
                what: "the response recursion (overflow)".into(),
            });
        }
        Ok(Feedforward {
            steps: n,
            offsets,
            initial_state: initial_state.to_vec(),
        })
    }

    /// One exact sample of the distribution around the optimum of `feedforward`'s references,
    /// with covariance scale `sigma` (`u_t | ξ_t ~ N(k_t − K_t ξ_t, σ S_t⁻¹)`, as
    /// [`ExactSampler`](crate::ExactSampler)); `sigma = 0` gives the mean.
    pub fn sample_feedforward<R: Rng + ?Sized>(
        &self,
        feedforward: &Feedforward,
        sigma: f64,
        rng: &mut R,
    ) -> Result<Trajectory> {
        if feedforward.steps != self.steps
            || feedforward.initial_state.len() != self.system.state_dim()
        {
            return Err(Error::InvalidParameter {
                name: "feedforward",
                reason: format!(
                    "made for {} steps, this backward pass has {}",
                    feedforward.steps, self.steps
                ),
            });
        }
        crate::distribution::check_sigma(sigma)?;
        let mut out = self.empty_trajectory();
        if sigma == 0.0 {
            self.rollout_feedforward_into(feedforward, &mut out, |_, _| {});
            return Ok(out);
        }
        let nu = self.system.control_dim();
        let scale = sigma.sqrt();
        let mut z = [0.0; crate::system::MAX_DIMENSION];
        self.rollout_feedforward_into(feedforward, &mut out, |t, u| {
            let z = &mut z[..nu];
            z.iter_mut().for_each(|v| *v = StandardNormal.sample(rng));
            let noise = self.input_noise(t);
            for (i, u) in u.iter_mut().enumerate() {
                *u += scale * dot(&noise[i * nu..(i + 1) * nu], z);
            }
        });
        Ok(out)
    }

    fn rollout_feedforward_into(
        &self,
        feedforward: &Feedforward,
        out: &mut Trajectory,
        mut perturb: impl FnMut(usize, &mut [f64]),
    ) {
        let (nx, nu) = (self.system.state_dim(), self.system.control_dim());
        with_dims!(nx, nu, d => self.rollout_kernel(
            &feedforward.offsets,
            &feedforward.initial_state,
            out,
            &mut perturb,
            d,
        ))
    }

    /// [`Riccati::response`] for `k` sets of references at once, returning positions only.
    ///
    /// `linear` holds, for each step, the `nx × k` matrix whose column `j` is `q_t` of set `j`
    /// (row-major: `linear[(t·nx + i)·k + j]`); `initial` the `nx × k` matrix of initial states.
    /// The result holds, for each step, the `D × k` positions (`out[(t·D + i)·k + j]`). The
    /// columns are independent; computing them together lets the loops run over contiguous
    /// columns, which is several times faster than `k` separate responses.
    ///
    /// Systems of the sizes of integrator chains of order 1–8 in 1–3 dimensions run a kernel with
    /// constant sizes that takes a block of columns through the whole recursion in fixed-size
    /// arrays; it performs, for every entry, the same floating-point operations in the same order
    /// as the general kernel, so both give the same bits.
    pub fn responses(&self, k: usize, linear: &[f64], initial: &[f64]) -> Result<Vec<f64>> {
        let (nx, n) = (self.system.state_dim(), self.steps);
        // Saturating: a size that overflows cannot be the length of a slice.
        check_len(linear.len(), (n * nx).saturating_mul(k), || {
            "linear terms of the responses".into()
        })?;
        check_len(initial.len(), nx.saturating_mul(k), || {
            "initial states of the responses".into()
        })?;
        check_finite(linear, || "linear terms of the responses".into())?;
        check_finite(initial, || "initial states of the responses".into())?;
        self.responses_on(pulp::Arch::new(), k, linear, initial)
    }

    /// [`Riccati::responses`] after its checks, on the instruction set `arch` (the tests compare
    /// them).
    pub(crate) fn responses_on(
        &self,
        arch: pulp::Arch,
        k: usize,
        linear: &[f64],
        initial: &[f64],
    ) -> Result<Vec<f64>> {
        let (nx, nu) = (self.system.state_dim(), self.system.control_dim());
        with_dims!(nx, nu, d => d.responses(arch, self, k, linear, initial))
    }

    /// [`Riccati::responses`] after its checks, for any sizes: `k` columns at a time, each loop
    /// over contiguous columns, skipping zero coefficients. This is the original kernel and the
    /// reference that the fixed-size kernel ([`responses_fixed`]) must match bit for bit (see the
    /// tests): its operations and their order are the specification, not to be changed.
    pub(crate) fn responses_general(
        &self,
        k: usize,
        linear: &[f64],
        initial: &[f64],
    ) -> Result<Vec<f64>> {
        let (nx, nu, n) = (
            self.system.state_dim(),
            self.system.control_dim(),
            self.steps,
        );
        let d = self.system.position_dim();
        let a = self.system.a_columns.transpose();
        let b = self.system.b_columns.transpose();
        let (a, b) = (a.as_slice(), b.as_slice());
        let mut offsets = vec![0.0; (n - 1) * nu * k];
        let mut p = linear[(n - 1) * nx * k..].to_vec();
        let mut next = vec![0.0; nx * k];
        let (mut bp, mut half) = (vec![0.0; nu * k], vec![0.0; nu * k]);
        for t in (0..n - 1).rev() {
            // bp = Bᵀ p
            bp.iter_mut().for_each(|v| *v = 0.0);
            for i in 0..nx {
                let row = &p[i * k..(i + 1) * k];
                for l in 0..nu {
                    axpy(b[i * nu + l], row, &mut bp[l * k..(l + 1) * k]);
                }
            }
            // k_t = M Mᵀ bp with M = L⁻ᵀ.
            let m = self.input_noise(t);
            half.iter_mut().for_each(|v| *v = 0.0);
            for jj in 0..nu {
                for i in 0..nu {
                    let (src, dst) = (i * k, jj * k);
                    let coefficient = m[i * nu + jj];
                    if coefficient != 0.0 {
                        for c in 0..k {
                            half[dst + c] += coefficient * bp[src + c];
                        }
                    }
                }
            }
            let offset = &mut offsets[t * nu * k..(t + 1) * nu * k];
            offset.iter_mut().for_each(|v| *v = 0.0);
            for i in 0..nu {
                for jj in 0..nu {
                    axpy(
                        m[i * nu + jj],
                        &half[jj * k..(jj + 1) * k],
                        &mut offset[i * k..(i + 1) * k],
                    );
                }
            }
            // p_t = q_t + Aᵀ p − Kᵀ bp
            next.copy_from_slice(&linear[t * nx * k..(t + 1) * nx * k]);
            let gain = self.gain(t);
            for jx in 0..nx {
                let dst = &mut next[jx * k..(jx + 1) * k];
                for i in 0..nx {
                    axpy(a[i * nx + jx], &p[i * k..(i + 1) * k], dst);
                }
                for l in 0..nu {
                    axpy(-gain[l * nx + jx], &bp[l * k..(l + 1) * k], dst);
                }
            }
            std::mem::swap(&mut p, &mut next);
        }
        if !offsets.iter().all(|v| v.is_finite()) {
            return Err(Error::NotFinite {
                what: "the response recursion (overflow)".into(),
            });
        }
        let mut out = vec![0.0; n * d * k];
        let mut x = initial.to_vec();
        let mut u = vec![0.0; nu * k];
        for t in 0..n {
            out[t * d * k..(t + 1) * d * k].copy_from_slice(&x[..d * k]);
            if t + 1 == n {
                break;
            }
            u.copy_from_slice(&offsets[t * nu * k..(t + 1) * nu * k]);
            let gain = self.gain(t);
            for l in 0..nu {
                for i in 0..nx {
                    axpy(
                        -gain[l * nx + i],
                        &x[i * k..(i + 1) * k],
                        &mut u[l * k..(l + 1) * k],
                    );
                }
            }
            next.iter_mut().for_each(|v| *v = 0.0);
            for i in 0..nx {
                let dst = &mut next[i * k..(i + 1) * k];
                for jx in 0..nx {
                    axpy(a[i * nx + jx], &x[jx * k..(jx + 1) * k], dst);
                }
                for l in 0..nu {
                    axpy(b[i * nu + l], &u[l * k..(l + 1) * k], dst);
                }
            }
            std::mem::swap(&mut x, &mut next);
        }
        Ok(out)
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
        with_dims!(nx, nu, d => self.rollout_kernel(&self.offsets, &self.initial_state, out, &mut perturb, d))
    }

    #[inline(always)]
    fn rollout_kernel(
        &self,
        offsets: &[f64],
        initial_state: &[f64],
        out: &mut Trajectory,
        perturb: &mut impl FnMut(usize, &mut [f64]),
        d: impl Dims,
    ) {
        let (nx, nu) = (d.nx(), d.nu());
        // Columns of A and B as rows, so that A x + B u is a sum of contiguous (vector) updates.
        let (a_t, b_t) = (
            self.system.a_columns.as_slice(),
            self.system.b_columns.as_slice(),
        );
        out.states[..nx].copy_from_slice(initial_state);
        for t in 0..self.steps - 1 {
            let (done, rest) = out.states.split_at_mut((t + 1) * nx);
            let x = &done[t * nx..(t + 1) * nx];
            let next = &mut rest[..nx];
            let u = &mut out.controls[t * nu..(t + 1) * nu];
            let gain = &self.gains[t * nu * nx..(t + 1) * nu * nx];
            for l in 0..nu {
                u[l] = offsets[t * nu + l] - sum4(nx, |k| gain[l * nx + k] * x[k]);
            }
            perturb(t, u);
            next.iter_mut().for_each(|v| *v = 0.0);
            for (&xk, column) in x.iter().zip(a_t.chunks_exact(nx)) {
                for (n, a) in next.iter_mut().zip(column) {
                    *n += xk * a;
                }
            }
            for (&uc, column) in u.iter().zip(b_t.chunks_exact(nx)) {
                for (n, b) in next.iter_mut().zip(column) {
                    *n += uc * b;
                }
            }
        }
    }
}

/// Columns per block of the fixed-size responses kernel: two AVX2 vectors of `f64`. A block runs
/// through the whole recursion; a wider one shares the loads of the coefficients among more
/// columns.
const BLOCK: usize = 8;

/// The narrower block for the last columns: one AVX2 vector.
const TAIL_BLOCK: usize = 4;

/// The non-zero coefficients of `A` and `B` in the orders in which [`Riccati::responses_general`]
/// adds their products (it skips zero coefficients): by column of `A` and `B` for the backward
/// pass (`Aᵀp`, `Bᵀp`), by row for the forward pass (`Ax + Bu`), each with increasing index.
struct Pattern<const NX: usize, const NU: usize> {
    /// Column `j` of `A`: `(i, A_ij)` for `A_ij ≠ 0`.
    a_columns: [([(usize, f64); NX], usize); NX],
    /// Row `i` of `A`: `(j, A_ij)` for `A_ij ≠ 0`.
    a_rows: [([(usize, f64); NX], usize); NX],
    /// Column `l` of `B`: `(i, B_il)` for `B_il ≠ 0`.
    b_columns: [([(usize, f64); NX], usize); NU],
    /// Row `i` of `B`: `(l, B_il)` for `B_il ≠ 0`.
    b_rows: [([(usize, f64); NU], usize); NX],
}

impl<const NX: usize, const NU: usize> Pattern<NX, NU> {
    fn of(system: &LinearSystem) -> Self {
        let (a, b) = (system.a().as_slice(), system.b().as_slice());
        let mut out = Self {
            a_columns: [([(0, 0.0); NX], 0); NX],
            a_rows: [([(0, 0.0); NX], 0); NX],
            b_columns: [([(0, 0.0); NX], 0); NU],
            b_rows: [([(0, 0.0); NU], 0); NX],
        };
        fn push<const N: usize>(list: &mut ([(usize, f64); N], usize), index: usize, v: f64) {
            if v != 0.0 {
                list.0[list.1] = (index, v);
                list.1 += 1;
            }
        }
        for i in 0..NX {
            for j in 0..NX {
                push(&mut out.a_columns[j], i, a[i * NX + j]);
                push(&mut out.a_rows[i], j, a[i * NX + j]);
            }
            for l in 0..NU {
                push(&mut out.b_columns[l], i, b[i * NU + l]);
                push(&mut out.b_rows[i], l, b[i * NU + l]);
            }
        }
        out
    }
}

/// The entries of a list of [`Pattern`].
#[inline(always)]
fn entries<const N: usize>(list: &([(usize, f64); N], usize)) -> &[(usize, f64)] {
    &list.0[..list.1]
}

/// `y += alpha · x` on one block of columns.
#[inline(always)]
fn axpy_lanes<const W: usize>(alpha: f64, x: &[f64; W], y: &mut [f64; W]) {
    for c in 0..W {
        y[c] += alpha * x[c];
    }
}

/// Columns `c0..c0 + W` of row `row` of a row-major matrix with `stride` columns.
#[inline(always)]
fn load_lanes<const W: usize>(m: &[f64], row: usize, stride: usize, c0: usize) -> [f64; W] {
    let mut v = [0.0; W];
    v.copy_from_slice(&m[row * stride + c0..row * stride + c0 + W]);
    v
}

/// The responses of an `NX × NU` system a block of columns at a time, on the instruction set
/// `arch` (the tests compare them).
///
/// For each entry this performs exactly the operations of [`Riccati::responses_general`] in the
/// same order, with the same zero coefficients skipped: the accumulators start from the same values
/// (zero, the linear term or the offset) and add the same products in the same sequence; only the
/// loops are rearranged (one block of columns through every step instead of every column through
/// one step), which the columns' independence allows. Rust never contracts `a * b + c` into a
/// fused multiply-add, so the vectorised copies compute the same bits.
#[inline(never)]
fn responses_fixed<const NX: usize, const NU: usize>(
    arch: pulp::Arch,
    riccati: &Riccati,
    k: usize,
    linear: &[f64],
    initial: &[f64],
) -> Result<Vec<f64>> {
    struct Op<'a, const NX: usize, const NU: usize> {
        riccati: &'a Riccati,
        k: usize,
        linear: &'a [f64],
        initial: &'a [f64],
    }
    impl<const NX: usize, const NU: usize> pulp::WithSimd for Op<'_, NX, NU> {
        type Output = Result<Vec<f64>>;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
            responses_blocks::<NX, NU>(self.riccati, self.k, self.linear, self.initial)
        }
    }
    arch.dispatch(Op::<NX, NU> {
        riccati,
        k,
        linear,
        initial,
    })
}

/// Blocks of [`BLOCK`] columns, then one of [`TAIL_BLOCK`], then the rest padded with zero columns
/// to [`TAIL_BLOCK`] (the columns are independent, and a zero column stays zero).
#[inline(always)]
fn responses_blocks<const NX: usize, const NU: usize>(
    riccati: &Riccati,
    k: usize,
    linear: &[f64],
    initial: &[f64],
) -> Result<Vec<f64>> {
    let (n, d) = (riccati.steps, riccati.system.position_dim());
    let pattern = Pattern::<NX, NU>::of(&riccati.system);
    let mut out = vec![0.0; n * d * k];
    let widest = if k >= BLOCK { BLOCK } else { TAIL_BLOCK };
    let mut offsets = vec![0.0; (n - 1) * NU * widest];
    let direct = |c0| Block {
        linear,
        initial,
        stride: k,
        c0,
    };
    let mut c0 = 0;
    while c0 + BLOCK <= k {
        responses_block::<NX, NU, BLOCK>(riccati, &pattern, &direct(c0), &mut offsets, &mut out)?;
        c0 += BLOCK;
    }
    if c0 + TAIL_BLOCK <= k {
        responses_block::<NX, NU, TAIL_BLOCK>(
            riccati,
            &pattern,
            &direct(c0),
            &mut offsets,
            &mut out,
        )?;
        c0 += TAIL_BLOCK;
    }
    if c0 < k {
        let w = k - c0;
        let pad = |m: &[f64]| {
            let mut padded = vec![0.0; m.len() / k * TAIL_BLOCK];
            for (dst, src) in padded.chunks_exact_mut(TAIL_BLOCK).zip(m.chunks_exact(k)) {
                dst[..w].copy_from_slice(&src[c0..]);
            }
            padded
        };
        let (padded_linear, padded_initial) = (pad(linear), pad(initial));
        let mut padded_out = vec![0.0; n * d * TAIL_BLOCK];
        let block = Block {
            linear: &padded_linear,
            initial: &padded_initial,
            stride: TAIL_BLOCK,
            c0: 0,
        };
        responses_block::<NX, NU, TAIL_BLOCK>(
            riccati,
            &pattern,
            &block,
            &mut offsets,
            &mut padded_out,
        )?;
        for (dst, src) in out
            .chunks_exact_mut(k)
            .zip(padded_out.chunks_exact(TAIL_BLOCK))
        {
            dst[c0..].copy_from_slice(&src[..w]);
        }
    }
    Ok(out)
}

/// Where one block of columns comes from and goes to: columns `c0..c0 + W` of the row-major
/// `linear` (`N·nx` rows) and `initial` (`nx` rows), and of the positions (`N·D` rows), all with
/// `stride` columns.
struct Block<'a> {
    linear: &'a [f64],
    initial: &'a [f64],
    stride: usize,
    c0: usize,
}

/// One block of `W` columns through the backward recursion of the offsets (kept in `offsets`,
/// `(N − 1)·NU` rows of `W`) and the forward rollout, whose positions go to `out`. The comments
/// give the statement of [`Riccati::responses_general`] that each loop reproduces.
#[inline(always)]
fn responses_block<const NX: usize, const NU: usize, const W: usize>(
    riccati: &Riccati,
    pattern: &Pattern<NX, NU>,
    block: &Block<'_>,
    offsets: &mut [f64],
    out: &mut [f64],
) -> Result<()> {
    let (n, d) = (riccati.steps, riccati.system.position_dim());
    let (s, c0) = (block.stride, block.c0);
    let offsets = &mut offsets[..(n - 1) * NU * W];
    // Two buffers for the state of the recursion, swapped (not copied) after each step.
    let (mut first, mut second) = ([[0.0; W]; NX], [[0.0; W]; NX]);
    let (mut p, mut next) = (&mut first, &mut second);
    // p = linear[N − 1]
    for (i, p) in p.iter_mut().enumerate() {
        *p = load_lanes(block.linear, (n - 1) * NX + i, s, c0);
    }
    for t in (0..n - 1).rev() {
        // bp = 0; bp[l] += B_il p[i] for i ascending, B_il ≠ 0.
        let mut bp = [[0.0; W]; NU];
        for (bp, column) in bp.iter_mut().zip(&pattern.b_columns) {
            for &(i, b) in entries(column) {
                axpy_lanes(b, &p[i], bp);
            }
        }
        // half = 0; half[j] += M_ij bp[i] for i ascending; k_t = 0; k_t[i] += M_ij half[j] for
        // j ascending; M_ij ≠ 0.
        let m = &riccati.input_noise[t * NU * NU..(t + 1) * NU * NU];
        let mut half = [[0.0; W]; NU];
        for (j, half) in half.iter_mut().enumerate() {
            for (i, bp) in bp.iter().enumerate() {
                let coefficient = m[i * NU + j];
                if coefficient != 0.0 {
                    axpy_lanes(coefficient, bp, half);
                }
            }
        }
        let offset = &mut offsets[t * NU * W..(t + 1) * NU * W];
        for (i, offset) in offset.chunks_exact_mut(W).enumerate() {
            let mut v = [0.0; W];
            for (j, half) in half.iter().enumerate() {
                let coefficient = m[i * NU + j];
                if coefficient != 0.0 {
                    axpy_lanes(coefficient, half, &mut v);
                }
            }
            offset.copy_from_slice(&v);
        }
        // next[j] = q_t[j]; += A_ij p[i] for i ascending, A_ij ≠ 0; += (−K_lj) bp[l] for l
        // ascending, K_lj ≠ 0.
        let gain = &riccati.gains[t * NU * NX..(t + 1) * NU * NX];
        for (j, next) in next.iter_mut().enumerate() {
            let mut v = load_lanes(block.linear, t * NX + j, s, c0);
            for &(i, a) in entries(&pattern.a_columns[j]) {
                axpy_lanes(a, &p[i], &mut v);
            }
            for (l, bp) in bp.iter().enumerate() {
                let coefficient = -gain[l * NX + j];
                if coefficient != 0.0 {
                    axpy_lanes(coefficient, bp, &mut v);
                }
            }
            *next = v;
        }
        std::mem::swap(&mut p, &mut next);
    }
    if !all_finite(offsets) {
        return Err(Error::NotFinite {
            what: "the response recursion (overflow)".into(),
        });
    }
    // x = initial
    let (mut x, mut next) = (p, next);
    for (i, x) in x.iter_mut().enumerate() {
        *x = load_lanes(block.initial, i, s, c0);
    }
    for t in 0..n {
        for (i, x) in x[..d].iter().enumerate() {
            let row = (t * d + i) * s + c0;
            out[row..row + W].copy_from_slice(x);
        }
        if t + 1 == n {
            break;
        }
        // u[l] = k_t[l]; += (−K_li) x[i] for i ascending, K_li ≠ 0.
        let gain = &riccati.gains[t * NU * NX..(t + 1) * NU * NX];
        let mut u = [[0.0; W]; NU];
        for (l, u) in u.iter_mut().enumerate() {
            let mut v = load_lanes(offsets, t * NU + l, W, 0);
            for (i, x) in x.iter().enumerate() {
                let coefficient = -gain[l * NX + i];
                if coefficient != 0.0 {
                    axpy_lanes(coefficient, x, &mut v);
                }
            }
            *u = v;
        }
        // next[i] = 0; += A_ij x[j] for j ascending, A_ij ≠ 0; += B_il u[l] for l ascending,
        // B_il ≠ 0.
        for (i, next) in next.iter_mut().enumerate() {
            let mut v = [0.0; W];
            for &(j, a) in entries(&pattern.a_rows[i]) {
                axpy_lanes(a, &x[j], &mut v);
            }
            for &(l, b) in entries(&pattern.b_rows[i]) {
                axpy_lanes(b, &u[l], &mut v);
            }
            *next = v;
        }
        std::mem::swap(&mut x, &mut next);
    }
    Ok(())
}

/// `y += alpha · x`, skipping structural zeros (most of `A`, `B` and the gains of a chain).
#[inline(always)]
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    if alpha != 0.0 {
        for (y, x) in y.iter_mut().zip(x) {
            *y += alpha * x;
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

/// `Σ_{k<len} term(k)` in four interleaved partial sums, combined as `(s₀ + s₁) + (s₂ + s₃)`: a
/// fixed order (deterministic everywhere) that breaks the add-latency chain of a plain loop, which
/// bounds the backward pass otherwise.
#[inline(always)]
fn sum4(len: usize, term: impl Fn(usize) -> f64) -> f64 {
    let mut s = [0.0; 4];
    let mut k = 0;
    while k + 4 <= len {
        s[0] += term(k);
        s[1] += term(k + 1);
        s[2] += term(k + 2);
        s[3] += term(k + 3);
        k += 4;
    }
    while k < len {
        s[0] += term(k);
        k += 1;
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

/// Cholesky factor of the `n × n` row-major `m` into `out` (lower, zeros above); false if `m` is
/// not positive definite.
#[inline(always)]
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

/// The inverse of the `n × n` lower triangular `l` into `out` (lower, zeros above).
#[inline(always)]
fn invert_lower(l: &[f64], n: usize, out: &mut [f64]) {
    out.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..n {
        out[j * n + j] = 1.0 / l[j * n + j];
        for i in j + 1..n {
            let s: f64 = (j..i).map(|k| l[i * n + k] * out[k * n + j]).sum();
            out[i * n + j] = -s / l[i * n + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::reference_problem;

    /// The SIMD copy of the kernel computes exactly the bits of the scalar copy: no sum is
    /// reassociated and nothing is fused, so results do not depend on the machine.
    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        for order in [2, 4, 6] {
            let problem = reference_problem(order, 120).unwrap();
            let (nx, nu) = (problem.system().state_dim(), problem.system().control_dim());
            let run = |arch: pulp::Arch| {
                let mut out = Gains {
                    gains: vec![0.0; 119 * nu * nx],
                    offsets: vec![0.0; 119 * nu],
                    input_noise: vec![0.0; 119 * nu * nu],
                };
                let value = backward_on(arch, &problem, &mut out).unwrap();
                (
                    out.gains,
                    out.offsets,
                    out.input_noise,
                    value.quadratic,
                    value.constant.to_bits(),
                )
            };
            // On a machine without AVX2 both runs are scalar and the check is vacuous.
            let best = run(pulp::Arch::new());
            let scalar = run(pulp::Arch::Scalar);
            assert!(
                best == scalar,
                "order {order}: the dispatched kernel differs from the scalar one"
            );
        }
    }
}
