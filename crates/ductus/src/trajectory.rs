//! The mean pen movement of each glyph of a text, in the set's font units (y up), as CSV rows or
//! one JSON document (`ductus trajectory`). Letters are not joined: each stroke is solved on its
//! own, from t = 0 at its start.

use std::fmt::Write as _;

use ductus_plan::{GlyphSet, Motion, StrokeKind, stroke_problem};
use ductus_render::text::fixed;
use rayon::prelude::*;

use crate::{Error, Result, label};

/// Most characters of one text: one run writes at most this many glyphs (a long novel chapter).
pub const MAX_TEXT_CHARS: usize = 100_000;

/// Decimals of `t`, seconds (µs).
const TIME_DECIMALS: usize = 6;
/// Decimals of positions and velocities, font units.
const VALUE_DECIMALS: usize = 4;

/// The `format` tag of the JSON output.
pub const FORMAT: &str = "ductus-trajectory";
/// Its version.
pub const VERSION: u32 = 1;

/// The solved strokes of one character of the text.
#[derive(Clone, Debug)]
pub struct GlyphMotion {
    /// Its index in the text (characters, spaces included).
    pub index: usize,
    /// The character.
    pub c: char,
    /// Its strokes in order: their kind and mean movement.
    pub strokes: Vec<(StrokeKind, Motion)>,
}

/// The mean movement of every stroke of every character, in text order (strokes solved in
/// parallel, results in order).
pub fn mean_motions(set: &GlyphSet, text: &[char], speed: f64) -> Result<Vec<GlyphMotion>> {
    let jobs: Vec<(usize, char, usize)> = text
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            let n = set.glyphs.get(c).map_or(0, |g| g.strokes.len());
            (0..n).map(move |s| (i, *c, s))
        })
        .collect();
    let solved: Vec<Result<Motion>> = jobs
        .par_iter()
        .map(|&(i, c, s)| {
            let stroke = &set.glyphs[&c].strokes[s];
            stroke_problem(stroke, &set.dynamics, set.units_per_em, speed)
                .and_then(|p| p.mean())
                .map_err(|e| {
                    Error::from(e).at(format!("glyph {} (text index {i}), stroke {s}", label(c)))
                })
        })
        .collect();
    let mut glyphs: Vec<GlyphMotion> = text
        .iter()
        .enumerate()
        .map(|(index, &c)| GlyphMotion {
            index,
            c,
            strokes: Vec::new(),
        })
        .collect();
    for ((i, c, s), motion) in jobs.into_iter().zip(solved) {
        let kind = set.glyphs[&c].strokes[s].kind;
        glyphs[i].strokes.push((kind, motion?));
    }
    Ok(glyphs)
}

fn kind_name(kind: StrokeKind) -> &'static str {
    match kind {
        StrokeKind::Main => "main",
        StrokeKind::Delayed => "delayed",
    }
}

/// The rows of `glyphs` as CSV: `glyph,char,stroke,kind,step,t,x,y,vx,vy`, a row per step.
pub fn to_csv(glyphs: &[GlyphMotion]) -> String {
    let mut out = String::from("glyph,char,stroke,kind,step,t,x,y,vx,vy\n");
    for g in glyphs {
        let c = csv_field(g.c);
        for (s, (kind, motion)) in g.strokes.iter().enumerate() {
            for (step, (p, v)) in motion.positions.iter().zip(&motion.velocities).enumerate() {
                let _ = writeln!(
                    out,
                    "{},{c},{s},{},{step},{},{},{},{},{}",
                    g.index,
                    kind_name(*kind),
                    fixed(step as f64 * motion.dt, TIME_DECIMALS),
                    fixed(p[0], VALUE_DECIMALS),
                    fixed(p[1], VALUE_DECIMALS),
                    fixed(v[0], VALUE_DECIMALS),
                    fixed(v[1], VALUE_DECIMALS),
                );
            }
        }
    }
    out
}

/// A character as a CSV field, quoted when it is a comma, a quote or a control character.
fn csv_field(c: char) -> String {
    if c == '"' {
        "\"\"\"\"".to_owned()
    } else if c == ',' || c.is_control() {
        format!("\"{c}\"")
    } else {
        c.to_string()
    }
}

