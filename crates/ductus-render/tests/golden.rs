//! Golden files: what every writer makes of the same small strokes, byte for byte.
//!
//! A change of any writer's output shows as a diff of the files in `tests/golden/`. When the
//! change is meant, `DUCTUS_BLESS=1 cargo test -p ductus-render --test golden` rewrites them;
//! review the diff and commit it with the change.

use std::f64::consts::PI;
use std::path::PathBuf;

use ductus_render::ink::InkStroke;
use ductus_render::{
    AnimatedSvgWriter, AnimationOptions, Brush, CsvInkWriter, Figure, FigureOptions, FigureStroke,
    Gaussian, InkOptions, InkmlWriter, JsonInkWriter, Nib, Page, Pressure, SpeedBrush, SvgOptions,
    SvgWriter, TimedInkWriter, Trace, figure_svg, outline,
};

/// A loop like an `l` (a circle of radius 4 mm entered from below) and a bar, written with a
/// minimum-jerk time course: each starts and ends at rest.
fn strokes() -> Vec<InkStroke> {
    let dt = 0.01;
    // Minimum-jerk progress s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its derivatives, over `duration` s.
    let timed = |duration: f64, path: &dyn Fn(f64) -> ([f64; 2], [f64; 2], [f64; 2])| {
        let n = (duration / dt).round() as usize;
        let mut out = InkStroke::new(Vec::new(), Vec::new(), Vec::new(), dt);
        for i in 0..=n {
            let tau = i as f64 / n as f64;
            let s = ductus_maths::powi(tau, 3) * (10.0 - 15.0 * tau + 6.0 * tau * tau);
            let ds = 30.0 * tau * tau * ductus_maths::powi(1.0 - tau, 2) / duration;
            let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (duration * duration);
            let (p, d1, d2) = path(s);
            out.points.push(p);
            out.velocities.push([d1[0] * ds, d1[1] * ds]);
            out.accelerations
                .push([d2[0] * ds * ds + d1[0] * dds, d2[1] * ds * ds + d1[1] * dds]);
        }
        out
    };
    let circle = |s: f64| {
        let (r, a) = (4.0, 2.0 * PI * s - PI / 2.0);
        let w = 2.0 * PI;
        (
            [
                20.0 + r * ductus_maths::cos(a),
                20.0 + r * ductus_maths::sin(a),
            ],
            [-r * w * ductus_maths::sin(a), r * w * ductus_maths::cos(a)],
            [
                -r * w * w * ductus_maths::cos(a),
                -r * w * w * ductus_maths::sin(a),
            ],
        )
    };
    let bar = |s: f64| ([14.0 + 14.0 * s, 27.0], [14.0, 0.0], [0.0, 0.0]);
    vec![timed(0.6, &circle), timed(0.3, &bar)]
}

/// Compares `bytes` with `tests/golden/NAME`, or writes them there under `DUCTUS_BLESS`.
fn golden(name: &str, bytes: &[u8]) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("DUCTUS_BLESS").is_some() {
        std::fs::write(&path, bytes).expect("write the golden file");
        return;
    }
    let expected = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}: make it with DUCTUS_BLESS=1 cargo test -p ductus-render --test golden",
            path.display()
        )
    });
    if bytes != expected {
        let (got, want) = (
            String::from_utf8_lossy(bytes),
            String::from_utf8_lossy(&expected),
        );
        let line = got
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| got.lines().count().min(want.lines().count()));
        panic!(
            "{name} differs from its golden file from line {}:\n  now:    {}\n  golden: {}\n\
             (if the change is meant: DUCTUS_BLESS=1 cargo test -p ductus-render --test golden)",
            line + 1,
            got.lines().nth(line).unwrap_or("(end)"),
            want.lines().nth(line).unwrap_or("(end)")
        );
    }
}

const PAGE: Page = Page {
    width: 40.0,
    height: 35.0,
};

#[test]
fn plotter_svg_with_guides() {
    let strokes = strokes();
    let mut svg = SvgWriter::new(
        Vec::new(),
        PAGE,
        &SvgOptions::default(),
        Some("golden & <plotter>"),
        Some("two strokes"),
    )
    .unwrap();
    svg.begin_layer("variant 1").unwrap();
    for s in &strokes {
        svg.timed_stroke(s).unwrap();
    }
    svg.end_layer().unwrap();
    svg.begin_guide_layer("% guides").unwrap();
    svg.stroke(&[[5.0, 30.0], [35.0, 30.0]]).unwrap();
    svg.ellipse([20.0, 16.0], [[2.0, 0.5], [0.5, 1.0]], 1.0)
        .unwrap();
    svg.end_layer().unwrap();
    golden("plotter.svg", &svg.finish().unwrap());
}

