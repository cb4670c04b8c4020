//! Fits a single-line source and reports sparsity, fidelity and the quality of motion: the
//! measures of `docs/fidelity.md`.
//!
//! ```text
//! cargo run --release -p ductus-plan --example fit_report -- FILE [CHARS | ALL]
//! ```
//!
//! With `MD=1` it prints the font's row of the table in `docs/fidelity.md` instead.
//!
//! Per glyph (with `GLYPHS=1`): targets, Hausdorff deviation and mean distance (% em), speed
//! peaks. Then the summary over the glyphs: targets per lower-case letter (median and maximum),
//! Hausdorff median and 90th percentile, mean distance median, speed peaks per letter and the
//! most peaks per target of a stroke, β, and the fit time; and the pangram written at the default
//! options: tempo (letters per second, pen lifts of 0.1 s plus travel at 200 mm/s, four variants), speed peaks
//! per letter and β of the written line. `FIDELITY=f` sets the fit's fidelity; `SEED=s` and
//! `VARIANTS=k` the pangram's seed (0) and variants (4).

use std::time::Instant;

use ductus_font::SourceFormat;
use ductus_plan::measure::{Kinematics, flatten, hausdorff, mean_distance};
use ductus_plan::{
    FitOptions, Layout, LayoutOptions, WordSlot, WriteOptions, Writer, fit_glyph, fit_source, place,
};
use kurbo::Point;

const PANGRAM: &str = "The quick brown fox jumps over the lazy dog";

fn env(k: &str) -> Option<f64> {
    std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok())
}