/// `glyphs` as one JSON document ("ductus-trajectory", `docs/formats.md`): the glyphs, their
/// strokes and their points `[t, x, y, vx, vy]`.
pub fn to_json(set: &GlyphSet, glyphs: &[GlyphMotion]) -> String {
    let number = |v: f64| serde_json::Value::from(v).to_string();
    let mut out = String::new();
    let _ = writeln!(out, "{{");
    let _ = writeln!(out, "  \"format\": \"{FORMAT}\",");
    let _ = writeln!(out, "  \"version\": {VERSION},");
    let _ = writeln!(out, "  \"units_per_em\": {},", number(set.units_per_em));
    let _ = writeln!(out, "  \"dt\": {},", number(set.dynamics.dt));
    out.push_str("  \"glyphs\": [");
    for (gi, g) in glyphs.iter().enumerate() {
        out.push_str(if gi == 0 { "\n" } else { ",\n" });
        let c = serde_json::Value::from(g.c.to_string()).to_string();
        let _ = write!(
            out,
            "    {{ \"index\": {}, \"char\": {c}, \"strokes\": [",
            g.index
        );
        for (si, (kind, motion)) in g.strokes.iter().enumerate() {
            out.push_str(if si == 0 { "\n" } else { ",\n" });
            let _ = write!(
                out,
                "      {{ \"kind\": \"{}\", \"points\": [",
                kind_name(*kind)
            );
            for (step, (p, v)) in motion.positions.iter().zip(&motion.velocities).enumerate() {
                out.push_str(if step == 0 { "\n" } else { ",\n" });
                let _ = write!(
                    out,
                    "        [{}, {}, {}, {}, {}]",
                    fixed(step as f64 * motion.dt, TIME_DECIMALS),
                    fixed(p[0], VALUE_DECIMALS),
                    fixed(p[1], VALUE_DECIMALS),
                    fixed(v[0], VALUE_DECIMALS),
                    fixed(v[1], VALUE_DECIMALS),
                );
            }
            out.push_str(if motion.is_empty() {
                "] }"
            } else {
                "\n      ] }"
            });
        }
        out.push_str(if g.strokes.is_empty() {
            "] }"
        } else {
            "\n    ] }"
        });
    }
    out.push_str(if glyphs.is_empty() { "]\n" } else { "\n  ]\n" });
    out.push_str("}\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ductus_render::text::fixed;

    #[test]
    fn fields_and_numbers() {
        assert_eq!(csv_field(','), "\",\"");
        assert_eq!(csv_field('"'), "\"\"\"\"");
        assert_eq!(csv_field('a'), "a");
        assert_eq!(fixed(-0.00001, 4), "0.0000");
        assert_eq!(fixed(2.5, 6), "2.500000");
    }

    #[test]
    fn json_of_glyphs_without_strokes_is_valid() {
        let glyphs = [
            GlyphMotion {
                index: 0,
                c: ' ',
                strokes: vec![],
            },
            GlyphMotion {
                index: 1,
                c: '"',
                strokes: vec![(
                    StrokeKind::Delayed,
                    Motion {
                        dt: 0.01,
                        positions: vec![[1.0, 2.0], [-0.0, 3.0]],
                        velocities: vec![[0.0, 0.0], [1.0, -1.0]],
                        accelerations: vec![],
                    },
                )],
            },
        ];
        let set = GlyphSet::from_json(
            r#"{"format":"ductus-glyph-set","version":1,"name":"n","source":"s","licence":"l",
            "units_per_em":1000,"metrics":{"ascender":800,"descender":-200},
            "dynamics":{"order":4,"dt":0.01,"max_displacement":50,"segment_time":0.15},
            "glyphs":{}}"#,
        )
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&to_json(&set, &glyphs)).unwrap();
        assert_eq!(v["glyphs"][0]["strokes"].as_array().unwrap().len(), 0);
        assert_eq!(v["glyphs"][1]["char"], "\"");
        assert_eq!(v["glyphs"][1]["strokes"][0]["kind"], "delayed");
        assert_eq!(
            v["glyphs"][1]["strokes"][0]["points"][1],
            serde_json::json!([0.01, 0.0, 3.0, 1.0, -1.0])
        );
        let v: serde_json::Value = serde_json::from_str(&to_json(&set, &[])).unwrap();
        assert!(v["glyphs"].as_array().unwrap().is_empty());
    }
}
