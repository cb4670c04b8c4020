//! Interpolation [4.2] against the closed forms of minimum-jerk movement (Flash & Hogan, 1985).

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::{Discretization, Interpolation, Keypoint, LinearSystem, solve_iterative};

/// The minimum-jerk path through a via-point `pv` at time `t1`, from `p0` to `pf` in time `t`, at
/// rest at both ends: two quintics joined with continuous velocity, acceleration, jerk and snap
/// (the Euler–Lagrange solution; the 5th derivative jumps at the via-point). Returns, per
/// dimension, the coefficients `[a0..a5]` on `[0, t1]` and `[b0..b5]` in `(t − t1)` on `[t1, t]`.
fn via_point_quintics(p0: f64, pv: f64, pf: f64, t1: f64, t: f64) -> ([f64; 6], [f64; 6]) {
    // Unknowns a3 a4 a5 b1 b2 b3 b4 b5 (a0 = p0, a1 = a2 = 0, b0 = pv).
    let t2 = t - t1;
    let mut m = Mat::<f64>::zeros(8, 8);
    let mut r = Mat::<f64>::zeros(8, 1);
    // x1(t1) = pv
    m[(0, 0)] = ductus_maths::powi(t1, 3);
    m[(0, 1)] = ductus_maths::powi(t1, 4);
    m[(0, 2)] = ductus_maths::powi(t1, 5);
    r[(0, 0)] = pv - p0;
    // Derivatives 1..4 of x1 at t1 equal those of x2 at 0: k! b_k.
    let falling = |n: i32, k: i32| (0..k).map(|j| (n - j) as f64).product::<f64>();
    for (row, k) in (1..=4).enumerate() {
        for (col, n) in (3..=5).enumerate() {
            if n >= k {
                m[(row + 1, col)] = falling(n, k) * ductus_maths::powi(t1, n - k);
            }
        }
        m[(row + 1, 3 + (k as usize - 1))] = -falling(k, k);
    }
    // x2(T) = pf, x2'(T) = 0, x2''(T) = 0.
    for (row, k) in (0..=2).enumerate() {
        for n in 1..=5 {
            if n >= k {
                m[(5 + row, 3 + (n as usize - 1))] = falling(n, k) * ductus_maths::powi(t2, n - k);
            }
        }
    }
    r[(5, 0)] = pf - pv;
    let x = m.partial_piv_lu().solve(&r);
    let a = [p0, 0.0, 0.0, x[(0, 0)], x[(1, 0)], x[(2, 0)]];
    let b = [pv, x[(3, 0)], x[(4, 0)], x[(5, 0)], x[(6, 0)], x[(7, 0)]];
    (a, b)
}

fn eval_poly(c: &[f64; 6], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &v| acc * t + v)
}

/// ∫ (x''')² of a quintic over `[0, len]` (Simpson, 2000 intervals: exact to 1e-12 for this degree).
fn jerk_cost(c: &[f64; 6], len: f64) -> f64 {
    let jerk = |t: f64| 6.0 * c[3] + 24.0 * c[4] * t + 60.0 * c[5] * t * t;
    let n = 2000;
    let h = len / n as f64;
    (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * ductus_maths::powi(jerk(i as f64 * h), 2)
        })
        .sum::<f64>()
        * h
        / 3.0
}

/// Total jerk cost in the plane for a via time `t1`.
fn plane_cost(p0: [f64; 2], pv: [f64; 2], pf: [f64; 2], t1: f64, t: f64) -> f64 {
    (0..2)
        .map(|k| {
            let (a, b) = via_point_quintics(p0[k], pv[k], pf[k], t1, t);
            jerk_cost(&a, t1) + jerk_cost(&b, t - t1)
        })
        .sum()
}

#[test]
fn order_3_through_a_via_point_is_flash_hogan_minimum_jerk() {
    let (p0, pv, pf) = ([0.0, 0.0], [0.3, 0.8], [1.0, 0.1]);
    let (steps, dt) = (301, 0.01);
    let t = (steps - 1) as f64 * dt;
    // The via-point time that minimises the jerk cost (Flash & Hogan find it as a root of a degree-9
    // polynomial; golden-section search on the cost gives the same minimum).
    let (mut lo, mut hi) = (0.05 * t, 0.95 * t);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if plane_cost(p0, pv, pf, a, t) < plane_cost(p0, pv, pf, b, t) {
            hi = b
        } else {
            lo = a
        }
    }
    let via_step = ((lo + hi) / 2.0 / dt).round() as usize;
    let t1 = via_step as f64 * dt;

    let system = LinearSystem::integrator_chain(3, 2, dt, Discretization::ZeroOrderHold).unwrap();
    let problem = Interpolation::new(vec![
        Keypoint::position(0, p0.to_vec()),
        Keypoint::position(via_step, pv.to_vec()),
        Keypoint::position(steps - 1, pf.to_vec()),
    ])
    .problem(&system, steps)
    .unwrap();
    let mpc = solve_iterative(&problem).unwrap().trajectory;
    let polys: Vec<_> = (0..2)
        .map(|k| via_point_quintics(p0[k], pv[k], pf[k], t1, t))
        .collect();
    let mut worst: f64 = 0.0;
    for step in 0..steps {
        let time = step as f64 * dt;
        let p = mpc.position(step);
        let d: f64 = (0..2)
            .map(|k| {
                let (a, b) = &polys[k];
                let x = if time <= t1 {
                    eval_poly(a, time)
                } else {
                    eval_poly(b, time - t1)
                };
                ductus_maths::powi(x - p[k], 2)
            })
            .sum::<f64>()
            .sqrt();
        worst = worst.max(d);
    }
    let extent = mpc.extent();
    assert!(
        worst <= 0.01 * extent,
        "gap {worst} of extent {extent} (via at {t1} s of {t} s)"
    );
}

#[test]
fn order_3_point_to_point_is_the_minimum_jerk_quintic() {
    let (steps, dt) = (201, 0.005);
    let (p0, pf) = ([0.2, -0.1], [1.2, 0.6]);
    let system = LinearSystem::integrator_chain(3, 2, dt, Discretization::ZeroOrderHold).unwrap();
    let problem = Interpolation::new(vec![
        Keypoint::position(0, p0.to_vec()),
        Keypoint::position(steps - 1, pf.to_vec()),
    ])
    .problem(&system, steps)
    .unwrap();
    let mpc = solve_iterative(&problem).unwrap().trajectory;
    let extent = mpc.extent();
    let mut worst: f64 = 0.0;
    for step in 0..steps {
        let tau = step as f64 / (steps - 1) as f64;
        let s = 10.0 * ductus_maths::powi(tau, 3) - 15.0 * ductus_maths::powi(tau, 4)
            + 6.0 * ductus_maths::powi(tau, 5);
        let p = mpc.position(step);
        let d = (ductus_maths::powi(p0[0] + (pf[0] - p0[0]) * s - p[0], 2)
            + ductus_maths::powi(p0[1] + (pf[1] - p0[1]) * s - p[1], 2))
        .sqrt();
        worst = worst.max(d);
    }
    assert!(worst <= 0.01 * extent, "gap {worst} of extent {extent}");
    // The discrete optimum converges to the continuous one: far inside the 1 % asked for.
    assert!(worst <= 1e-3 * extent, "gap {worst} of extent {extent}");
}
