//! Discrete linear time-invariant systems ξ_{t+1} = A ξ_t + B u_t [eq. 1], and the chain of
//! integrators of the paper [3.1, App. A] with its two discretisations.

use crate::error::{Error, Result, check_finite};
use crate::matrix::Matrix;

/// The highest order of an integrator chain.
///
/// Orders 1–6 are the tested range; above 8 the batch normal equations lose every significant digit
/// in double precision (their condition number grows about a thousandfold per order), and no
/// handwriting use needs a smoother pen than snap (order 4) or its next two derivatives.
pub const MAX_ORDER: usize = 8;

/// The largest number of dimensions (D) of an integrator chain: the plane plus pressure, tilt,
/// z and more stay far below it; the limit keeps a typo from allocating gigabytes.
pub const MAX_DIMENSION: usize = 16;

/// How a continuous chain of integrators is turned into a discrete system [App. A].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretization {
    /// Exact zero-order hold: `A = Σ_k dtᵏ/k! Āᵏ`, `B = [dtⁿ/n!, …, dt] ⊗ I`. The default.
    #[default]
    ZeroOrderHold,
    /// Forward Euler [eq. 12]: `A = I + dt Ā`, `B = dt B̄`.
    ForwardEuler,
}

/// A discrete linear system with its time step, validated on construction.
///
/// The state is laid out as `[x, ẋ, …, x⁽ⁿ⁻¹⁾]` [eq. 2] when the system is an integrator chain; for
/// a system given by the caller the first `position_dim` state components are taken as the pen
/// position. The spans of non-zeros in the rows of `A` and `B` are recorded for the O(N)
/// recursions of the batch solver and the distribution.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    a: Matrix,
    b: Matrix,
    dt: f64,
    position_dim: usize,
    order: Option<usize>,
    pub(crate) a_sparse: Sparse,
    pub(crate) b_sparse: Sparse,
    /// `Aᵀ` and `Bᵀ` row-major (the columns of `A` and `B`), for column-wise products in rollouts.
    pub(crate) a_columns: Matrix,
    pub(crate) b_columns: Matrix,
}

impl LinearSystem {
    /// A chain of `order` integrators in `dim` dimensions with time step `dt`, controlled by the
    /// `order`-th derivative [App. A, eq. 11].
    pub fn integrator_chain(
        order: usize,
        dim: usize,
        dt: f64,
        discretization: Discretization,
    ) -> Result<Self> {
        if order == 0 || order > MAX_ORDER {
            return Err(Error::InvalidOrder {
                order,
                max: MAX_ORDER,
            });
        }
        if dim == 0 || dim > MAX_DIMENSION {
            return Err(Error::InvalidParameter {
                name: "dimension",
                reason: format!("must be between 1 and {MAX_DIMENSION}, got {dim}"),
            });
        }
        check_time_step(dt)?;
        let (a1, b1) = match discretization {
            Discretization::ZeroOrderHold => zero_order_hold(order, dt),
            Discretization::ForwardEuler => forward_euler(order, dt),
        };
        let nx = order * dim;
        let mut a = Matrix::zeros(nx, nx);
        let mut b = Matrix::zeros(nx, dim);
        for i in 0..order {
            for d in 0..dim {
                for j in 0..order {
                    a.set(i * dim + d, j * dim + d, a1[i * order + j]);
                }
                b.set(i * dim + d, d, b1[i]);
            }
        }
        let mut system = Self::new(a, b, dt, dim)?;
        system.order = Some(order);
        Ok(system)
    }

    /// Any linear system `(A, B)` with time step `dt`, whose first `position_dim` state components
    /// are the pen position.
    pub fn new(a: Matrix, b: Matrix, dt: f64, position_dim: usize) -> Result<Self> {
        check_time_step(dt)?;
        let nx = a.rows();
        if nx == 0 || !a.is_square() {
            return Err(Error::DimensionMismatch {
                what: "system matrix A".into(),
                expected: "a non-empty square matrix".into(),
                found: format!("{}×{}", a.rows(), a.cols()),
            });
        }
        if b.rows() != nx || b.cols() == 0 {
            return Err(Error::DimensionMismatch {
                what: "input matrix B".into(),
                expected: format!("{nx} rows and at least one column"),
                found: format!("{}×{}", b.rows(), b.cols()),
            });
        }
        if position_dim == 0 || position_dim > nx {
            return Err(Error::InvalidParameter {
                name: "position dimension",
                reason: format!("must be between 1 and the state size {nx}, got {position_dim}"),
            });
        }
        check_finite(a.as_slice(), || "system matrix A".into())?;
        check_finite(b.as_slice(), || "input matrix B".into())?;
        let (a_sparse, b_sparse) = (Sparse::of(&a), Sparse::of(&b));
        let (a_columns, b_columns) = (a.transpose(), b.transpose());
        Ok(Self {
            a,
            b,
            dt,
            position_dim,
            order: None,
            a_sparse,
            b_sparse,
            a_columns,
            b_columns,
        })
    }

