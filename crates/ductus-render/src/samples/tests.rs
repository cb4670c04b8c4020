//! JSON parses with serde_json and CSV by RFC 4180 into the strokes written, on real
//! handwriting: numbers within the printed precision, times on the PenLift time line.

use super::*;
use crate::Pressure;
use crate::ink::PenLift;
use crate::timed::tests::{handwriting, write_all};

use ductus_plan::InkStroke;
use serde_json::Value;

const LIFT: PenLift = PenLift {
    pause: 0.2,
    speed: 120.0,
};

/// The options of these tests: [`LIFT`], without and with pressure.
fn lift_options() -> [InkOptions; 2] {
    [None, Some(Pressure::default())].map(|pressure| InkOptions {
        lift: LIFT,
        pressure,
        ..InkOptions::default()
    })
}

/// Half a unit of the last decimal, and the float error of the parse.
fn within(printed: f64, exact: f64, decimals: i32) -> bool {
    (printed - exact).abs()
        <= 0.5 * ductus_maths::powi(10f64, -decimals) + 1e-9 * exact.abs().max(1.0)
}

/// Checks one variant's strokes given as (start, samples of [t, x, y, vx, vy, ax, ay, p?]).
fn check_variant(strokes: &[(f64, Vec<Vec<f64>>)], ink: &[InkStroke], pressure: Option<Pressure>) {
    assert_eq!(strokes.len(), ink.len());
    let mut end: Option<(f64, [f64; 2])> = None;
    for ((start, samples), s) in strokes.iter().zip(ink) {
        assert_eq!(samples.len(), s.points.len());
        assert_eq!(samples[0][0], *start);
        match end {
            None => assert_eq!(*start, 0.0),
            Some((t, at)) => {
                let want = LIFT.time(at, s.points[0]);
                assert!(
                    (start - t - want).abs() <= 1.01e-6,
                    "gap {} s, PenLift {want} s",
                    start - t
                );
            }
        }
        for (i, row) in samples.iter().enumerate() {
            assert_eq!(row.len(), 7 + usize::from(pressure.is_some()));
            assert!(within(row[0], start + i as f64 * s.dt, 6), "t {}", row[0]);
            if i > 0 {
                assert!(row[0] > samples[i - 1][0]);
            }
            let exact = [
                s.points[i][0],
                s.points[i][1],
                s.velocities[i][0],
                s.velocities[i][1],
                s.accelerations[i][0],
                s.accelerations[i][1],
            ];
            for (k, e) in exact.iter().enumerate() {
                assert!(
                    within(row[k + 1], *e, 3),
                    "sample {i}, field {k}: {} vs {e}",
                    row[k + 1]
                );
            }
            if let Some(p) = pressure {
                assert!(within(row[7], p.at(s.speed(i)), 3));
            }
        }
        end = Some((samples.last().unwrap()[0], *s.points.last().unwrap()));
    }
}

#[test]
fn json_parses_and_round_trips_real_handwriting() {
    let ink = handwriting("minimum handwriting", 2);
    for options in lift_options() {
        let pressure = options.pressure;
        let bytes = write_all(
            JsonInkWriter::new(Vec::new(), &options, Some("minimum \"handwriting\"\n")).unwrap(),
            &ink,
        )
        .unwrap();
        let doc: Value = serde_json::from_slice(&bytes).unwrap();
        assert_eq!(doc["format"], "ductus-ink");
        assert_eq!(doc["version"], 1);
        assert_eq!(doc["text"], "minimum \"handwriting\"\n");
        assert_eq!(doc["units"]["ax"], "mm/s^2");
        assert_eq!(doc["pen_lift"]["pause"], 0.2);
        assert_eq!(doc["pen_lift"]["speed"], 120.0);
        match pressure {
            None => assert!(doc["pressure"].is_null()),
            Some(p) => {
                assert_eq!(doc["pressure"]["half_speed"], p.half_speed);
                assert_eq!(doc["pressure"]["exponent"], p.exponent);
            }
        }
        let variants = doc["variants"].as_array().unwrap();
        assert_eq!(variants.len(), 2);
        for (v, (variant, strokes)) in variants.iter().zip(&ink).enumerate() {
            assert_eq!(variant["label"], format!("variant {}", v + 1));
            let parsed: Vec<(f64, Vec<Vec<f64>>)> = variant["strokes"]
                .as_array()
                .unwrap()
                .iter()
                .zip(strokes)
                .map(|(s, i)| {
                    assert!(within(s["dt"].as_f64().unwrap(), i.dt, 9));
                    let samples: Vec<Vec<f64>> = s["samples"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| {
                            let o = x.as_object().unwrap();
                            // Pressure only when asked for.
                            assert_eq!(o.contains_key("p"), pressure.is_some());
                            ["t", "x", "y", "vx", "vy", "ax", "ay", "p"]
                                .iter()
                                .filter_map(|k| o.get(*k).map(|v| v.as_f64().unwrap()))
                                .collect()
                        })
                        .collect();
                    let end = s["end"].as_f64().unwrap();
                    assert_eq!(end, samples.last().unwrap()[0]);
                    (s["start"].as_f64().unwrap(), samples)
                })
                .collect();
            check_variant(&parsed, strokes, pressure);
        }
    }
}

