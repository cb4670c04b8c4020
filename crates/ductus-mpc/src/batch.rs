//! The batch solution [B.1, eq. 13–16]: all controls at once by regularised least squares,
//! `u = (S_uᵀ Q S_u + R)⁻¹ S_uᵀ Q (ξ̂ − S_ξ ξ_0)`, which also gives the trajectory distribution
//! of [App. C].
//!
//! `H = S_uᵀ Q S_u + R` is never formed as a product of dense matrices. With `Ψ_k = AᵏB` and the
//! backward sums `M_j = Q_{j+1} + Aᵀ M_{j+1} A` (the weight of control `j` seen through every state
//! it moves), block `(i, j ≥ i)` of `H` is `Ψ_{j−i}ᵀ M_j B`: `O(N² D² n D)` work instead of the
//! `O(N³ n D³)` of the dense product, and the right-hand side comes from one backward recursion.
//!
//! Scaling [B.1]: the references are divided by their largest magnitude `s` (so the right-hand side
//! is of order one) and `H` is normalised by its largest diagonal entry; both are exact changes of
//! units, undone on the solution. Two factorisations ([`BatchMethod`]): faer's Cholesky of `H` with
//! three steps of refinement against the residual of the exact problem in double-double, or
//! faer's Householder QR of the stacked square-root form, whose
//! condition number is `√κ(H)`; the default picks the first while its condition estimate allows.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::qr::no_pivoting::factor::{
    qr_in_place, qr_in_place_scratch, recommended_block_size,
};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par};

use crate::error::{Error, Result};
use crate::matrix::dot;
use crate::problem::Problem;
use crate::refine::normal_residual;
use crate::system::LinearSystem;
use crate::trajectory::{Solution, Trajectory};

/// The most unknowns `(N − 1)·D` the batch solver accepts.
///
/// `H` is dense: 8192 unknowns take 512 MiB and about 10 s to factor on one core. Longer problems
/// belong to the iterative solver, whose cost is linear in N.
pub const MAX_BATCH_UNKNOWNS: usize = 8192;

/// Refinement steps after the Cholesky solve; each multiplies the error by about κ(H)·ε.
const REFINEMENT_STEPS: usize = 3;

/// Largest estimated condition number of `H` for which [`BatchMethod::Auto`] keeps the normal
/// equations. The estimate `(max Lᵢᵢ / min Lᵢᵢ)²` is a lower bound of κ(H). With refinement against
/// the double-double residual the Cholesky solution agrees with the Riccati optimum to 1e-10 of the
/// trajectory's size up to estimates of 1e12 and to 3e-9 at 5e12 in the tested plans; above, the
/// factor stops being a good enough preconditioner (or the factorisation breaks down) and the
/// square-root form takes over.
pub const NORMAL_EQUATIONS_CONDITION_LIMIT: f64 = 5e12;

/// How the batch least-squares problem is factored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BatchMethod {
    /// The normal equations when their estimated condition number allows
    /// ([`NORMAL_EQUATIONS_CONDITION_LIMIT`]), the square-root form otherwise.
    #[default]
    Auto,
    /// Cholesky of `H = S_uᵀ Q S_u + R` assembled from its blocks, refined against the residual of
    /// the exact problem in double-double: `O(N³D³/3)`, fast, and accurate while the factor is a
    /// useful preconditioner (estimated κ(H) up to about 5e12).
    NormalEquations,
    /// Householder QR of the stacked square-root form `[Q^{1/2} S_u; R^{1/2}]`, whose condition
    /// number is √κ(H): about 12 times the flops of the normal equations, accurate to orders 6+.
    SquareRoot,
}

/// A factored batch problem in normalised units.
struct Factored {
    /// Lower factor `L` of `H' = α H = L Lᵀ`.
    factor: Mat<f64>,
    alpha: f64,
    controls: Vec<f64>,
    cost: f64,
    condition_estimate: f64,
}

