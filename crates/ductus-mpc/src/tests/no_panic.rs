//! Property tests: whatever numbers a caller passes, building and solving returns a value or an
//! error, never a panic.

use proptest::prelude::*;

use crate::{
    Batch, ControlWeight, Discretization, EigenSampler, ExactSampler, GaussianTarget,
    Interpolation, Keypoint, LinearSystem, Matrix, MinimalIntervention, TrajectoryDistribution,
    seeded_rng, solve_iterative,
};

/// Floats that include the troublesome ones.
fn any_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0f64..10.0,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1e300),
        1 => Just(1e-300),
    ]
}

fn solve_everything(problem: &crate::Problem) {
    if let Ok(solution) = solve_iterative(problem) {
        let _ = problem.cost(&solution.trajectory);
    }
    if let Ok(sampler) = ExactSampler::new(problem, 1.0) {
        let _ = sampler.sample(&mut seeded_rng(0, &[]));
    }
    if problem.steps() <= 40
        && let Ok(batch) = Batch::new(problem)
        && let Ok(distribution) = TrajectoryDistribution::new(batch, 1.0)
    {
        let _ = EigenSampler::new(&distribution, 3);
        let _ = distribution.sample(&mut seeded_rng(1, &[]));
    }
}

/// Mostly sensible values, sometimes a troublesome one.
fn mostly(range: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![8 => range, 1 => any_float()]
}

/// A vector of mostly sensible floats whose length is drawn from `len`.
fn floats(
    len: impl Strategy<Value = usize>,
    range: std::ops::Range<f64>,
) -> impl Strategy<Value = Vec<f64>> {
    len.prop_flat_map(move |n| prop::collection::vec(mostly(range.clone()), n))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn minimal_intervention_never_panics(
        order in prop_oneof![8 => 1usize..7, 1 => 0usize..10],
        dim in prop_oneof![8 => 2usize..3, 1 => 0usize..4],
        dt in mostly(0.002..0.05),
        steps in prop_oneof![8 => 2usize..60, 1 => 0usize..2, 1 => Just(usize::MAX), 1 => Just(crate::MAX_STEPS + 1)],
        (means, durations) in (0usize..6).prop_flat_map(|m| (
            prop::collection::vec((mostly(-2.0..2.0), mostly(-2.0..2.0)), m),
            prop::option::of(floats(prop_oneof![4 => Just(m), 1 => 0usize..6], 0.1..3.0)),
        )),
        cov in (mostly(1e-4..1e-1), mostly(-0.005..0.005), mostly(1e-4..1e-1)),
        control in prop_oneof![
            mostly(1e-9..1e-3).prop_map(ControlWeight::Constant),
            mostly(0.001..3.0).prop_map(ControlWeight::MaxDisplacement),
        ],
        end in prop::option::of(mostly(1.0..1e8)),
    ) {
        let Ok(system) = LinearSystem::integrator_chain(order, dim, dt, Discretization::ZeroOrderHold) else { return Ok(()) };
        let targets: Vec<GaussianTarget> = means
            .iter()
            .filter_map(|&(x, y)| {
                let c = Matrix::from_rows(&[[cov.0, cov.1], [cov.1, cov.2]]).ok()?;
                GaussianTarget::new(vec![x, y], c).ok()
            })
            .collect();
        let mut plan = MinimalIntervention::new(targets).control(control).end_precision(end);
        if let Some(d) = durations {
            plan = plan.durations(d);
        }
        if let Ok(problem) = plan.problem(&system, steps) {
            solve_everything(&problem);
        }
    }

    #[test]
    fn interpolation_never_panics(
        order in 1usize..7,
        steps in 0usize..50,
        start in prop::option::of(floats(prop_oneof![4 => Just(2usize), 1 => 0usize..7], -2.0..2.0)),
        keys in prop::collection::vec(
            (1usize..60, floats(prop_oneof![2 => Just(2usize), 1 => Just(4usize), 1 => 0usize..7], -2.0..2.0)),
            0..5,
        ),
        lambda in mostly(1e-16..1e-3),
    ) {
        let system = LinearSystem::integrator_chain(order, 2, 0.01, Discretization::ForwardEuler).unwrap();
        let keypoints = start
            .map(|v| (0, v))
            .into_iter()
            .chain(keys)
            .map(|(s, v)| Keypoint::with_derivatives(s, v))
            .collect();
        if let Ok(problem) = Interpolation::new(keypoints).regularization(lambda).problem(&system, steps) {
            solve_everything(&problem);
        }
    }

    #[test]
    fn custom_systems_never_panic(
        (n, a, b, position_dim) in (0usize..5).prop_flat_map(|n| (
            Just(n),
            floats(prop_oneof![4 => Just(n * n), 1 => 0usize..17], -1.5..1.5),
            prop::collection::vec(mostly(-1.0..1.0), n),
            0usize..=n,
        )),
    ) {
        let (Ok(a), Ok(b)) = (Matrix::from_row_major(n, n, a), Matrix::from_row_major(n, 1, b)) else {
            return Ok(());
        };
        if let Ok(system) = LinearSystem::new(a, b, 0.01, position_dim) {
            let nx = system.state_dim();
            let problem = crate::Problem::builder(system.clone(), 20)
                .initial_state(vec![0.0; nx])
                .control_weight(Matrix::identity(system.control_dim()))
                .track(19, vec![1.0; nx], Matrix::identity(nx))
                .build();
            if let Ok(problem) = problem {
                solve_everything(&problem);
            }
        }
    }
}
