//! The samplers against the batch distribution [4.1.1, App. C].

use crate::{
    Batch, Discretization, EigenSampler, ExactSampler, GaussianTarget, LinearSystem,
    MinimalIntervention, Problem, Trajectory, TrajectoryDistribution, seeded_rng,
};

fn small_problem() -> Problem {
    let system = LinearSystem::integrator_chain(3, 2, 0.02, Discretization::ZeroOrderHold).unwrap();
    let targets = [[0.0, 0.0], [0.5, 0.8], [1.0, 0.1]]
        .iter()
        .map(|m| GaussianTarget::isotropic(m.to_vec(), 1e-3).unwrap())
        .collect();
    MinimalIntervention::new(targets)
        .control(crate::ControlWeight::MaxDisplacement(0.05))
        .problem(&system, 30)
        .unwrap()
}

/// The positions of a trajectory, step after step.
fn flat(t: &Trajectory) -> Vec<f64> {
    t.positions().flatten().copied().collect()
}

/// Empirical mean and covariance of position samples (each `N·D` long).
fn moments(samples: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let (n, m) = (samples.len() as f64, samples[0].len());
    let mut mean = vec![0.0; m];
    for s in samples {
        mean.iter_mut().zip(s).for_each(|(a, b)| *a += b / n);
    }
    let mut cov = vec![0.0; m * m];
    for s in samples {
        for i in 0..m {
            let di = s[i] - mean[i];
            for j in 0..m {
                cov[i * m + j] += di * (s[j] - mean[j]) / (n - 1.0);
            }
        }
    }
    (mean, cov)
}

/// Every empirical moment within 5 standard errors of the exact one: for the mean √(Σᵢᵢ/n), for
/// a covariance entry √((ΣᵢᵢΣⱼⱼ + Σᵢⱼ²)/n) (Gaussian fourth moments).
fn assert_matches(name: &str, samples: &[Vec<f64>], mean: &[f64], cov: &crate::Matrix) {
    let n = samples.len() as f64;
    let m = mean.len();
    let (emp_mean, emp_cov) = moments(samples);
    for i in 0..m {
        let se = (cov.get(i, i) / n).sqrt();
        assert!(
            (emp_mean[i] - mean[i]).abs() <= 5.0 * se + 1e-12,
            "{name}: mean {i}: {} vs {}",
            emp_mean[i],
            mean[i]
        );
        for j in 0..m {
            let se =
                ((cov.get(i, i) * cov.get(j, j) + ductus_maths::powi(cov.get(i, j), 2)) / n).sqrt();
            let (e, x) = (emp_cov[i * m + j], cov.get(i, j));
            assert!(
                (e - x).abs() <= 5.0 * se + 1e-15,
                "{name}: covariance ({i}, {j}): {e} vs {x} (se {se})"
            );
        }
    }
}

#[test]
fn exact_sampler_draws_the_batch_distribution() {
    let problem = small_problem();
    let distribution = TrajectoryDistribution::new(Batch::new(&problem).unwrap(), 1.0).unwrap();
    let sampler = ExactSampler::new(&problem, 1.0).unwrap();
    let (a, b) = (sampler.sigma(), distribution.sigma());
    assert!((a - b).abs() <= 1e-6 * b, "same σ: {a} vs {b}");
    let mean: Vec<f64> = distribution.mean().positions().flatten().copied().collect();
    let cov = distribution.position_covariance();
    let draws = 20_000;
    let mut rng = seeded_rng(3, &[]);
    let exact: Vec<Vec<f64>> = (0..draws)
        .map(|_| flat(&sampler.sample(&mut rng)))
        .collect();
    assert_matches("exact O(N)", &exact, &mean, &cov);
    let batch: Vec<Vec<f64>> = (0..draws)
        .map(|_| flat(&distribution.sample(&mut rng)))
        .collect();
    assert_matches("batch O(N²)", &batch, &mean, &cov);
    // And the test has teeth: a sampler with twice the variance fails it.
    let wide =
        ExactSampler::from_riccati(sampler.riccati().clone(), 2.0 * sampler.sigma()).unwrap();
    let wide: Vec<Vec<f64>> = (0..5_000).map(|_| flat(&wide.sample(&mut rng))).collect();
    assert!(std::panic::catch_unwind(|| assert_matches("wide", &wide, &mean, &cov)).is_err());
}

