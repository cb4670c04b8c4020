//! The shared behaviour of the three timed-ink writers (options, pressure, call order, bad
//! strokes, determinism), and the real handwriting the format tests write.

use super::*;
use crate::{CsvInkWriter, InkmlWriter, JsonInkWriter};

use ductus_plan::{
    GlyphSet, InkStroke, Join, Layout, LayoutOptions, Variation, WriteOptions, Writer, place,
};

/// The embedded connected cursive (Hershey Scripts).
fn scripts() -> GlyphSet {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `text` written by `variants` variants of one hand (seed 7, neatness 0.3) at the default
/// 4 mm x-height, on one line 10 mm from the left and the top: for each variant its strokes
/// in writing order, words one after another.
pub(crate) fn handwriting(text: &str, variants: u64) -> Vec<Vec<InkStroke>> {
    let set = scripts();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let slots: Vec<_> = place(&layout, text, 10.0, 10.0, 190.0, None).collect();
    let writer = Writer::new(
        layout,
        WriteOptions {
            join: Join::Auto,
            variation: Variation::from_neatness(0.3).unwrap(),
            seed: 7,
            tempo: 1.0,
        },
    )
    .unwrap();
    writer
        .write_block(&slots, 0..variants)
        .unwrap()
        .into_iter()
        .map(|words| words.into_iter().flatten().collect())
        .collect()
}

/// Writes every variant (labelled `variant N`) through any of the writers.
pub(crate) fn write_all<T: TimedInkWriter>(
    mut writer: T,
    variants: &[Vec<InkStroke>],
) -> Result<T::Output> {
    for (v, strokes) in variants.iter().enumerate() {
        writer.begin_variant(&format!("variant {}", v + 1))?;
        for s in strokes {
            writer.stroke(s)?;
        }
        writer.end_variant()?;
    }
    writer.finish()
}

/// The three writers on one set of options, as bytes.
fn all_three(options: &InkOptions, variants: &[Vec<InkStroke>]) -> [Vec<u8>; 3] {
    [
        write_all(
            InkmlWriter::new(Vec::new(), options, Some("text")).unwrap(),
            variants,
        )
        .unwrap(),
        write_all(
            JsonInkWriter::new(Vec::new(), options, Some("text")).unwrap(),
            variants,
        )
        .unwrap(),
        write_all(
            CsvInkWriter::new(Vec::new(), options, Some("text")).unwrap(),
            variants,
        )
        .unwrap(),
    ]
}

#[test]
fn real_handwriting_has_the_speeds_the_pressure_default_assumes() {
    let ink = handwriting("minimum handwriting", 1);
    let (mut sum, mut n, mut fastest) = (0.0, 0usize, 0.0f64);
    for s in &ink[0] {
        crate::ink::validate(s, 0).unwrap();
        for i in 0..s.points.len() {
            sum += s.speed(i);
            fastest = fastest.max(s.speed(i));
            n += 1;
        }
    }
    let mean = sum / n as f64;
    // The default half speed (60 mm/s) sits within a factor of two of the mean speed, so the
    // derived pressure spans most of (0, 1] along real writing.
    let half = Pressure::default().half_speed;
    assert!(
        (0.5 * half..2.0 * half).contains(&mean),
        "mean speed {mean} mm/s, fastest {fastest}"
    );
    let p = Pressure::default();
    assert!(
        p.at(fastest) < 0.35,
        "fastest {fastest} mm/s: {}",
        p.at(fastest)
    );
}

#[test]
fn pressure_follows_its_model() {
    let p = Pressure::default();
    p.validate().unwrap();
    assert_eq!(p.at(0.0), 1.0);
    let half = p.half_speed;
    assert!((p.at(half) - 0.5).abs() < 1e-15);
    assert!((p.at(2.0 * half) - 1.0 / (1.0 + ductus_maths::powf(2f64, 1.5))).abs() < 1e-15);
    // Fast: the inverse power (v½ / v)^γ within 1 %.
    let fast = 500.0 * half;
    assert!((p.at(fast) / ductus_maths::powf(half / fast, 1.5) - 1.0).abs() < 0.01);
    let mut last = 1.0;
    for v in 1..200 {
        let now = p.at(f64::from(v));
        assert!(now < last && now > 0.0);
        last = now;
    }
}

#[test]
fn bad_options_are_named() {
    let cases = [
        (
            InkOptions {
                precision: 7,
                ..InkOptions::default()
            },
            "precision",
        ),
        (
            InkOptions {
                pressure: Some(Pressure {
                    exponent: 0.0,
                    ..Pressure::default()
                }),
                ..InkOptions::default()
            },
            "pressure exponent",
        ),
        (
            InkOptions {
                pressure: Some(Pressure {
                    half_speed: f64::NAN,
                    ..Pressure::default()
                }),
                ..InkOptions::default()
            },
            "pressure half_speed",
        ),
        (
            InkOptions {
                lift: PenLift {
                    pause: -1.0,
                    ..PenLift::default()
                },
                ..InkOptions::default()
            },
            "pen lift pause",
        ),
    ];
    for (options, name) in cases {
        for e in [
            InkmlWriter::new(Vec::new(), &options, None).unwrap_err(),
            JsonInkWriter::new(Vec::new(), &options, None).unwrap_err(),
            CsvInkWriter::new(Vec::new(), &options, None).unwrap_err(),
        ] {
            assert!(
                matches!(&e, Error::Option { name: n, .. } if *n == name),
                "{name}: {e}"
            );
        }
    }
}

/// Calls out of order are errors naming the fix, for every writer.
fn check_order<T: TimedInkWriter>(mut w: T) {
    let p = [[1.0, 2.0]];
    let z = [[0.0, 0.0]];
    let s = InkStroke::new(p.to_vec(), z.to_vec(), z.to_vec(), 0.01);
    let e = w.stroke(&s).unwrap_err().to_string();
    assert!(e.contains("begin_variant first"), "{e}");
    let e = w.end_variant().unwrap_err().to_string();
    assert!(e.contains("without an open variant"), "{e}");
    w.begin_variant("a").unwrap();
    let e = w.begin_variant("b").unwrap_err().to_string();
    assert!(e.contains("call end_variant first"), "{e}");
    w.stroke(&s).unwrap();
    let e = w.end_word().unwrap_err().to_string();
    assert!(e.contains("without an open word"), "{e}");
    w.begin_word("hi").unwrap();
    let e = w.begin_word("there").unwrap_err().to_string();
    assert!(e.contains("words do not nest"), "{e}");
    let e = w.end_variant().unwrap_err().to_string();
    assert!(e.contains("call end_word first"), "{e}");
    w.stroke(&s).unwrap();
    // finish closes the open word and variant.
    w.finish().unwrap();
}

#[test]
fn calls_out_of_order_are_errors() {
    let o = InkOptions::default();
    check_order(InkmlWriter::new(Vec::new(), &o, None).unwrap());
    check_order(JsonInkWriter::new(Vec::new(), &o, None).unwrap());
    check_order(CsvInkWriter::new(Vec::new(), &o, None).unwrap());
}

/// A bad stroke is an error naming it, writes nothing and leaves the time line as it was: the
/// output equals the output without the bad call.
fn check_bad_strokes<T: TimedInkWriter<Output = Vec<u8>>>(make: impl Fn() -> T) {
    let ink = handwriting("in", 1);
    let clean = write_all(make(), &ink).unwrap();
    let good = ink[0][0].clone();
    let mut nan = ink[0][0].points.clone();
    nan[3][0] = f64::NAN;
    let mut fast = ink[0][0].velocities.clone();
    fast[2][1] = 2.0 * MAX_RATE;
    let bad: [(InkStroke, &str); 5] = [
        (
            InkStroke {
                points: nan,
                ..good.clone()
            },
            "point 3",
        ),
        (
            InkStroke {
                velocities: good.velocities[1..].to_vec(),
                ..good.clone()
            },
            "velocities",
        ),
        (
            InkStroke {
                velocities: fast,
                ..good.clone()
            },
            "MAX_RATE",
        ),
        (InkStroke::new(vec![], vec![], vec![], 0.01), "no points"),
        (InkStroke { dt: 10.0, ..good }, "time step"),
    ];
    let mut w = make();
    w.begin_variant("variant 1").unwrap();
    for (k, s) in ink[0].iter().enumerate() {
        if k == 1 {
            for (call, (b, what)) in bad.iter().enumerate() {
                let e = w.stroke(b).unwrap_err().to_string();
                // Strokes are numbered by call: one good one came before.
                assert!(
                    e.contains(&format!("stroke {}", call + 1)) && e.contains(what),
                    "{what}: {e}"
                );
            }
        }
        w.stroke(s).unwrap();
    }
    w.end_variant().unwrap();
    assert!(
        w.finish().unwrap() == clean,
        "a failed stroke changed the output"
    );
}

#[test]
fn bad_strokes_are_errors_and_write_nothing() {
    let o = InkOptions {
        pressure: Some(Pressure::default()),
        ..InkOptions::default()
    };
    check_bad_strokes(|| InkmlWriter::new(Vec::new(), &o, Some("in")).unwrap());
    check_bad_strokes(|| JsonInkWriter::new(Vec::new(), &o, Some("in")).unwrap());
    check_bad_strokes(|| CsvInkWriter::new(Vec::new(), &o, Some("in")).unwrap());
}

#[test]
fn a_time_line_beyond_max_time_is_an_error() {
    // A very slow pen lift: 20 m in the air at 1 µm/s is 2·10⁷ s.
    let o = InkOptions {
        lift: PenLift {
            pause: 0.0,
            speed: 1e-3,
        },
        ..InkOptions::default()
    };
    let z = [[0.0; 2]];
    let mut w = JsonInkWriter::new(Vec::new(), &o, None).unwrap();
    w.begin_variant("v").unwrap();
    let at = |p: &'static [[f64; 2]]| InkStroke::new(p.to_vec(), z.to_vec(), z.to_vec(), 0.01);
    w.stroke(&at(&[[0.0, 0.0]])).unwrap();
    let e = w.stroke(&at(&[[20_000.0, 0.0]])).unwrap_err().to_string();
    assert!(e.contains("stroke 1") && e.contains("MAX_TIME"), "{e}");
    // The next variant starts a new time line.
    w.end_variant().unwrap();
    w.begin_variant("w").unwrap();
    w.stroke(&at(&[[20_000.0, 0.0]])).unwrap();
    w.finish().unwrap();
}

#[test]
fn same_strokes_same_bytes() {
    let ink = handwriting("minimum", 2);
    for options in [
        InkOptions::default(),
        InkOptions {
            pressure: Some(Pressure::default()),
            precision: 2,
            ..InkOptions::default()
        },
    ] {
        let a = all_three(&options, &ink);
        let b = all_three(&options, &handwriting("minimum", 2));
        assert!(a == b, "bytes differ between two runs");
        // And the two variants differ (the files are not trivially equal).
        assert_ne!(ink[0][0].points, ink[1][0].points);
    }
}

/// Words group their strokes under their text: nested trace groups with a truth annotation in
/// InkML, a `word` on each stroke in JSON; CSV rows stay as they are. Outside a word nothing
/// changes.
#[test]
fn words_carry_their_text() {
    let words = ["minimum", "wave"];
    let ink: Vec<Vec<InkStroke>> = words.iter().map(|w| handwriting(w, 1).remove(0)).collect();
    let o = InkOptions::default();
    fn grouped<T: TimedInkWriter>(mut w: T, words: &[&str], ink: &[Vec<InkStroke>]) -> T::Output {
        w.begin_variant("variant 1").unwrap();
        for (word, strokes) in words.iter().zip(ink) {
            w.begin_word(word).unwrap();
            for s in strokes {
                w.stroke(s).unwrap();
            }
            w.end_word().unwrap();
        }
        // A stroke outside any word.
        w.stroke(&ink[0][0]).unwrap();
        w.end_variant().unwrap();
        w.finish().unwrap()
    }
    let inkml = grouped(
        InkmlWriter::new(Vec::new(), &o, None).unwrap(),
        &words,
        &ink,
    );
    let text = String::from_utf8(inkml).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let groups: Vec<_> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "traceGroup")
        .collect();
    // The variant's group and one per word inside it.
    assert_eq!(groups.len(), 3);
    for (k, (word, strokes)) in words.iter().zip(&ink).enumerate() {
        let g = groups[k + 1];
        assert_eq!(g.parent_element(), Some(groups[0]));
        assert_eq!(
            g.attribute(("http://www.w3.org/XML/1998/namespace", "id")),
            Some(format!("v1w{}", k + 1).as_str())
        );
        let truth = g
            .children()
            .find(|n| n.tag_name().name() == "annotation")
            .unwrap();
        assert_eq!(truth.attribute("type"), Some("truth"));
        assert_eq!(truth.text(), Some(*word));
        let traces = g
            .children()
            .filter(|n| n.tag_name().name() == "trace")
            .count();
        assert_eq!(traces, strokes.len());
    }
    let outside = groups[0]
        .children()
        .filter(|n| n.tag_name().name() == "trace")
        .count();
    assert_eq!(outside, 1);

    let json = grouped(
        JsonInkWriter::new(Vec::new(), &o, None).unwrap(),
        &words,
        &ink,
    );
    let json: serde_json::Value = serde_json::from_slice(&json).unwrap();
    let strokes = json["variants"][0]["strokes"].as_array().unwrap();
    let expected: Vec<Option<&str>> = words
        .iter()
        .zip(&ink)
        .flat_map(|(w, s)| std::iter::repeat_n(Some(*w), s.len()))
        .chain([None])
        .collect();
    let found: Vec<Option<&str>> = strokes.iter().map(|s| s["word"].as_str()).collect();
    assert_eq!(found, expected);

    // CSV: the same rows as without words.
    let flat: Vec<Vec<InkStroke>> =
        vec![ink.iter().flatten().chain([&ink[0][0]]).cloned().collect()];
    let csv = grouped(
        CsvInkWriter::new(Vec::new(), &o, None).unwrap(),
        &words,
        &ink,
    );
    let plain = write_all(CsvInkWriter::new(Vec::new(), &o, None).unwrap(), &flat).unwrap();
    assert_eq!(csv, plain);
}
