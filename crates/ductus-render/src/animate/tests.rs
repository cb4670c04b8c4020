use super::*;
use crate::{SvgWriter, svg_to_gray};

const SVG: &str = "http://www.w3.org/2000/svg";

/// A timed stroke.
type Timed = InkStroke;

/// A stroke through `path(s)` for `s` in 0..=1 over `n` samples 10 ms apart; velocities by
/// central differences (the animation only reads positions and dt).
fn timed(n: usize, path: impl Fn(f64) -> [f64; 2]) -> Timed {
    let dt = 0.01;
    let points: Vec<[f64; 2]> = (0..n)
        .map(|i| path(i as f64 / (n - 1).max(1) as f64))
        .collect();
    let velocities = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let span = (b - a).max(1) as f64 * dt;
            [
                (points[b][0] - points[a][0]) / span,
                (points[b][1] - points[a][1]) / span,
            ]
        })
        .collect();
    InkStroke::new(points, velocities, vec![[0.0; 2]; n], dt)
}

/// A handwriting-like loop of a few millimetres starting at (x0, y0), `n` samples.
fn wobble(n: usize, x0: f64, y0: f64) -> Timed {
    timed(n, |s| {
        let t = s * std::f64::consts::TAU;
        [
            x0 + 3.0 * t + 1.5 * ductus_maths::sin(t),
            y0 - 2.0 * ductus_maths::sin(1.5 * t),
        ]
    })
}

/// A few words' worth: loops, a dot, a short bar, in two layers.
fn strokes() -> Vec<Vec<Timed>> {
    vec![
        vec![
            wobble(120, 5.0, 10.0),
            wobble(80, 30.0, 10.0),
            timed(1, |_| [12.0, 4.0]),
            timed(15, |s| [40.0 + 4.0 * s, 6.0]),
        ],
        vec![wobble(100, 5.0, 20.0), timed(3, |_| [20.0, 15.0])],
    ]
}

const PAGE: Page = Page {
    width: 60.0,
    height: 30.0,
};

fn animated(layers: &[Vec<Timed>], options: &AnimationOptions) -> (String, f64) {
    let mut svg = AnimatedSvgWriter::new(
        Vec::new(),
        PAGE,
        &SvgOptions::default(),
        options,
        Some("test"),
        Some("animated"),
    )
    .unwrap();
    for (k, layer) in layers.iter().enumerate() {
        svg.begin_layer(&format!("variant {}", k + 1)).unwrap();
        for stroke in layer {
            svg.stroke(&stroke.clone()).unwrap();
        }
        svg.end_layer().unwrap();
    }
    let duration = svg.duration();
    (String::from_utf8(svg.finish().unwrap()).unwrap(), duration)
}

fn plotter(layers: &[Vec<Timed>]) -> String {
    let mut svg = SvgWriter::new(
        Vec::new(),
        PAGE,
        &SvgOptions::default(),
        Some("test"),
        Some("animated"),
    )
    .unwrap();
    for (k, layer) in layers.iter().enumerate() {
        svg.begin_layer(&format!("variant {}", k + 1)).unwrap();
        for stroke in layer {
            svg.timed_stroke(&stroke.clone()).unwrap();
        }
        svg.end_layer().unwrap();
    }
    String::from_utf8(svg.finish().unwrap()).unwrap()
}

/// One path's animation as written.
#[derive(Debug)]
struct Animated {
    d: String,
    /// `dur` of the visibility `<set>`, s (0 without one).
    hidden: f64,
    /// `begin`, `dur`, `keyTimes`, `values` of the dash offset animation.
    dash: Option<(f64, f64, Vec<f64>, Vec<f64>)>,
    dot: bool,
}

fn seconds(v: &str) -> f64 {
    v.strip_suffix('s').unwrap().parse().unwrap()
}

fn list(v: &str) -> Vec<f64> {
    v.split(';').map(|x| x.parse().unwrap()).collect()
}

