//! Draws the figures of the README and docs/method.md as plain SVG into `docs/images/`:
//!
//! ```sh
//! cargo run --release -p ductus-mpc --example figures
//! ```
//!
//! - `letter-samples.svg`: a letter "N" as five Gaussian targets (one-σ ellipses), the mean movement
//!   of an order-4 pen (black), twenty exact samples of its distribution (grey) [Fig. 4], and the
//!   speed profiles below.
//! - `orders.svg`: the same targets followed by pens of order 2 to 5 with R from one maximum
//!   displacement [eq. 10].
//!
//! (The real renderers arrive with ductus-render; this example only needs strings.)

use std::fmt::Write as _;

use ductus_mpc::{
    ControlWeight, Discretization, ExactSampler, GaussianTarget, LinearSystem, MinimalIntervention,
    Trajectory, seeded_rng, solve_iterative,
};

const STEPS: usize = 240;

fn letter_n() -> MinimalIntervention {
    let targets = vec![
        GaussianTarget::ellipse([0.0, 0.0], 1.5, 0.10, 0.06).unwrap(),
        GaussianTarget::ellipse([0.05, 1.0], 1.5, 0.14, 0.06).unwrap(),
        GaussianTarget::ellipse([0.35, 0.5], -1.0, 0.30, 0.05).unwrap(),
        GaussianTarget::ellipse([0.65, 0.0], 1.5, 0.14, 0.06).unwrap(),
        GaussianTarget::ellipse([0.7, 1.0], 1.5, 0.10, 0.06).unwrap(),
    ];
    MinimalIntervention::new(targets).control(ControlWeight::MaxDisplacement(0.05))
}

/// Maps plan coordinates (y up) into a panel of the SVG (y down).
struct Panel {
    x: f64,
    y: f64,
    scale: f64,
}

impl Panel {
    fn point(&self, p: &[f64]) -> (f64, f64) {
        (self.x + self.scale * p[0], self.y - self.scale * p[1])
    }

    fn path(&self, svg: &mut String, t: &Trajectory, style: &str) {
        let mut d = String::new();
        for (i, p) in t.positions().enumerate() {
            let (x, y) = self.point(p);
            let _ = write!(d, "{}{x:.2},{y:.2} ", if i == 0 { "M" } else { "L" });
        }
        let _ = writeln!(svg, r#"<path d="{d}" fill="none" {style}/>"#);
    }

    fn ellipses(&self, svg: &mut String, targets: &[GaussianTarget]) {
        for target in targets {
            self.ellipse(svg, target);
        }
    }

    fn ellipse(&self, svg: &mut String, target: &GaussianTarget) {
        // One-σ ellipse from the covariance's eigen-decomposition.
        let c = target.covariance();
        let (angle, major, minor) = ductus_mpc::covariance_ellipse([
            [c.get(0, 0), c.get(0, 1)],
            [c.get(1, 0), c.get(1, 1)],
        ]);
        let (cx, cy) = self.point(target.mean());
        let _ = writeln!(
            svg,
            r##"<ellipse cx="{cx:.2}" cy="{cy:.2}" rx="{:.2}" ry="{:.2}" transform="rotate({:.2} {cx:.2} {cy:.2})" fill="#d9534f" fill-opacity="0.18" stroke="#d9534f" stroke-width="0.8"/>"##,
            self.scale * major,
            self.scale * minor,
            -angle.to_degrees()
        );
    }
}

/// The opening of an SVG of `w × h` pixels on a white background.
fn header(w: u32, h: u32) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
    )
}

/// A speed chart: the time axis from `x0` over `w`, speeds from `y0` up to `h` at `peak`.
struct Chart {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    peak: f64,
}

