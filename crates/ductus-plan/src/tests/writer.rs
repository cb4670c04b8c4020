//! Words written on the page: determinism, variants as pure functions of their index, the
//! variability knobs, and the smoothness of joins.

use super::word::{chars, scripts};
use crate::{
    GlyphSet, InkStroke, Join, Layout, LayoutOptions, Variation, WordSlot, WriteOptions, Writer,
    stroke_problem, word_plan,
};

fn slots(words: &[&str]) -> Vec<WordSlot> {
    words
        .iter()
        .enumerate()
        .map(|(i, w)| WordSlot {
            chars: chars(w),
            x: 10.0 + 30.0 * i as f64,
            baseline: 20.0,
            line_start: 10.0,
            line: 0,
            page: 0,
            index: i as u64,
        })
        .collect()
}

fn writer(set: &GlyphSet, variation: Variation, seed: u64) -> Writer<'_> {
    let layout = Layout::new(set, LayoutOptions::default()).unwrap();
    let options = WriteOptions {
        join: Join::Auto,
        variation,
        seed,
        tempo: 1.0,
    };
    Writer::new(layout, options).unwrap()
}

/// Largest distance between corresponding points of two writings of the same words.
/// The default layout of `set` with the slant `slant`, degrees.
fn slanted(set: &GlyphSet, slant: f64) -> Layout<'_> {
    Layout::new(
        set,
        LayoutOptions {
            slant,
            ..LayoutOptions::default()
        },
    )
    .unwrap()
}

fn gap(a: &[Vec<InkStroke>], b: &[Vec<InkStroke>]) -> f64 {
    let mut worst: f64 = 0.0;
    for (wa, wb) in a.iter().zip(b) {
        assert_eq!(wa.len(), wb.len());
        for (sa, sb) in wa.iter().zip(wb) {
            assert_eq!(sa.points.len(), sb.points.len());
            for (p, q) in sa.points.iter().zip(&sb.points) {
                worst = worst.max(ductus_maths::hypot(p[0] - q[0], p[1] - q[1]));
            }
        }
    }
    worst
}

#[test]
fn variants_are_pure_functions_of_seed_and_index_at_any_thread_count() {
    let set = scripts();
    let w = writer(&set, Variation::from_neatness(0.3).unwrap(), 11);
    let words = slots(&["minimum", "handwriting", "the", "minimum"]);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = pool(1).install(|| w.write_block(&words, 0..4).unwrap());
    let two = pool(2).install(|| w.write_block(&words, 0..4).unwrap());
    assert_eq!(one, two);
    // Variant 2 alone is variant 2 of the group; other variants and seeds differ.
    let alone = w.write_block(&words, 2..3).unwrap();
    assert_eq!(alone[0], one[2]);
    assert!(gap(&one[0], &one[1]) > 0.05);
    let other = writer(&set, Variation::from_neatness(0.3).unwrap(), 12);
    assert!(gap(&other.write_block(&words, 0..1).unwrap()[0], &one[0]) > 0.05);
    // The same word at two places is written differently (its own stream).
    assert_ne!(
        one[0][0][0].points[10][1] - 20.0,
        one[0][3][0].points[10][1] - 20.0
    );
}

/// Words kept in a cache write the same bytes as words prepared afresh, at any thread count;
/// a writer of another kind (another neatness: another smoothness spread) does not take them.
#[test]
fn cached_words_write_what_fresh_ones_write() {
    let set = scripts();
    let words = slots(&["minimum", "the", "minimum"]);
    let fresh = writer(&set, Variation::from_neatness(0.3).unwrap(), 5);
    let expected = fresh.write_block(&words, 0..3).unwrap();
    let cache = crate::WordCache::new();
    let cached = writer(&set, Variation::from_neatness(0.3).unwrap(), 5).with_cache(&cache);
    assert_eq!(cached.write_block(&words, 0..3).unwrap(), expected);
    // Two distinct words, at the smoothness levels the three variants use.
    let kept = cache.len();
    assert!((2..=6).contains(&kept), "{kept}");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(
        pool.install(|| cached.write_block(&words, 0..3).unwrap()),
        expected
    );
    assert_eq!(cache.len(), kept);
    cache.forget('h');
    assert!(cache.len() < kept);
    let other = writer(&set, Variation::from_neatness(0.9).unwrap(), 5);
    let expected = other.write_block(&words, 0..3).unwrap();
    let other = other.with_cache(&cache);
    assert_eq!(other.write_block(&words, 0..3).unwrap(), expected);
}

