//! Fitting and solving never panic: random and degenerate strokes give a plan or an error.

use ductus_font::{PenStroke, StrokeKind};
use kurbo::{BezPath, Point, Vec2};
use proptest::prelude::*;

use crate::{FitOptions, fit_stroke};

fn stroke(points: &[(f64, f64)], closed: bool) -> PenStroke {
    let mut path = BezPath::new();
    for (i, &(x, y)) in points.iter().enumerate() {
        if i == 0 {
            path.move_to((x, y));
        } else {
            path.line_to((x, y));
        }
    }
    if closed && !points.is_empty() {
        path.close_path();
    }
    let first = points
        .first()
        .map_or(Point::ZERO, |&(x, y)| Point::new(x, y));
    let last = points
        .last()
        .map_or(Point::ZERO, |&(x, y)| Point::new(x, y));
    PenStroke {
        path,
        kind: StrokeKind::Main,
        entry: first,
        entry_tangent: Vec2::new(1.0, 0.0),
        exit: last,
        exit_tangent: Vec2::new(1.0, 0.0),
        width: None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    /// Random polylines from a dot to several em, in any font size: a plan whose movement stays
    /// finite, or an error.
    #[test]
    fn random_strokes_fit_or_fail(
        points in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 1..16),
        scale in prop::sample::select(vec![1e-3, 0.05, 0.3, 1.0]),
        em in prop::sample::select(vec![1.0, 32.0, 1000.0, 2048.0]),
        closed in any::<bool>(),
        fidelity in 0.0f64..=1.0,
    ) {
        let pts: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x * scale * em, y * scale * em)).collect();
        let options = FitOptions { fidelity, max_targets: 24, ..FitOptions::default() };
        if let Ok(fit) = fit_stroke(&stroke(&pts, closed), em, &options) {
            prop_assert!(!fit.plan.targets.is_empty());
            prop_assert!(fit.deviation.is_finite());
            prop_assert!(fit.motion.positions.iter().flatten().all(|v| v.is_finite()));
        }
    }
}

#[test]
fn degenerate_strokes_do_not_panic() {
    let options = FitOptions::default();
    // Empty, a single point, a repeated point, a zero-length closed path, a huge coordinate.
    for pts in [
        vec![],
        vec![(5.0, 5.0)],
        vec![(1.0, 1.0), (1.0, 1.0)],
        vec![(0.0, 0.0), (1e12, 0.0)],
    ] {
        let _ = fit_stroke(&stroke(&pts, false), 1000.0, &options);
        let _ = fit_stroke(&stroke(&pts, true), 1000.0, &options);
    }
    let long = fit_stroke(&stroke(&[(0.0, 0.0), (1e12, 0.0)], false), 1000.0, &options);
    assert!(
        matches!(long, Err(crate::Error::StrokeTooLong { .. })),
        "{long:?}"
    );
    // NaN in the path and a non-positive em.
    let _ = fit_stroke(
        &stroke(&[(0.0, 0.0), (f64::NAN, 1.0), (2.0, 2.0)], false),
        1000.0,
        &options,
    );
    let _ = fit_stroke(&stroke(&[(0.0, 0.0), (100.0, 100.0)], false), 0.0, &options);
    let _ = fit_stroke(
        &stroke(&[(0.0, 0.0), (100.0, 100.0)], false),
        f64::NAN,
        &options,
    );
}
