//! Fitting real single-line fonts: every glyph regenerated within 2 % of the em of its source,
//! with human-like kinematics.

use ductus_font::{GlyphSource, SourceFormat};

use crate::measure::PowerLawFit;
use crate::{FitOptions, fit_source};

fn font(relative: &str) -> GlyphSource {
    let path = format!(
        "{}/../../tests/fonts/{relative}",
        env!("CARGO_MANIFEST_DIR")
    );
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let ext = relative.rsplit('.').next();
    ductus_font::read(&data, SourceFormat::detect(ext, &data).unwrap()).unwrap()
}

/// The bar: within 2 % of the em (Hausdorff) for every glyph of the font.
const FIDELITY_BAR: f64 = 0.02;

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
fn hershey_scripts_every_glyph_within_two_percent() {
    check_every_glyph("hershey/scripts.jhf", 95);
}

#[test]
fn ems_allure_every_glyph_within_two_percent() {
    check_every_glyph("svg-fonts/EMSAllure.svg", 206);
}

#[test]
fn ems_readability_every_glyph_within_two_percent() {
    check_every_glyph("svg-fonts/EMSReadability.svg", 206);
}

/// Kinematics of a fitted set: every stroke starts and ends at rest; the pen does not back up
/// (under 3 % of its moving steps run against the stroke's direction; a stiffer pen, d = 5 % em,
/// that reaches each target and waits, backs up in 3.6 %, the chosen d = 3 % em in 2.1 %); its speed minima are in bends (at
/// least 85 % where the curvature is above the stroke's median; chance would give half); it
/// slows in bends (β of log speed against log curvature in 0.2–0.45; human movement gives about
/// 1/3); and the written plan, solved afresh, is the fitted movement.
#[test]
fn kinematics_of_hershey_scripts_are_human_like() {
    let source = font("hershey/scripts.jhf");
    let chars: Vec<char> = ('a'..='z').collect();
    let fit = fit_source(&source, Some(&chars), &FitOptions::default()).unwrap();
    let em = source.metrics.units_per_em;
    let mut law = PowerLawFit::default();
    let (mut moving, mut backward, mut minima, mut bent) = (0, 0, 0, 0);
    for (c, glyph) in &fit.glyphs {
        let pen = ductus_font::pen_strokes(source.glyph(*c).unwrap(), &source.metrics);
        for (i, (stroke, path)) in glyph.strokes.iter().zip(&pen).enumerate() {
            let m = &stroke.motion;
            let n = m.len();
            let speeds: Vec<f64> = m.velocities.iter().map(|v| v[0].hypot(v[1])).collect();
            let peak = speeds.iter().copied().fold(0.0, f64::max);
            assert!(
                peak > 0.5 * em,
                "{c:?} stroke {i}: peak speed {peak} is too slow for writing"
            );
            assert!(
                speeds[0] <= 1e-9 * peak,
                "{c:?} stroke {i} does not start at rest"
            );
            assert!(
                speeds[n - 1] <= 0.02 * peak,
                "{c:?} stroke {i} does not end at rest: {} of {peak}",
                speeds[n - 1]
            );
            law.add(&m.velocities, &m.accelerations, 0.05 * peak, 0.5 / em);
            let (forward, back) = direction_counts(m, &path.path, 0.1 * peak);
            moving += forward + back;
            backward += back;
            let (all, in_bends) = speed_minima(m, 0.02 * peak);
            minima += all;
            bent += in_bends;
            // The written plan, solved again, is the fitted movement (to the rounding of the
            // file's coordinates).
            let again = crate::stroke_problem(&stroke.plan, &fit.set.dynamics, em, 1.0)
                .unwrap()
                .mean()
                .unwrap();
            assert_eq!(again.len(), n);
            let gap = again
                .positions
                .iter()
                .zip(&m.positions)
                .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
                .fold(0.0, f64::max);
            assert!(
                gap <= 1e-3 * em,
                "{c:?} stroke {i}: the plan file moves the pen by {gap}"
            );
        }
    }
    let back = backward as f64 / moving as f64;
    assert!(back < 0.03, "{back} of the moving steps run backwards");
    let in_bends = bent as f64 / minima as f64;
    assert!(
        in_bends >= 0.85,
        "only {in_bends} of {minima} speed minima are in bends"
    );
    let law = law.fit().unwrap();
    assert!((0.2..=0.45).contains(&law.beta), "{law:?}");
}