impl Chart {
    fn speeds(&self, svg: &mut String, t: &Trajectory, style: &str) {
        let speeds = t.speeds();
        let mut d = String::new();
        for (i, s) in speeds.iter().enumerate() {
            let x = self.x0 + self.w * i as f64 / (speeds.len() - 1) as f64;
            let y = self.y0 - self.h * s / self.peak;
            let _ = write!(d, "{}{x:.2},{y:.2} ", if i == 0 { "M" } else { "L" });
        }
        let _ = writeln!(svg, r#"<path d="{d}" fill="none" {style}/>"#);
    }
}

fn letter_samples() -> String {
    let system = LinearSystem::integrator_chain(4, 2, 0.01, Discretization::ZeroOrderHold).unwrap();
    let plan = letter_n();
    let problem = plan.problem(&system, STEPS).unwrap();
    let sampler = ExactSampler::new(&problem, 8.0).unwrap();
    let samples: Vec<Trajectory> = (0..20)
        .map(|i| sampler.sample(&mut seeded_rng(7, &[i])))
        .collect();
    let mean = sampler.mean();
    let peak = samples
        .iter()
        .chain(std::iter::once(mean))
        .flat_map(|t| t.speeds())
        .fold(0.0, f64::max);

    let mut svg = header(520, 420);
    let panel = Panel {
        x: 150.0,
        y: 260.0,
        scale: 190.0,
    };
    panel.ellipses(&mut svg, plan.targets());
    for s in &samples {
        panel.path(
            &mut svg,
            s,
            r##"stroke="#888" stroke-opacity="0.6" stroke-width="0.8""##,
        );
    }
    panel.path(&mut svg, mean, r#"stroke="black" stroke-width="2""#);
    let chart = Chart {
        x0: 40.0,
        y0: 400.0,
        w: 440.0,
        h: 110.0,
        peak,
    };
    let (x0, y0) = (chart.x0, chart.y0);
    let _ = writeln!(
        svg,
        r##"<line x1="{x0}" y1="{y0}" x2="{}" y2="{y0}" stroke="#444"/>"##,
        x0 + chart.w
    );
    for s in &samples {
        chart.speeds(
            &mut svg,
            s,
            r##"stroke="#888" stroke-opacity="0.6" stroke-width="0.8""##,
        );
    }
    chart.speeds(&mut svg, mean, r#"stroke="black" stroke-width="1.5""#);
    let _ = writeln!(
        svg,
        r#"<text x="{x0}" y="{}">speed</text>"#,
        y0 - chart.h - 4.0
    );
    let _ = writeln!(
        svg,
        r#"<text x="20" y="20">order 4, {STEPS} steps: mean (black), 20 exact samples (grey), targets (one σ)</text>"#
    );
    svg.push_str("</svg>\n");
    svg
}

fn orders() -> String {
    let plan = letter_n();
    let colours = ["#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd"];
    let mut svg = header(420, 300);
    let panel = Panel {
        x: 120.0,
        y: 260.0,
        scale: 200.0,
    };
    panel.ellipses(&mut svg, plan.targets());
    for (k, order) in (2..=5).enumerate() {
        let system =
            LinearSystem::integrator_chain(order, 2, 0.01, Discretization::ZeroOrderHold).unwrap();
        let mean = solve_iterative(&plan.problem(&system, STEPS).unwrap())
            .unwrap()
            .trajectory;
        panel.path(
            &mut svg,
            &mean,
            &format!(r#"stroke="{}" stroke-width="1.5""#, colours[k]),
        );
        let _ = writeln!(
            svg,
            r#"<text x="330" y="{}" fill="{}">order {order}</text>"#,
            60 + 18 * k,
            colours[k]
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="20" y="20">the same plan at orders 2–5, R from d = 0.05 (eq. 10)</text>"#
    );
    svg.push_str("</svg>\n");
    svg
}

fn main() -> std::io::Result<()> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/images");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("letter-samples.svg"), letter_samples())?;
    std::fs::write(dir.join("orders.svg"), orders())?;
    println!("wrote {}", dir.display());
    Ok(())
}
