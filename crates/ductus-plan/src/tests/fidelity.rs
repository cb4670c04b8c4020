//! Fitting real single-line fonts: every glyph regenerated near its source, the plan file the
//! fitted movement, the fidelity knob trading targets for closeness. The sparsity, the fidelity
//! of the median glyph and the kinematics are in `motion.rs`.

use crate::{FitOptions, fit_source};

use super::font;

/// Every glyph of a font within this of its source (Hausdorff, em): the median glyph is within
/// 2.5 % (`motion.rs`); the worst are symbols of many strokes that share the budget of twelve
/// targets (`&`, `@`, `%`).
const FIDELITY_BAR: f64 = 0.08;

fn check_every_glyph(relative: &str, expected_glyphs: usize) {
    let source = font(relative);
    let fit = fit_source(&source, None, &FitOptions::default()).unwrap();
    assert_eq!(fit.glyphs.len(), expected_glyphs, "{relative}");
    let em = source.metrics.units_per_em;
    let mut worst = (0.0, ' ');
    for (c, glyph) in &fit.glyphs {
        let source_paths = source.glyph(*c).unwrap().paths.len();
        if source_paths > 0 {
            assert!(
                !glyph.strokes.is_empty(),
                "{relative} {c:?} lost its strokes"
            );
        }
        let deviation = glyph.deviation() / em;
        if deviation > worst.0 {
            worst = (deviation, *c);
        }
    }
    assert!(
        worst.0 <= FIDELITY_BAR,
        "{relative}: {:?} is {:.2} % of the em from its source",
        worst.1,
        100.0 * worst.0
    );
    // The set round-trips through its file format.
    let text = fit.set.to_json();
    assert_eq!(crate::GlyphSet::from_json(&text).unwrap(), fit.set);
}

#[test]
fn hershey_scripts_every_glyph_is_near_its_source() {
    check_every_glyph("hershey/scripts.jhf", 95);
}

#[test]
fn ems_allure_every_glyph_is_near_its_source() {
    check_every_glyph("svg-fonts/EMSAllure.svg", 206);
}

#[test]
fn ems_readability_every_glyph_is_near_its_source() {
    check_every_glyph("svg-fonts/EMSReadability.svg", 206);
}

/// Every fitted stroke of a–z of Hershey scripts starts and ends at rest, moves at writing speed,
/// and the written plan, solved afresh, is the fitted movement (to the rounding of the file's
/// coordinates).
#[test]
fn the_plan_file_is_the_fitted_movement() {
    let source = font("hershey/scripts.jhf");
    let chars: Vec<char> = ('a'..='z').collect();
    let fit = fit_source(&source, Some(&chars), &FitOptions::default()).unwrap();
    let em = source.metrics.units_per_em;
    let set = crate::GlyphSet::from_json(&fit.set.to_json()).unwrap();
    for (c, glyph) in &fit.glyphs {
        for (i, stroke) in glyph.strokes.iter().enumerate() {
            let m = &stroke.motion;
            let n = m.len();
            let speeds: Vec<f64> = m
                .velocities
                .iter()
                .map(|v| ductus_maths::hypot(v[0], v[1]))
                .collect();
            let peak = speeds.iter().copied().fold(0.0, f64::max);
            if stroke.plan.targets.len() > 1 {
                assert!(
                    peak > 2.0 * em,
                    "{c:?} stroke {i}: peak speed {peak} is too slow for writing"
                );
            }
            assert!(
                speeds[0] <= 1e-9 * peak.max(1.0),
                "{c:?} stroke {i} does not start at rest"
            );
            assert!(
                speeds[n - 1] <= 0.02 * peak.max(1e-9),
                "{c:?} stroke {i} does not end at rest: {} of {peak}",
                speeds[n - 1]
            );
            let written = &set.glyphs[c].strokes[i];
            let again = crate::stroke_problem(written, &set.dynamics, em, 1.0)
                .unwrap()
                .mean()
                .unwrap();
            assert_eq!(again.len(), n);
            let gap = again
                .positions
                .iter()
                .zip(&m.positions)
                .map(|(a, b)| ductus_maths::hypot(a[0] - b[0], a[1] - b[1]))
                .fold(0.0, f64::max);
            assert!(
                gap <= 1e-3 * em,
                "{c:?} stroke {i}: the plan file moves the pen by {gap}"
            );
        }
    }
}

