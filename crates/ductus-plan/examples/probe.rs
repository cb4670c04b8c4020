//! Dev only: step response of the pen.
use ductus_plan::{Anchor, Dynamics, Ellipse, StrokeKind, StrokePlan, Target, stroke_problem};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let (d, ts, sigma, t1) = (a[0], a[1], a[2], a[3]);
    let dynamics = Dynamics {
        order: 4,
        dt: 0.01,
        max_displacement: d,
        segment_time: ts,
    };
    let anchor = Anchor {
        point: [0.0, 0.0],
        tangent: [1.0, 0.0],
    };
    let t = |x: f64, dur: f64| Target {
        mean: [x, 0.0],
        ellipse: Some(Ellipse {
            theta: 0.0,
            a: sigma,
            b: sigma,
        }),
        covariance: None,
        duration: dur,
        velocity: None,
    };
    let plan = StrokePlan {
        kind: StrokeKind::Main,
        entry: anchor,
        exit: anchor,
        targets: vec![t(0.0, 0.02), t(1.0, t1)],
        width: None,
    };
    let m = stroke_problem(&plan, &dynamics, 1.0, 1.0)
        .unwrap()
        .mean()
        .unwrap();
    let xs: Vec<String> = m.positions.iter().map(|p| format!("{:.2}", p[0])).collect();
    println!("x: {}", xs.join(" "));
}
