//! Fits the glyphs of a source and prints, per glyph, targets and deviation; then β.
//!
//! `cargo run --release -p ductus-plan --example fit_report -- FILE [CHARS]`

use std::time::Instant;

use ductus_font::{PenStroke, SourceFormat, StrokeKind};
use ductus_plan::measure::PowerLawFit;
use ductus_plan::{FitOptions, fit_glyph};
use kurbo::{ParamCurve, ParamCurveDeriv, PathSeg, Vec2};

fn naive(path: &kurbo::BezPath) -> PenStroke {
    let segs: Vec<PathSeg> = path.segments().collect();
    let unit = |v: Vec2| {
        if v.hypot() > 0.0 {
            v / v.hypot()
        } else {
            Vec2::new(1.0, 0.0)
        }
    };
    let first = segs.first().copied();
    let last = segs.last().copied();
    PenStroke {
        path: path.clone(),
        kind: StrokeKind::Main,
        entry: first.map_or(kurbo::Point::ZERO, |s| s.eval(0.0)),
        entry_tangent: first.map_or(Vec2::new(1.0, 0.0), |s| unit(deriv(s, 0.0))),
        exit: last.map_or(kurbo::Point::ZERO, |s| s.eval(1.0)),
        exit_tangent: last.map_or(Vec2::new(1.0, 0.0), |s| unit(deriv(s, 1.0))),
    }
}

fn deriv(s: PathSeg, t: f64) -> Vec2 {
    match s {
        PathSeg::Line(l) => l.p1 - l.p0,
        PathSeg::Quad(q) => q.deriv().eval(t).to_vec2(),
        PathSeg::Cubic(c) => c.deriv().eval(t).to_vec2(),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = &args[1];
    let chars: Vec<char> = args
        .get(2)
        .map_or("abcdefghijklmnopqrstuvwxyz".chars().collect(), |s| {
            s.chars().collect()
        });
    let data = std::fs::read(path).unwrap();
    let ext = std::path::Path::new(path)
        .extension()
        .and_then(|e| e.to_str());
    let source = ductus_font::read(&data, SourceFormat::detect(ext, &data).unwrap()).unwrap();
    let em = source.metrics.units_per_em;
    let chars: Vec<char> = if args.get(2).is_some_and(|a| a == "ALL") {
        source.glyphs.keys().copied().collect()
    } else {
        chars
    };
    let mut options = FitOptions::default();
    if let Ok(f) = std::env::var("FIDELITY") {
        options.fidelity = f.parse().unwrap();
    }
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
    if let Some(v) = env("ST") {
        options.segment_time = v;
    }
    if let Some(v) = env("TS") {
        options.dynamics.segment_time = v;
    }
    if let Some(v) = env("ORDER") {
        options.dynamics.order = v as usize;
    }
    if std::env::var("JSON").is_ok() {
        let fit = ductus_plan::fit_source(&source, Some(&chars), &options).unwrap();
        print!("{}", fit.set.to_json());
        return;
    }
    let mut law = PowerLawFit::default();
    let start = Instant::now();
    let (mut worst, mut total_targets) = (0.0f64, 0);
    for c in chars {
        let Some(glyph) = source.glyph(c) else {
            continue;
        };
        let mut strokes = ductus_font::pen_strokes(glyph, &source.metrics);
        if strokes.is_empty() {
            strokes = glyph.paths.iter().map(naive).collect();
        }
        let t0 = Instant::now();
        let fit = fit_glyph(c, &strokes, glyph.advance, em, &options).unwrap();
        let targets: usize = fit.plan.strokes.iter().map(|s| s.targets.len()).sum();
        total_targets += targets;
        worst = worst.max(fit.deviation() / em);
        for s in &fit.strokes {
            law.add(
                &s.motion.velocities,
                &s.motion.accelerations,
                0.05 * em,
                0.5 / em,
            );
        }
        println!(
            "{c}: {} strokes, {targets} targets, deviation {:.2} % em, {:.1} ms",
            strokes.len(),
            100.0 * fit.deviation() / em,
            t0.elapsed().as_secs_f64() * 1e3
        );
    }
    println!(
        "worst {:.2} % em, {total_targets} targets, {:.1} ms total",
        100.0 * worst,
        start.elapsed().as_secs_f64() * 1e3
    );
    println!("{:?}", law.fit());
}