#[test]
fn brush_and_nib_svg() {
    let strokes = strokes();
    for (name, brush) in [
        ("brush.svg", Brush::Speed(SpeedBrush::default())),
        ("nib.svg", Brush::Nib(Nib::default())),
    ] {
        let mut svg =
            SvgWriter::new(Vec::new(), PAGE, &SvgOptions::default(), Some(name), None).unwrap();
        svg.begin_layer("variant 1").unwrap();
        svg.fill(&outline(&strokes, &brush).unwrap()).unwrap();
        svg.end_layer().unwrap();
        golden(name, &svg.finish().unwrap());
    }
}

#[test]
fn animated_svg() {
    let strokes = strokes();
    let mut svg = AnimatedSvgWriter::new(
        Vec::new(),
        PAGE,
        &SvgOptions::default(),
        &AnimationOptions::default(),
        Some("animated"),
        None,
    )
    .unwrap();
    svg.begin_layer("variant 1").unwrap();
    for s in &strokes {
        svg.stroke(s).unwrap();
    }
    svg.end_layer().unwrap();
    golden("animated.svg", &svg.finish().unwrap());
}

#[test]
fn timed_ink_with_pressure() {
    let strokes = strokes();
    let options = InkOptions {
        pressure: Some(Pressure::default()),
        ..InkOptions::default()
    };
    fn write(ink: &mut impl TimedInkWriter, strokes: &[InkStroke]) {
        ink.begin_variant("variant 1").unwrap();
        ink.begin_word("lo").unwrap();
        for s in strokes {
            ink.stroke(s).unwrap();
        }
        ink.end_word().unwrap();
        ink.end_variant().unwrap();
    }
    let mut inkml = InkmlWriter::new(Vec::new(), &options, Some("lo")).unwrap();
    write(&mut inkml, &strokes);
    golden("ink.inkml", &inkml.finish().unwrap());
    let mut json = JsonInkWriter::new(Vec::new(), &options, Some("lo")).unwrap();
    write(&mut json, &strokes);
    golden("ink.json", &json.finish().unwrap());
    let mut csv = CsvInkWriter::new(Vec::new(), &options, Some("lo")).unwrap();
    write(&mut csv, &strokes);
    golden("ink.csv", &csv.finish().unwrap());
}

#[test]
fn figure_svg_of_a_stroke() {
    let s = &strokes()[0];
    let speeds: Vec<f64> = s
        .velocities
        .iter()
        .map(|v| ductus_maths::hypot(v[0], v[1]))
        .collect();
    let commands: Vec<f64> = s
        .accelerations
        .windows(2)
        .map(|a| ductus_maths::hypot(a[1][0] - a[0][0], a[1][1] - a[0][1]) / s.dt)
        .collect();
    let mean = Trace {
        points: s.points.clone(),
        speeds: speeds.clone(),
        commands: commands.clone(),
    };
    let sample = Trace {
        points: s.points.iter().map(|p| [p[0] + 0.3, p[1]]).collect(),
        speeds: speeds.iter().map(|v| 0.95 * v).collect(),
        commands,
    };
    let gaussian = |mean, start, end| Gaussian {
        mean,
        covariance: [[0.5, 0.1], [0.1, 0.3]],
        start,
        end,
    };
    let figure = Figure {
        title: "golden figure".to_owned(),
        strokes: vec![FigureStroke {
            start: 0.0,
            dt: s.dt,
            gaussians: vec![
                gaussian([20.0, 16.0], 0.0, 0.3),
                gaussian([20.0, 24.0], 0.3, 0.61),
            ],
            mean,
            samples: vec![sample],
        }],
        command_label: "command (jerk) |u|".to_owned(),
        command_unit: "mm/s³".to_owned(),
    };
    golden(
        "figure.svg",
        figure_svg(&figure, &FigureOptions::default())
            .unwrap()
            .as_bytes(),
    );
}
