//! Criterion benchmarks of the solvers and samplers on the reference problem
//! (`ductus_mpc::reference`), for N ∈ {50 … 3200} and orders 2–6 in the plane.
//!
//! `DUCTUS_BENCH_FULL=1` runs the whole grid; by default the batch cases stop at N = 800 (one
//! batch solve at N = 3200 takes seconds).
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ductus_mpc::reference::reference_problem;
use ductus_mpc::{Batch, EigenSampler, ExactSampler, Riccati, TrajectoryDistribution, seeded_rng};

const STEPS: [usize; 7] = [50, 100, 200, 400, 800, 1600, 3200];
const ORDERS: [usize; 5] = [2, 3, 4, 5, 6];

fn batch_limit() -> usize {
    if std::env::var_os("DUCTUS_BENCH_FULL").is_some() {
        3200
    } else {
        800
    }
}

fn iterative(c: &mut Criterion) {
    let mut group = c.benchmark_group("iterative");
    for order in ORDERS {
        for steps in STEPS {
            let problem = reference_problem(order, steps).unwrap();
            group.bench_with_input(
                BenchmarkId::new(format!("order{order}"), steps),
                &problem,
                |b, p| b.iter(|| Riccati::new(black_box(p)).unwrap().rollout()),
            );
        }
    }
    group.finish();
}

fn exact_sample(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact-sample");
    for order in ORDERS {
        for steps in STEPS {
            let sampler =
                ExactSampler::new(&reference_problem(order, steps).unwrap(), 1.0).unwrap();
            let mut out = sampler.mean().clone();
            let mut rng = seeded_rng(1, &[]);
            group.bench_function(BenchmarkId::new(format!("order{order}"), steps), |b| {
                b.iter(|| sampler.sample_into(&mut rng, black_box(&mut out)))
            });
        }
    }
    group.finish();
}

fn batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("batch");
    group.sample_size(10);
    for order in ORDERS {
        for steps in STEPS.into_iter().filter(|&n| n <= batch_limit()) {
            let problem = reference_problem(order, steps).unwrap();
            group.bench_with_input(
                BenchmarkId::new(format!("order{order}"), steps),
                &problem,
                |b, p| {
                    b.iter(|| {
                        TrajectoryDistribution::new(Batch::new(black_box(p)).unwrap(), 1.0).unwrap()
                    })
                },
            );
        }
    }
    group.finish();
}

fn eigen_sample(c: &mut Criterion) {
    let mut group = c.benchmark_group("eigen-sample");
    for order in ORDERS {
        for steps in STEPS.into_iter().filter(|&n| n <= batch_limit()) {
            let problem = reference_problem(order, steps).unwrap();
            let distribution =
                TrajectoryDistribution::new(Batch::new(&problem).unwrap(), 1.0).unwrap();
            let sampler = match EigenSampler::new(&distribution, 9) {
                Ok(sampler) => sampler,
                Err(e) => {
                    eprintln!("eigen-sample/order{order}/{steps} left out: {e}");
                    continue;
                }
            };
            let mut out = sampler.mean().to_vec();
            let mut rng = seeded_rng(2, &[]);
            group.bench_function(BenchmarkId::new(format!("order{order}"), steps), |b| {
                b.iter(|| sampler.sample_into(&mut rng, black_box(&mut out)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, iterative, exact_sample, batch, eigen_sample);
criterion_main!(benches);
