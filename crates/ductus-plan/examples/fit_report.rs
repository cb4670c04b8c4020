//! Fits the glyphs of a single-line source and reports fidelity and kinematics.
//!
//! ```text
//! cargo run --release -p ductus-plan --example fit_report -- FILE [CHARS | ALL]
//! ```
//!
//! Prints per glyph the strokes, targets and Hausdorff deviation (in % of the em), then the worst
//! glyph and the speed–curvature exponent β over the set. With `MD=1` it prints one Markdown
//! table row instead (the rows of `docs/fidelity.md`); with `JSON=1` the fitted glyph set;
//! `FIDELITY=f` sets the fit's fidelity. Without CHARS: a–z.

use std::time::Instant;

use ductus_font::SourceFormat;
use ductus_plan::measure::PowerLawFit;
use ductus_plan::{FitOptions, fit_glyph, fit_source};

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
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(v) = env("D") {
        options.dynamics.max_displacement = v;
    }
    if let Some(v) = env("SA") {
        options.sigma_along = v;
    }
    if let Some(v) = env("SX") {
        options.sigma_across = v;
    }
    if let Some(v) = env("ORDER") {
        options.dynamics.order = v as usize;
    }
    if let Some(v) = env("TS") {
        options.dynamics.segment_time = v;
    }
    if let Some(v) = env("ST") {
        options.segment_time = v;
    }
    if let Some(f) = std::env::var("FIDELITY").ok().and_then(|f| f.parse().ok()) {
        options.fidelity = f;
    }
    if std::env::var("JSON").is_ok() {
        let fit = fit_source(&source, Some(&chars), &options).unwrap();
        print!("{}", fit.set.to_json());
        return;
    }
    let markdown = std::env::var("MD").is_ok();
    let mut law = PowerLawFit::default();
    let (mut worst, mut targets) = ((0.0f64, ' '), 0usize);
    let mut deviations = Vec::new();
    let mut far = 0.0f64;
    let (mut backward, mut moving) = (0usize, 0usize);
    let (mut stops, mut stroke_count) = (0usize, 0usize);
    let (mut minima, mut bent, mut straight_stops) = (0usize, 0usize, 0usize);
    let start = Instant::now();
    for &c in &chars {
        let Some(glyph) = source.glyph(c) else {
            continue;
        };
        let strokes = ductus_font::pen_strokes(glyph, &source.metrics);
        let t0 = Instant::now();
        let fit = fit_glyph(c, &strokes, glyph.advance, em, &options).unwrap();
        let count: usize = fit.plan.strokes.iter().map(|s| s.targets.len()).sum();
        targets += count;
        let deviation = fit.deviation() / em;
        if deviation > worst.0 {
            worst = (deviation, c);
        }
        if !fit.strokes.is_empty() {
            deviations.push(deviation);
        }
        for (stroke, s) in strokes.iter().zip(&fit.strokes) {
            let mut line = Vec::new();
            kurbo::flatten(stroke.path.iter(), 1e-3 * em, |el| match el {
                kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => line.push(p),
                _ => {}
            });
            // Steps where the pen runs against the stroke's direction at the nearest point of it
            // (faster than 10 % of its peak): backing up, not writing.
            let top = s
                .motion
                .velocities
                .iter()
                .map(|v| v[0].hypot(v[1]))
                .fold(0.0, f64::max);
            for (p, v) in s.motion.positions.iter().zip(&s.motion.velocities) {
                let speed = v[0].hypot(v[1]);
                if speed < 0.1 * top || line.len() < 2 {
                    continue;
                }
                let k = (0..line.len() - 1)
                    .min_by(|&a, &b| {
                        let da = ductus_plan::measure::distance_to_polyline(
                            kurbo::Point::new(p[0], p[1]),
                            &line[a..a + 2],
                        );
                        let db = ductus_plan::measure::distance_to_polyline(
                            kurbo::Point::new(p[0], p[1]),
                            &line[b..b + 2],
                        );
                        da.total_cmp(&db)
                    })
                    .unwrap_or(0);
                let d = line[k + 1] - line[k];
                if d.hypot() > 0.0 && (v[0] * d.x + v[1] * d.y) / (speed * d.hypot()) < -0.5 {
                    backward += 1;
                }
                moving += 1;
            }
            for t in &s.plan.targets {
                let d = ductus_plan::measure::distance_to_polyline(
                    kurbo::Point::new(t.mean[0], t.mean[1]),
                    &line,
                );
                far = far.max(d / em);
            }
        }
        for s in &fit.strokes {
            let speeds: Vec<f64> = s
                .motion
                .velocities
                .iter()
                .map(|v| v[0].hypot(v[1]))
                .collect();
            let top = speeds.iter().copied().fold(0.0, f64::max);
            let n = speeds.len();
            stroke_count += 1;
            let curv: Vec<f64> = s
                .motion
                .velocities
                .iter()
                .zip(&s.motion.accelerations)
                .map(|(v, a)| {
                    let sp = v[0].hypot(v[1]);
                    if sp > 1e-9 {
                        (v[0] * a[1] - v[1] * a[0]).abs() / sp.powi(3)
                    } else {
                        0.0
                    }
                })
                .collect();
            let mut sorted: Vec<f64> = curv[1..n - 1].to_vec();
            sorted.sort_by(f64::total_cmp);
            let median_k = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
            for t in 2..n.saturating_sub(2) {
                if speeds[t] < speeds[t - 1] && speeds[t] <= speeds[t + 1] && speeds[t] > 0.02 * top
                {
                    minima += 1;
                    let k = curv[t - 1].max(curv[t]).max(curv[t + 1]);
                    if k > median_k {
                        bent += 1;
                    }
                    if speeds[t] < 0.15 * top && (n / 10..n - n / 10).contains(&t) {
                        stops += 1;
                        if k <= median_k {
                            straight_stops += 1;
                        }
                    }
                }
            }
            let peak = s
                .motion
                .velocities
                .iter()
                .map(|v| v[0].hypot(v[1]))
                .fold(0.0, f64::max);
            law.add(
                &s.motion.velocities,
                &s.motion.accelerations,
                0.05 * peak,
                0.5 / em,
            );
        }
        if std::env::var("STROKES").is_ok() {
            for (i, (st, f)) in strokes.iter().zip(&fit.strokes).enumerate() {
                println!(
                    "  stroke {i}: {:?}, length {:.3} em, {} targets, {} steps, deviation {:.2} % em, entry {:?}",
                    st.kind,
                    kurbo::ParamCurveArclen::arclen(&st.path.segments().next().unwrap(), 1e-6) / em,
                    f.plan.targets.len(),
                    f.motion.len(),
                    100.0 * f.deviation / em,
                    st.entry
                );
            }
        }
        if !markdown {
            println!(
                "{c}: {} strokes, {count} targets, deviation {:.2} % em, {:.1} ms",
                strokes.len(),
                100.0 * deviation,
                t0.elapsed().as_secs_f64() * 1e3
            );
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    deviations.sort_by(f64::total_cmp);
    let median = deviations.get(deviations.len() / 2).copied().unwrap_or(0.0);
    let law = law.fit();
    let (beta, r2) = law.map_or((f64::NAN, f64::NAN), |l| (l.beta, l.r_squared));
    let name = std::path::Path::new(path)
        .file_name()
        .unwrap()
        .to_string_lossy();
    if markdown {
        println!(
            "| {name} | {} | {:.1} | {:.2} % | {:.2} % (`{}`) | {:.1} % | {:.1} % | {:.0} % | {beta:.3} | {r2:.2} | {:.0} ms |",
            chars.len(),
            targets as f64 / chars.len() as f64,
            100.0 * median,
            100.0 * worst.0,
            worst.1,
            100.0 * far,
            100.0 * backward as f64 / moving.max(1) as f64,
            100.0 * bent as f64 / minima.max(1) as f64,
            elapsed * 1e3
        );
    } else {
        println!(
            "{name}: worst {:.2} % em ({:?}), median {:.2} % em, {targets} targets, β = {beta:.3} \
             (R² = {r2:.2}), means up to {:.1} % em off the path, {:.2} stops per stroke ({:.2} outside bends), {:.0} % of {minima} speed minima in bends, {:.2} % of moving steps backwards, {:.1} ms",
            100.0 * worst.0,
            worst.1,
            100.0 * median,
            100.0 * far,
            stops as f64 / stroke_count.max(1) as f64,
            straight_stops as f64 / stroke_count.max(1) as f64,
            100.0 * bent as f64 / minima.max(1) as f64,
            100.0 * backward as f64 / moving.max(1) as f64,
            elapsed * 1e3
        );
    }
}
