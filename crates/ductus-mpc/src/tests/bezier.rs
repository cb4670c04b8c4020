//! Bézier mimicking [4.3, Fig. 6–8].

use super::common::TestRng;
use crate::{ControlWeight, CubicBezierPath, Discretization, LinearSystem, solve_iterative};

fn chain(order: usize) -> LinearSystem {
    LinearSystem::integrator_chain(order, 2, 0.01, Discretization::ZeroOrderHold).unwrap()
}

#[test]
fn order_2_with_bezier_velocities_reproduces_the_cubic() {
    let path = CubicBezierPath::new(2, vec![0.0, 0.0, 0.2, 1.0, 1.1, 1.2, 1.0, 0.1]).unwrap();
    let per_segment = 100;
    let problem = path
        .keypoints(&chain(2), per_segment)
        .unwrap()
        .problem(&chain(2), per_segment + 1)
        .unwrap();
    let mpc = solve_iterative(&problem).unwrap().trajectory;
    let size = mpc.extent();
    let worst = (0..=per_segment)
        .map(|t| {
            let b = path.eval(0, t as f64 / per_segment as f64);
            let p = mpc.position(t);
            (ductus_maths::powi(b[0] - p[0], 2) + ductus_maths::powi(b[1] - p[1], 2)).sqrt()
        })
        .fold(0.0, f64::max);
    assert!(worst <= 1e-3 * size, "gap {worst} of size {size}");
}

