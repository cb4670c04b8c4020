//! Draws words of a glyph set, joined by concatenation, as an SVG (for looking, not for use).
//!
//! `cargo run --release -p ductus-plan --example word_sheet -- GLYPHS.json WORD... > words.svg`

use ductus_plan::{GlyphSet, Join, stroke_problem, word_plan};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let set = GlyphSet::from_json(&std::fs::read_to_string(&args[1]).unwrap()).unwrap();
    let em = set.units_per_em;
    let scale = 40.0 / em;
    let mut out = String::new();
    let mut y = 0.0;
    for word in &args[2..] {
        y += 1.4 * em;
        let plan = word_plan(&set, &word.chars().collect::<Vec<_>>(), Join::Auto, 0.0).unwrap();
        for stroke in &plan.strokes {
            let m = stroke_problem(&stroke.plan, &set.dynamics, em, 1.0)
                .unwrap()
                .mean()
                .unwrap();
            let pts: Vec<String> = m
                .positions
                .iter()
                .map(|p| format!("{:.2},{:.2}", 10.0 + p[0] * scale, (y - p[1]) * scale))
                .collect();
            out.push_str(&format!(
                "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1\" points=\"{}\"/>\n",
                pts.join(" ")
            ));
        }
    }
    println!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"600\" height=\"{:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{out}</svg>",
        (y + 0.6 * em) * scale
    );
}