/// A text's cache keeps a word once it has been prepared twice, drops the least recently used
/// beyond its budget of time steps, and writes what a fresh writer writes throughout.
#[test]
fn a_texts_cache_keeps_the_words_it_meets_again() {
    let set = scripts();
    let fresh = writer(&set, Variation::NONE, 5);
    let cache = crate::WordCache::for_text();
    let cached = writer(&set, Variation::NONE, 5);
    let write = |words: &[&str]| {
        let words = slots(words);
        let expected = fresh.write_block(&words, 0..1).unwrap();
        let got = cached.write_block_in(&words, 0..1, Some(&cache)).unwrap();
        assert_eq!(got, expected);
    };
    write(&["minimum", "the"]);
    assert_eq!(cache.len(), 0, "kept at first sight");
    write(&["minimum"]);
    assert_eq!(cache.len(), 1);
    write(&["the", "minimum"]);
    assert_eq!(cache.len(), 2);
    // Words enough to pass the budget of steps: the oldest go, the newest stay.
    let many: Vec<String> = (0..400)
        .map(|i| format!("w{}", "m".repeat(1 + i % 9)))
        .collect();
    let many: Vec<&str> = many.iter().map(String::as_str).collect();
    for _ in 0..2 {
        write(&many);
    }
    let kept = cache.len();
    assert!(kept > 2 && kept < 400, "{kept}");
    write(&["wmm"]);
    assert_eq!(cache.len(), kept, "a kept word is not prepared again");
    // Forgotten words are gone and counted afresh: "wmm" is not kept at its next sight.
    cache.forget('w');
    let left = cache.len();
    assert!(left <= 2, "{left}");
    write(&["wmm"]);
    assert_eq!(cache.len(), left);
}

#[test]
fn without_variability_every_variant_is_the_plans_mean_placed_on_the_page() {
    let set = scripts();
    let w = writer(&set, Variation::NONE, 3);
    let words = slots(&["minimum"]);
    let ink = w.write_block(&words, 0..3).unwrap();
    assert_eq!(ink[0], ink[1]);
    assert_eq!(ink[0], ink[2]);
    // One body and the two dots, in that order.
    let strokes = &ink[0][0];
    let delayed: Vec<bool> = strokes.iter().map(|s| s.delayed).collect();
    assert_eq!(delayed, [false, true, true]);
    // The body is the word plan's mean movement, scaled to mm and flipped to y down.
    let plan = word_plan(&set, &chars("minimum"), Join::Auto, 0.0).unwrap();
    let motion = stroke_problem(&plan.strokes[0].plan, &set.dynamics, set.units_per_em, 1.0)
        .unwrap()
        .mean()
        .unwrap();
    let scale = w.layout().scale();
    assert_eq!(motion.len(), strokes[0].points.len());
    for (p, q) in motion.positions.iter().zip(&strokes[0].points) {
        let expected = [10.0 + scale * p[0], 20.0 - scale * p[1]];
        assert!((expected[0] - q[0]).abs() < 1e-9 && (expected[1] - q[1]).abs() < 1e-9);
    }
    assert_eq!(strokes[0].dt, set.dynamics.dt);
}

/// The movement is affine in the target means and linear in the noise: with one knob on and
/// the same seed, doubling the perturbation of the means (or quadrupling the sampler's variance)
/// doubles the deviation from the mean movement, step by step.
#[test]
fn target_and_sampling_spread_scale_as_their_knobs() {
    let set = scripts();
    let words = slots(&["handwriting"]);
    let mean = writer(&set, Variation::NONE, 5)
        .write_block(&words, 0..1)
        .unwrap();
    for (knob, small, large) in [("targets", 0.3, 0.6), ("sampling", 0.5, 2.0)] {
        let with = |value: f64| {
            let mut v = Variation::NONE;
            match knob {
                "targets" => v.targets = value,
                _ => v.sampling = value,
            }
            writer(&set, v, 5).write_block(&words, 0..1).unwrap()
        };
        let (a, b) = (with(small), with(large));
        let (da, db) = (gap(&a[0], &mean[0]), gap(&b[0], &mean[0]));
        assert!(da > 0.01, "{knob}: deviation {da} mm");
        assert!((db / da - 2.0).abs() < 1e-6, "{knob}: {da} → {db}");
        for (sa, (sb, sm)) in a[0][0].iter().zip(b[0][0].iter().zip(&mean[0][0])) {
            for (p, (q, m)) in sa.points.iter().zip(sb.points.iter().zip(&sm.points)) {
                for d in 0..2 {
                    let expected = m[d] + 2.0 * (p[d] - m[d]);
                    assert!((q[d] - expected).abs() < 1e-6, "{knob}");
                }
            }
        }
    }
}

