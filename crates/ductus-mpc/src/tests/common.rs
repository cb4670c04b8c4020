//! Helpers shared by the method tests.

use crate::{Matrix, Problem, Trajectory};

/// Seeded pseudo-random numbers for building test plans (not the sampling RNG under test).
pub(crate) struct TestRng(crate::DuctusRng);

impl TestRng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(crate::seeded_rng(seed, &[0x7465_7374]))
    }

    /// Uniform in `[lo, hi)`.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        use rand::Rng;
        let u = (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// A random symmetric positive definite `n × n` matrix with eigenvalues in `[lo, hi]`.
pub(crate) fn random_spd(rng: &mut TestRng, n: usize, lo: f64, hi: f64) -> Matrix {
    // Q diag Qᵀ with Q from Gram–Schmidt of a random matrix.
    let mut q: Vec<Vec<f64>> = Vec::new();
    while q.len() < n {
        let mut v: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        for u in &q {
            let c: f64 = v.iter().zip(u).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(u).for_each(|(a, b)| *a -= c * b);
        }
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 1e-3 {
            v.iter_mut().for_each(|x| *x /= norm);
            q.push(v);
        }
    }
    let eig: Vec<f64> = (0..n).map(|_| rng.uniform(lo, hi)).collect();
    let mut m = Matrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            m.set(i, j, (0..n).map(|k| q[k][i] * eig[k] * q[k][j]).sum());
        }
    }
    m.symmetrize();
    m
}

/// The cost of a trajectory evaluated directly, unwrapped.
pub(crate) fn direct_cost(problem: &Problem, trajectory: &Trajectory) -> f64 {
    problem
        .cost(trajectory)
        .expect("trajectory matches its problem")
}