#[test]
fn exact_samples_are_reproducible_from_their_seed() {
    let sampler = ExactSampler::new(&small_problem(), 1.0).unwrap();
    let a = sampler.sample(&mut seeded_rng(9, &[1, 2]));
    let b = sampler.sample(&mut seeded_rng(9, &[1, 2]));
    let c = sampler.sample(&mut seeded_rng(9, &[1, 3]));
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn eigen_sampler_uses_the_top_eigenpairs_of_the_position_covariance() {
    let problem = small_problem();
    let distribution = TrajectoryDistribution::new(Batch::new(&problem).unwrap(), 1.0).unwrap();
    let k = 9;
    let sampler = EigenSampler::new(&distribution, k).unwrap();
    // Lanczos against faer's dense eigensolver of the explicit covariance.
    let cov = distribution.position_covariance();
    let m = cov.rows();
    let dense = faer::Mat::<f64>::from_fn(m, m, |i, j| cov.get(i, j));
    let values = dense.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    for (i, &lambda) in sampler.eigenvalues().iter().enumerate() {
        let expected = values[m - 1 - i];
        assert!(
            (lambda - expected).abs() <= 1e-8 * values[m - 1],
            "eigenvalue {i}: {lambda} vs {expected}"
        );
        let v = sampler.eigenvector(i);
        let cv = cov.mul_vec(v);
        let residual: f64 = cv
            .iter()
            .zip(v)
            .map(|(a, b)| ductus_maths::powi(a - lambda * b, 2))
            .sum::<f64>()
            .sqrt();
        assert!(
            residual <= 1e-7 * values[m - 1],
            "eigenvector {i}: residual {residual}"
        );
    }
    // Samples lie in the span of the k eigenvectors, with their variances.
    let mut rng = seeded_rng(4, &[]);
    let draws = 10_000;
    let mut along = vec![0.0; k];
    for _ in 0..draws {
        let x = sampler.sample(&mut rng);
        let mut d: Vec<f64> = x.iter().zip(sampler.mean()).map(|(a, b)| a - b).collect();
        let norm: f64 = d.iter().map(|v| v * v).sum::<f64>().sqrt();
        for (i, a) in along.iter_mut().enumerate() {
            let v = sampler.eigenvector(i);
            let c: f64 = d.iter().zip(v).map(|(a, b)| a * b).sum();
            *a += c * c / draws as f64;
            d.iter_mut().zip(v).for_each(|(a, b)| *a -= c * b);
        }
        let rest: f64 = d.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(
            rest <= 1e-9 * norm.max(1e-300),
            "a sample leaves the span: {rest} of {norm}"
        );
    }
    for (i, (&a, &lambda)) in along.iter().zip(sampler.eigenvalues()).enumerate() {
        // Variance of a variance estimate: 2λ²/n.
        let se = lambda * (2.0 / draws as f64).sqrt();
        assert!(
            (a - lambda).abs() <= 5.0 * se,
            "variance along eigenvector {i}: {a} vs {lambda}"
        );
    }
    assert!(EigenSampler::new(&distribution, 0).is_err());
    assert!(EigenSampler::new(&distribution, m + 1).is_err());
}

/// The feed-forward of a problem's own references samples what the exact sampler does (same
/// stream, same draws up to the rounding of the recomputed offsets); for moved references it is the optimum of the moved problem.
#[test]
fn feedforward_samples_are_the_exact_samples_of_the_moved_problem() {
    let problem = small_problem();
    let sampler = ExactSampler::new(&problem, 1.0).unwrap();
    let riccati = sampler.riccati();
    let own = riccati
        .feedforward(&problem.linear_terms(), problem.initial_state())
        .unwrap();
    let drawn = riccati
        .sample_feedforward(&own, sampler.sigma(), &mut seeded_rng(4, &[7]))
        .unwrap();
    let exact = sampler.sample(&mut seeded_rng(4, &[7]));
    assert!(drawn.max_position_gap(&exact) <= 1e-12);
    assert!(drawn.max_position_gap(sampler.mean()) >= 1e-3);
    let mean = riccati
        .sample_feedforward(&own, 0.0, &mut seeded_rng(4, &[7]))
        .unwrap();
    assert!(mean.max_position_gap(sampler.mean()) <= 1e-12);

    // Targets moved by (0.2, −0.1): the feed-forward of the moved references, through the old
    // gains, is the optimum of the moved problem solved from scratch.
    let system = problem.system().clone();
    let moved = [[0.2, -0.1], [0.7, 0.7], [1.2, 0.0]]
        .iter()
        .map(|m| GaussianTarget::isotropic(m.to_vec(), 1e-3).unwrap())
        .collect();
    let moved = MinimalIntervention::new(moved)
        .control(crate::ControlWeight::MaxDisplacement(0.05))
        .problem(&system, 30)
        .unwrap();
    let feedforward = riccati
        .feedforward(&moved.linear_terms(), moved.initial_state())
        .unwrap();
    let through_old = riccati
        .sample_feedforward(&feedforward, 0.0, &mut seeded_rng(0, &[]))
        .unwrap();
    let fresh = crate::Riccati::new(&moved).unwrap().rollout();
    assert!(through_old.max_position_gap(&fresh) <= 1e-10);
    assert!(through_old.max_position_gap(sampler.mean()) >= 0.1);

    // A feed-forward of another length, a negative σ: errors.
    let short = crate::Riccati::new(
        &MinimalIntervention::new(vec![
            GaussianTarget::isotropic(vec![0.0, 0.0], 1e-3).unwrap(),
        ])
        .problem(&system, 10)
        .unwrap(),
    )
    .unwrap();
    let mut rng = seeded_rng(0, &[]);
    assert!(
        short
            .sample_feedforward(&feedforward, 0.0, &mut rng)
            .is_err()
    );
    assert!(
        riccati
            .sample_feedforward(&feedforward, -1.0, &mut rng)
            .is_err()
    );
}