fn percentile(values: &mut [f64], q: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    if values.is_empty() {
        return f64::NAN;
    }
    values[((values.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        eprintln!("usage: fit_report FILE [CHARS | ALL]");
        std::process::exit(2);
    };
    let data = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let ext = std::path::Path::new(path)
        .extension()
        .and_then(|e| e.to_str());
    let format = SourceFormat::detect(ext, &data).unwrap();
    let source = ductus_font::read(&data, format).unwrap_or_else(|e| panic!("{path}: {e}"));
    let em = source.metrics.units_per_em;
    let chars: Vec<char> = match args.get(2).map(String::as_str) {
        Some("ALL") => source.glyphs.keys().copied().collect(),
        Some(list) => list.chars().collect(),
        None => ('a'..='z').collect(),
    };
    let mut options = FitOptions::default();
    if let Some(f) = env("FIDELITY") {
        options.fidelity = f;
    }
    if let Some(v) = env("D") {
        options.dynamics.max_displacement = v;
    }
    if let Some(v) = env("ORDER") {
        options.dynamics.order = v as usize;
    }
    if let Some(v) = env("DT") {
        options.dynamics.dt = v;
    }
    if let Some(v) = env("TS") {
        options.dynamics.segment_time = v;
    }
    if let Some(v) = env("ST") {
        options.segment_time = v;
    }
    if let Some(v) = env("SA") {
        options.sigma_along = v;
    }
    if let Some(v) = env("SS") {
        options.sigma_along_straight = v;
    }
    if let Some(v) = env("SX") {
        options.sigma_across = v;
    }
    if let Some(v) = env("CONTEXT") {
        options.context = v;
    }
    if let Some(v) = env("BUDGET") {
        // 0: no budget, as `ductus plan --budget 0`.
        options.budget = (v >= 1.0).then_some(v as usize);
    }
    if let Some(v) = env("REL") {
        options.relevance = v;
    }
    if let Some(v) = env("SMOOTH") {
        options.smoothing = Some(v);
    }
    let verbose = std::env::var("GLYPHS").is_ok();
    if let Ok(out) = std::env::var("JSON") {
        // The whole source fitted with these options, as a glyph set file.
        let fit = fit_source(&source, None, &options).unwrap();
        std::fs::write(&out, fit.set.to_json()).unwrap();
    }
    let mut targets_per_letter = Vec::new();
    let (mut hausdorffs, mut means) = (Vec::new(), Vec::new());
    let mut letters = 0usize;
    let mut peaks = 0usize;
    let mut law = Kinematics::new(em);
    let start = Instant::now();
    for &c in &chars {
        let Some(glyph) = source.glyph(c) else {
            continue;
        };
        let strokes = ductus_font::pen_strokes(glyph, &source.metrics);
        if strokes.is_empty() {
            continue;
        }
        let t0 = Instant::now();
        let fit = fit_glyph(c, &strokes, glyph.advance, em, &options).unwrap();
        let elapsed = t0.elapsed().as_secs_f64() * 1e3;
        let count: usize = fit.plan.strokes.iter().map(|s| s.targets.len()).sum();
        let (mut h, mut md, mut glyph_peaks) = (0.0f64, 0.0f64, 0usize);
        for s in &fit.strokes {
            let line = flatten(&s.path, 1e-4 * em);
            let motion = s.motion.points();
            h = h.max(hausdorff(&motion, &line) / em);
            md = md.max(mean_distance(&motion, &line) / em);
            glyph_peaks += law.add_planned(
                &s.motion.positions,
                &s.motion.velocities,
                &s.motion.accelerations,
                s.motion.dt,
                s.plan.targets.len(),
            );
        }
        if c.is_ascii_lowercase() {
            targets_per_letter.push(count as f64);
            peaks += glyph_peaks;
            letters += 1;
        }
        hausdorffs.push(100.0 * h);
        means.push(100.0 * md);
        if verbose {
            println!(
                "{c}: {} strokes, {count} targets, Hausdorff {:.2} % em, mean {:.2} % em, {glyph_peaks} peaks, {elapsed:.1} ms",
                strokes.len(),
                100.0 * h,
                100.0 * md
            );
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    let markdown = std::env::var("MD").is_ok();
    let name = std::path::Path::new(path)
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let mut row = vec![name, chars.len().to_string()];
    let max_targets = targets_per_letter.iter().copied().fold(0.0, f64::max);
    let beta = law.power_law().map_or(f64::NAN, |l| l.beta);
    let worst_ratio = law.peaks_per_target;
    row.push(format!(
        "{} ({max_targets})",
        percentile(&mut targets_per_letter.clone(), 0.5)
    ));
    row.push(format!(
        "{:.2} / {:.2} / {:.2}",
        percentile(&mut hausdorffs.clone(), 0.5),
        percentile(&mut hausdorffs.clone(), 0.9),
        percentile(&mut hausdorffs.clone(), 1.0)
    ));
    row.push(format!("{:.2}", percentile(&mut means.clone(), 0.5)));
    println!(
        "glyphs: targets/letter median {:.1} (max {max_targets}), Hausdorff median {:.2} % p90 {:.2} % max {:.2} %, mean distance median {:.2} %, peaks/letter {:.2}, peaks/target max {:.2}, β {beta:.3}, fit {:.0} ms",
        percentile(&mut targets_per_letter, 0.5),
        percentile(&mut hausdorffs.clone(), 0.5),
        percentile(&mut hausdorffs.clone(), 0.9),
        percentile(&mut hausdorffs, 1.0),
        percentile(&mut means, 0.5),
        peaks as f64 / letters.max(1) as f64,
        worst_ratio,
        elapsed * 1e3
    );
    // The pangram, written at the default options.
    let wanted: Vec<char> = {
        let mut v: Vec<char> = PANGRAM
            .chars()
            .filter(|c| source.glyph(*c).is_some())
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let set = fit_source(&source, Some(&wanted), &options).unwrap().set;
    // Each word of the pangram joined (its mean movement), against its letters' sources.
    let mut word_devs = Vec::new();
    for word in PANGRAM.split(' ') {
        let chars: Vec<char> = word
            .chars()
            .filter(|c| set.glyphs.contains_key(c))
            .collect();
        let plan = ductus_plan::word_plan(&set, &chars, ductus_plan::Join::Auto, 0.0).unwrap();
        let mut ink: Vec<Point> = Vec::new();
        let mut inks: Vec<Vec<Point>> = Vec::new();
        for stroke in &plan.strokes {
            let m = ductus_plan::stroke_problem(&stroke.plan, &set.dynamics, em, 1.0)
                .unwrap()
                .mean()
                .unwrap();
            let pts = m.points();
            ink.extend(&pts);
            inks.push(pts);
        }
        let mut x = 0.0;
        let mut worst = 0.0f64;
        for (i, c) in chars.iter().enumerate() {
            let glyph = source.glyph(*c).unwrap();
            for stroke in ductus_font::pen_strokes(glyph, &source.metrics) {
                for p in flatten(&stroke.path, 1e-3 * em) {
                    let p = Point::new(p.x + x, p.y);
                    let d = inks
                        .iter()
                        .map(|s| ductus_plan::measure::distance_to_polyline(p, s))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d);
                }
            }
            let plan = &set.glyphs[c];
            x += plan.advance
                + chars
                    .get(i + 1)
                    .and_then(|n| plan.kerning.get(n))
                    .copied()
                    .unwrap_or(0.0);
        }
        word_devs.push(100.0 * worst / em);
        if verbose {
            println!("word {word}: source to ink {:.2} % em", 100.0 * worst / em);
        }
    }
    // The pen at the joins: the slowest speed within 3 steps of each join over the peaks of the
    // sub-movements on either side.
    let mut join_ratios: Vec<(f64, String)> = Vec::new();
    for word in PANGRAM.split(' ').chain(["minimum", "handwriting"]) {
        let chars: Vec<char> = word
            .chars()
            .filter(|c| set.glyphs.contains_key(c))
            .collect();
        let plan = ductus_plan::word_plan(&set, &chars, ductus_plan::Join::Auto, 0.0).unwrap();
        for stroke in &plan.strokes {
            let problem =
                ductus_plan::stroke_problem(&stroke.plan, &set.dynamics, em, 1.0).unwrap();
            let m = problem.mean().unwrap();
            let v = ductus_plan::measure::speeds(&m.positions, m.dt);
            let b = &problem.boundaries;
            for i in 1..stroke.target_letters.len() {
                if stroke.target_letters[i] == stroke.target_letters[i - 1] {
                    continue;
                }
                let j = b[i].min(v.len() - 1);
                // A cusp, where the pen turns back, is where a writer stops: not a join to flow
                // through.
                let reach = (0.015 / m.dt).round() as usize;
                let (p, q, r) = (
                    m.positions[j.saturating_sub(reach)],
                    m.positions[j],
                    m.positions[(j + reach).min(v.len() - 1)],
                );
                if (q[0] - p[0]) * (r[0] - q[0]) + (q[1] - p[1]) * (r[1] - q[1]) < 0.0 {
                    continue;
                }
                let lo = v[j.saturating_sub(3)..(j + 4).min(v.len())]
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                let before = v[b[i.saturating_sub(2)].min(j)..=j]
                    .iter()
                    .copied()
                    .fold(0.0, f64::max);
                let after = v[j..b[(i + 2).min(b.len() - 1)].clamp(j + 1, v.len())]
                    .iter()
                    .copied()
                    .fold(0.0, f64::max);
                let ratio = lo / before.min(after).max(1e-12);
                join_ratios.push((
                    ratio,
                    format!(
                        "{word}:{}{}",
                        chars[stroke.target_letters[i - 1]],
                        chars[stroke.target_letters[i]]
                    ),
                ));
            }
        }
    }
    join_ratios.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!(
        "joins: {} slowest speed over neighbouring peaks: min {:.2} ({}), median {:.2}",
        join_ratios.len(),
        join_ratios.first().map_or(f64::NAN, |r| r.0),
        join_ratios.first().map_or("", |r| r.1.as_str()),
        join_ratios
            .get(join_ratios.len() / 2)
            .map_or(f64::NAN, |r| r.0)
    );
    let join_cell = format!(
        "{:.2} / {:.2}",
        join_ratios.first().map_or(f64::NAN, |r| r.0),
        join_ratios
            .get(join_ratios.len() / 2)
            .map_or(f64::NAN, |r| r.0)
    );
    if verbose {
        for (r, name) in &join_ratios {
            println!("  join {name}: {r:.2}");
        }
    }
    row.push(format!(
        "{:.2} ({:.2})",
        percentile(&mut word_devs.clone(), 0.5),
        percentile(&mut word_devs.clone(), 1.0)
    ));
    row.push(join_cell);
    println!(
        "words: source to joined ink median {:.2} % max {:.2} %",
        percentile(&mut word_devs.clone(), 0.5),
        percentile(&mut word_devs, 1.0)
    );
    {
        // The sampled tremor alone at the default neatness: how far it moves the pen, mm.
        let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
        let slots: Vec<WordSlot> = place(&layout, PANGRAM, 10.0, 10.0, 1000.0, None).collect();
        let only = ductus_plan::Variation {
            sampling: ductus_plan::Variation::default().sampling,
            ..ductus_plan::Variation::NONE
        };
        let write = |variation| {
            Writer::new(
                layout.clone(),
                WriteOptions {
                    variation,
                    ..WriteOptions::default()
                },
            )
            .unwrap()
            .write_block(&slots, 0..1)
            .unwrap()
        };
        let (a, b) = (write(ductus_plan::Variation::NONE), write(only));
        let (mut sum, mut n, mut worst) = (0.0, 0usize, 0.0f64);
        for (wa, wb) in a[0].iter().zip(&b[0]) {
            for (sa, sb) in wa.iter().zip(wb) {
                for (p, q) in sa.points.iter().zip(&sb.points) {
                    let d = ductus_maths::hypot(p[0] - q[0], p[1] - q[1]);
                    sum += d;
                    n += 1;
                    worst = worst.max(d);
                }
            }
        }
        println!(
            "tremor at the default neatness: mean {:.3} mm, largest {:.3} mm",
            sum / n as f64,
            worst
        );
    }
    for (label, variation) in [
        ("pangram", ductus_plan::Variation::default()),
        ("pangram (mean)", ductus_plan::Variation::NONE),
    ] {
        let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
        let writer = Writer::new(
            layout.clone(),
            WriteOptions {
                variation,
                seed: env("SEED").map_or(0, |s| s as u64),
                ..WriteOptions::default()
            },
        )
        .unwrap();
        let slots: Vec<WordSlot> = place(&layout, PANGRAM, 10.0, 10.0, 1000.0, None).collect();
        let variants = env("VARIANTS").map_or(4, |v| v.max(1.0) as u64);
        let ink = writer.write_block(&slots, 0..variants).unwrap();
        let (mut time, mut lifts, mut lift_time) = (0.0, 0usize, 0.0);
        let mut line_law = Kinematics::new(layout.em());
        for words in &ink {
            let mut last_end: Option<[f64; 2]> = None;
            for word in words {
                for stroke in word {
                    if let Some(end) = last_end {
                        let p = stroke.points[0];
                        let lift = 0.1 + ductus_maths::hypot(p[0] - end[0], p[1] - end[1]) / 200.0;
                        time += lift;
                        lifts += 1;
                        lift_time += lift;
                    }
                    time += (stroke.points.len() - 1) as f64 * stroke.dt;
                    last_end = stroke.points.last().copied();
                    let k = line_law.add_planned(
                        &stroke.points,
                        &stroke.velocities,
                        &stroke.accelerations,
                        stroke.dt,
                        stroke.targets.len(),
                    );
                    if verbose && k as f64 > 1.3 * stroke.targets.len() as f64 {
                        println!(
                            "  {label}: a stroke of {} targets has {k} peaks",
                            stroke.targets.len()
                        );
                    }
                }
            }
        }
        let (time, lifts, lift_time) = (
            time / variants as f64,
            lifts / variants as usize,
            lift_time / variants as f64,
        );
        let n = PANGRAM.chars().filter(|c| c.is_alphabetic()).count() as f64;
        let beta = line_law.power_law().map_or(f64::NAN, |l| l.beta);
        if label == "pangram" {
            row.push(format!("{:.2}", n / time));
            row.push(format!(
                "{:.2}",
                line_law.peaks as f64 / n / variants as f64
            ));
            row.push(format!("{:.2}", line_law.peaks_per_target));
            row.push(format!("{beta:.3}"));
        } else {
            row.push(format!("{beta:.3}"));
        }
        println!(
            "{label}: {lifts} lifts ({lift_time:.1} s), {:.1} s, tempo {:.2} letters/s, peaks/letter {:.2}, peaks/target {:.2}, β {:.3}",
            time,
            n / time,
            line_law.peaks as f64 / n / variants as f64,
            line_law.peaks_per_target,
            beta
        );
    }
    row.push(format!("{:.0} ms", elapsed * 1e3));
    if markdown {
        println!("| {} |", row.join(" | "));
    }
}