/// A solved batch problem: the optimal trajectory, J*, and the factored normal equations from which
/// the distribution and its samples are drawn.
#[derive(Debug, Clone)]
pub struct Batch {
    pub(crate) solution: Solution,
    pub(crate) system: LinearSystem,
    /// Lower Cholesky factor of the normalised `H' = α H`.
    pub(crate) factor: Mat<f64>,
    /// The normalisation α of `H' = α H`.
    pub(crate) alpha: f64,
    /// `Ψ_k = AᵏB` for `k < N − 1`, `nx × nu` row-major each.
    pub(crate) psi: Vec<f64>,
}

impl Batch {
    /// Solves `problem` in batch form with [`BatchMethod::Auto`].
    pub fn new(problem: &Problem) -> Result<Self> {
        Self::with_method(problem, BatchMethod::Auto)
    }

    /// Solves `problem` in batch form with the given factorisation.
    pub fn with_method(problem: &Problem, method: BatchMethod) -> Result<Self> {
        let system = problem.system();
        let (nu, n) = (system.control_dim(), problem.steps());
        let unknowns = (n - 1) * nu;
        if unknowns > MAX_BATCH_UNKNOWNS {
            return Err(Error::TooManySteps {
                steps: n,
                limit: MAX_BATCH_UNKNOWNS / nu + 1,
                solver: "batch",
            });
        }
        let psi = input_responses(system, n);
        let scale = match problem.reference_scale() {
            s if s > 0.0 => s,
            _ => 1.0,
        };
        let free = free_response(problem);
        let normal = match method {
            BatchMethod::SquareRoot => None,
            BatchMethod::NormalEquations => Some(normal_equations(problem, &psi, &free, scale)?),
            BatchMethod::Auto => normal_equations(problem, &psi, &free, scale)
                .ok()
                .filter(|f| f.condition_estimate <= NORMAL_EQUATIONS_CONDITION_LIMIT),
        };
        let Factored {
            factor,
            alpha,
            controls,
            cost,
            ..
        } = match normal {
            Some(f) => f,
            None => square_root(problem, &psi, &free, scale)?,
        };
        if !controls.iter().all(|v| v.is_finite()) || !cost.is_finite() {
            return Err(Error::NotFinite {
                what: "the batch solution (overflow)".into(),
            });
        }
        let trajectory = rollout(system, problem.initial_state(), n, &controls);
        Ok(Self {
            solution: Solution { trajectory, cost },
            system: system.clone(),
            factor,
            alpha,
            psi,
        })
    }

    /// The optimal trajectory and cost.
    pub fn solution(&self) -> &Solution {
        &self.solution
    }

    /// Consumes the batch, keeping the solution.
    pub fn into_solution(self) -> Solution {
        self.solution
    }

    /// Number of states.
    pub(crate) fn steps(&self) -> usize {
        self.solution.trajectory.steps()
    }

    /// `Ψ_k = AᵏB`.
    pub(crate) fn psi(&self, k: usize) -> &[f64] {
        let (nx, nu) = (self.system.state_dim(), self.system.control_dim());
        &self.psi[k * nx * nu..(k + 1) * nx * nu]
    }
}

/// The normal equations `H u = g`, factored by Cholesky and refined.
fn normal_equations(
    problem: &Problem,
    psi: &[f64],
    free: &FreeResponse,
    scale: f64,
) -> Result<Factored> {
    let mut h = normal_matrix(problem, psi);
    let mut g = gradient(problem, &free.states);
    let unknowns = h.nrows();
    let alpha = 1.0
        / (0..unknowns)
            .map(|i| h[(i, i)])
            .fold(f64::MIN_POSITIVE, f64::max);
    for j in 0..unknowns {
        for i in 0..unknowns {
            h[(i, j)] *= alpha;
        }
    }
    g.iter_mut().for_each(|v| *v *= alpha / scale);

    let mut factor = h;
    let par = Par::Seq;
    let mut buffer = MemBuffer::new(cholesky_in_place_scratch::<f64>(
        unknowns,
        par,
        Default::default(),
    ));
    cholesky_in_place(
        factor.as_mut(),
        Default::default(),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|e| match e {
        faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
            Error::IllConditioned {
                pivot: index,
                size: unknowns,
            }
        }
    })?;
    for j in 0..unknowns {
        for i in 0..j {
            factor[(i, j)] = 0.0;
        }
    }
    let diagonal = (0..unknowns).map(|i| factor[(i, i)]);
    let (lo, hi) = diagonal.fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
        (lo.min(d), hi.max(d))
    });
    let condition_estimate = ductus_maths::powi(hi / lo, 2);

    // Solve H' u' = g', then refine.
    let mut u = Mat::<f64>::from_fn(unknowns, 1, |i, _| g[i]);
    cholesky_solve(&factor, &mut u);
    refine(problem, &factor, alpha, scale, &mut u);
    // Back to the problem's units: u = s u', J* = eᵀQe − gᵀu with g = g' s / α.
    let controls: Vec<f64> = (0..unknowns).map(|i| u[(i, 0)] * scale).collect();
    let gu: f64 = g.iter().zip(&controls).map(|(g, u)| g * u).sum::<f64>() * scale / alpha;
    Ok(Factored {
        factor,
        alpha,
        controls,
        cost: free.cost - gu,
        condition_estimate,
    })
}

