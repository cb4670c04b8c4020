//! `Riccati::responses` gives the same bits as its general kernel, the original implementation,
//! on the problems plan fitting solves and on harder ones.

use super::common::{TestRng, random_spd};
use crate::{Discretization, LinearSystem, Matrix, Problem, Riccati};

/// A random problem of the fitter's kind: stepwise targets on a fractional schedule (the steps
/// where one target hands over to the next carry both, weighted), precisions that are
/// position-only (rank D of nx), full, or diagonal with zeros, extra terms on some steps, the end
/// at rest, and a random (possibly non-diagonal) control weight.
fn random_problem(rng: &mut TestRng, system: LinearSystem, steps: usize) -> Problem {
    let (nx, nu, dim) = (
        system.state_dim(),
        system.control_dim(),
        system.position_dim(),
    );
    let targets = 2 + (rng.uniform(0.0, 8.0) as usize);
    let mut builder = Problem::builder(system, steps);
    let precision = |rng: &mut TestRng| match rng.uniform(0.0, 3.0) as usize {
        0 => {
            let block = random_spd(rng, dim, 1.0, 1e4);
            let mut q = Matrix::zeros(nx, nx);
            for i in 0..dim {
                for j in 0..dim {
                    q.set(i, j, block.get(i, j));
                }
            }
            q
        }
        1 => random_spd(rng, nx, 1e-2, 1e3),
        _ => Matrix::diagonal(
            &(0..nx)
                .map(|_| {
                    if rng.uniform(0.0, 1.0) < 0.5 {
                        0.0
                    } else {
                        rng.uniform(0.0, 1e3)
                    }
                })
                .collect::<Vec<_>>(),
        ),
    };
    // Fractional boundaries between targets.
    let mut bounds: Vec<f64> = (0..targets - 1)
        .map(|_| rng.uniform(0.0, (steps - 1) as f64))
        .collect();
    bounds.sort_by(f64::total_cmp);
    let mut from = 0.0f64;
    for i in 0..targets {
        let to = bounds.get(i).copied().unwrap_or(steps as f64);
        let reference: Vec<f64> = (0..nx).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let q = precision(rng);
        let (first, last) = (from.ceil() as usize, (to.floor() as usize).min(steps));
        if first < last {
            builder = builder.track_steps(first..last, reference.clone(), q.clone());
        }
        // The step cut by a boundary carries a share of both targets.
        let cut = to.floor() as usize;
        let share = to - to.floor();
        if i + 1 < targets && cut < steps && share > 0.0 {
            builder = builder.track(cut, reference.clone(), q.scaled(share));
        }
        if i > 0 && from.fract() > 0.0 && (from.floor() as usize) < steps {
            builder = builder.track(
                from.floor() as usize,
                reference,
                q.scaled(1.0 - from.fract()),
            );
        }
        from = to;
    }
    // A few extra terms anywhere, some over several steps.
    for _ in 0..(rng.uniform(0.0, 4.0) as usize) {
        let start = rng.uniform(0.0, steps as f64) as usize;
        let end = (start + 1 + rng.uniform(0.0, 10.0) as usize).min(steps);
        let reference: Vec<f64> = (0..nx).map(|_| rng.uniform(-1.0, 1.0)).collect();
        builder = builder.track_steps(start..end, reference, precision(rng));
    }
    let end: Vec<f64> = (0..nx).map(|i| if i < dim { 0.0 } else { 1e6 }).collect();
    let r = ductus_maths::powf(10f64, rng.uniform(-8.0, -4.0));
    let weight = if rng.uniform(0.0, 1.0) < 0.5 {
        Matrix::scaled_identity(nu, r)
    } else {
        random_spd(rng, nu, r, 10.0 * r)
    };
    let initial: Vec<f64> = (0..nx).map(|_| rng.uniform(-1.0, 1.0)).collect();
    builder
        .track(steps - 1, vec![0.0; nx], Matrix::diagonal(&end))
        .control_weight(weight)
        .initial_state(initial)
        .build()
        .unwrap()
}

/// Random entries as the fitter's columns have them: mostly exact zeros (of both signs), some
/// values.
fn sparse_values(rng: &mut TestRng, len: usize) -> Vec<f64> {
    (0..len)
        .map(|_| match rng.uniform(0.0, 8.0) as usize {
            0 => -0.0,
            1..=4 => 0.0,
            5 => rng.uniform(-1e3, 1e3),
            _ => rng.uniform(-1.0, 1.0),
        })
        .collect()
}

