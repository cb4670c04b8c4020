//! Kinematic and geometric claims of [4.1] and [5]: bell-shaped speed, the effect of the
//! covariances [Fig. 3], and order-independent tracking with R from a maximum displacement [eq. 10].

use crate::{
    ControlWeight, Discretization, GaussianTarget, LinearSystem, Matrix, MinimalIntervention,
    Trajectory, solve_iterative,
};

fn chain(order: usize) -> LinearSystem {
    LinearSystem::integrator_chain(order, 2, 0.01, Discretization::ZeroOrderHold).unwrap()
}

fn iso(x: f64, y: f64, v: f64) -> GaussianTarget {
    GaussianTarget::isotropic(vec![x, y], v).unwrap()
}

/// Smallest distance from the path to `p`, and the path point where it occurs.
fn closest(path: &Trajectory, p: [f64; 2]) -> (f64, [f64; 2]) {
    path.positions()
        .map(|q| {
            (
                (ductus_maths::powi(q[0] - p[0], 2) + ductus_maths::powi(q[1] - p[1], 2)).sqrt(),
                [q[0], q[1]],
            )
        })
        .fold((f64::INFINITY, [0.0; 2]), |best, c| {
            if c.0 < best.0 { c } else { best }
        })
}

#[test]
fn a_single_stroke_has_a_bell_shaped_speed_profile() {
    let steps = 200;
    // A stroke of length 1.04 between targets of standard deviation 0.1, with d = 0.5.
    let plan = MinimalIntervention::new(vec![iso(0.0, 0.0, 1e-2), iso(1.0, 0.3, 1e-2)])
        .control(ControlWeight::MaxDisplacement(0.5));
    let mean = solve_iterative(&plan.problem(&chain(4), steps).unwrap())
        .unwrap()
        .trajectory;
    let speed = mean.speeds();
    let peak = speed.iter().cloned().fold(0.0, f64::max);
    assert_eq!(speed[0], 0.0, "starts at rest");
    assert!(
        speed[steps - 1] < 1e-3 * peak,
        "ends at rest: {} of {peak}",
        speed[steps - 1]
    );
    // One maximum: the profile rises, then falls (no interior local maximum above 0.1 % noise).
    let at = speed.iter().position(|&s| s == peak).unwrap();
    let rises = speed[..=at].windows(2).all(|w| w[1] >= w[0] - 1e-3 * peak);
    let falls = speed[at..].windows(2).all(|w| w[1] <= w[0] + 1e-3 * peak);
    assert!(rises && falls, "unimodal speed");
    assert!(
        (0.4..=0.6).contains(&(at as f64 / steps as f64)),
        "peak near the middle: step {at}"
    );
}

#[test]
fn smaller_covariance_passes_closer_to_the_target() {
    let middle = [1.0, 1.0];
    let distances: Vec<f64> = [1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4]
        .iter()
        .map(|&v| {
            let plan = MinimalIntervention::new(vec![
                iso(0.0, 0.0, 1e-4),
                iso(middle[0], middle[1], v),
                iso(2.0, 0.0, 1e-4),
            ])
            .control(ControlWeight::MaxDisplacement(0.1));
            let mean = solve_iterative(&plan.problem(&chain(4), 240).unwrap())
                .unwrap()
                .trajectory;
            closest(&mean, middle).0
        })
        .collect();
    assert!(
        distances.windows(2).all(|w| w[1] < w[0]),
        "monotone: {distances:?}"
    );
    assert!(
        distances[0] > 5.0 * distances[5],
        "and by a wide margin: {distances:?}"
    );
}

#[test]
fn an_elongated_covariance_lets_the_path_deviate_along_its_major_axis_only() {
    // The corner at (1, 1) is cut downwards (−y). A vertical ellipse lets the path deviate along
    // its major axis; a horizontal one holds it across its minor axis.
    let middle = [1.0, 1.0];
    let deviation = |cov: Matrix| {
        let target = GaussianTarget::new(middle.to_vec(), cov).unwrap();
        let plan = MinimalIntervention::new(vec![iso(0.0, 0.0, 1e-4), target, iso(2.0, 0.0, 1e-4)])
            .control(ControlWeight::MaxDisplacement(0.3));
        let mean = solve_iterative(&plan.problem(&chain(4), 240).unwrap())
            .unwrap()
            .trajectory;
        let p = closest(&mean, middle).1;
        [p[0] - middle[0], p[1] - middle[1]]
    };
    let (major, minor) = (0.6, 0.02);
    let vertical =
        deviation(crate::ellipse_covariance(std::f64::consts::FRAC_PI_2, major, minor).unwrap());
    let horizontal = deviation(crate::ellipse_covariance(0.0, major, minor).unwrap());
    let wide = deviation(Matrix::scaled_identity(
        2,
        ductus_maths::powi(major / 2.0, 2),
    ));
    // Vertical major axis: the corner is cut along y, and the path barely moves across (x).
    assert!(
        vertical[1].abs() > 10.0 * vertical[0].abs(),
        "vertical: {vertical:?}"
    );
    assert!(
        vertical[1].abs() > 0.5 * wide[1].abs(),
        "vertical {vertical:?} vs wide {wide:?}"
    );
    // Horizontal major axis: across it (y) the path stays within two minor standard deviations,
    // where an isotropic target as wide as the major axis lets it cut the corner freely.
    assert!(horizontal[1].abs() <= minor, "horizontal: {horizontal:?}");
    assert!(
        horizontal[1].abs() < 0.1 * wide[1].abs(),
        "horizontal {horizontal:?} vs wide {wide:?}"
    );
}

/// RMS distance between the pen and the mean of the target it follows, over all steps: the
/// tracking part of the cost [eq. 3] in length units.
fn tracking_error(plan: &MinimalIntervention, order: usize, steps: usize) -> f64 {
    let mean = solve_iterative(&plan.problem(&chain(order), steps).unwrap())
        .unwrap()
        .trajectory;
    let assignment = plan.assignment(steps).unwrap();
    let sum: f64 = (0..steps)
        .map(|t| {
            let (m, p) = (plan.targets()[assignment[t]].mean(), mean.position(t));
            ductus_maths::powi(m[0] - p[0], 2) + ductus_maths::powi(m[1] - p[1], 2)
        })
        .sum();
    (sum / steps as f64).sqrt()
}

fn spread(values: &[f64]) -> f64 {
    let (lo, hi) = values.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e), hi.max(e))
    });
    hi / lo
}

#[test]
fn tracking_with_r_from_displacement_is_similar_across_orders() {
    for (variance, d) in [(1e-3, 1.0), (1e-3, 0.3), (1e-2, 1.0), (1e-2, 0.3)] {
        let targets: Vec<_> = (0..5)
            .map(|i| iso(i as f64, (i % 2) as f64, variance))
            .collect();
        let plan =
            MinimalIntervention::new(targets.clone()).control(ControlWeight::MaxDisplacement(d));
        let errors: Vec<f64> = (2..=5)
            .map(|order| tracking_error(&plan, order, 300))
            .collect();
        assert!(
            spread(&errors) < 2.0,
            "variance {variance}, d = {d}: errors across orders 2–5 {errors:?}"
        );
        // The same constant r at every order does not compensate the order: a far wider spread.
        let r = crate::displacement_weight(d, 4, 2.99, 5).unwrap();
        let constant = MinimalIntervention::new(targets).control(ControlWeight::Constant(r));
        let errors: Vec<f64> = (2..=5)
            .map(|order| tracking_error(&constant, order, 300))
            .collect();
        assert!(spread(&errors) > 3.0, "constant r: {errors:?}");
    }
}