/// The square-root form: Householder QR of `[W S_u | W(ξ̂ − S_ξ ξ_0); R^{1/2} | 0]`, whose
/// triangular factor holds the Cholesky factor of `H` (transposed), the projected right-hand side
/// and, in its corner, the residual norm √J*.
fn square_root(
    problem: &Problem,
    psi: &[f64],
    free: &FreeResponse,
    scale: f64,
) -> Result<Factored> {
    let system = problem.system();
    let (nx, nu, n) = (system.state_dim(), system.control_dim(), problem.steps());
    let unknowns = (n - 1) * nu;
    let tracking_rows: usize = (1..n)
        .map(|t| problem.stage(t).map_or(0, |s| s.sqrt_rows().len()))
        .sum();
    let rows = (tracking_rows + unknowns).max(unknowns + 1);
    let mut m = Mat::<f64>::zeros(rows, unknowns + 1);
    let mut row = 0;
    for t in 1..n {
        let Some(stage) = problem.stage(t) else {
            continue;
        };
        let z = &free.states[t * nx..(t + 1) * nx];
        for (w, b) in stage.sqrt_rows() {
            for j in 0..t {
                let p = &psi[(t - 1 - j) * nx * nu..(t - j) * nx * nu];
                for l in 0..nu {
                    m[(row, j * nu + l)] = (0..nx).map(|i| w[i] * p[i * nu + l]).sum();
                }
            }
            m[(row, unknowns)] = (b - dot(w, z)) / scale;
            row += 1;
        }
    }
    for t in 0..n - 1 {
        let l = problem
            .control_weight(t)
            .cholesky()
            .expect("validated positive definite");
        for r in 0..nu {
            for c in r..nu {
                m[(row + r, t * nu + c)] = l.get(c, r);
            }
        }
        row += nu;
    }
    // Normalise: α = 1 / max column norm² (the largest diagonal entry of H).
    let largest = (0..unknowns)
        .map(|j| (0..rows).map(|i| m[(i, j)] * m[(i, j)]).sum::<f64>())
        .fold(f64::MIN_POSITIVE, f64::max);
    let alpha = 1.0 / largest;
    let root = alpha.sqrt();
    for j in 0..=unknowns {
        for i in 0..rows {
            m[(i, j)] *= root;
        }
    }
    let par = Par::Seq;
    let block = recommended_block_size::<f64>(rows, unknowns + 1);
    let mut householder = Mat::<f64>::zeros(block, unknowns + 1);
    let mut buffer = MemBuffer::new(qr_in_place_scratch::<f64>(
        rows,
        unknowns + 1,
        block,
        par,
        Default::default(),
    ));
    qr_in_place(
        m.as_mut(),
        householder.as_mut(),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    );
    let factor = Mat::<f64>::from_fn(
        unknowns,
        unknowns,
        |i, j| if j <= i { m[(j, i)] } else { 0.0 },
    );
    if let Some(i) = (0..unknowns).find(|&i| factor[(i, i)] == 0.0 || !factor[(i, i)].is_finite()) {
        return Err(Error::IllConditioned {
            pivot: i,
            size: unknowns,
        });
    }
    let mut u = Mat::<f64>::from_fn(unknowns, 1, |i, _| m[(i, unknowns)]);
    solve_upper_triangular_in_place(factor.as_ref().transpose(), u.as_mut(), par);
    refine(problem, &factor, alpha, scale, &mut u);
    let residual = m[(unknowns, unknowns)];
    let controls = (0..unknowns).map(|i| u[(i, 0)] * scale).collect();
    let cost = residual * residual * scale * scale / alpha;
    Ok(Factored {
        factor,
        alpha,
        controls,
        cost,
        condition_estimate: f64::NAN,
    })
}

