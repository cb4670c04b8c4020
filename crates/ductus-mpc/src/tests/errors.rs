//! Every bad input of the list returns its error (more cases sit beside each type).

use crate::{
    Batch, Discretization, Error, GaussianTarget, Interpolation, Keypoint, LinearSystem,
    MAX_BATCH_UNKNOWNS, Matrix, MinimalIntervention, Problem, TrajectoryDistribution, reference,
};

#[test]
fn bad_inputs_return_errors() {
    let system = LinearSystem::integrator_chain(3, 2, 0.01, Discretization::ZeroOrderHold).unwrap();
    // No targets.
    assert!(matches!(
        MinimalIntervention::new(vec![]).problem(&system, 10),
        Err(Error::NoTargets { .. })
    ));
    assert!(matches!(
        Interpolation::new(vec![]).problem(&system, 10),
        Err(Error::NoTargets { .. })
    ));
    // N < 2.
    assert!(matches!(
        reference::reference_problem(4, 1),
        Err(Error::TooFewSteps { .. })
    ));
    // Order 0 or above the maximum.
    assert!(matches!(
        reference::reference_problem(0, 10),
        Err(Error::InvalidOrder { .. })
    ));
    assert!(matches!(
        reference::reference_problem(9, 10),
        Err(Error::InvalidOrder { .. })
    ));
    // Covariances that are not symmetric positive definite.
    let indefinite = Matrix::from_rows(&[[1.0, 2.0], [2.0, 1.0]]).unwrap();
    assert!(matches!(
        GaussianTarget::new(vec![0.0, 0.0], indefinite),
        Err(Error::NotPositiveDefinite { .. })
    ));
    let asymmetric = Matrix::from_rows(&[[1.0, 0.5], [0.0, 1.0]]).unwrap();
    assert!(matches!(
        GaussianTarget::new(vec![0.0, 0.0], asymmetric),
        Err(Error::NotPositiveDefinite { .. })
    ));
    assert!(GaussianTarget::isotropic(vec![0.0, 0.0], 0.0).is_err());
    // NaN and infinity anywhere.
    assert!(matches!(
        GaussianTarget::isotropic(vec![f64::NAN, 0.0], 1.0),
        Err(Error::NotFinite { .. })
    ));
    let nan_cov = Matrix::from_rows(&[[1.0, f64::NAN], [f64::NAN, 1.0]]).unwrap();
    assert!(matches!(
        GaussianTarget::new(vec![0.0, 0.0], nan_cov),
        Err(Error::NotFinite { .. })
    ));
    let key = Interpolation::new(vec![
        Keypoint::position(0, vec![0.0, 0.0]),
        Keypoint::position(5, vec![f64::INFINITY, 0.0]),
    ]);
    assert!(matches!(
        key.problem(&system, 10),
        Err(Error::NotFinite { .. })
    ));
    // Dimension mismatches.
    let wrong = GaussianTarget::isotropic(vec![0.0; 3], 1.0).unwrap();
    assert!(matches!(
        MinimalIntervention::new(vec![wrong]).problem(&system, 10),
        Err(Error::DimensionMismatch { .. })
    ));
    let key = Interpolation::new(vec![Keypoint::position(0, vec![0.0; 3])]);
    assert!(matches!(
        key.problem(&system, 10),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        Problem::builder(system.clone(), 10)
            .initial_state(vec![0.0; 5])
            .control_weight(Matrix::identity(2))
            .build(),
        Err(Error::DimensionMismatch { .. })
    ));
    // Steps over a named limit.
    assert!(matches!(
        reference::reference_problem(2, crate::MAX_STEPS + 1),
        Err(Error::TooManySteps { .. })
    ));
    let long = reference::reference_problem(2, MAX_BATCH_UNKNOWNS / 2 + 2).unwrap();
    assert!(matches!(
        Batch::new(&long),
        Err(Error::TooManySteps {
            solver: "batch",
            ..
        })
    ));
    // A keypoint outside the horizon, a negative variability.
    let key = Interpolation::new(vec![
        Keypoint::position(0, vec![0.0; 2]),
        Keypoint::position(10, vec![0.0; 2]),
    ]);
    assert!(matches!(
        key.problem(&system, 10),
        Err(Error::StepOutOfRange { .. })
    ));
    let batch = Batch::new(&reference::reference_problem(2, 20).unwrap()).unwrap();
    assert!(TrajectoryDistribution::new(batch.clone(), -1.0).is_err());
    assert!(TrajectoryDistribution::new(batch, f64::NAN).is_err());
}