/// Every entry the same `f64` bits.
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The systems of the test: integrator chains (both discretisations) of orders 1–6 in 1–4
/// dimensions (4 has no fixed-size kernel and runs the general one), and caller's systems with
/// the sizes of chains but other sparsity.
fn systems(rng: &mut TestRng) -> Vec<LinearSystem> {
    let mut out = Vec::new();
    for order in 1..=6 {
        for dim in [1, 2, 3, 4] {
            for discretization in [Discretization::ZeroOrderHold, Discretization::ForwardEuler] {
                let dt = rng.uniform(0.002, 0.02);
                out.push(LinearSystem::integrator_chain(order, dim, dt, discretization).unwrap());
            }
        }
    }
    for (nx, nu) in [(8, 2), (6, 3), (4, 1)] {
        let a: Vec<f64> = (0..nx * nx)
            .map(|i| {
                let diagonal = if i % (nx + 1) == 0 { 1.0 } else { 0.0 };
                if rng.uniform(0.0, 1.0) < 0.4 {
                    diagonal
                } else {
                    diagonal + rng.uniform(-0.05, 0.05)
                }
            })
            .collect();
        let b: Vec<f64> = (0..nx * nu)
            .map(|_| {
                if rng.uniform(0.0, 1.0) < 0.3 {
                    0.0
                } else {
                    rng.uniform(-0.1, 0.1)
                }
            })
            .collect();
        let position = 1 + (rng.uniform(0.0, nx as f64) as usize).min(nx - 1);
        out.push(
            LinearSystem::new(
                Matrix::from_row_major(nx, nx, a).unwrap(),
                Matrix::from_row_major(nx, nu, b).unwrap(),
                0.01,
                position,
            )
            .unwrap(),
        );
    }
    out
}

/// The fixed-size kernels of `Riccati::responses` compute, for every k = 1…30 and every system,
/// exactly the bits of the general kernel (the original implementation), on SIMD and scalar
/// instruction sets alike.
#[test]
fn responses_are_bit_identical_to_the_general_kernel() {
    let mut rng = TestRng::new(0x7265_7370);
    let mut compared = 0usize;
    for system in systems(&mut rng) {
        let steps = 40 + rng.uniform(0.0, 81.0) as usize;
        let problem = random_problem(&mut rng, system, steps);
        let riccati = Riccati::new(&problem).unwrap();
        let (n, nx) = (problem.steps(), problem.system().state_dim());
        for k in 1..=30 {
            let linear = sparse_values(&mut rng, n * nx * k);
            let initial = sparse_values(&mut rng, nx * k);
            let expected = riccati.responses_general(k, &linear, &initial).unwrap();
            let fast = riccati.responses(k, &linear, &initial).unwrap();
            let scalar = riccati
                .responses_on(pulp::Arch::Scalar, k, &linear, &initial)
                .unwrap();
            assert!(
                same_bits(&fast, &expected),
                "nx = {nx}, k = {k}: the fixed-size kernel differs from the general one"
            );
            assert!(
                same_bits(&scalar, &expected),
                "nx = {nx}, k = {k}: the scalar copy differs from the general kernel"
            );
            compared += expected.len();
        }
    }
    assert!(compared > 1_000_000, "only {compared} entries compared");
}

/// Overflow in the recursion is the same error on both kernels.
#[test]
fn responses_report_overflow_like_the_general_kernel() {
    let mut rng = TestRng::new(5);
    let system = LinearSystem::integrator_chain(4, 2, 0.01, Discretization::ZeroOrderHold).unwrap();
    let problem = random_problem(&mut rng, system, 60);
    let riccati = Riccati::new(&problem).unwrap();
    for k in [3, 4, 7] {
        let mut linear = vec![0.0; 60 * 8 * k];
        // Every position term of the last column near the largest `f64`: their sum overflows.
        for t in 0..60 {
            linear[(t * 8) * k + k - 1] = 1e308;
            linear[(t * 8 + 1) * k + k - 1] = -1e308;
        }
        let initial = vec![0.0; 8 * k];
        let general = riccati.responses_general(k, &linear, &initial);
        let fast = riccati.responses(k, &linear, &initial);
        assert_eq!(format!("{general:?}"), format!("{fast:?}"));
        assert!(fast.is_err(), "k = {k}: {fast:?}");
    }
}

/// `Riccati::response`, one column at a time, agrees with `Riccati::responses`. It rolls out with
/// other sums (four interleaved partial sums for `K_t ξ_t`, `Aᵀp` before `Kᵀ Bᵀp`), so the two
/// agree to rounding, not to the bit: making them bit-equal would change the bits of `response`
/// and `feedforward`, which `ductus write` samples from.
#[test]
fn single_responses_agree_with_the_block() {
    let mut rng = TestRng::new(0x006f_6e65);
    for order in 1..=6 {
        for dim in [2, 3] {
            let system =
                LinearSystem::integrator_chain(order, dim, 0.005, Discretization::ZeroOrderHold)
                    .unwrap();
            let steps = 40 + rng.uniform(0.0, 81.0) as usize;
            let problem = random_problem(&mut rng, system, steps);
            let riccati = Riccati::new(&problem).unwrap();
            let (n, nx) = (problem.steps(), problem.system().state_dim());
            let k = 1 + rng.uniform(0.0, 30.0) as usize;
            let linear = sparse_values(&mut rng, n * nx * k);
            let initial = sparse_values(&mut rng, nx * k);
            let all = riccati.responses(k, &linear, &initial).unwrap();
            let mut worst = 0.0f64;
            for j in 0..k {
                let column: Vec<f64> = (0..n * nx).map(|r| linear[r * k + j]).collect();
                let start: Vec<f64> = (0..nx).map(|r| initial[r * k + j]).collect();
                let single = riccati.response(&column, &start).unwrap();
                let scale = 1.0 + single.extent();
                for t in 0..n {
                    for i in 0..dim {
                        let (a, b) = (all[(t * dim + i) * k + j], single.position(t)[i]);
                        worst = worst.max((a - b).abs() / scale);
                    }
                }
            }
            assert!(worst <= 1e-9, "order {order}, D = {dim}: gap {worst:e}");
        }
    }
}