/// Iterative refinement of the normalised solution `u'` of `H' u' = g'` against the residual of the
/// exact problem, computed in double-double ([`normal_residual`]); `factor` is a Cholesky factor of
/// `H'` (from either factorisation).
fn refine(problem: &Problem, factor: &Mat<f64>, alpha: f64, scale: f64, u: &mut Mat<f64>) {
    let unknowns = factor.nrows();
    let mut residual = Mat::<f64>::zeros(unknowns, 1);
    let mut controls = vec![0.0; unknowns];
    let mut r = vec![0.0; unknowns];
    for _ in 0..REFINEMENT_STEPS {
        for i in 0..unknowns {
            controls[i] = u[(i, 0)] * scale;
        }
        normal_residual(problem, &controls, &mut r);
        for i in 0..unknowns {
            residual[(i, 0)] = r[i] * alpha / scale;
        }
        cholesky_solve(factor, &mut residual);
        for i in 0..unknowns {
            u[(i, 0)] += residual[(i, 0)];
        }
    }
}

/// Solves `problem` with the batch solver: the optimal trajectory and J*.
pub fn solve_batch(problem: &Problem) -> Result<Solution> {
    Batch::new(problem).map(Batch::into_solution)
}

/// Solves `L Lᵀ x = b` in place with faer's sequential triangular solves.
pub(crate) fn cholesky_solve(factor: &Mat<f64>, rhs: &mut Mat<f64>) {
    solve_lower_triangular_in_place(factor.as_ref(), rhs.as_mut(), Par::Seq);
    solve_upper_triangular_in_place(factor.as_ref().transpose(), rhs.as_mut(), Par::Seq);
}

/// `Ψ_k = AᵏB` for `k = 0 … N − 2`.
fn input_responses(system: &LinearSystem, n: usize) -> Vec<f64> {
    let (nx, nu) = (system.state_dim(), system.control_dim());
    let mut psi = vec![0.0; (n - 1) * nx * nu];
    psi[..nx * nu].copy_from_slice(system.b().as_slice());
    let mut column = vec![0.0; nx];
    let mut next = vec![0.0; nx];
    for k in 1..n - 1 {
        let (prev, cur) = psi.split_at_mut(k * nx * nu);
        let prev = &prev[(k - 1) * nx * nu..];
        for c in 0..nu {
            for i in 0..nx {
                column[i] = prev[i * nu + c];
            }
            system.apply_a(&column, &mut next);
            for i in 0..nx {
                cur[i * nu + c] = next[i];
            }
        }
    }
    psi
}