fn parse(text: &str) -> Vec<Animated> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name((SVG, "path")))
        .map(|path| {
            let mut a = Animated {
                d: path.attribute("d").unwrap().to_owned(),
                hidden: 0.0,
                dash: None,
                dot: path.attribute("stroke-dasharray") == Some("none"),
            };
            for child in path.children().filter(|n| n.is_element()) {
                match child.tag_name().name() {
                    "set" => {
                        assert_eq!(child.attribute("attributeName"), Some("visibility"));
                        assert_eq!(child.attribute("to"), Some("hidden"));
                        a.hidden = seconds(child.attribute("dur").unwrap());
                    }
                    "animate" => {
                        assert_eq!(child.attribute("attributeName"), Some("stroke-dashoffset"));
                        assert_eq!(child.attribute("fill"), Some("freeze"));
                        assert_eq!(path.attribute("pathLength"), Some("1"));
                        a.dash = Some((
                            seconds(child.attribute("begin").unwrap()),
                            seconds(child.attribute("dur").unwrap()),
                            list(child.attribute("keyTimes").unwrap()),
                            list(child.attribute("values").unwrap()),
                        ));
                    }
                    other => panic!("unexpected <{other}>"),
                }
            }
            a
        })
        .collect()
}

/// Without SMIL the animated file is the plotter file: usvg sees the same paths and resvg draws
/// the same pixels.
#[test]
fn the_static_form_is_the_plotter_drawing() {
    let layers = strokes();
    let (text, _) = animated(&layers, &AnimationOptions::default());
    let plain = plotter(&layers);
    let ours: Vec<String> = parse(&text).into_iter().map(|a| a.d).collect();
    let theirs: Vec<String> = parse(&plain).into_iter().map(|a| a.d).collect();
    assert_eq!(ours, theirs);
    let (a, b) = (
        svg_to_gray(text.as_bytes(), 600.0).unwrap(),
        svg_to_gray(plain.as_bytes(), 600.0).unwrap(),
    );
    assert_eq!((a.width, a.height), (b.width, b.height));
    let inked = b.pixels.iter().filter(|&&p| p < 128).count();
    assert!(
        inked > 5000,
        "{inked} inked pixels: the test draws something"
    );
    let differ = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(p, q)| p != q)
        .count();
    assert_eq!(differ, 0, "pixels that differ from the plotter render");
}

/// Starts and durations are the clock's; keys rise from 0 to 1, offsets fall from 1 to 0;
/// layers restart the clock; dots are dots.
#[test]
fn times_follow_the_clock_and_keys_are_monotone() {
    let layers = strokes();
    let options = AnimationOptions::default();
    let (text, duration) = animated(&layers, &options);
    let written = parse(&text);
    let mut expected = Vec::new();
    let mut end: f64 = 0.0;
    for layer in &layers {
        let mut clock = Clock::new(options.lift);
        for s in layer {
            let start = clock.start_stroke(&s.clone());
            expected.push((start, s.clone().duration()));
            end = end.max(clock.now());
        }
    }
    assert!((duration - end).abs() < 1e-12, "{duration} against {end}");
    assert_eq!(written.len(), expected.len());
    for (k, (a, &(start, length))) in written.iter().zip(&expected).enumerate() {
        assert!(
            (a.hidden - start).abs() <= 5e-4,
            "{k}: hidden until {}",
            a.hidden
        );
        if start == 0.0 {
            assert_eq!(a.hidden, 0.0, "{k}");
        }
        match &a.dash {
            None => assert!(a.dot, "{k}: only dots have no dash animation"),
            Some((begin, dur, times, values)) => {
                assert!(!a.dot);
                assert_eq!(*begin, a.hidden, "{k}: visible when drawing begins");
                assert!(
                    (begin - start).abs() <= 5e-4,
                    "{k}: begin {begin} for {start}"
                );
                assert!((dur - length).abs() <= 5e-4, "{k}: dur {dur} for {length}");
                assert_eq!(times.len(), values.len());
                assert_eq!((times[0], *times.last().unwrap()), (0.0, 1.0));
                assert_eq!((values[0], *values.last().unwrap()), (1.0, 0.0));
                assert!(times.windows(2).all(|w| w[0] < w[1]), "{k}: {times:?}");
                assert!(values.windows(2).all(|w| w[0] >= w[1]), "{k}: {values:?}");
                // 25 keyframes per second of a stroke sampled every 10 ms: every 4th sample.
                let n = (length / 0.01).round() as usize;
                assert_eq!(times.len(), n.div_ceil(4) + 1, "{k}");
            }
        }
    }
    // The first dot: an i-dot 1 s or so into the first layer; the 3-sample stroke of the
    // second layer stands still: a dot too, hidden until it starts.
    assert!(written[2].dot && written[2].hidden > 1.0);
    assert!(written[5].dot && written[5].hidden > 0.5);
    // The second layer starts at 0 again.
    assert_eq!(written[4].dash.as_ref().unwrap().0, 0.0);
    // The same strokes give the same bytes.
    assert_eq!(animated(&layers, &options).0, text);
}