/// Fewer targets at lower fidelity, closer fits at higher.
#[test]
fn fidelity_trades_targets_for_closeness() {
    let source = font("svg-fonts/EMSAllure.svg");
    let chars: Vec<char> = "agks".chars().collect();
    let run = |fidelity: f64| {
        let options = FitOptions {
            fidelity,
            ..FitOptions::default()
        };
        let fit = fit_source(&source, Some(&chars), &options).unwrap();
        let targets: usize = fit
            .set
            .glyphs
            .values()
            .flat_map(|g| &g.strokes)
            .map(|s| s.targets.len())
            .sum();
        let worst = fit
            .glyphs
            .iter()
            .map(|(_, g)| g.deviation())
            .fold(0.0, f64::max);
        (
            targets,
            worst / source.metrics.units_per_em,
            options.tolerance(),
        )
    };
    let (coarse, loose, _) = run(0.2);
    let (fine, close, _) = run(0.9);
    assert!(coarse < fine, "{coarse} targets at 0.2 vs {fine} at 0.9");
    assert!(close < loose, "{close} at 0.9 vs {loose} at 0.2");
    // The tolerance of 0.9 (0.43 % em) is a goal the refinement may stop short of (short strokes
    // such as the lead-in of `k` stay near 1.2 % em); the 2 % bar holds.
    assert!(close <= FIDELITY_BAR, "{close} at fidelity 0.9");
}

#[test]
fn missing_characters_are_listed() {
    let source = font("hershey/futural.jhf");
    let chars: Vec<char> = "aé€b€".chars().collect();
    let e = fit_source(&source, Some(&chars), &FitOptions::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(&e, crate::Error::MissingGlyphs { chars } if chars == &['é', '€']),
        "{e:?}"
    );
    assert!(
        text.contains("'é' (U+00E9)") && text.contains("'€' (U+20AC)"),
        "{text}"
    );
    let bad = FitOptions {
        fidelity: 1.5,
        ..FitOptions::default()
    };
    assert!(matches!(
        fit_source(&source, None, &bad),
        Err(crate::Error::Option {
            name: "fidelity",
            ..
        })
    ));
}

/// Filled fonts: the regenerated movement follows the centerline it was fitted to (the fit's
/// deviation is measured against the pen strokes, here the centerlines) — the median glyph of a–z
/// and A–Z within 2.5 % of the em and every glyph within 6 % (script capitals with long swashes
/// sharing the budget of targets are the worst) — for three filled fonts (print, script,
/// script).
#[test]
fn filled_fonts_follow_their_centerlines() {
    let chars: Vec<char> = ('a'..='z').chain('A'..='Z').collect();
    for name in [
        "outline/DejaVuSans.ttf",
        "outline/DancingScript-Regular.otf",
        "outline/Allura-Regular.ttf",
    ] {
        let source = font(name);
        assert!(source.filled, "{name}");
        let fit = fit_source(&source, Some(&chars), &FitOptions::default()).unwrap();
        let em = source.metrics.units_per_em;
        let mut deviations = Vec::new();
        let mut worst = (0.0, ' ');
        for (c, glyph) in &fit.glyphs {
            assert!(!glyph.strokes.is_empty(), "{name} {c:?}: no strokes");
            // The outline's stroke width travels with the plan.
            assert!(
                glyph.plan.strokes.iter().all(|s| s.width.is_some()),
                "{name} {c:?}"
            );
            let d = glyph.deviation() / em;
            deviations.push(d);
            if d > worst.0 {
                worst = (d, *c);
            }
        }
        deviations.sort_by(f64::total_cmp);
        let median = deviations[deviations.len() / 2];
        eprintln!(
            "{name}: median {:.2} % em, worst {:.2} % em ({:?})",
            100.0 * median,
            100.0 * worst.0,
            worst.1
        );
        assert!(median <= 0.025, "{name}: median {:.2} % em", 100.0 * median);
        assert!(
            worst.0 <= 0.06,
            "{name}: {:?} at {:.2} % em",
            worst.1,
            100.0 * worst.0
        );
    }
}

/// A filled glyph whose centerlines take longer than the per-glyph time limit is an error that
/// names the glyph (here with a limit no glyph can meet).
#[test]
fn the_centerline_work_limit_names_the_glyph() {
    let source = font("outline/DejaVuSans.ttf");
    let mut options = FitOptions::default();
    options.centerline.work_limit = Some(1);
    let e = crate::fit_char(&source, 'g', &[], &options).unwrap_err();
    assert!(
        matches!(
            e,
            crate::Error::Centerline {
                glyph: 'g',
                error: ductus_font::CenterlineError::WorkLimit { .. }
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("'g'"), "{e}");
    // With the default limit the same glyph plans.
    assert!(crate::fit_char(&source, 'g', &[], &FitOptions::default()).is_ok());
}
