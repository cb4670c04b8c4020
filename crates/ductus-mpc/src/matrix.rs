//! A small dense row-major matrix for system matrices, covariances and weights.
//!
//! The matrices of a motor plan are tiny (a state of order 6 in 3 dimensions has 18 components), so
//! they are plain row-major arrays; the large batch matrices use faer.

use crate::error::{Error, Result, check_finite};

/// A dense row-major matrix of `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// The `rows × cols` zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The `n × n` identity.
    pub fn identity(n: usize) -> Self {
        Self::diagonal(&vec![1.0; n])
    }

    /// `value · I` of size `n`.
    pub fn scaled_identity(n: usize, value: f64) -> Self {
        Self::diagonal(&vec![value; n])
    }

    /// A square matrix with `diagonal` on its diagonal.
    pub fn diagonal(diagonal: &[f64]) -> Self {
        let n = diagonal.len();
        let mut m = Self::zeros(n, n);
        for (i, &d) in diagonal.iter().enumerate() {
            m.data[i * n + i] = d;
        }
        m
    }

    /// A matrix from its entries in row-major order.
    pub fn from_row_major(rows: usize, cols: usize, data: Vec<f64>) -> Result<Self> {
        if data.len() != rows * cols {
            return Err(Error::DimensionMismatch {
                what: "matrix data".into(),
                expected: format!("{rows}×{cols} = {} entries", rows * cols),
                found: format!("{} entries", data.len()),
            });
        }
        Ok(Self { rows, cols, data })
    }

    /// A matrix from its rows; all rows must have the same length.
    pub fn from_rows<R: AsRef<[f64]>>(rows: &[R]) -> Result<Self> {
        let cols = rows.first().map_or(0, |r| r.as_ref().len());
        let mut data = Vec::with_capacity(rows.len() * cols);
        for (i, row) in rows.iter().enumerate() {
            let row = row.as_ref();
            if row.len() != cols {
                return Err(Error::DimensionMismatch {
                    what: format!("row {i} of a matrix"),
                    expected: cols.to_string(),
                    found: row.len().to_string(),
                });
            }
            data.extend_from_slice(row);
        }
        Ok(Self {
            rows: rows.len(),
            cols,
            data,
        })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Whether the matrix is square.
    pub fn is_square(&self) -> bool {
        self.rows == self.cols
    }

    /// The entries in row-major order.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Mutable entries in row-major order.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// Entry `(i, j)`.
    ///
    /// # Panics
    /// If the index is out of bounds (a programming error, never an input error).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        assert!(
            i < self.rows && j < self.cols,
            "index ({i}, {j}) out of bounds"
        );
        self.data[i * self.cols + j]
    }

    /// Sets entry `(i, j)`.
    ///
    /// # Panics
    /// If the index is out of bounds.
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, value: f64) {
        assert!(
            i < self.rows && j < self.cols,
            "index ({i}, {j}) out of bounds"
        );
        self.data[i * self.cols + j] = value;
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let mut t = Self::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t.data[j * self.rows + i] = self.data[i * self.cols + j];
            }
        }
        t
    }

    /// The product `self · other`, or an error if the inner sizes differ.
    pub fn mul(&self, other: &Self) -> Result<Self> {
        if self.cols != other.rows {
            return Err(Error::DimensionMismatch {
                what: "matrix product".into(),
                expected: format!("{} rows on the right", self.cols),
                found: other.rows.to_string(),
            });
        }
        let mut out = Self::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.data[i * self.cols + k];
                if a == 0.0 {
                    continue;
                }
                let (src, dst) = (
                    other.row(k),
                    &mut out.data[i * other.cols..(i + 1) * other.cols],
                );
                for (d, s) in dst.iter_mut().zip(src) {
                    *d += a * s;
                }
            }
        }
        Ok(out)
    }

    /// `self · x` for a vector `x` of length `cols`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        debug_assert_eq!(x.len(), self.cols);
        (0..self.rows).map(|i| dot(self.row(i), x)).collect()
    }

    /// Every entry multiplied by `factor`.
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|v| v * factor).collect(),
        }
    }

    /// Adds `other` in place; sizes must match.
    pub fn add_assign(&mut self, other: &Self) -> Result<()> {
        if self.rows != other.rows || self.cols != other.cols {
            return Err(Error::DimensionMismatch {
                what: "matrix sum".into(),
                expected: format!("{}×{}", self.rows, self.cols),
                found: format!("{}×{}", other.rows, other.cols),
            });
        }
        for (a, b) in self.data.iter_mut().zip(&other.data) {
            *a += b;
        }
        Ok(())
    }

    /// The largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Whether `self` equals its transpose within `tolerance` relative to its largest entry.
    pub fn is_symmetric(&self, tolerance: f64) -> bool {
        self.is_square() && self.symmetric_within(tolerance * self.max_abs().max(f64::MIN_POSITIVE))
    }

    /// Whether the square `self` equals its transpose within the absolute `bound`.
    fn symmetric_within(&self, bound: f64) -> bool {
        let (n, m) = (self.rows, &self.data);
        (0..n).all(|i| (0..i).all(|j| (m[i * n + j] - m[j * n + i]).abs() <= bound))
    }

    /// The lower Cholesky factor `L` with `self = L Lᵀ`, or `None` if `self` is not (numerically)
    /// positive definite. Only the lower triangle of `self` is read.
    pub fn cholesky(&self) -> Option<Self> {
        if !self.is_square() {
            return None;
        }
        let n = self.rows;
        let mut l = Self::zeros(n, n);
        for j in 0..n {
            let mut d = self.get(j, j);
            for k in 0..j {
                d -= l.get(j, k) * l.get(j, k);
            }
            if d <= 0.0 || !d.is_finite() {
                return None;
            }
            let d = d.sqrt();
            l.set(j, j, d);
            for i in j + 1..n {
                let mut s = self.get(i, j);
                for k in 0..j {
                    s -= l.get(i, k) * l.get(j, k);
                }
                l.set(i, j, s / d);
            }
        }
        Some(l)
    }

    /// The inverse of a symmetric positive definite matrix, via its Cholesky factor.
    pub fn spd_inverse(&self) -> Option<Self> {
        let l = self.cholesky()?;
        let n = self.rows;
        let mut inv = Self::zeros(n, n);
        let mut e = vec![0.0; n];
        for j in 0..n {
            e.iter_mut().for_each(|v| *v = 0.0);
            e[j] = 1.0;
            cholesky_solve(l.as_slice(), n, &mut e);
            for i in 0..n {
                inv.set(i, j, e[i]);
            }
        }
        inv.symmetrize();
        Some(inv)
    }

    /// Replaces `self` by `(self + selfᵀ) / 2`.
    pub fn symmetrize(&mut self) {
        let n = self.rows;
        for i in 0..n {
            for j in 0..i {
                let m = 0.5 * (self.get(i, j) + self.get(j, i));
                self.set(i, j, m);
                self.set(j, i, m);
            }
        }
    }

    /// Eigenvalues and unit eigenvectors of a symmetric matrix by cyclic Jacobi rotations, which
    /// are accurate to rounding for the small matrices of this crate. Eigenvectors are the rows of
    /// the returned matrix.
    pub fn symmetric_eigen(&self) -> (Vec<f64>, Self) {
        let n = self.rows;
        let mut a = self.clone();
        a.symmetrize();
        let mut v = Self::identity(n);
        for _sweep in 0..64 {
            let off: f64 = (0..n)
                .flat_map(|i| (0..i).map(move |j| (i, j)))
                .map(|(i, j)| ductus_maths::powi(a.get(i, j), 2))
                .sum();
            let scale: f64 = a.data.iter().map(|x| x * x).sum();
            if off <= 1e-32 * scale || off == 0.0 {
                break;
            }
            for p in 0..n {
                for q in p + 1..n {
                    let apq = a.get(p, q);
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (a.get(q, q) - a.get(p, p)) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    for k in 0..n {
                        let (akp, akq) = (a.get(k, p), a.get(k, q));
                        a.set(k, p, c * akp - s * akq);
                        a.set(k, q, s * akp + c * akq);
                    }
                    for k in 0..n {
                        let (apk, aqk) = (a.get(p, k), a.get(q, k));
                        a.set(p, k, c * apk - s * aqk);
                        a.set(q, k, s * apk + c * aqk);
                    }
                    for k in 0..n {
                        let (vpk, vqk) = (v.get(p, k), v.get(q, k));
                        v.set(p, k, c * vpk - s * vqk);
                        v.set(q, k, s * vpk + c * vqk);
                    }
                }
            }
        }
        ((0..n).map(|i| a.get(i, i)).collect(), v)
    }

    /// Checks that the matrix is finite, square of size `n`, symmetric and positive definite.
    pub(crate) fn check_spd(&self, n: usize, what: impl Fn() -> String) -> Result<()> {
        self.check_square(n, &what)?;
        if !self.is_symmetric(SYMMETRY_TOLERANCE) || self.cholesky().is_none() {
            return Err(Error::NotPositiveDefinite { what: what() });
        }
        Ok(())
    }

    /// Checks that the matrix is finite, square of size `n`, symmetric and positive semidefinite.
    /// `buffer` holds the factor of the test (one buffer serves many checks).
    pub(crate) fn check_psd(
        &self,
        n: usize,
        what: impl Fn() -> String,
        buffer: &mut Vec<f64>,
    ) -> Result<()> {
        self.check_square(n, &what)?;
        // Positive semidefinite within rounding: shifting by a tiny multiple of the largest entry
        // must leave it positive definite.
        let scale = self.max_abs().max(f64::MIN_POSITIVE);
        if !self.symmetric_within(SYMMETRY_TOLERANCE * scale)
            || !self.shifted_cholesky_exists(PSD_SHIFT * scale, buffer)
        {
            return Err(Error::NotPositiveSemidefinite { what: what() });
        }
        Ok(())
    }

    /// Whether `self + shift·I` has a Cholesky factor: [`Matrix::cholesky`] of the shifted matrix,
    /// the same operations (the shift is added to each diagonal entry where it is read) into
    /// `buffer`, without a copy of the matrix.
    ///
    /// Rows (and, the matrix being symmetric, columns) of zeros are left out: their row of the
    /// factor is zero but for `√shift` on the diagonal, so they subtract exact zeros from every
    /// other entry and the answer is the same as with them. A tracking weight is mostly such
    /// rows (only the position block of an 8×8 state weight is non-zero). That needs a positive
    /// shift (a zero row with no shift has no factor), which `check_psd` always gives.
    fn shifted_cholesky_exists(&self, shift: f64, buffer: &mut Vec<f64>) -> bool {
        debug_assert!(shift > 0.0, "shift {shift}");
        let (n, m) = (self.rows, &self.data);
        let rows: Vec<usize> = (0..n)
            .filter(|&i| m[i * n..(i + 1) * n].iter().any(|&v| v != 0.0))
            .collect();
        self.shifted_cholesky_on(shift, &rows, buffer)
    }

    /// [`Matrix::shifted_cholesky_exists`] of the principal submatrix on `rows`.
    fn shifted_cholesky_on(&self, shift: f64, rows: &[usize], buffer: &mut Vec<f64>) -> bool {
        let (n, m) = (self.rows, &self.data);
        let r = rows.len();
        buffer.clear();
        buffer.resize(r * r, 0.0);
        let l = buffer.as_mut_slice();
        for (j, &mj) in rows.iter().enumerate() {
            let mut d = m[mj * n + mj] + shift;
            for k in 0..j {
                d -= l[j * r + k] * l[j * r + k];
            }
            if d <= 0.0 || !d.is_finite() {
                return false;
            }
            let d = d.sqrt();
            l[j * r + j] = d;
            for (i, &mi) in rows.iter().enumerate().skip(j + 1) {
                let mut s = m[mi * n + mj];
                for k in 0..j {
                    s -= l[i * r + k] * l[j * r + k];
                }
                l[i * r + j] = s / d;
            }
        }
        true
    }

    fn check_square(&self, n: usize, what: &impl Fn() -> String) -> Result<()> {
        if self.rows != n || self.cols != n {
            return Err(Error::DimensionMismatch {
                what: what(),
                expected: format!("{n}×{n}"),
                found: format!("{}×{}", self.rows, self.cols),
            });
        }
        check_finite(&self.data, what)
    }
}

