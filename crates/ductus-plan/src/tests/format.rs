//! The JSON format: round trip, and every kind of bad document rejected with its path.

use std::collections::BTreeMap;

use crate::model::{Anchor, Dynamics, Ellipse, GlyphPlan, GlyphSet, Metrics, StrokePlan, Target};
use crate::{Error, FORMAT, StrokeKind, VERSION};

pub(crate) fn small_set() -> GlyphSet {
    let target = |x: f64, y: f64| Target {
        mean: [x, y],
        ellipse: Some(Ellipse {
            theta: 0.3,
            a: 20.0,
            b: 8.0,
        }),
        covariance: None,
        duration: 0.12,
        velocity: None,
    };
    let anchor = Anchor {
        point: [0.0, 0.0],
        tangent: [1.0, 0.0],
    };
    let stroke = StrokePlan {
        kind: StrokeKind::Main,
        entry: anchor,
        exit: anchor,
        targets: vec![target(0.0, 0.0), target(100.0, 300.0), target(200.0, 0.0)],
        width: Some(40.0),
    };
    let mut glyphs = BTreeMap::new();
    glyphs.insert(
        'v',
        GlyphPlan {
            advance: 250.0,
            kerning: BTreeMap::from([('a', -12.5)]),
            strokes: vec![stroke],
        },
    );
    glyphs.insert(
        ' ',
        GlyphPlan {
            advance: 200.0,
            kerning: BTreeMap::new(),
            strokes: vec![],
        },
    );
    GlyphSet {
        format: FORMAT.into(),
        version: VERSION,
        name: "test".into(),
        source: "hand-made".into(),
        licence: "CC0".into(),
        units_per_em: 1000.0,
        metrics: Metrics {
            ascender: 800.0,
            descender: -200.0,
            x_height: Some(500.0),
            cap_height: None,
        },
        dynamics: Dynamics {
            order: 4,
            dt: 0.01,
            max_displacement: 50.0,
            segment_time: 0.15,
        },
        glyphs,
    }
}

#[test]
fn round_trip_is_exact() {
    let set = small_set();
    let text = set.to_json();
    let back = GlyphSet::from_json(&text).unwrap();
    assert_eq!(back, set);
    assert_eq!(back.to_json(), text, "writing is deterministic");
    assert!(text.contains("\"format\": \"ductus-glyph-set\""));
}

/// Every double reads back as the one written, however its digits came (a fuzzer's plan: an
/// advance of 1.0777777777777779e74, which the fast float parser read one unit in the last
/// place off, so that a set written and read again differed from itself).
#[test]
fn every_number_reads_back_as_written() {
    let mut set = small_set();
    for advance in [
        1.077_777_777_777_777_9e74,
        0.1 + 0.2,
        5e-324,
        f64::MAX,
        -2.225e-308,
    ] {
        set.glyphs.get_mut(&'v').unwrap().advance = advance;
        let back = GlyphSet::from_json(&set.to_json()).unwrap();
        assert_eq!(
            back.glyphs[&'v'].advance.to_bits(),
            advance.to_bits(),
            "{advance:e}"
        );
    }
}

/// Replaces the first occurrence of `from` in the JSON of the small set by `to` and parses it.
fn broken(from: &str, to: &str) -> Error {
    let text = small_set().to_json();
    assert!(text.contains(from), "{from} not in the document");
    GlyphSet::from_json(&text.replacen(from, to, 1)).unwrap_err()
}

/// A character given twice (as a glyph here; kerning keys are read alike) is refused, naming it: JSON
/// allows it, and a reader that kept one of the two would lose the other without a word.
#[test]
fn a_character_given_twice_is_refused() {
    let text = small_set().to_json();
    let glyphs = text.find("\"glyphs\": {").expect("the glyphs");
    let doubled = format!(
        "{}\"glyphs\": {{\n    \"v\": {{\"advance\": 1, \"strokes\": []}},{}",
        &text[..glyphs],
        &text[glyphs + "\"glyphs\": {".len()..]
    );
    let e = GlyphSet::from_json(&doubled).unwrap_err();
    let (path, reason) = path_and_reason(&e);
    assert_eq!(path, "glyphs");
    assert!(
        reason.contains("the character 'v' is given twice"),
        "{reason}"
    );
}

fn path_and_reason(e: &Error) -> (String, String) {
    match e {
        Error::Json { path, reason } | Error::Invalid { path, reason } => {
            (path.clone(), reason.clone())
        }
        other => panic!("unexpected error {other:?}"),
    }
}

