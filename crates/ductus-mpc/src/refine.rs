//! The residual of the batch normal equations in double-double arithmetic, for iterative
//! refinement: `r = g − H u = S_uᵀ Q (ξ̂ − ξ(u)) − R u`, computed as the adjoint of one rollout,
//! never from the assembled `H` (whose rounding would limit the refined solution to κ(H)·ε).
//!
//! With the residual exact to about 1e-32 relative, each refinement step multiplies the error of
//! the solution by about κ(H)·ε of the Cholesky factor: a factor that is useless as a solver at
//! κ ≈ 1e13 is still a good preconditioner there.

use crate::problem::Problem;

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy, Default)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    fn new(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    /// `self + other` (sloppy double-double addition: about 1e-32 relative away from cancellation).
    #[inline]
    fn add(self, other: Self) -> Self {
        let (s, e) = two_sum(self.hi, other.hi);
        quick_two_sum(s, e + self.lo + other.lo)
    }

    /// `self · x` for a double `x`.
    #[inline]
    fn mul(self, x: f64) -> Self {
        let (p, e) = two_prod(self.hi, x);
        quick_two_sum(p, e + self.lo * x)
    }

    /// `self + a · x` for a double `a` (skipped when zero: most entries of a chain's `A` and of a
    /// position-only precision are).
    #[inline]
    fn add_product(self, a: f64, x: Self) -> Self {
        if a == 0.0 { self } else { self.add(x.mul(a)) }
    }

    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// `out = S_uᵀ Q (ξ̂ − ξ(u)) − R u` for the controls `u` of `problem` (in its units).
pub(crate) fn normal_residual(problem: &Problem, u: &[f64], out: &mut [f64]) {
    let system = problem.system();
    let (nx, nu, n) = (system.state_dim(), system.control_dim(), problem.steps());
    let (a, b) = (system.a().as_slice(), system.b().as_slice());
    // Forward: ξ_{t+1} = A ξ_t + B u_t.
    let mut states = vec![Dd::default(); n * nx];
    for (s, &x) in states.iter_mut().zip(problem.initial_state()) {
        *s = Dd::new(x);
    }
    for t in 0..n - 1 {
        let (done, rest) = states.split_at_mut((t + 1) * nx);
        let x = &done[t * nx..];
        for (i, next) in rest[..nx].iter_mut().enumerate() {
            let mut v = Dd::default();
            for k in 0..nx {
                v = v.add_product(a[i * nx + k], x[k]);
            }
            for c in 0..nu {
                v = v.add_product(b[i * nu + c], Dd::new(u[t * nu + c]));
            }
            *next = v;
        }
    }
    // Backward: λ_t = (q_t − Q_t ξ_t) + Aᵀ λ_{t+1}; r_{t−1} = Bᵀ λ_t − R_{t−1} u_{t−1}.
    let mut lambda = vec![Dd::default(); nx];
    let mut next = vec![Dd::default(); nx];
    for t in (1..n).rev() {
        for j in 0..nx {
            let mut v = Dd::default();
            for k in 0..nx {
                v = v.add_product(a[k * nx + j], lambda[k]);
            }
            if let Some(stage) = problem.stage(t) {
                let x = &states[t * nx..(t + 1) * nx];
                let q = stage.precision.as_slice();
                v = v.add(Dd::new(stage.linear[j]));
                for k in 0..nx {
                    v = v.add_product(q[j * nx + k], x[k].neg());
                }
            }
            next[j] = v;
        }
        std::mem::swap(&mut lambda, &mut next);
        let r = problem.control_weight(t - 1).as_slice();
        for c in 0..nu {
            let mut v = Dd::default();
            for k in 0..nx {
                v = v.add_product(b[k * nu + c], lambda[k]);
            }
            for l in 0..nu {
                v = v.add_product(-r[c * nu + l], Dd::new(u[(t - 1) * nu + l]));
            }
            out[(t - 1) * nu + c] = v.to_f64();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_double_keeps_what_doubles_lose() {
        // (1 + 1e-20) − 1 is lost in doubles, kept in double-double.
        let x = Dd::new(1.0).add(Dd::new(1e-20)).add(Dd::new(-1.0));
        assert_eq!(x.to_f64(), 1e-20);
        // (1 + 2⁻⁶⁰)·3 − 3 = 3·2⁻⁶⁰.
        let tiny = ductus_maths::powi(2f64, -60);
        let y = Dd::new(1.0).add(Dd::new(tiny)).mul(3.0).add(Dd::new(-3.0));
        assert_eq!(y.to_f64(), 3.0 * tiny);
    }
}
