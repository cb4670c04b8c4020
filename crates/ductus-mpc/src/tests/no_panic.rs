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

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn minimal_intervention_never_panics(
        order in 0usize..10,
        dim in 0usize..4,
        dt in any_float(),
        steps in prop_oneof![0usize..60, Just(usize::MAX), Just(crate::MAX_STEPS + 1)],
        means in prop::collection::vec((any_float(), any_float()), 0..5),
        cov in (any_float(), any_float(), any_float()),
        durations in prop::option::of(prop::collection::vec(any_float(), 0..5)),
        control in prop_oneof![any_float().prop_map(ControlWeight::Constant), any_float().prop_map(ControlWeight::MaxDisplacement)],
        end in prop::option::of(any_float()),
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
        keys in prop::collection::vec((0usize..60, prop::collection::vec(any_float(), 0..7)), 0..5),
        lambda in any_float(),
    ) {
        let system = LinearSystem::integrator_chain(order, 2, 0.01, Discretization::ForwardEuler).unwrap();
        let keypoints = keys.into_iter().map(|(s, v)| Keypoint::with_derivatives(s, v)).collect();
        if let Ok(problem) = Interpolation::new(keypoints).regularization(lambda).problem(&system, steps) {
            solve_everything(&problem);
        }
    }

    #[test]
    fn custom_systems_never_panic(
        n in 0usize..4,
        a in prop::collection::vec(any_float(), 0..17),
        b in prop::collection::vec(any_float(), 0..9),
        position_dim in 0usize..4,
    ) {
        let (Ok(a), Ok(b)) = (Matrix::from_row_major(n, n, a), Matrix::from_row_major(n, 2.min(n.max(1)), b)) else {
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