    /// The state transition matrix `A`.
    pub fn a(&self) -> &Matrix {
        &self.a
    }

    /// The input matrix `B`.
    pub fn b(&self) -> &Matrix {
        &self.b
    }

    /// The time step in seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Size of the state, `n·D` for an integrator chain.
    pub fn state_dim(&self) -> usize {
        self.a.rows()
    }

    /// Size of the control, `D` for an integrator chain.
    pub fn control_dim(&self) -> usize {
        self.b.cols()
    }

    /// Number of position components (D).
    pub fn position_dim(&self) -> usize {
        self.position_dim
    }

    /// The order `n` of an integrator chain, `None` for a system given by the caller.
    pub fn order(&self) -> Option<usize> {
        self.order
    }

    /// Number of derivative blocks `[x, ẋ, …]` in the state: the chain order, or for a caller's
    /// system `state_dim / position_dim` when that divides evenly.
    pub fn derivative_blocks(&self) -> Option<usize> {
        self.order.or_else(|| {
            self.state_dim()
                .is_multiple_of(self.position_dim)
                .then(|| self.state_dim() / self.position_dim)
        })
    }

    /// `out = A x`.
    #[inline]
    pub(crate) fn apply_a(&self, x: &[f64], out: &mut [f64]) {
        self.a_sparse.mul_vec(x, out);
    }

    /// `out += B u`.
    #[inline]
    pub(crate) fn add_b(&self, u: &[f64], out: &mut [f64]) {
        self.b_sparse.mul_vec_add(u, out);
    }
}

fn check_time_step(dt: f64) -> Result<()> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "time step",
            reason: format!("must be positive and finite, got {dt}"),
        })
    }
}

/// Exact discretisation of one scalar chain: `A₁[i][j] = dt^{j−i}/(j−i)!`, `B₁[i] = dt^{n−i}/(n−i)!`.
fn zero_order_hold(order: usize, dt: f64) -> (Vec<f64>, Vec<f64>) {
    // powers[k] = dtᵏ / k!
    let mut powers = vec![1.0; order + 1];
    for k in 1..=order {
        powers[k] = powers[k - 1] * dt / k as f64;
    }
    let mut a = vec![0.0; order * order];
    for i in 0..order {
        for j in i..order {
            a[i * order + j] = powers[j - i];
        }
    }
    let b = (0..order).map(|i| powers[order - i]).collect();
    (a, b)
}

/// Forward-Euler discretisation of one scalar chain [eq. 12].
fn forward_euler(order: usize, dt: f64) -> (Vec<f64>, Vec<f64>) {
    let mut a = vec![0.0; order * order];
    for i in 0..order {
        a[i * order + i] = 1.0;
        if i + 1 < order {
            a[i * order + i + 1] = dt;
        }
    }
    let mut b = vec![0.0; order];
    b[order - 1] = dt;
    (a, b)
}

/// A small dense matrix with, per row, the span of columns that holds its non-zeros: the solvers'
/// kernels run contiguous (vectorisable) loops over those spans only, which skips the zeros of an
/// integrator chain (its `A` is upper triangular) without the scattered access of a sparse format.
#[derive(Debug, Clone)]
pub(crate) struct Sparse {
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    /// Row-major entries.
    data: Vec<f64>,
    /// `[start, end)` of the non-zero columns of each row (empty for a zero row).
    spans: Vec<(usize, usize)>,
}

