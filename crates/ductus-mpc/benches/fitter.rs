//! Criterion benchmark of the plan fitter's pattern in ductus-plan: thousands of small problems,
//! each built, run through one backward pass and asked for the responses of a block of columns.
//!
//! The problem: an integrator chain of order 4 in the plane (nx = 8, nu = 2), dt = 5 ms, 80 steps,
//! 8 targets with position-only (rank-2) precisions on a fractional schedule (a step where one
//! target hands over to the next carries both, weighted by the share of the step each covers), a
//! rest term on every derivative at the last step, and `R` from eq. 10. The responses take
//! k = 16 columns: one per coordinate of each target, as the least-squares design matrix of the
//! fitter.
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use criterion::{Criterion, criterion_group, criterion_main};
use ductus_mpc::{
    DEFAULT_END_PRECISION, Discretization, LinearSystem, Matrix, Piece, Problem, Riccati,
    displacement_weight, schedule,
};
use std::hint::black_box;

const ORDER: usize = 4;
const DT: f64 = 0.005;
const TARGETS: usize = 8;
const COLUMNS: usize = 2 * TARGETS;

/// The inputs of one fitter problem (everything but the problem itself).
struct Case {
    system: LinearSystem,
    steps: usize,
    means: Vec<[f64; 2]>,
    precisions: Vec<[f64; 4]>,
    pieces: Vec<Piece>,
    control_weight: f64,
    linear: Vec<f64>,
    start: Vec<f64>,
}

fn case() -> Case {
    let system =
        LinearSystem::integrator_chain(ORDER, 2, DT, Discretization::ZeroOrderHold).unwrap();
    let nx = system.state_dim();
    // 79 steps of 5 ms, split unevenly so that most hand-overs fall inside a step.
    let shares = [0.9, 1.3, 0.7, 1.1, 1.0, 1.4, 0.6, 1.0];
    let total: f64 = shares.iter().sum();
    let durations: Vec<f64> = shares.iter().map(|s| s / total * 79.0 * DT).collect();
    let (steps, pieces) = schedule(&durations, DT);
    assert_eq!(steps, 80);
    let means: Vec<[f64; 2]> = (0..TARGETS)
        .map(|i| {
            let a = i as f64 * 0.8;
            [
                0.1 * i as f64 + 0.2 * ductus_maths::cos(a),
                0.3 * ductus_maths::sin(a),
            ]
        })
        .collect();
    // Σ⁻¹ of an ellipse with standard deviations 0.02 and 0.05 em turned by θ.
    let precisions: Vec<[f64; 4]> = (0..TARGETS)
        .map(|i| {
            let theta = 0.4 * i as f64;
            let (c, s) = (ductus_maths::cos(theta), ductus_maths::sin(theta));
            let (a, b) = (
                1.0 / ductus_maths::powi(0.02f64, 2),
                1.0 / ductus_maths::powi(0.05f64, 2),
            );
            let xy = (a - b) * c * s;
            [a * c * c + b * s * s, xy, xy, a * s * s + b * c * c]
        })
        .collect();
    let control_weight = displacement_weight(0.05, ORDER, 79.0 * DT, TARGETS).unwrap();
    let mut linear = vec![0.0; steps * nx * COLUMNS];
    for piece in &pieces {
        let q = precisions[piece.target];
        for d in 0..2 {
            let column = 2 * piece.target + d;
            for t in piece.steps.clone() {
                linear[(t * nx) * COLUMNS + column] += piece.weight * q[d];
                linear[(t * nx + 1) * COLUMNS + column] += piece.weight * q[2 + d];
            }
        }
    }
    let mut start = vec![0.0; nx * COLUMNS];
    start[0] = 1.0;
    start[COLUMNS + 1] = 1.0;
    Case {
        system,
        steps,
        means,
        precisions,
        pieces,
        control_weight,
        linear,
        start,
    }
}

fn build(case: &Case) -> Problem {
    let nx = case.system.state_dim();
    let mut builder = Problem::builder(case.system.clone(), case.steps);
    for piece in &case.pieces {
        let mut reference = vec![0.0; nx];
        reference[..2].copy_from_slice(&case.means[piece.target]);
        let p = case.precisions[piece.target];
        let mut q = Matrix::zeros(nx, nx);
        q.set(0, 0, p[0]);
        q.set(0, 1, p[1]);
        q.set(1, 0, p[2]);
        q.set(1, 1, p[3]);
        let q = if piece.weight == 1.0 {
            q
        } else {
            q.scaled(piece.weight)
        };
        builder = builder.track_steps(piece.steps.clone(), reference, q);
    }
    let end: Vec<f64> = (0..nx)
        .map(|k| if k < 2 { 0.0 } else { DEFAULT_END_PRECISION })
        .collect();
    builder
        .track(case.steps - 1, vec![0.0; nx], Matrix::diagonal(&end))
        .control_weight(Matrix::scaled_identity(2, case.control_weight))
        .initial_state(vec![0.0; nx])
        .build()
        .unwrap()
}

fn fitter(c: &mut Criterion) {
    let case = case();
    let mut group = c.benchmark_group("fitter");
    group.bench_function("order4-80-k16", |b| {
        b.iter(|| {
            let problem = build(black_box(&case));
            let riccati = Riccati::new(&problem).unwrap();
            riccati
                .responses(COLUMNS, black_box(&case.linear), black_box(&case.start))
                .unwrap()
        })
    });
    // The three parts on their own, to tell where the time goes.
    group.bench_function("build", |b| b.iter(|| build(black_box(&case))));
    let problem = build(&case);
    group.bench_function("riccati", |b| {
        b.iter(|| Riccati::new(black_box(&problem)).unwrap())
    });
    let riccati = Riccati::new(&problem).unwrap();
    group.bench_function("responses-k16", |b| {
        b.iter(|| {
            riccati
                .responses(COLUMNS, black_box(&case.linear), black_box(&case.start))
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, fitter);
criterion_main!(benches);
