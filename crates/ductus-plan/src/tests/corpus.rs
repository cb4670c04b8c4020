//! Every broken glyph-set file in `tests/plans/broken` is rejected with a path and a reason; the
//! minimal document they were made from is accepted.

use crate::{Error, GlyphSet};

fn dir(relative: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/plans")
        .join(relative)
}

#[test]
fn the_minimal_document_is_valid_and_solves() {
    let text = std::fs::read_to_string(dir("minimal.json")).unwrap();
    let set = GlyphSet::from_json(&text).unwrap();
    let stroke = &set.glyphs[&'l'].strokes[0];
    let motion = crate::stroke_problem(stroke, &set.dynamics, set.units_per_em, 1.0)
        .unwrap()
        .mean()
        .unwrap();
    // 0.33 s at 100 Hz, one state more than steps.
    assert_eq!(motion.len(), 34);
    let end = motion.positions.last().unwrap();
    assert!(
        (end[0] - 100.0).abs() < 1.0 && end[1].abs() < 60.0,
        "{end:?}"
    );
}

#[test]
fn every_broken_document_is_rejected() {
    let mut seen = 0;
    for entry in std::fs::read_dir(dir("broken")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        seen += 1;
        let bytes = std::fs::read(&path).unwrap();
        let Ok(text) = String::from_utf8(bytes) else {
            // Not text: the CLI refuses it before parsing (random-bytes.json).
            continue;
        };
        match GlyphSet::from_json(&text) {
            Ok(_) => panic!("{} was accepted", path.display()),
            Err(Error::Json { reason, .. } | Error::Invalid { reason, .. }) => {
                assert!(!reason.is_empty(), "{}", path.display())
            }
            Err(other) => panic!("{}: unexpected {other:?}", path.display()),
        }
    }
    assert_eq!(seen, 16, "the corpus lost files");
}

/// The complete example of `docs/plan-format.md` is a valid glyph set.
#[test]
fn the_documented_example_is_valid() {
    let doc = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/plan-format.md"),
    )
    .unwrap();
    let example = doc
        .split("```json\n")
        .nth(1)
        .and_then(|s| s.split("```").next())
        .unwrap();
    let set = GlyphSet::from_json(example).unwrap();
    assert_eq!(set.glyphs.len(), 2);
    let l = &set.glyphs[&'l'];
    assert_eq!(l.kerning[&'t'], -20.0);
    assert!(l.strokes[0].targets[1].velocity.is_some());
    crate::stroke_problem(&l.strokes[0], &set.dynamics, set.units_per_em, 1.0)
        .unwrap()
        .mean()
        .unwrap();
}