#[test]
fn bad_documents_name_the_path() {
    let cases: &[(&str, &str, &str, &str)] = &[
        // (replace, by, expected path, words in the reason)
        (
            "\"name\": \"test\"",
            "\"name\": \"test\", \"colour\": 1",
            "colour",
            "unknown field `colour`",
        ),
        (
            "\"duration\": 0.12",
            "\"duration\": -0.12",
            "glyphs.v.strokes[0].targets[0].duration",
            "positive",
        ),
        (
            "\"duration\": 0.12",
            "\"duration\": 0.001",
            "glyphs.v.strokes[0].targets[0].duration",
            "shorter than one time step",
        ),
        (
            "\"a\": 20.0",
            "\"a\": 0.0",
            "glyphs.v.strokes[0].targets[0].ellipse.a",
            "positive",
        ),
        (
            "\"b\": 8.0",
            "\"b\": 1e-9",
            "glyphs.v.strokes[0].targets[0].ellipse",
            "near singular",
        ),
        (
            "\"mean\": [",
            "\"wobble\": 1, \"mean\": [",
            "glyphs.v.strokes[0].targets[0]",
            "unknown field `wobble`",
        ),
        (
            "\"format\": \"ductus-glyph-set\"",
            "\"format\": \"other\"",
            "format",
            "expected",
        ),
        (
            "\"version\": 2",
            "\"version\": 9",
            "version",
            "not supported",
        ),
        ("\"order\": 4", "\"order\": 0", "dynamics.order", "1..="),
        (
            "\"dt\": 0.01",
            "\"dt\": \"fast\"",
            "dynamics.dt",
            "invalid type",
        ),
        (
            "\"units_per_em\": 1000.0",
            "\"units_per_em\": 1e999",
            "units_per_em",
            "",
        ),
        (
            "\"kind\": \"main\"",
            "\"kind\": \"sideways\"",
            "glyphs.v.strokes[0].kind",
            "unknown variant",
        ),
        ("\"v\": {", "\"vw\": {", "glyphs", "character"),
        (
            "\"ascender\": 800.0",
            "\"ascender\": -300.0",
            "metrics",
            "above descender",
        ),
    ];
    for (from, to, path, words) in cases {
        let e = broken(from, to);
        let (p, reason) = path_and_reason(&e);
        assert!(
            p.starts_with(path),
            "{from} → {to}: path {p:?}, expected {path:?} ({reason})"
        );
        assert!(
            reason.contains(words),
            "{from} → {to}: reason {reason:?} lacks {words:?}"
        );
    }
}

#[test]
fn covariance_matrices_are_checked() {
    let mut set = small_set();
    let stroke = &mut set.glyphs.get_mut(&'v').unwrap().strokes[0];
    stroke.targets[1].ellipse = None;
    stroke.targets[1].covariance = Some([[4.0, 1.0], [1.0, 9.0]]);
    set.validate().unwrap();
    let check = |c: [[f64; 2]; 2], words: &str| {
        let mut s = set.clone();
        s.glyphs.get_mut(&'v').unwrap().strokes[0].targets[1].covariance = Some(c);
        let (path, reason) = path_and_reason(&s.validate().unwrap_err());
        assert!(
            path.starts_with("glyphs.v.strokes[0].targets[1].covariance"),
            "{path}"
        );
        assert!(reason.contains(words), "{reason}");
    };
    check([[4.0, 3.0], [3.0, 2.0]], "not positive definite");
    check([[4.0, 1.0], [0.0, 9.0]], "not symmetric");
    check([[f64::NAN, 0.0], [0.0, 1.0]], "finite");
    let mut both = set.clone();
    both.glyphs.get_mut(&'v').unwrap().strokes[0].targets[1].ellipse = Some(Ellipse {
        theta: 0.0,
        a: 1.0,
        b: 1.0,
    });
    assert!(
        path_and_reason(&both.validate().unwrap_err())
            .1
            .contains("not both")
    );
    let mut none = set.clone();
    none.glyphs.get_mut(&'v').unwrap().strokes[0].targets[1].covariance = None;
    assert!(
        path_and_reason(&none.validate().unwrap_err())
            .1
            .contains("needs")
    );
}

#[test]
fn not_json_is_an_error_not_a_panic() {
    for text in [
        "",
        "{",
        "[]",
        "null",
        "{\"format\": 1}",
        "\u{feff}{}",
        "{} trailing",
    ] {
        assert!(GlyphSet::from_json(text).is_err(), "{text:?}");
    }
}

#[test]
fn ellipse_covariance_matches_eq_9() {
    // θ = 90°: the a axis is vertical.
    let c = Ellipse {
        theta: std::f64::consts::FRAC_PI_2,
        a: 3.0,
        b: 2.0,
    }
    .covariance();
    assert!(
        (c[0][0] - 4.0).abs() < 1e-12 && (c[1][1] - 9.0).abs() < 1e-12 && c[0][1].abs() < 1e-12
    );
    let c = Ellipse {
        theta: std::f64::consts::FRAC_PI_4,
        a: 3.0,
        b: 1.0,
    }
    .covariance();
    assert!((c[0][1] - 4.0).abs() < 1e-12 && (c[0][0] - 5.0).abs() < 1e-12);
}