/// The fraction drawn follows the arc length of the samples, not time: a stroke that covers
/// 2 mm in its first half and 8 mm in its second is a fifth drawn half way.
#[test]
fn the_pen_slows_where_the_movement_slows() {
    let stroke = timed(201, |s| {
        let x = if s <= 0.5 {
            4.0 * s
        } else {
            2.0 + 16.0 * (s - 0.5)
        };
        [10.0 + x, 10.0]
    });
    let (text, _) = animated(&[vec![stroke]], &AnimationOptions::default());
    let (_, dur, times, values) = parse(&text).remove(0).dash.unwrap();
    assert!((dur - 2.0).abs() < 1e-9);
    let half = times
        .iter()
        .position(|&t| t == 0.5)
        .expect("a key half way");
    assert!((1.0 - values[half] - 0.2).abs() < 1e-3, "{}", values[half]);
    // And in the slow half, a key every 4 samples advances 0.008 of the length each.
    assert!((values[0] - values[1] - 0.008).abs() < 1e-3, "{values:?}");
}

/// The speed divides starts, durations and pen lifts; the keyframes stay 25 per second of
/// playback, so there are fewer of them.
#[test]
fn the_speed_factor_divides_every_time() {
    let layers = strokes();
    let base = parse(&animated(&layers, &AnimationOptions::default()).0);
    for speed in [0.5, 2.0, 4.0] {
        let options = AnimationOptions {
            speed,
            ..AnimationOptions::default()
        };
        let (text, duration) = animated(&layers, &options);
        let (_, real) = animated(&layers, &AnimationOptions::default());
        assert!((duration * speed - real).abs() < 1e-9, "{speed}");
        for (k, (fast, slow)) in parse(&text).iter().zip(&base).enumerate() {
            assert!(
                (fast.hidden * speed - slow.hidden).abs() <= 1e-3 * speed.max(1.0),
                "{k}"
            );
            if let (Some(f), Some(s)) = (&fast.dash, &slow.dash) {
                assert!(
                    (f.0 * speed - s.0).abs() <= 1e-3 * speed.max(1.0),
                    "{k} begin"
                );
                assert!(
                    (f.1 * speed - s.1).abs() <= 1e-3 * speed.max(1.0),
                    "{k} dur"
                );
                // The stride is round(speed · 4) samples.
                let stride = (speed * 4.0).round() as usize;
                let n = (s.1 / 0.01).round() as usize;
                assert_eq!(f.2.len(), n.div_ceil(stride) + 1, "{k} at {speed}");
            }
        }
    }
}

