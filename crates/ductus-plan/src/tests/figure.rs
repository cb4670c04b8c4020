//! Figure data: the mean is the solver's, samples are seeded draws around it whose spread
//! follows the variability, and the targets carry their times.

use super::word::{chars, scripts};
use crate::{FigureOptions, Join, MAX_FIGURE_SAMPLES, stroke_problem, word_figure, word_plan};

fn gap(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| ductus_maths::hypot(p[0] - q[0], p[1] - q[1]))
        .fold(0.0, f64::max)
}

#[test]
fn the_mean_profile_is_the_solvers_mean_movement() {
    let set = scripts();
    let word = chars("nu");
    let figure = word_figure(&set, &word, 0, &FigureOptions::default()).unwrap();
    let plan = word_plan(&set, &word, Join::Auto, 0.0).unwrap();
    assert_eq!(figure.strokes.len(), plan.strokes.len());
    assert_eq!(figure.advance, plan.advance);
    for (fig, stroke) in figure.strokes.iter().zip(&plan.strokes) {
        let problem = stroke_problem(&stroke.plan, &set.dynamics, set.units_per_em, 1.0).unwrap();
        let motion = problem.mean().unwrap();
        let n = motion.len();
        assert_eq!(fig.mean.positions, motion.positions);
        assert_eq!((fig.mean.speeds.len(), fig.mean.commands.len()), (n, n - 1));
        for (s, v) in fig.mean.speeds.iter().zip(&motion.velocities) {
            assert!(
                (s - ductus_maths::hypot(v[0], v[1])).abs() <= 1e-9 * set.units_per_em,
                "{s} vs {v:?}"
            );
        }
        // The pen moves: its peak speed is a few em per second, and its command is not zero.
        let peak = fig.mean.speeds.iter().copied().fold(0.0, f64::max);
        assert!(
            peak > 0.5 * set.units_per_em && peak < 50.0 * set.units_per_em,
            "{peak}"
        );
        assert!(fig.mean.commands.iter().any(|c| *c > 0.0));
        // Targets: the plan's, tiling the stroke's time from 0 to the last state.
        assert_eq!(fig.targets.len(), stroke.plan.targets.len());
        assert_eq!(fig.targets[0].start, 0.0);
        for (w, t) in fig.targets.windows(2).zip(&stroke.plan.targets[1..]) {
            assert_eq!(w[0].end, w[1].start);
            assert!(w[0].start < w[0].end);
            assert_eq!(w[1].mean, t.mean);
            assert_eq!(w[1].covariance, t.covariance_matrix());
        }
        let end = fig.targets.last().unwrap().end;
        assert!((end - n as f64 * fig.dt).abs() < 1e-9, "{end} vs {n} steps");
    }
}

#[test]
fn samples_are_seeded_draws_whose_spread_follows_the_variability() {
    let set = scripts();
    let em = set.units_per_em;
    let word = chars("N");
    let options = FigureOptions {
        samples: 4,
        seed: 11,
        ..FigureOptions::default()
    };
    let a = word_figure(&set, &word, 0, &options).unwrap();
    assert_eq!(a, word_figure(&set, &word, 0, &options).unwrap());
    let stroke = &a.strokes[0];
    assert_eq!(stroke.samples.len(), 4);
    for (k, sample) in stroke.samples.iter().enumerate() {
        let d = gap(&sample.positions, &stroke.mean.positions);
        // Visibly off the mean, but still the letter.
        assert!(d > 1e-3 * em && d < 0.5 * em, "sample {k}: {d}");
        assert_ne!(sample.positions, stroke.samples[(k + 1) % 4].positions);
    }
    // Another seed, another word index: other samples, the same mean.
    for other in [
        word_figure(
            &set,
            &word,
            0,
            &FigureOptions {
                seed: 12,
                ..options
            },
        )
        .unwrap(),
        word_figure(&set, &word, 1, &options).unwrap(),
    ] {
        assert_eq!(other.strokes[0].mean, stroke.mean);
        assert!(
            gap(
                &other.strokes[0].samples[0].positions,
                &stroke.samples[0].positions
            ) > 0.0
        );
    }
    // Four times the variability, twice the deviation (the same noise through the same linear
    // system); none, the mean itself.
    let wide = word_figure(
        &set,
        &word,
        0,
        &FigureOptions {
            variability: 4.0,
            ..options
        },
    )
    .unwrap();
    for (narrow, wide) in stroke.samples.iter().zip(&wide.strokes[0].samples) {
        let (d1, d4) = (
            gap(&narrow.positions, &stroke.mean.positions),
            gap(&wide.positions, &stroke.mean.positions),
        );
        assert!((d4 / d1 - 2.0).abs() < 1e-6, "{d4} / {d1}");
    }
    let none = word_figure(
        &set,
        &word,
        0,
        &FigureOptions {
            variability: 0.0,
            ..options
        },
    )
    .unwrap();
    assert!(
        gap(
            &none.strokes[0].samples[0].positions,
            &stroke.mean.positions
        ) < 1e-9 * em
    );
}

#[test]
fn bad_options_and_missing_glyphs_are_refused() {
    let set = scripts();
    let err = |word: &str, options: FigureOptions| {
        word_figure(&set, &chars(word), 0, &options)
            .unwrap_err()
            .to_string()
    };
    let e = err(
        "N",
        FigureOptions {
            samples: MAX_FIGURE_SAMPLES + 1,
            ..FigureOptions::default()
        },
    );
    assert!(e.contains("samples") && e.contains("1001"), "{e}");
    let e = err(
        "N",
        FigureOptions {
            variability: f64::NAN,
            ..FigureOptions::default()
        },
    );
    assert!(e.contains("variability"), "{e}");
    let e = err("N€", FigureOptions::default());
    assert!(e.contains("no glyph for '€'"), "{e}");
}