/// Largest change of acceleration from one step to the next, relative to the acceleration scale.
fn acceleration_jump(order: usize, path: &CubicBezierPath, per_segment: usize) -> f64 {
    let system = chain(order);
    let steps = path.segments() * per_segment + 1;
    let mean = solve_iterative(
        &path
            .keypoints(&system, per_segment)
            .unwrap()
            .problem(&system, steps)
            .unwrap(),
    )
    .unwrap()
    .trajectory;
    // Acceleration: the control for order 2 (piecewise constant), the third state block for order 3.
    let acc = |t: usize| -> [f64; 2] {
        if order == 2 {
            let u = mean.control(t.min(steps - 2));
            [u[0], u[1]]
        } else {
            let s = mean.state(t);
            [s[4], s[5]]
        }
    };
    let scale = (0..steps)
        .map(|t| ductus_maths::hypot(acc(t)[0], acc(t)[1]))
        .fold(0.0, f64::max);
    (1..steps - 1)
        .map(|t| {
            let (a, b) = (acc(t - 1), acc(t));
            ductus_maths::hypot(a[0] - b[0], a[1] - b[1])
        })
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn order_3_with_the_same_keypoints_has_continuous_acceleration() {
    // Two segments meeting with a common tangent but different curvature: the order-2 (Bézier)
    // solution's acceleration jumps at the join, the order-3 one's cannot.
    let path = CubicBezierPath::new(
        2,
        vec![
            0.0, 0.0, 0.0, 0.6, 0.4, 1.0, 1.0, 1.0, 1.6, 1.0, 2.0, 0.2, 2.0, -0.6,
        ],
    )
    .unwrap();
    let order2 = acceleration_jump(2, &path, 100);
    let order3 = acceleration_jump(3, &path, 100);
    assert!(
        order2 > 0.2,
        "order 2 acceleration jumps at the join: {order2}"
    );
    assert!(
        order3 < 0.05,
        "order 3 acceleration is continuous: {order3}"
    );
}

/// The largest turning angle (degrees) between successive chords of a polyline resampled at
/// `samples` equal arc-length steps: a corner shows its angle, a smooth curve about κ·h.
fn max_turning_degrees(points: &[[f64; 2]], samples: usize) -> f64 {
    let mut lengths = vec![0.0];
    for w in points.windows(2) {
        lengths.push(
            lengths.last().unwrap() + ductus_maths::hypot(w[1][0] - w[0][0], w[1][1] - w[0][1]),
        );
    }
    let total = *lengths.last().unwrap();
    let mut resampled = Vec::with_capacity(samples + 1);
    let mut k = 0;
    for i in 0..=samples {
        let s = total * i as f64 / samples as f64;
        while k + 2 < lengths.len() && lengths[k + 1] < s {
            k += 1;
        }
        let f = ((s - lengths[k]) / (lengths[k + 1] - lengths[k]).max(1e-300)).clamp(0.0, 1.0);
        resampled.push([
            points[k][0] + f * (points[k + 1][0] - points[k][0]),
            points[k][1] + f * (points[k + 1][1] - points[k][1]),
        ]);
    }
    resampled
        .windows(3)
        .map(|w| {
            let (a, b) = (
                [w[1][0] - w[0][0], w[1][1] - w[0][1]],
                [w[2][0] - w[1][0], w[2][1] - w[1][1]],
            );
            ductus_maths::atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
                .abs()
                .to_degrees()
        })
        .fold(0.0, f64::max)
}

fn polyline_length(points: &[[f64; 2]]) -> f64 {
    points
        .windows(2)
        .map(|w| ductus_maths::hypot(w[1][0] - w[0][0], w[1][1] - w[0][1]))
        .sum()
}

#[test]
fn displaced_control_points_keep_the_mpc_path_smooth_but_break_the_bezier() {
    // A letter-like piecewise cubic ("n" with an exit stroke), G1 at its joins.
    let base = CubicBezierPath::new(
        2,
        vec![
            0.0, 0.0, 0.0, 0.5, 0.0, 0.9, 0.2, 1.0, 0.4, 1.1, 0.6, 1.0, 0.6, 0.6, 0.6, 0.2, 0.6,
            0.0, 0.9, 0.0,
        ],
    )
    .unwrap();
    let mut rng = TestRng::new(8);
    for trial in 0..5 {
        let mut path = base.clone();
        for i in 1..path.len() {
            let p = path.point(i).to_vec();
            path.set_point(
                i,
                &[
                    p[0] + rng.uniform(-0.08, 0.08),
                    p[1] + rng.uniform(-0.08, 0.08),
                ],
            );
        }
        let bezier: Vec<[f64; 2]> = (0..path.segments())
            .flat_map(|s| (0..200).map(move |k| (s, k as f64 / 200.0)))
            .map(|(s, tau)| {
                let p = path.eval(s, tau);
                [p[0], p[1]]
            })
            .chain(std::iter::once({
                let p = path.point(path.len() - 1);
                [p[0], p[1]]
            }))
            .collect();
        let system = chain(4);
        // Gaussians of standard deviation 0.05 on the curve and 0.2 off it, R from d = 0.002:
        // the smoothing regime of Fig. 7–8 (with a much larger d the pen stops on every target).
        let plan = path
            .gaussians(0.05, 0.2)
            .unwrap()
            .control(ControlWeight::MaxDisplacement(0.002));
        let mean = solve_iterative(&plan.problem(&system, 300).unwrap())
            .unwrap()
            .trajectory;
        let mpc: Vec<[f64; 2]> = mean.positions().map(|p| [p[0], p[1]]).collect();
        // The Bézier's corners: the angle between the tangents where segments meet. The MPC path's
        // smoothness: a smooth curve turns by κ·h per arc-length step h, so halving h halves the
        // largest turn (a corner would keep its angle).
        let corner = (1..path.segments())
            .map(|j| {
                let (a, b) = (path.derivative(j - 1, 1.0), path.derivative(j, 0.0));
                ductus_maths::atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
                    .abs()
                    .to_degrees()
            })
            .fold(0.0, f64::max);
        let (m1, m2) = (
            max_turning_degrees(&mpc, 400),
            max_turning_degrees(&mpc, 800),
        );
        assert!(
            corner > 10.0,
            "trial {trial}: the displaced Bézier has corners ({corner:.1}°)"
        );
        assert!(
            m1 < 5.0 || m2 < 0.6 * m1,
            "trial {trial}: the MPC path keeps continuous tangents ({m1:.1}°, {m2:.1}°)"
        );
        // And it still draws the letter: most of the curve's length, ending near its last point.
        let (lb, lm) = (polyline_length(&bezier), polyline_length(&mpc));
        assert!(
            lm > 0.6 * lb,
            "trial {trial}: MPC length {lm} vs Bézier {lb}"
        );
        let (end, last) = (mpc[mpc.len() - 1], bezier[bezier.len() - 1]);
        assert!(
            ductus_maths::hypot(end[0] - last[0], end[1] - last[1]) < 0.15,
            "trial {trial}: ends at {end:?}, not {last:?}"
        );
    }
}