#[test]
fn bad_options_and_strokes_are_errors() {
    let svg = SvgOptions::default();
    let with = |change: fn(&mut AnimationOptions)| {
        let mut options = AnimationOptions::default();
        change(&mut options);
        options
    };
    let pause = PenLift {
        pause: -1.0,
        speed: 100.0,
    };
    for (options, name) in [
        (with(|o| o.speed = 0.0), "speed"),
        (with(|o| o.speed = f64::NAN), "speed"),
        (with(|o| o.speed = MAX_SPEED * 1.5), "speed"),
        (with(|o| o.frame_rate = 0.5), "frame_rate"),
        (with(|o| o.frame_rate = f64::INFINITY), "frame_rate"),
        (
            AnimationOptions {
                lift: pause,
                ..AnimationOptions::default()
            },
            "pen lift pause",
        ),
    ] {
        let e = AnimatedSvgWriter::new(Vec::new(), PAGE, &svg, &options, None, None).unwrap_err();
        assert!(
            matches!(e, Error::Option { name: n, .. } if n == name),
            "{options:?}: {e}"
        );
    }
    let bad_page = Page {
        width: -1.0,
        height: 10.0,
    };
    let options = AnimationOptions::default();
    assert!(matches!(
        AnimatedSvgWriter::new(Vec::new(), bad_page, &svg, &options, None, None),
        Err(Error::Page { .. })
    ));

    // A refused stroke writes nothing and leaves the clock where it was.
    let good = wobble(50, 5.0, 10.0);
    let mut nan = wobble(50, 5.0, 10.0);
    nan.points[7][0] = f64::NAN;
    let write = |with_bad: bool| {
        let mut w = AnimatedSvgWriter::new(Vec::new(), PAGE, &svg, &options, None, None).unwrap();
        w.stroke(&good.clone()).unwrap();
        if with_bad {
            let e = w.stroke(&nan.clone()).unwrap_err().to_string();
            assert!(
                e.contains("stroke 1, point 7") && e.contains("not finite"),
                "{e}"
            );
            let short = InkStroke {
                velocities: good.velocities[..3].to_vec(),
                ..good.clone()
            };
            let e = w.stroke(&short).unwrap_err().to_string();
            assert!(e.contains("stroke 2") && e.contains("3 velocities"), "{e}");
        }
        w.stroke(&good.clone()).unwrap();
        String::from_utf8(w.finish().unwrap()).unwrap()
    };
    assert_eq!(write(true), write(false));

    let mut w = AnimatedSvgWriter::new(Vec::new(), PAGE, &svg, &options, None, None).unwrap();
    assert!(matches!(w.end_layer(), Err(Error::Layer(_))));
    w.begin_layer("a").unwrap();
    assert!(matches!(w.begin_layer("b"), Err(Error::Layer(_))));
    assert!(w.begin_layer("c").is_err());
    let e = AnimatedSvgWriter::new(Vec::new(), PAGE, &svg, &options, Some("a\u{1}"), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("title") && e.contains("U+0001"), "{e}");
}

/// The keys of a very long stroke (20 000 samples played one keyframe each, more than four
/// decimals of its duration resolve) still rise strictly and end at 1.
#[test]
fn keys_stay_strictly_monotone_on_very_long_strokes() {
    let long = timed(20_001, |s| {
        [5.0 + 50.0 * s, 10.0 + ductus_maths::sin(40.0 * s)]
    });
    let options = AnimationOptions {
        speed: MIN_SPEED,
        ..AnimationOptions::default()
    };
    let (text, duration) = animated(&[vec![long]], &options);
    assert!((duration - 20_000.0).abs() < 1e-6);
    let (_, dur, times, values) = parse(&text).remove(0).dash.unwrap();
    assert_eq!(dur, 20_000.0);
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(*times.last().unwrap(), 1.0);
    assert_eq!(*values.last().unwrap(), 0.0);
    // One key per sample would be 20 001; four decimals hold at most 10 001.
    assert!((9_000..=10_001).contains(&times.len()), "{}", times.len());
}