/// Page variability moves whole words: baseline jitter shifts a word up or down, within a few
/// standard deviations of the knob.
#[test]
fn baseline_jitter_moves_words_by_its_spread() {
    let set = scripts();
    let words = slots(&["a"; 200]);
    let mean = writer(&set, Variation::NONE, 1)
        .write_block(&words[..1], 0..1)
        .unwrap();
    let v = Variation {
        baseline: 0.1,
        ..Variation::NONE
    };
    let w = writer(&set, v, 1);
    let ink = w.write_block(&words, 0..1).unwrap();
    let x_height = w.layout().x_height();
    let offsets: Vec<f64> = ink[0]
        .iter()
        .map(|word| word[0].points[0][1] - mean[0][0][0].points[0][1])
        .collect();
    let n = offsets.len() as f64;
    let avg = offsets.iter().sum::<f64>() / n;
    let sd = (offsets
        .iter()
        .map(|o| ductus_maths::powi(o - avg, 2))
        .sum::<f64>()
        / n)
        .sqrt();
    assert!(avg.abs() < 0.3 * 0.1 * x_height, "mean offset {avg}");
    assert!((sd / (0.1 * x_height) - 1.0).abs() < 0.2, "sd {sd}");
}

/// Joined letters are one movement of the integrator chain: through every join the pen keeps
/// moving (no stop) and its velocity, acceleration and jerk (finite differences of the
/// positions) change no faster than inside the letters — the ligature is C^(n−1), here for the
/// order-4 pen of the default set, for the mean and for a messy sample.
#[test]
fn joins_are_smooth_to_the_order_of_the_system() {
    let set = scripts();
    let order = set.dynamics.order;
    for variation in [Variation::NONE, Variation::from_neatness(0.0).unwrap()] {
        let w = writer(&set, variation, 9);
        let word = "minimum";
        let ink = w.write_block(&slots(&[word]), 0..1).unwrap();
        let body = &ink[0][0][0];
        // Where the letters join: the first step of each letter's first target.
        let plan = word_plan(&set, &chars(word), Join::Auto, 0.0).unwrap();
        let stroke = &plan.strokes[0];
        let problem = stroke_problem(&stroke.plan, &set.dynamics, set.units_per_em, 1.0).unwrap();
        let joins: Vec<usize> = (1..stroke.target_letters.len())
            .filter(|&i| stroke.target_letters[i] != stroke.target_letters[i - 1])
            .map(|i| problem.boundaries[i])
            .collect();
        assert_eq!(joins.len(), word.len() - 1);
        let mut signal: Vec<[f64; 2]> = body.points.clone();
        let speed: Vec<f64> = signal
            .windows(2)
            .map(|p| ductus_maths::hypot(p[1][0] - p[0][0], p[1][1] - p[0][1]))
            .collect();
        let mut sorted = speed.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        for &j in &joins {
            let around = speed[j.saturating_sub(3)..(j + 3).min(speed.len())]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
            // A lone letter comes to rest (speed 0); a joined one slows at most (0.09 of the
            // median speed measured at a cusp of the mean).
            assert!(around > 0.05 * median, "join at step {j}: the pen stops");
        }
        for k in 1..order {
            signal = signal
                .windows(2)
                .map(|p| [p[1][0] - p[0][0], p[1][1] - p[0][1]])
                .collect();
            let jumps: Vec<f64> = signal
                .windows(2)
                .map(|p| ductus_maths::hypot(p[1][0] - p[0][0], p[1][1] - p[0][1]))
                .collect();
            let mut inside: Vec<f64> = jumps
                .iter()
                .enumerate()
                .filter(|(t, _)| joins.iter().all(|j| t.abs_diff(*j) > 5))
                .map(|(_, v)| *v)
                .collect();
            inside.sort_by(f64::total_cmp);
            let typical = inside[inside.len() * 99 / 100];
            for &j in &joins {
                let near = jumps[j.saturating_sub(5)..(j + 5).min(jumps.len())]
                    .iter()
                    .copied()
                    .fold(0.0, f64::max);
                assert!(
                    near <= 2.0 * typical,
                    "derivative {k} jumps by {near} at the join at step {j} (99 % inside: {typical})"
                );
            }
        }
    }
}