/// `H = S_uᵀ Q S_u + R` from its block structure.
fn normal_matrix(problem: &Problem, psi: &[f64]) -> Mat<f64> {
    let system = problem.system();
    let (nx, nu, n) = (system.state_dim(), system.control_dim(), problem.steps());
    let unknowns = (n - 1) * nu;
    let mut h = Mat::<f64>::zeros(unknowns, unknowns);
    let a = &system.a_sparse;
    // M_j for j = N−2 down to 0, and Y_j = M_j B.
    let mut m = vec![0.0; nx * nx];
    let mut ma = vec![0.0; nx * nx];
    let mut y = vec![0.0; nx * nu];
    for j in (0..n - 1).rev() {
        if j < n - 2 {
            a.right_mul(&m, nx, &mut ma);
            a.transpose_left_mul(&ma, nx, &mut m);
        }
        if let Some(stage) = problem.stage(j + 1) {
            m.iter_mut()
                .zip(stage.precision.as_slice())
                .for_each(|(m, q)| *m += q);
        }
        system.b_sparse.right_mul(&m, nx, &mut y);
        // Blocks (i, j) for i ≤ j: Ψ_{j−i}ᵀ Y_j.
        for i in 0..=j {
            let p = &psi[(j - i) * nx * nu..(j - i + 1) * nx * nu];
            for r in 0..nu {
                for c in 0..nu {
                    let v: f64 = (0..nx).map(|k| p[k * nu + r] * y[k * nu + c]).sum();
                    h[(i * nu + r, j * nu + c)] = v;
                    h[(j * nu + c, i * nu + r)] = v;
                }
            }
        }
        let weight = problem.control_weight(j).as_slice();
        for r in 0..nu {
            for c in 0..nu {
                h[(j * nu + r, j * nu + c)] += weight[r * nu + c];
            }
        }
    }
    h
}

/// The free (uncontrolled) response `z_t = Aᵗ ξ_0` and its cost `(ξ̂ − z)ᵀ Q (ξ̂ − z)`.
struct FreeResponse {
    states: Vec<f64>,
    cost: f64,
}

fn free_response(problem: &Problem) -> FreeResponse {
    let system = problem.system();
    let (nx, n) = (system.state_dim(), problem.steps());
    let mut z = vec![0.0; n * nx];
    z[..nx].copy_from_slice(problem.initial_state());
    for t in 1..n {
        let (prev, cur) = z.split_at_mut(t * nx);
        system.apply_a(&prev[(t - 1) * nx..], &mut cur[..nx]);
    }
    let mut free_cost = 0.0;
    let mut residual = vec![0.0; nx];
    for t in 0..n {
        for term in problem.terms_at(t) {
            for (r, (a, b)) in residual
                .iter_mut()
                .zip(term.reference.iter().zip(&z[t * nx..(t + 1) * nx]))
            {
                *r = a - b;
            }
            free_cost += dot(&residual, &term.precision.mul_vec(&residual));
        }
    }
    FreeResponse {
        states: z,
        cost: free_cost,
    }
}

/// The right-hand side `g = S_uᵀ Q (ξ̂ − S_ξ ξ_0)` from the free response `z`.
fn gradient(problem: &Problem, z: &[f64]) -> Vec<f64> {
    let system = problem.system();
    let (nx, nu, n) = (system.state_dim(), system.control_dim(), problem.steps());
    // v_j = w_{j+1} + Aᵀ v_{j+1} with w_t = q_t − Q_t z_t; g_j = Bᵀ v_j.
    let mut g = vec![0.0; (n - 1) * nu];
    let mut v = vec![0.0; nx];
    let mut next = vec![0.0; nx];
    for j in (0..n - 1).rev() {
        system.a_sparse.mul_transpose_vec(&v, &mut next);
        if let Some(stage) = problem.stage(j + 1) {
            let zt = &z[(j + 1) * nx..(j + 2) * nx];
            let qz = stage.precision.mul_vec(zt);
            for i in 0..nx {
                next[i] += stage.linear[i] - qz[i];
            }
        }
        std::mem::swap(&mut v, &mut next);
        system
            .b_sparse
            .mul_transpose_vec(&v, &mut g[j * nu..(j + 1) * nu]);
    }
    g
}

/// The states reached from `initial` under `controls`.
pub(crate) fn rollout(
    system: &LinearSystem,
    initial: &[f64],
    n: usize,
    controls: &[f64],
) -> Trajectory {
    let (nx, nu) = (system.state_dim(), system.control_dim());
    let mut out = Trajectory::zeros(n, nx, nu, system.position_dim(), system.dt());
    out.states[..nx].copy_from_slice(initial);
    out.controls.copy_from_slice(controls);
    for t in 0..n - 1 {
        let (done, rest) = out.states.split_at_mut((t + 1) * nx);
        let next = &mut rest[..nx];
        system.apply_a(&done[t * nx..], next);
        system.add_b(&controls[t * nu..(t + 1) * nu], next);
    }
    out
}
