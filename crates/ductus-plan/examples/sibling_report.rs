//! Allura (a filled script) against EMS Allure (its single-line sibling): each glyph's
//! regenerated movement — Allura's outline → centerlines → plans → mean movement — mapped onto
//! EMS Allure's pen paths by the best similarity (scale, rotation, translation), then the
//! Hausdorff distance between the two drawings in em of EMS Allure.
//!
//! `cargo run --release -p ductus-plan --example sibling_report` prints a Markdown summary and,
//! with `ROWS=1`, one row per glyph (the tables of `docs/centerlines.md`).

mod common;

use ductus_plan::measure::{fit_similarity, point_hausdorff};
use ductus_plan::{FitOptions, fit_char};
use kurbo::{ParamCurve, ParamCurveArclen, Point};

/// Points every `step` font units along every path of a glyph.
fn sample_paths(paths: &[kurbo::BezPath], step: f64) -> Vec<Point> {
    let mut out = Vec::new();
    for path in paths {
        for seg in path.segments() {
            let n = (seg.arclen(1e-3) / step).ceil().max(1.0) as usize;
            out.extend((0..=n).map(|k| seg.eval(k as f64 / n as f64)));
        }
    }
    out
}

fn main() {
    let allura = common::font("outline/Allura-Regular.ttf");
    let ems = common::font("svg-fonts/EMSAllure.svg");
    let chars: Vec<char> = ('a'..='z')
        .chain('A'..='Z')
        .filter(|c| allura.glyph(*c).is_some() && ems.glyph(*c).is_some())
        .collect();
    let (ea, ee) = (allura.metrics.units_per_em, ems.metrics.units_per_em);
    let rows = std::env::var_os("ROWS").is_some();
    if rows {
        println!("| glyph | strokes (Allura / EMS) | Hausdorff, % em | scale |");
        println!("|---|---|---|---|");
    }
    let mut distances = Vec::new();
    for &c in &chars {
        let fit = fit_char(&allura, c, &chars, &FitOptions::default()).unwrap();
        // Allura's regenerated movement, in em.
        let moving: Vec<Point> = fit
            .strokes
            .iter()
            .flat_map(|s| s.motion.positions.iter())
            .map(|p| Point::new(p[0] / ea, p[1] / ea))
            .collect();
        let fixed: Vec<Point> = sample_paths(&ems.glyph(c).unwrap().paths, 0.01 * ee)
            .into_iter()
            .map(|p| Point::new(p.x / ee, p.y / ee))
            .collect();
        let t = fit_similarity(&moving, &fixed);
        let moved: Vec<Point> = moving.iter().map(|&p| t.apply(p)).collect();
        let d = point_hausdorff(&moved, &fixed);
        if rows {
            let ems_strokes = ductus_font::pen_strokes(ems.glyph(c).unwrap(), &ems.metrics).len();
            println!(
                "| {c} | {} / {ems_strokes} | {:.2} | {:.3} |",
                fit.strokes.len(),
                100.0 * d,
                t.scale
            );
        }
        distances.push((d, c));
    }
    distances.sort_by(|a, b| a.0.total_cmp(&b.0));
    let at = |q: f64| distances[((distances.len() - 1) as f64 * q).round() as usize];
    let (median, p90, worst) = (at(0.5), at(0.9), at(1.0));
    println!(
        "{} glyphs (a–z, A–Z): Hausdorff after the similarity fit, median {:.2} % em, 90th \
         percentile {:.2} % em ({}), worst {:.2} % em ({})",
        distances.len(),
        100.0 * median.0,
        100.0 * p90.0,
        p90.1,
        100.0 * worst.0,
        worst.1
    );
}