#[test]
fn bad_knobs_and_missing_letters_are_errors() {
    let set = scripts();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    for v in [
        Variation {
            sampling: -1.0,
            ..Variation::NONE
        },
        Variation {
            slant: f64::NAN,
            ..Variation::NONE
        },
        Variation {
            size: 10.0,
            ..Variation::NONE
        },
    ] {
        let options = WriteOptions {
            variation: v,
            ..WriteOptions::default()
        };
        assert!(Writer::new(layout.clone(), options).is_err());
    }
    assert!(Variation::from_neatness(1.5).is_err());
    assert!(Variation::from_neatness(f64::NAN).is_err());
    assert_eq!(Variation::from_neatness(1.0).unwrap(), Variation::NONE);
    let w = writer(&set, Variation::NONE, 0);
    let e = w.write_block(&slots(&["naïve"]), 0..1).unwrap_err();
    assert!(e.to_string().contains("'ï'"), "{e}");
}

/// A variant's smoothness is one of `LEVELS` levels (so that variants share backward passes),
/// spread as a normal law rounded to half standard deviations: about 20 % of the variants at the
/// middle level, every level in use over many variants.
#[test]
fn smoothness_levels_are_few_and_spread() {
    let set = scripts();
    let w = writer(&set, Variation::from_neatness(0.0).unwrap(), 2);
    let levels: Vec<i32> = (0..4000).map(|v| w.hand(v).level).collect();
    let mut distinct = levels.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct, (-4..=4).collect::<Vec<_>>());
    assert_eq!(distinct.len() as u64, crate::writer::LEVELS);
    let middle = levels.iter().filter(|&&l| l == 0).count() as f64 / 4000.0;
    // P(|z| < 0.25) = 0.197 for a standard normal: level 0 is z·2 rounded to 0.
    assert!((middle - 0.197).abs() < 0.03, "{middle}");
    // Without the knob every variant has the middle level.
    let neat = writer(&set, Variation::NONE, 2);
    assert!((0..100).all(|v| neat.hand(v).level == 0));
}

#[test]
fn velocities_and_accelerations_are_the_derivatives_of_the_points_on_the_page() {
    let set = scripts();
    // Slant and line drift make the page transform a shear with a rotation-like part.
    let mut variation = Variation::from_neatness(0.2).unwrap();
    variation.drift = 3.0;
    let layout = slanted(&set, 12.0);
    let w = Writer::new(
        layout,
        WriteOptions {
            join: Join::Auto,
            variation,
            seed: 5,
            tempo: 1.0,
        },
    )
    .unwrap();
    let written = w.write_block(&slots(&["minimum", "slow"]), 0..1).unwrap();
    let mut checked = 0;
    for stroke in written[0].iter().flatten() {
        let n = stroke.points.len();
        assert_eq!(stroke.velocities.len(), n);
        assert_eq!(stroke.accelerations.len(), n);
        let dt = stroke.dt;
        let peak = |v: &[[f64; 2]]| {
            v.iter()
                .map(|d| ductus_maths::hypot(d[0], d[1]))
                .fold(0.0, f64::max)
        };
        let (vmax, amax) = (peak(&stroke.velocities), peak(&stroke.accelerations));
        for i in 1..n.saturating_sub(1) {
            for axis in 0..2 {
                // Central differences are second-order accurate: off by dt²/6 of the next
                // derivatives, a few per cent of the peak at dt = 10 ms.
                let v = (stroke.points[i + 1][axis] - stroke.points[i - 1][axis]) / (2.0 * dt);
                let a =
                    (stroke.velocities[i + 1][axis] - stroke.velocities[i - 1][axis]) / (2.0 * dt);
                assert!(
                    (v - stroke.velocities[i][axis]).abs() < 0.03 * vmax,
                    "velocity {v} vs {:?}",
                    stroke.velocities[i]
                );
                assert!(
                    (a - stroke.accelerations[i][axis]).abs() < 0.1 * amax,
                    "acceleration {a} vs {:?}",
                    stroke.accelerations[i]
                );
                checked += 1;
            }
        }
        // Real pen speeds: tens of mm/s at 4 mm x-height.
        assert!(vmax > 5.0 && vmax < 500.0, "peak speed {vmax} mm/s");
    }
    assert!(checked > 200);
}