impl Sparse {
    pub(crate) fn of(m: &Matrix) -> Self {
        let (rows, cols) = (m.rows(), m.cols());
        let spans = (0..rows)
            .map(|i| {
                let row = m.row(i);
                match (
                    row.iter().position(|&v| v != 0.0),
                    row.iter().rposition(|&v| v != 0.0),
                ) {
                    (Some(s), Some(e)) => (s, e + 1),
                    _ => (0, 0),
                }
            })
            .collect();
        Self {
            rows,
            cols,
            data: m.as_slice().to_vec(),
            spans,
        }
    }

    /// The non-zero part of row `k` and the column where it starts.
    #[inline]
    fn span(&self, k: usize) -> (usize, &[f64]) {
        let (s, e) = self.spans[k];
        (s, &self.data[k * self.cols + s..k * self.cols + e])
    }

    /// `out = M x`.
    #[inline]
    pub(crate) fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        for (i, o) in out[..self.rows].iter_mut().enumerate() {
            let (s, row) = self.span(i);
            *o = row.iter().zip(&x[s..]).map(|(a, b)| a * b).sum();
        }
    }

    /// `out += M x`.
    #[inline]
    pub(crate) fn mul_vec_add(&self, x: &[f64], out: &mut [f64]) {
        for (i, o) in out[..self.rows].iter_mut().enumerate() {
            let (s, row) = self.span(i);
            *o += row.iter().zip(&x[s..]).map(|(a, b)| a * b).sum::<f64>();
        }
    }

    /// `out = Mᵀ x`.
    #[inline]
    pub(crate) fn mul_transpose_vec(&self, x: &[f64], out: &mut [f64]) {
        out[..self.cols].iter_mut().for_each(|o| *o = 0.0);
        for k in 0..self.rows {
            let (s, row) = self.span(k);
            let xk = x[k];
            for (o, a) in out[s..].iter_mut().zip(row) {
                *o += a * xk;
            }
        }
    }

    /// `out = P M` for a dense row-major `P` of `p_rows × rows`; `out` is `p_rows × cols`.
    #[inline]
    pub(crate) fn right_mul(&self, p: &[f64], p_rows: usize, out: &mut [f64]) {
        let (n, c) = (self.rows, self.cols);
        for r in 0..p_rows {
            let orow = &mut out[r * c..(r + 1) * c];
            orow.iter_mut().for_each(|o| *o = 0.0);
            for (k, &prk) in p[r * n..(r + 1) * n].iter().enumerate() {
                let (s, row) = self.span(k);
                for (o, a) in orow[s..].iter_mut().zip(row) {
                    *o += prk * a;
                }
            }
        }
    }

    /// `out = Mᵀ P` for a dense row-major `P` of `rows × p_cols`; `out` is `cols × p_cols`.
    #[inline]
    pub(crate) fn transpose_left_mul(&self, p: &[f64], p_cols: usize, out: &mut [f64]) {
        out[..self.cols * p_cols].iter_mut().for_each(|o| *o = 0.0);
        for k in 0..self.rows {
            let prow = &p[k * p_cols..(k + 1) * p_cols];
            let (s, row) = self.span(k);
            for (j, &a) in row.iter().enumerate() {
                let orow = &mut out[(s + j) * p_cols..(s + j + 1) * p_cols];
                for (o, x) in orow.iter_mut().zip(prow) {
                    *o += a * x;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The matrix exponential of the block matrix [[Ā, B̄], [0, 0]] by its Taylor series, which
    /// gives A and B of the zero-order hold [App. A] independently of the closed form.
    fn zoh_by_series(order: usize, dim: usize, dt: f64) -> (Matrix, Matrix) {
        let nx = order * dim;
        let m = nx + dim;
        let mut generator = Matrix::zeros(m, m);
        for i in 0..order {
            for d in 0..dim {
                let row = i * dim + d;
                let col = if i + 1 < order {
                    (i + 1) * dim + d
                } else {
                    nx + d
                };
                generator.set(row, col, dt);
            }
        }
        let mut term = Matrix::identity(m);
        let mut sum = Matrix::identity(m);
        for k in 1..30 {
            term = term.mul(&generator).unwrap().scaled(1.0 / k as f64);
            sum.add_assign(&term).unwrap();
        }
        let mut a = Matrix::zeros(nx, nx);
        let mut b = Matrix::zeros(nx, dim);
        for i in 0..nx {
            for j in 0..nx {
                a.set(i, j, sum.get(i, j));
            }
            for j in 0..dim {
                b.set(i, j, sum.get(i, nx + j));
            }
        }
        (a, b)
    }

    #[test]
    fn zero_order_hold_equals_exponential_series() {
        for order in 1..=6 {
            for dim in [1, 2, 3] {
                let dt = 0.037;
                let sys =
                    LinearSystem::integrator_chain(order, dim, dt, Discretization::ZeroOrderHold)
                        .unwrap();
                let (a, b) = zoh_by_series(order, dim, dt);
                for (x, y) in sys.a().as_slice().iter().zip(a.as_slice()) {
                    assert!(
                        (x - y).abs() <= 1e-15 * y.abs().max(1.0),
                        "A order {order}: {x} vs {y}"
                    );
                }
                for (x, y) in sys.b().as_slice().iter().zip(b.as_slice()) {
                    assert!(
                        (x - y).abs() <= 1e-15 * y.abs().max(1e-12),
                        "B order {order}: {x} vs {y}"
                    );
                }
            }
        }
    }

    #[test]
    fn euler_is_identity_plus_dt_times_generator() {
        let (order, dim, dt) = (4, 2, 0.01);
        let sys =
            LinearSystem::integrator_chain(order, dim, dt, Discretization::ForwardEuler).unwrap();
        let nx = order * dim;
        for i in 0..nx {
            for j in 0..nx {
                let generator = if j == i + dim { 1.0 } else { 0.0 };
                let expected = if i == j { 1.0 } else { 0.0 } + dt * generator;
                assert_eq!(sys.a().get(i, j), expected);
            }
            for d in 0..dim {
                let expected = if i == nx - dim + d { dt } else { 0.0 };
                assert_eq!(sys.b().get(i, d), expected);
            }
        }
    }

    #[test]
    fn bad_systems_are_rejected() {
        use Discretization::ZeroOrderHold as Zoh;
        assert!(matches!(
            LinearSystem::integrator_chain(0, 2, 0.01, Zoh),
            Err(Error::InvalidOrder { .. })
        ));
        assert!(matches!(
            LinearSystem::integrator_chain(MAX_ORDER + 1, 2, 0.01, Zoh),
            Err(Error::InvalidOrder { .. })
        ));
        assert!(LinearSystem::integrator_chain(2, 0, 0.01, Zoh).is_err());
        assert!(LinearSystem::integrator_chain(2, 2, f64::NAN, Zoh).is_err());
        assert!(LinearSystem::integrator_chain(2, 2, -1.0, Zoh).is_err());
        let a = Matrix::identity(2);
        let b = Matrix::zeros(3, 1);
        assert!(matches!(
            LinearSystem::new(a.clone(), b, 0.1, 1),
            Err(Error::DimensionMismatch { .. })
        ));
        let mut bad = a.clone();
        bad.set(0, 1, f64::INFINITY);
        assert!(matches!(
            LinearSystem::new(bad, Matrix::zeros(2, 1), 0.1, 1),
            Err(Error::NotFinite { .. })
        ));
    }

    #[test]
    fn sparse_kernels_match_dense_products() {
        let sys = LinearSystem::integrator_chain(3, 2, 0.1, Discretization::ZeroOrderHold).unwrap();
        let nx = 6;
        let p: Vec<f64> = (0..nx * nx).map(|k| ((k * 7 % 11) as f64) - 5.0).collect();
        let pm = Matrix::from_row_major(nx, nx, p.clone()).unwrap();
        let mut out = vec![0.0; nx * nx];
        sys.a_sparse.right_mul(&p, nx, &mut out);
        assert_eq!(out, pm.mul(sys.a()).unwrap().as_slice());
        sys.a_sparse.transpose_left_mul(&p, nx, &mut out);
        assert_eq!(out, sys.a().transpose().mul(&pm).unwrap().as_slice());
        let x: Vec<f64> = (0..nx).map(|k| k as f64 - 2.5).collect();
        let mut y = vec![0.0; nx];
        sys.a_sparse.mul_transpose_vec(&x, &mut y);
        assert_eq!(y, sys.a().transpose().mul_vec(&x));
        sys.a_sparse.mul_vec(&x, &mut y);
        assert_eq!(y, sys.a().mul_vec(&x));
    }
}