/// Relative tolerance for symmetry checks: covariances typed by hand or produced by `Θ S² Θᵀ`
/// are symmetric to rounding, far inside this.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Relative diagonal shift under which a positive semidefinite matrix must factor: large enough to
/// absorb rounding of a rank-deficient precision, small enough to reject a negative eigenvalue of a
/// millionth of the largest entry.
const PSD_SHIFT: f64 = 1e-10;

/// The dot product of two slices of equal length.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solves `L Lᵀ x = b` in place for a lower Cholesky factor `l` (row-major `n × n`).
pub(crate) fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_reconstructs_and_inverse_inverts() {
        let m = Matrix::from_rows(&[[4.0, 2.0, 0.4], [2.0, 3.0, 0.5], [0.4, 0.5, 2.0]]).unwrap();
        let l = m.cholesky().unwrap();
        let back = l.mul(&l.transpose()).unwrap();
        for (a, b) in back.as_slice().iter().zip(m.as_slice()) {
            assert!((a - b).abs() < 1e-14);
        }
        let inv = m.spd_inverse().unwrap();
        let id = inv.mul(&m).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!((id.get(i, j) - expected).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn jacobi_eigen_reconstructs() {
        let m = Matrix::from_rows(&[[4.0, 2.0, 0.4], [2.0, 3.0, 0.5], [0.4, 0.5, 0.0]]).unwrap();
        let (values, vectors) = m.symmetric_eigen();
        for i in 0..3 {
            let v = vectors.row(i);
            let mv = m.mul_vec(v);
            for k in 0..3 {
                assert!((mv[k] - values[i] * v[k]).abs() < 1e-13);
            }
            assert!((dot(v, v) - 1.0).abs() < 1e-14);
        }
    }

    /// The positive semidefiniteness test factors in place exactly as the Cholesky factor of a
    /// shifted copy (its definition): the same verdict on matrices at the edge of the tolerance.
    #[test]
    fn psd_test_is_the_factor_of_the_shifted_copy() {
        let definition = |m: &Matrix| {
            let n = m.rows();
            let mut shifted = m.clone();
            let shift = PSD_SHIFT * m.max_abs().max(f64::MIN_POSITIVE);
            for i in 0..n {
                shifted.data[i * n + i] += shift;
            }
            m.is_symmetric(SYMMETRY_TOLERANCE) && shifted.cholesky().is_some()
        };
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut buffer = Vec::new();
        let (mut accepted, mut rejected) = (0, 0);
        for case in 0..4000 {
            let n = 1 + case % 8;
            // V diag(λ) Vᵀ with random V and λ from clearly negative to clearly positive,
            // many at the size of the shift, some exactly zero; an asymmetric nudge sometimes.
            let v: Vec<f64> = (0..n * n).map(|_| uniform()).collect();
            let lambda: Vec<f64> = (0..n)
                .map(|_| match (uniform() * 4.0 + 4.0) as usize {
                    0 => 0.0,
                    1 => uniform() * 1e-9,
                    2 => -1e-11 * uniform().abs(),
                    _ => uniform().abs() * 10.0,
                })
                .collect();
            let mut m = Matrix::zeros(n, n);
            for i in 0..n {
                for j in 0..n {
                    let x: f64 = (0..n)
                        .map(|k| v[i * n + k] * lambda[k] * v[j * n + k])
                        .sum();
                    m.set(i, j, x);
                }
            }
            m.symmetrize();
            if case % 17 == 0 && n > 1 {
                m.set(0, 1, m.get(0, 1) * (1.0 + 1e-8));
            }
            let fast = m.check_psd(n, || "m".into(), &mut buffer).is_ok();
            assert_eq!(fast, definition(&m), "case {case}: {m:?}");
            if fast {
                accepted += 1;
            } else {
                rejected += 1;
            }
        }
        assert!(
            accepted > 500 && rejected > 500,
            "{accepted} accepted, {rejected} rejected"
        );
    }

    #[test]
    fn definiteness_checks() {
        // (case, rows, positive definite, positive semi-definite); the asymmetric matrix is
        // only checked as semi-definite.
        for (case, rows, spd, psd) in [
            ("indefinite", [[1.0, 2.0], [2.0, 1.0]], Some(false), false),
            ("singular", [[1.0, 1.0], [1.0, 1.0]], Some(false), true),
            ("asymmetric", [[1.0, 0.5], [0.0, 1.0]], None, false),
        ] {
            let m = Matrix::from_rows(&rows).unwrap();
            if let Some(spd) = spd {
                assert_eq!(m.check_spd(2, || "m".into()).is_ok(), spd, "{case}");
            }
            let semi = m.check_psd(2, || "m".into(), &mut Vec::new());
            assert_eq!(semi.is_ok(), psd, "{case}");
        }
        assert!(Matrix::from_rows(&[vec![1.0, 2.0], vec![1.0]]).is_err());
    }
}