/// Splits RFC 4180 text into records of fields (quoted fields with doubled quotes allowed).
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let (mut record, mut field) = (Vec::new(), String::new());
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => {
                assert!(field.is_empty(), "a quote inside an unquoted field");
                quoted = true;
            }
            (false, ',') => record.push(std::mem::take(&mut field)),
            (false, '\r') => {
                assert_eq!(chars.next(), Some('\n'), "CR without LF");
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
            }
            (false, '\n') => panic!("bare LF: RFC 4180 lines end in CRLF"),
            (false, c) => field.push(c),
        }
    }
    assert!(
        !quoted && field.is_empty() && record.is_empty(),
        "last line unterminated"
    );
    records
}

#[test]
fn csv_is_rfc_4180_and_round_trips_real_handwriting() {
    let ink = handwriting("minimum handwriting", 2);
    for options in lift_options() {
        let pressure = options.pressure;
        let mut w = CsvInkWriter::new(Vec::new(), &options, Some("ignored")).unwrap();
        let labels = ["hand \"A\", neat", "hand B"];
        for (label, strokes) in labels.iter().zip(&ink) {
            w.begin_variant(label).unwrap();
            for s in strokes {
                w.stroke(s).unwrap();
            }
            w.end_variant().unwrap();
        }
        let bytes = w.finish().unwrap();
        let text = String::from_utf8(bytes).unwrap();
        assert!(text.contains("\"hand \"\"A\"\", neat\",1,down,0.000000,"));
        let records = parse_csv(&text);
        let mut header = vec![
            "variant", "stroke", "pen", "t", "x", "y", "vx", "vy", "ax", "ay",
        ];
        if pressure.is_some() {
            header.push("p");
        }
        assert_eq!(records[0], header);
        assert!(records.iter().all(|r| r.len() == header.len()));
        let samples: usize = ink.iter().flatten().map(|s| s.points.len()).sum();
        let strokes: usize = ink.iter().map(Vec::len).sum();
        assert_eq!(records.len(), 1 + samples + strokes);
        for (label, strokes) in labels.iter().zip(&ink) {
            let rows: Vec<&Vec<String>> = records[1..].iter().filter(|r| r[0] == *label).collect();
            let mut parsed: Vec<(f64, Vec<Vec<f64>>)> = Vec::new();
            let mut up = 0;
            for r in rows {
                let n: usize = r[1].parse().unwrap();
                match r[2].as_str() {
                    "down" => {
                        if parsed.len() < n {
                            assert_eq!(parsed.len() + 1, n, "strokes numbered from 1 in order");
                            assert_eq!(up, parsed.len(), "an up row ends each stroke");
                            parsed.push((r[3].parse().unwrap(), Vec::new()));
                        }
                        let values = r[3..].iter().map(|v| v.parse().unwrap()).collect();
                        parsed[n - 1].1.push(values);
                    }
                    "up" => {
                        up += 1;
                        assert_eq!(up, n);
                        // At the last sample's time and place; no derivatives.
                        let last = parsed[n - 1].1.last().unwrap();
                        let at: Vec<f64> = r[3..6].iter().map(|v| v.parse().unwrap()).collect();
                        assert_eq!(at, last[..3]);
                        assert!(r[6..].iter().all(String::is_empty));
                    }
                    other => panic!("pen {other:?}"),
                }
            }
            assert_eq!(up, parsed.len());
            check_variant(&parsed, strokes, pressure);
        }
    }
}

#[test]
fn the_three_formats_carry_the_same_numbers() {
    let ink = handwriting("in", 1);
    let o = InkOptions::default();
    let json: Value = serde_json::from_slice(
        &write_all(JsonInkWriter::new(Vec::new(), &o, None).unwrap(), &ink).unwrap(),
    )
    .unwrap();
    let csv = String::from_utf8(
        write_all(CsvInkWriter::new(Vec::new(), &o, None).unwrap(), &ink).unwrap(),
    )
    .unwrap();
    let row = parse_csv(&csv)[2].clone();
    let sample = &json["variants"][0]["strokes"][0]["samples"][1];
    // The same numbers: t, x, y, vx, vy, ax, ay of stroke 1, sample 1.
    for (k, key) in ["t", "x", "y", "vx", "vy", "ax", "ay"].iter().enumerate() {
        let csv: f64 = row[3 + k].parse().unwrap();
        assert_eq!(sample[*key].as_f64(), Some(csv), "{key}");
    }
    assert_eq!(row[..3], ["variant 1", "1", "down"]);
}
