//! Dev only: dumps source, targets and motion of fitted glyphs as JSON lines.
use ductus_font::SourceFormat;
use ductus_plan::{FitOptions, fit_glyph};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = &args[1];
    let data = std::fs::read(path).unwrap();
    let ext = std::path::Path::new(path)
        .extension()
        .and_then(|e| e.to_str());
    let source = ductus_font::read(&data, SourceFormat::detect(ext, &data).unwrap()).unwrap();
    let em = source.metrics.units_per_em;
    let mut options = FitOptions::default();
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(f) = env("FIDELITY") {
        options.fidelity = f;
    }
    if let Some(v) = env("D") {
        options.dynamics.max_displacement = v;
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
    if let Some(v) = env("REL") {
        options.relevance = v;
    }
    if let Some(v) = env("SMOOTH") {
        options.smoothing = Some(v);
    }
    if let Ok(word) = std::env::var("WORD") {
        let chars: Vec<char> = {
            let mut v: Vec<char> = word.chars().filter(|c| *c != ' ').collect();
            v.sort();
            v.dedup();
            v
        };
        let set = ductus_plan::fit_source(&source, Some(&chars), &options)
            .unwrap()
            .set;
        let layout = ductus_plan::Layout::new(&set, ductus_plan::LayoutOptions::default()).unwrap();
        let variation = if std::env::var("NOISE").is_ok() {
            ductus_plan::Variation::default()
        } else {
            ductus_plan::Variation::NONE
        };
        let writer = ductus_plan::Writer::new(
            layout.clone(),
            ductus_plan::WriteOptions {
                variation,
                ..Default::default()
            },
        )
        .unwrap();
        let slots: Vec<_> = ductus_plan::place(&layout, &word, 10.0, 10.0, 1000.0, None).collect();
        let ink = writer.write_block(&slots, 0..1).unwrap();
        for w in &ink[0] {
            for st in w {
                let targets: Vec<_> = st
                    .targets
                    .iter()
                    .map(|t| serde_json::json!({"mean": t.mean, "cov": t.covariance}))
                    .collect();
                println!(
                    "{}",
                    serde_json::json!({"points": st.points, "vel": st.velocities, "acc": st.accelerations, "dt": st.dt, "targets": targets})
                );
            }
        }
        return;
    }
    for c in args[2].chars() {
        let glyph = source.glyph(c).unwrap();
        let strokes = ductus_font::pen_strokes(glyph, &source.metrics);
        let fit = fit_glyph(c, &strokes, glyph.advance, em, &options).unwrap();
        let mut out = Vec::new();
        for f in &fit.strokes {
            let mut line = Vec::new();
            kurbo::flatten(f.path.iter(), 1e-3 * em, |el| match el {
                kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => line.push([p.x, p.y]),
                _ => {}
            });
            let targets: Vec<_> = f.plan.targets.iter().map(|t| serde_json::json!({"mean": t.mean, "cov": t.covariance_matrix(), "duration": t.duration})).collect();
            out.push(serde_json::json!({"source": line, "targets": targets, "motion": f.motion.positions, "vel": f.motion.velocities, "dt": f.motion.dt, "deviation": f.deviation / em}));
        }
        println!(
            "{}",
            serde_json::json!({"char": c.to_string(), "em": em, "strokes": out})
        );
    }
}