#[test]
fn page_targets_follow_the_page_transform() {
    let set = scripts();
    let words = slots(&["minimum", "away"]);
    // Nearest distance from each target's mean to the stroke's points, mm.
    let nearness = |written: &[Vec<InkStroke>]| -> Vec<f64> {
        written
            .iter()
            .flatten()
            .flat_map(|s| {
                s.targets.iter().map(|t| {
                    s.points
                        .iter()
                        .map(|p| ductus_maths::hypot(p[0] - t.mean[0], p[1] - t.mean[1]))
                        .fold(f64::INFINITY, f64::min)
                })
            })
            .collect()
    };
    let still = writer(&set, Variation::from_neatness(1.0).unwrap(), 3);
    let written = still.write_block(&words, 0..1).unwrap();
    let scale = still.layout().scale();
    let plans: Vec<_> = words
        .iter()
        .map(|w| word_plan(&set, &w.chars, Join::Auto, 0.0).unwrap())
        .collect();
    for ((slot, strokes), plan) in words.iter().zip(&written[0]).zip(&plans) {
        for (stroke, planned) in strokes.iter().zip(&plan.strokes) {
            assert_eq!(stroke.targets.len(), planned.plan.targets.len());
            for (page, target) in stroke.targets.iter().zip(&planned.plan.targets) {
                // No variability, no slant: x scaled from the word's origin, y flipped.
                let x = slot.x + scale * target.mean[0];
                let y = slot.baseline - scale * target.mean[1];
                assert!((page.mean[0] - x).abs() < 1e-9 && (page.mean[1] - y).abs() < 1e-9);
                let [[xx, xy], [_, yy]] = target.covariance_matrix();
                let s2 = scale * scale;
                let c = page.covariance;
                assert!((c[0][0] - s2 * xx).abs() < 1e-9 * s2 * xx.abs().max(1.0));
                assert!((c[1][1] - s2 * yy).abs() < 1e-9 * s2 * yy.abs().max(1.0));
                assert!((c[0][1] + s2 * xy).abs() < 1e-9 * s2 * xx.abs().max(1.0));
                assert_eq!(c[0][1], c[1][0]);
            }
        }
    }
    // With a strong line drift and a slant the targets stay where the pen passes them.
    let mut variation = Variation::from_neatness(1.0).unwrap();
    variation.drift = 4.0;
    let layout = slanted(&set, 15.0);
    let options = WriteOptions {
        join: Join::Auto,
        variation,
        seed: 3,
        tempo: 1.0,
    };
    let drifting = Writer::new(layout, options).unwrap();
    let leaning = drifting.write_block(&words, 0..1).unwrap();
    let (a, b) = (nearness(&written[0]), nearness(&leaning[0]));
    assert_eq!(a.len(), b.len());
    for (a, b) in a.iter().zip(&b) {
        assert!((a - b).abs() < 0.1 + 0.3 * a, "{a} vs {b} mm");
    }
}

/// The tempo runs the clock faster and changes nothing else: the same samples at the same
/// places (variability included), velocities times the tempo, accelerations times its square,
/// the time step divided by it; and a tempo outside its range is refused, naming it.
#[test]
fn tempo_relabels_time_and_keeps_every_position() {
    let set = scripts();
    let words = slots(&["minimum", "the"]);
    let at = |tempo: f64| {
        let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
        let options = WriteOptions {
            join: Join::Auto,
            variation: Variation::default(),
            seed: 5,
            tempo,
        };
        Writer::new(layout, options)
    };
    let base = at(1.0).unwrap().write_block(&words, 0..2).unwrap();
    let fast = at(2.5).unwrap().write_block(&words, 0..2).unwrap();
    let mut samples = 0;
    for (vb, vf) in base.iter().zip(&fast) {
        for (wb, wf) in vb.iter().zip(vf) {
            assert_eq!(wb.len(), wf.len());
            for (b, f) in wb.iter().zip(wf) {
                assert_eq!(b.points, f.points);
                assert!((f.dt * 2.5 - b.dt).abs() < 1e-15);
                for (vb, vf) in b.velocities.iter().zip(&f.velocities) {
                    for c in 0..2 {
                        assert!((vf[c] - 2.5 * vb[c]).abs() <= 1e-9 * (1.0 + vb[c].abs()));
                    }
                }
                for (ab, af) in b.accelerations.iter().zip(&f.accelerations) {
                    for c in 0..2 {
                        assert!((af[c] - 6.25 * ab[c]).abs() <= 1e-9 * (1.0 + ab[c].abs()));
                    }
                }
                samples += b.points.len();
            }
        }
    }
    assert!(samples > 200, "{samples} samples");
    for bad in [0.2, 4.5, f64::NAN] {
        let Err(err) = at(bad) else {
            panic!("tempo {bad} accepted");
        };
        let err = err.to_string();
        assert!(err.contains("tempo"), "{err}");
    }
}
