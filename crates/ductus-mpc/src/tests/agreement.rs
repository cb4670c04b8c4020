//! Batch and iterative solvers reach the same optimum, and report its cost.

use super::common::{TestRng, direct_cost, random_spd};
use crate::{
    Batch, BatchMethod, ControlWeight, Discretization, Error, GaussianTarget, LinearSystem,
    MinimalIntervention, Problem, reference, solve_iterative,
};

/// A random plan: 3–6 targets with random means in [−1, 1]ᴰ and random full covariances
/// (eigenvalues 1e-3‥1e-2), random durations, the end at rest, and `R = r·I` with `r` log-uniform in
/// [1e-7, 1e-5]: the regime of the paper, where the batch form is solvable in double precision at
/// every order. (With eq. 10 at order ≥ 4 κ(H) passes 1e16; see `batch_limits_are_errors`.)
fn random_plan(rng: &mut TestRng, order: usize, dim: usize, steps: usize) -> Problem {
    let system =
        LinearSystem::integrator_chain(order, dim, 0.01, Discretization::ZeroOrderHold).unwrap();
    let m = 3 + (rng.uniform(0.0, 4.0) as usize);
    let targets = (0..m)
        .map(|_| {
            let mean = (0..dim).map(|_| rng.uniform(-1.0, 1.0)).collect();
            GaussianTarget::new(mean, random_spd(rng, dim, 1e-3, 1e-2)).unwrap()
        })
        .collect();
    let durations = (0..m).map(|_| rng.uniform(0.5, 2.0)).collect();
    MinimalIntervention::new(targets)
        .durations(durations)
        .control(ControlWeight::Constant(ductus_maths::powf(
            10f64,
            rng.uniform(-7.0, -5.0),
        )))
        .problem(&system, steps)
        .unwrap()
}

#[test]
fn batch_and_iterative_agree_for_orders_1_to_6() {
    let mut rng = TestRng::new(1);
    for order in 1..=6 {
        for dim in [2, 3] {
            for _ in 0..3 {
                let problem = random_plan(&mut rng, order, dim, 120);
                let iterative = solve_iterative(&problem).unwrap();
                let auto = Batch::with_method(&problem, BatchMethod::Auto)
                    .unwrap()
                    .into_solution();
                let qr = Batch::with_method(&problem, BatchMethod::SquareRoot)
                    .unwrap()
                    .into_solution();
                let extent = iterative.trajectory.extent();
                for (name, batch) in [("auto", &auto), ("square root", &qr)] {
                    let gap = iterative.trajectory.max_position_gap(&batch.trajectory);
                    assert!(
                        gap <= 1e-6 * extent,
                        "order {order}, D = {dim}, {name}: gap {gap:e} of extent {extent}"
                    );
                }
                for solution in [&iterative, &auto, &qr] {
                    let direct = direct_cost(&problem, &solution.trajectory);
                    assert!(
                        (solution.cost - direct).abs() <= 1e-6 * direct.abs().max(1e-12),
                        "order {order}, D = {dim}: reported cost {} vs direct {direct}",
                        solution.cost
                    );
                }
            }
        }
    }
}

#[test]
fn reference_problem_solvers_agree() {
    for order in 2..=6 {
        let problem = reference::reference_problem(order, 200).unwrap();
        let iterative = solve_iterative(&problem).unwrap();
        let batch = crate::solve_batch(&problem).unwrap();
        let gap = iterative.trajectory.max_position_gap(&batch.trajectory);
        let extent = iterative.trajectory.extent();
        assert!(gap <= 1e-6 * extent, "order {order}: gap {gap:e}");
        let speeds = iterative.trajectory.speeds();
        let peak = speeds.iter().cloned().fold(0.0, f64::max);
        assert!(
            speeds[199] < 1e-3 * peak,
            "order {order} ends at rest: {} of {peak}",
            speeds[199]
        );
    }
}

