//! The InkML parses as XML with the right channels, times and numbers, on real handwriting.

use super::*;
use crate::ink::PenLift;
use crate::timed::tests::{handwriting, write_all};
use crate::{Error, Pressure};

fn write(options: &InkOptions, text: Option<&str>, variants: u64) -> (String, usize) {
    let ink = handwriting("minimum handwriting", variants);
    let strokes = ink.iter().map(Vec::len).sum();
    let bytes = write_all(InkmlWriter::new(Vec::new(), options, text).unwrap(), &ink).unwrap();
    (String::from_utf8(bytes).unwrap(), strokes)
}

fn ns<'a>(node: roxmltree::Node<'a, 'a>, name: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    node.descendants()
        .filter(|n| {
            n.tag_name().name() == name && n.tag_name().namespace() == Some(INKML_NAMESPACE)
        })
        .collect()
}

/// Values of each point of a trace.
fn points(trace: roxmltree::Node<'_, '_>) -> Vec<Vec<f64>> {
    trace
        .text()
        .unwrap()
        .split(',')
        .map(|p| p.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn channels_and_values_per_point_with_and_without_pressure() {
    for (pressure, channels) in [
        (None, ["X", "Y", "T"].as_slice()),
        (Some(Pressure::default()), &["X", "Y", "T", "F"]),
    ] {
        let options = InkOptions {
            pressure,
            ..InkOptions::default()
        };
        let (text, strokes) = write(&options, Some("minimum handwriting"), 2);
        let doc = roxmltree::Document::parse(&text).unwrap();
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "ink");
        assert_eq!(root.tag_name().namespace(), Some(INKML_NAMESPACE));
        let names: Vec<_> = ns(root, "channel")
            .iter()
            .map(|c| c.attribute("name").unwrap())
            .collect();
        assert_eq!(names, channels);
        for c in ns(root, "channel") {
            let units = c.attribute("units");
            match c.attribute("name").unwrap() {
                "X" | "Y" => assert_eq!(units, Some("mm")),
                "T" => {
                    assert_eq!(units, Some("ms"));
                    assert_eq!(c.attribute("respectTo"), Some("#ts0"));
                }
                _ => assert_eq!(
                    (c.attribute("min"), c.attribute("max")),
                    (Some("0"), Some("1"))
                ),
            }
        }
        let ts = ns(root, "timestamp");
        assert_eq!(ts.len(), 1);
        assert_eq!(
            ts[0].attribute(("http://www.w3.org/XML/1998/namespace", "id")),
            Some("ts0")
        );
        let groups = ns(root, "traceGroup");
        assert_eq!(groups.len(), 2);
        let traces = ns(root, "trace");
        assert_eq!(traces.len(), strokes);
        let mut samples = 0;
        for trace in &traces {
            for (k, p) in points(*trace).iter().enumerate() {
                assert_eq!(
                    p.len(),
                    channels.len(),
                    "trace {:?} point {k}",
                    trace.attribute("timeOffset")
                );
                if let Some(&f) = p.get(3) {
                    assert!((0.0..=1.0).contains(&f) && f > 0.0, "pressure {f}");
                }
                samples += 1;
            }
        }
        assert!(samples > 1000, "{samples} samples");
        // Annotations: the text on the document, the label on each group.
        let truth: Vec<_> = root
            .children()
            .filter(|n| n.tag_name().name() == "annotation")
            .map(|n| (n.attribute("type").unwrap(), n.text().unwrap()))
            .collect();
        assert_eq!(truth, [("truth", "minimum handwriting")]);
        for (v, g) in groups.iter().enumerate() {
            let a = g.first_element_child().unwrap();
            assert_eq!(a.tag_name().name(), "annotation");
            assert_eq!(a.text(), Some(format!("variant {}", v + 1).as_str()));
            assert_eq!(g.attribute("contextRef"), Some("#ctx0"));
        }
    }
}

#[test]
fn times_and_positions_round_trip_and_lifts_follow_the_pen_lift() {
    let lift = PenLift {
        pause: 0.2,
        speed: 120.0,
    };
    let options = InkOptions {
        lift,
        ..InkOptions::default()
    };
    let ink = handwriting("minimum handwriting", 2);
    let text = String::from_utf8(
        write_all(InkmlWriter::new(Vec::new(), &options, None).unwrap(), &ink).unwrap(),
    )
    .unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    for (group, strokes) in ns(doc.root_element(), "traceGroup").iter().zip(&ink) {
        let traces = ns(*group, "trace");
        assert_eq!(traces.len(), strokes.len());
        // Each variant starts at 0.
        let mut end: Option<(f64, [f64; 2])> = None;
        for (trace, s) in traces.iter().zip(strokes) {
            let pts = points(*trace);
            assert_eq!(pts.len(), s.points.len());
            let offset: f64 = trace.attribute("timeOffset").unwrap().parse().unwrap();
            let duration: f64 = trace.attribute("duration").unwrap().parse().unwrap();
            assert_eq!(offset, pts[0][2]);
            assert!((duration - s.duration() * 1e3).abs() <= 1.5e-3);
            match end {
                None => assert_eq!(offset, 0.0),
                Some((t, at)) => {
                    let gap = (offset - t) * 1e-3;
                    let want = lift.time(at, s.points[0]);
                    // Two times rounded to the microsecond.
                    assert!(
                        (gap - want).abs() <= 1.01e-6,
                        "gap {gap} s, PenLift {want} s"
                    );
                    assert!(gap >= lift.pause);
                }
            }
            for (k, (p, q)) in pts.iter().zip(&s.points).enumerate() {
                // Printed to the micrometre: within half of it (and the float of the parse).
                assert!(
                    (p[0] - q[0]).abs() <= 0.5e-3 + 1e-9 && (p[1] - q[1]).abs() <= 0.5e-3 + 1e-9
                );
                let t = offset + k as f64 * s.dt * 1e3;
                assert!(
                    (p[2] - t).abs() <= 1.01e-3,
                    "sample {k}: {} ms, want {t}",
                    p[2]
                );
                if k > 0 {
                    assert!(p[2] > pts[k - 1][2]);
                }
            }
            end = Some((pts.last().unwrap()[2], *s.points.last().unwrap()));
        }
    }
}

#[test]
fn text_and_labels_are_escaped_and_control_characters_refused() {
    let o = InkOptions::default();
    let mut w = InkmlWriter::new(Vec::new(), &o, Some("a < b & \"c\"")).unwrap();
    w.begin_variant("v <1>").unwrap();
    let text = String::from_utf8(w.finish().unwrap()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: Vec<_> = ns(doc.root_element(), "annotation")
        .iter()
        .map(|a| a.text().unwrap().to_owned())
        .collect();
    assert_eq!(texts, ["a < b & \"c\"", "v <1>"]);
    let e = InkmlWriter::new(Vec::new(), &o, Some("bell \u{7}")).unwrap_err();
    assert!(matches!(e, Error::Option { name: "text", .. }), "{e}");
    let mut w = InkmlWriter::new(Vec::new(), &o, None).unwrap();
    let e = w.begin_variant("\u{1}").unwrap_err();
    assert!(
        matches!(
            e,
            Error::Option {
                name: "variant label",
                ..
            }
        ),
        "{e}"
    );
    // The refused label opened nothing.
    w.begin_variant("ok").unwrap();
    w.end_variant().unwrap();
    assert_eq!(
        ns(
            roxmltree::Document::parse(&String::from_utf8(w.finish().unwrap()).unwrap())
                .unwrap()
                .root_element(),
            "traceGroup"
        )
        .len(),
        1
    );
}