/// Steps faster than `min_speed` moving along and against the direction of the nearest segment
/// of the stroke (against: the cosine below −½).
fn direction_counts(m: &crate::Motion, path: &kurbo::BezPath, min_speed: f64) -> (usize, usize) {
    let mut line = Vec::new();
    kurbo::flatten(path.iter(), 1e-3, |el| match el {
        kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => line.push(p),
        _ => {}
    });
    let (mut forward, mut back) = (0, 0);
    for (p, v) in m.positions.iter().zip(&m.velocities) {
        let speed = v[0].hypot(v[1]);
        if speed < min_speed || line.len() < 2 {
            continue;
        }
        let p = kurbo::Point::new(p[0], p[1]);
        let nearest = (0..line.len() - 1)
            .map(|k| (k, crate::measure::distance_to_polyline(p, &line[k..k + 2])))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |(k, _)| k);
        let d = line[nearest + 1] - line[nearest];
        if d.hypot() > 0.0 && (v[0] * d.x + v[1] * d.y) / (speed * d.hypot()) < -0.5 {
            back += 1;
        } else {
            forward += 1;
        }
    }
    (forward, back)
}

/// Interior local minima of speed above `floor`, and how many of them are where the curvature
/// (at the step or a neighbour) exceeds the stroke's median curvature.
fn speed_minima(m: &crate::Motion, floor: f64) -> (usize, usize) {
    let n = m.len();
    let speeds: Vec<f64> = m.velocities.iter().map(|v| v[0].hypot(v[1])).collect();
    let curvature: Vec<f64> = m
        .velocities
        .iter()
        .zip(&m.accelerations)
        .map(|(v, a)| {
            let s = v[0].hypot(v[1]);
            if s > 1e-9 {
                (v[0] * a[1] - v[1] * a[0]).abs() / s.powi(3)
            } else {
                0.0
            }
        })
        .collect();
    let mut sorted = curvature[1..n - 1].to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let (mut all, mut bent) = (0, 0);
    for t in 2..n - 2 {
        if speeds[t] < speeds[t - 1] && speeds[t] <= speeds[t + 1] && speeds[t] > floor {
            all += 1;
            if curvature[t - 1].max(curvature[t]).max(curvature[t + 1]) > median {
                bent += 1;
            }
        }
    }
    (all, bent)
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

/// The bar for filled fonts: the regenerated movement within 4 % of the em of the
/// centerline it was fitted to (the fit's deviation is measured against the pen strokes, here
/// the centerlines), for every glyph of a–z and A–Z of three filled fonts (print, script,
/// script).
#[test]
fn filled_fonts_follow_their_centerlines_within_four_percent() {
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
        let mut worst = (0.0, ' ');
        for (c, glyph) in &fit.glyphs {
            assert!(!glyph.strokes.is_empty(), "{name} {c:?}: no strokes");
            // The outline's stroke width travels with the plan.
            assert!(
                glyph.plan.strokes.iter().all(|s| s.width.is_some()),
                "{name} {c:?}"
            );
            let d = glyph.deviation() / em;
            if d > worst.0 {
                worst = (d, *c);
            }
        }
        eprintln!("{name}: worst {:.2} % em ({:?})", 100.0 * worst.0, worst.1);
        assert!(
            worst.0 <= 0.04,
            "{name}: {:?} at {:.2} % em",
            worst.1,
            100.0 * worst.0
        );
    }
}

/// A filled glyph whose centerlines take longer than the per-glyph time limit is an error that
/// names the glyph (here with a limit no glyph can meet).
#[test]
fn the_centerline_time_limit_names_the_glyph() {
    let source = font("outline/DejaVuSans.ttf");
    let mut options = FitOptions::default();
    options.centerline.time_limit = Some(std::time::Duration::from_nanos(1));
    let e = crate::fit_char(&source, 'g', &[], &options).unwrap_err();
    assert!(
        matches!(
            e,
            crate::Error::Centerline {
                glyph: 'g',
                source: ductus_font::CenterlineError::TimeLimit { .. }
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("'g'"), "{e}");
    // With the default limit the same glyph plans.
    assert!(crate::fit_char(&source, 'g', &[], &FitOptions::default()).is_ok());
}