/// R from eq. 10 at order 6 makes `H` singular in double precision: the normal equations say so
/// with an error instead of returning garbage, and the iterative solver still reaches the targets.
#[test]
fn batch_limits_are_errors() {
    let system = LinearSystem::integrator_chain(6, 2, 0.01, Discretization::ZeroOrderHold).unwrap();
    let targets = (0..5)
        .map(|i| GaussianTarget::isotropic(vec![i as f64, (i % 2) as f64], 1e-3).unwrap())
        .collect();
    let problem = MinimalIntervention::new(targets)
        .control(ControlWeight::MaxDisplacement(1.0))
        .problem(&system, 120)
        .unwrap();
    assert!(matches!(
        Batch::with_method(&problem, BatchMethod::NormalEquations),
        Err(Error::IllConditioned { .. })
    ));
    let mean = solve_iterative(&problem).unwrap().trajectory;
    assert!(mean.states().iter().all(|v| v.is_finite()));
    let end = mean.position(119);
    assert!(
        (end[0] - 4.0).abs() < 0.1 && end[1].abs() < 0.1,
        "reaches the last target: {end:?}"
    );
}

/// Sizes outside the constant-size kernels (here D = 4) take the general kernel: same optimum.
#[test]
fn general_kernel_agrees_with_batch() {
    let mut rng = TestRng::new(5);
    for order in [2, 3] {
        let problem = random_plan(&mut rng, order, 4, 80);
        let iterative = solve_iterative(&problem).unwrap();
        let batch = Batch::new(&problem).unwrap().into_solution();
        let gap = iterative.trajectory.max_position_gap(&batch.trajectory);
        assert!(
            gap <= 1e-6 * iterative.trajectory.extent(),
            "order {order}, D = 4: gap {gap:e}"
        );
        let direct = direct_cost(&problem, &iterative.trajectory);
        assert!((iterative.cost - direct).abs() <= 1e-6 * direct);
    }
}

/// `Riccati::response` with a problem's own references is its rollout, and it is affine: the
/// response to a sum of references and starts is the sum of the responses.
#[test]
fn response_is_the_rollout_and_linear() {
    let mut rng = TestRng::new(41);
    for order in 1..=5 {
        let problem = random_plan(&mut rng, order, 2, 150);
        let riccati = crate::Riccati::new(&problem).unwrap();
        let linear = problem.linear_terms();
        let own = riccati.response(&linear, problem.initial_state()).unwrap();
        let extent = own.extent();
        assert!(own.max_position_gap(&riccati.rollout()) <= 1e-12 * extent);

        let nx = problem.system().state_dim();
        let other: Vec<f64> = linear.iter().map(|_| rng.uniform(-1.0, 1.0)).collect();
        let start: Vec<f64> = (0..nx).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let sum_linear: Vec<f64> = linear.iter().zip(&other).map(|(a, b)| a + b).collect();
        let sum_start: Vec<f64> = problem
            .initial_state()
            .iter()
            .zip(&start)
            .map(|(a, b)| a + b)
            .collect();
        let total = riccati.response(&sum_linear, &sum_start).unwrap();
        let part = riccati.response(&other, &start).unwrap();
        for t in 0..problem.steps() {
            for (k, v) in total.state(t).iter().enumerate() {
                let expected = own.state(t)[k] + part.state(t)[k];
                assert!(
                    (v - expected).abs() <= 1e-9 * (1.0 + expected.abs()),
                    "order {order} step {t} component {k}: {v} vs {expected}"
                );
            }
        }
        assert!(matches!(
            riccati.response(&linear[1..], problem.initial_state()),
            Err(Error::DimensionMismatch { .. })
        ));
    }
}

/// `Riccati::responses` computes many responses at once, equal to the one-at-a-time ones.
#[test]
fn batched_responses_equal_single_ones() {
    let mut rng = TestRng::new(43);
    for order in [1, 3, 4] {
        let problem = random_plan(&mut rng, order, 2, 90);
        let riccati = crate::Riccati::new(&problem).unwrap();
        let (n, nx, k) = (problem.steps(), problem.system().state_dim(), 5);
        let linear: Vec<f64> = (0..n * nx * k).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let initial: Vec<f64> = (0..nx * k).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let all = riccati.responses(k, &linear, &initial).unwrap();
        for j in 0..k {
            let single_linear: Vec<f64> = (0..n * nx).map(|r| linear[r * k + j]).collect();
            let single_initial: Vec<f64> = (0..nx).map(|r| initial[r * k + j]).collect();
            let single = riccati.response(&single_linear, &single_initial).unwrap();
            for t in 0..n {
                for i in 0..2 {
                    let (a, b) = (all[(t * 2 + i) * k + j], single.position(t)[i]);
                    assert!(
                        (a - b).abs() <= 1e-10 * (1.0 + b.abs()),
                        "order {order} t {t}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
