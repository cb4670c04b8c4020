//! Figures like the paper's Fig. 2–4: the Gaussian targets as ellipses, the mean trajectory,
//! gray samples of the trajectory distribution, and under the trace the speed and
//! command-magnitude profiles over time.
//!
//! [`figure_svg`] takes plain data ([`Figure`]: strokes of millimetres, y down, and seconds) and
//! returns one SVG document:
//!
//! - the top panel: each stroke's targets as ellipses at [`FigureOptions::sigmas`] standard
//!   deviations, filled lightly in one colour per target (the colours cycle through the
//!   word's targets in writing order), the samples in gray, the mean in black;
//! - below it (unless [`FigureOptions::profiles`] is off) the speed profile (mean black,
//!   samples gray) and the command magnitude profile of the mean, each with axes, ticks and tick labels in
//!   seconds and in the units given, then a band that shows when each target is tracked, in its
//!   ellipse's colour (the schematic state vector of Fig. 2).
//!
//! The document is in millimetres with a matching `viewBox`, numbers are printed with a fixed
//! number of decimals ([`FigureOptions::precision`]) and the same data gives the same bytes.
//! Labels are SVG `<text>`; a renderer without text support (this crate's PNG rendering) draws
//! everything but them.
//!
//!
//! Over 800 lines: one document of two panels with their axes, ticks and labels, and the
//! validation of every input it draws; split, the layout constants would be shared across files.

use std::fmt::Write as _;

use crate::svg::{MAX_COORDINATE, MAX_NUMBER_LEN, MAX_PAGE_SIZE, MAX_PRECISION};
use crate::svg::{check_points, escape, push_polyline, push_rounded, put_fixed, simplify};
use crate::{Error, Result};

/// Most standard deviations an ellipse may be drawn at: 5, where a Gaussian's density is 4·10⁻⁶
/// of its peak; wider ellipses cover the word and show nothing.
pub const MAX_SIGMAS: f64 = 5.0;

/// Widest margin, mm: 100 mm, more than any figure needs (a unit mistake otherwise).
pub const MAX_MARGIN: f64 = 100.0;

/// Smallest and largest height of a profile plot, mm: below 10 mm the ticks overlap, above
/// 500 mm the plot is taller than an A3 page.
pub const PROFILE_HEIGHTS: (f64, f64) = (10.0, 500.0);

/// Most ticks on an axis (a nice step is chosen for about [`TICKS`]; this bounds the labels).
const MAX_TICKS: usize = 12;

/// Ticks asked for on each axis.
const TICKS: f64 = 5.0;

/// Room left of a plot for the tick labels, mm.
const PLOT_LEFT: f64 = 16.0;
/// Room right of a plot (the last time label overhangs), mm.
const PLOT_RIGHT: f64 = 6.0;
/// Room above a plot for its title, mm.
const PLOT_TOP: f64 = 7.0;
/// Room below a plot for tick labels and the time axis title, mm.
const PLOT_BOTTOM: f64 = 11.0;
/// Height of the band of target times, mm.
const BAND_HEIGHT: f64 = 3.0;
/// Room below the band, mm.
const BAND_BOTTOM: f64 = 4.0;
/// Length of a tick mark, mm.
const TICK_LENGTH: f64 = 1.0;
/// Font size of titles and of tick labels, mm (about 8 pt and 7 pt).
const TITLE_SIZE: f64 = 3.0;
const LABEL_SIZE: f64 = 2.5;
/// Line widths, mm: the mean, the samples, the ellipses and the axes.
const MEAN_WIDTH: f64 = 0.4;
const SAMPLE_WIDTH: f64 = 0.2;
const ELLIPSE_WIDTH: f64 = 0.2;
const AXIS_WIDTH: f64 = 0.2;
/// Colour of the samples.
const SAMPLE_COLOUR: &str = "#9a9a9a";
/// Opacity of an ellipse's fill.
const ELLIPSE_FILL_OPACITY: f64 = 0.18;

/// A figure's data: strokes in millimetres (x right, y down, any origin: the figure is framed
/// around them) with their timing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figure {
    /// The document's `<title>` and the title of the top panel (e.g. the text).
    pub title: String,
    /// The strokes in writing order.
    pub strokes: Vec<FigureStroke>,
    /// What the command is, for the second plot's title (e.g. `command (snap) |u|`).
    pub command_label: String,
    /// The command's unit (e.g. `mm/s⁴`).
    pub command_unit: String,
}

/// One pen-down stroke of a figure.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FigureStroke {
    /// When the stroke starts on the figure's time axis, seconds (0 or more).
    pub start: f64,
    /// Time between samples, seconds (positive).
    pub dt: f64,
    /// Its targets, in order.
    pub gaussians: Vec<Gaussian>,
    /// The mean movement.
    pub mean: Trace,
    /// Samples of the movement's distribution.
    pub samples: Vec<Trace>,
}

/// A Gaussian target: mean, covariance and when it is tracked.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gaussian {
    /// Mean, mm.
    pub mean: [f64; 2],
    /// Covariance, mm², in the figure's axes (y down), symmetric positive definite.
    pub covariance: [[f64; 2]; 2],
    /// When its tracking starts, seconds from the stroke's start.
    pub start: f64,
    /// When it ends, seconds from the stroke's start (at least `start`).
    pub end: f64,
}

/// One movement sampled every `dt`: positions and its profiles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Pen positions, mm (at least one).
    pub points: Vec<[f64; 2]>,
    /// Speed at each position, mm/s (as many as `points`).
    pub speeds: Vec<f64>,
    /// Command magnitude between positions `t` and `t + 1`, drawn at time `t·dt` (one fewer
    /// than `points`).
    pub commands: Vec<f64>,
}

/// How a figure is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureOptions {
    /// Standard deviations at which the ellipses are drawn, in (0, [`MAX_SIGMAS`]]. Default 2
    /// (86 % of a 2-D Gaussian's mass inside).
    pub sigmas: f64,
    /// Whether the speed and command plots are drawn under the trace. Default on.
    pub profiles: bool,
    /// Decimals of every number, at most [`MAX_PRECISION`]. Default 2 (0.01 mm).
    pub precision: usize,
    /// Simplification tolerance of every line, mm ([`crate::svg::simplify`]) (0 keeps every point). Default 0.01.
    pub simplify: f64,
    /// Margin around the top panel, mm, 0 to [`MAX_MARGIN`]. Default 5.
    pub margin: f64,
    /// Height of each profile plot, mm, within [`PROFILE_HEIGHTS`]. Default 30.
    pub profile_height: f64,
    /// Smallest width of the figure, mm (the plots need room for their ticks), 0 to
    /// [`MAX_PAGE_SIZE`]. Default 120.
    pub min_width: f64,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            sigmas: 2.0,
            profiles: true,
            precision: 2,
            simplify: 0.01,
            margin: 5.0,
            profile_height: 30.0,
            min_width: 120.0,
        }
    }
}

impl FigureOptions {
    /// Checks every field; [`figure_svg`] does.
    pub fn validate(&self) -> Result<()> {
        let option = |name, reason: String| Err(Error::Option { name, reason });
        if !(self.sigmas.is_finite() && self.sigmas > 0.0 && self.sigmas <= MAX_SIGMAS) {
            return option(
                "sigmas",
                format!("{}; must be positive and at most {MAX_SIGMAS}", self.sigmas),
            );
        }
        if self.precision > MAX_PRECISION {
            return option(
                "precision",
                format!(
                    "{} decimals, beyond the limit of {MAX_PRECISION}",
                    self.precision
                ),
            );
        }
        if !(self.simplify.is_finite() && self.simplify >= 0.0) {
            return option(
                "simplify",
                format!("{} mm; must be finite and 0 or more", self.simplify),
            );
        }
        let between = |name, value: f64, (lo, hi): (f64, f64)| {
            if value.is_finite() && (lo..=hi).contains(&value) {
                Ok(())
            } else {
                option(name, format!("{value} mm; must be between {lo} and {hi}"))
            }
        };
        between("margin", self.margin, (0.0, MAX_MARGIN))?;
        between("profile_height", self.profile_height, PROFILE_HEIGHTS)?;
        between("min_width", self.min_width, (0.0, MAX_PAGE_SIZE))
    }
}

/// The colour of target `i` (counted through the figure): hues a golden angle apart, so that
/// neighbours differ and the sequence never repeats exactly.
pub fn target_colour(i: usize) -> String {
    // 137.5°: the golden angle; saturation and lightness of a colour that reads on white.
    let hue = (i as f64 * 137.507_764) % 360.0;
    let [r, g, b] = hsl_to_rgb(hue, 0.70, 0.45);
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn hsl_to_rgb(hue: f64, saturation: f64, lightness: f64) -> [u8; 3] {
    let chroma = (1.0 - (2.0 * lightness - 1.0).abs()) * saturation;
    let h = hue / 60.0;
    let x = chroma * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (chroma, x, 0.0),
        1 => (x, chroma, 0.0),
        2 => (0.0, chroma, x),
        3 => (0.0, x, chroma),
        4 => (x, 0.0, chroma),
        _ => (chroma, 0.0, x),
    };
    let m = lightness - chroma / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    [byte(r), byte(g), byte(b)]
}

/// The ellipse of `covariance` at `sigmas` standard deviations: semi-axes `(rx, ry)` (mm,
/// `rx ≥ ry`) and the angle of the `rx` axis from +x towards +y, degrees in (−90, 90]. `None`
/// when the matrix is not symmetric positive definite (or not finite).
pub fn ellipse_axes(covariance: [[f64; 2]; 2], sigmas: f64) -> Option<(f64, f64, f64)> {
    let [[a, b1], [b2, d]] = covariance;
    let b = 0.5 * (b1 + b2);
    let finite = [a, b1, b2, d].iter().all(|v| v.is_finite());
    let scale = a.abs().max(d.abs()).max(b.abs());
    let symmetric = (b1 - b2).abs() <= 1e-9 * scale;
    if !(finite && symmetric && a > 0.0 && d > 0.0 && a * d - b * b > 0.0) {
        return None;
    }
    let mid = 0.5 * (a + d);
    let half = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (major, minor) = (mid + half, (mid - half).max(0.0));
    let mut angle = (0.5 * ductus_maths::atan2(2.0 * b, a - d)).to_degrees();
    if angle <= -90.0 {
        angle += 180.0;
    }
    Some((sigmas * major.sqrt(), sigmas * minor.sqrt(), angle))
}

/// A linear map from data values to millimetres.
#[derive(Clone, Copy, Debug)]
struct Axis {
    /// Data value at `from` and at `to`.
    lo: f64,
    hi: f64,
    /// Page coordinates, mm.
    from: f64,
    to: f64,
}

impl Axis {
    fn map(&self, v: f64) -> f64 {
        self.from + (v - self.lo) / (self.hi - self.lo) * (self.to - self.from)
    }
}

/// A round step for about [`TICKS`] ticks from 0 to at least `max` (1, 2 or 5 times a power of
/// ten), the top tick and the decimals its labels need.
fn nice_ticks(max: f64) -> (f64, f64, usize) {
    let max = if max.is_finite() && max > 0.0 {
        max
    } else {
        1.0
    };
    let raw = max / TICKS;
    let magnitude = ductus_maths::powf(10f64, ductus_maths::log10(raw).floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * magnitude);
    let mut top = (max / step * (1.0 - 1e-12)).ceil() * step;
    if (top / step).round() as usize > MAX_TICKS {
        top = step * MAX_TICKS as f64;
    }
    let decimals = (-ductus_maths::log10(step).floor()).max(0.0) as usize;
    (step, top, decimals)
}

/// The SVG of `figure`; see the [module documentation](self) for what it shows.
///
/// Errors name the stroke (and point or target) that is wrong: a stroke with no points, a point
/// that is not finite or beyond [`MAX_COORDINATE`], profiles whose lengths do not match the
/// points, a negative or non-finite speed or time, a covariance that is not positive definite,
/// a figure larger than [`MAX_PAGE_SIZE`]; and options out of range.
pub fn figure_svg(figure: &Figure, options: &FigureOptions) -> Result<String> {
    options.validate()?;
    validate(figure)?;
    let out = Out {
        scale: ductus_maths::powi(10f64, options.precision as i32),
        precision: options.precision,
        simplify: options.simplify,
    };
    let k = options.sigmas;
    // The extent of the top panel's content: the mean and the Gaussians, not the samples, so that
    // another seed moves the samples and nothing else (the margin leaves them room).
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    let mut grow = |x: f64, y: f64, rx: f64, ry: f64| {
        x0 = x0.min(x - rx);
        x1 = x1.max(x + rx);
        y0 = y0.min(y - ry);
        y1 = y1.max(y + ry);
    };
    for stroke in &figure.strokes {
        for &[x, y] in &stroke.mean.points {
            grow(x, y, 0.0, 0.0);
        }
        for g in &stroke.gaussians {
            // The bounding box of an ellipse k·σ: half-sides k·√Σxx and k·√Σyy.
            let (sx, sy) = (g.covariance[0][0].sqrt(), g.covariance[1][1].sqrt());
            grow(g.mean[0], g.mean[1], k * sx, k * sy);
        }
    }
    let m = options.margin;
    let content = x1 - x0;
    let width = (content + 2.0 * m).max(options.min_width);
    // Whole tenths of a millimetre: a size that reads well in any tool.
    let width = (width * 10.0).ceil() / 10.0;
    let top_height = y1 - y0 + 2.0 * m + TITLE_SIZE;
    let panel = PLOT_TOP + options.profile_height + PLOT_BOTTOM;
    let mut height = top_height;
    if options.profiles {
        height += 2.0 * panel + BAND_HEIGHT + BAND_BOTTOM;
    }
    let height = (height * 10.0).ceil() / 10.0;
    if width > MAX_PAGE_SIZE || height > MAX_PAGE_SIZE {
        return Err(Error::Page {
            width,
            height,
            reason: format!("the figure is larger than {MAX_PAGE_SIZE} mm; draw less text"),
        });
    }
    // Content shift: centred across, below the title.
    let dx = 0.5 * (width - content) - x0;
    let dy = m + TITLE_SIZE - y0;
    let samples = figure
        .strokes
        .iter()
        .map(|s| s.samples.len())
        .max()
        .unwrap_or(0);

    let mut svg = String::with_capacity(64 * 1024);
    svg.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    svg.push_str("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"");
    out.num(&mut svg, width);
    svg.push_str("mm\" height=\"");
    out.num(&mut svg, height);
    svg.push_str("mm\" viewBox=\"0 0 ");
    out.nums(&mut svg, &[width, height]);
    svg.push_str("\" fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n<title>");
    text(&mut svg, &figure.title, "title")?;
    svg.push_str("</title>\n<desc>");
    let unit = if figure.command_unit.is_empty() {
        String::new()
    } else {
        format!(", {}", figure.command_unit)
    };
    let desc = format!(
        "Top: the strokes in millimetres; each Gaussian target as its ellipse at {k} standard \
         deviations (one colour per target), the mean trajectory in black and {samples} samples \
         of the trajectory distribution in gray.{}",
        if options.profiles {
            format!(
                " Below, over time in seconds: the speed (mm/s) of the mean (black) and the \
                 samples (gray), and the {}{unit} of the mean; the bottom band shows when each target is \
                 tracked, in its ellipse's colour.",
                if figure.command_label.is_empty() {
                    "command magnitude"
                } else {
                    &figure.command_label
                }
            )
        } else {
            String::new()
        }
    );
    text(&mut svg, &desc, "description")?;
    svg.push_str("</desc>\n");
    // Background: white paper.
    svg.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");

    // Top panel.
    svg.push_str("<g id=\"title\" font-family=\"sans-serif\" fill=\"black\"");
    out.attrs(&mut svg, &[("font-size", TITLE_SIZE)]);
    svg.push_str("><text");
    out.attrs(&mut svg, &[("x", m), ("y", m + 0.5 * TITLE_SIZE)]);
    svg.push('>');
    text(&mut svg, &figure.title, "title")?;
    svg.push_str("</text></g>\n");
    svg.push_str("<g id=\"gaussians\"");
    let gaussians = [
        ("stroke-width", ELLIPSE_WIDTH),
        ("fill-opacity", ELLIPSE_FILL_OPACITY),
    ];
    out.attrs(&mut svg, &gaussians);
    svg.push_str(">\n");
    let mut index = 0;
    for stroke in &figure.strokes {
        for g in &stroke.gaussians {
            let (rx, ry, angle) = ellipse_axes(g.covariance, k).unwrap_or((0.0, 0.0, 0.0));
            let colour = target_colour(index);
            let (cx, cy) = (g.mean[0] + dx, g.mean[1] + dy);
            let _ = write!(svg, "<ellipse id=\"target-{index}\"");
            out.attrs(&mut svg, &[("cx", cx), ("cy", cy), ("rx", rx), ("ry", ry)]);
            svg.push_str(" transform=\"rotate(");
            out.nums(&mut svg, &[angle, cx, cy]);
            let _ = writeln!(svg, ")\" fill=\"{colour}\" stroke=\"{colour}\"/>");
            index += 1;
        }
    }
    svg.push_str("</g>\n");
    let shift =
        |p: &[[f64; 2]]| -> Vec<[f64; 2]> { p.iter().map(|&[x, y]| [x + dx, y + dy]).collect() };
    let strokes = &figure.strokes;
    out.samples_and_means(
        &mut svg,
        "id",
        strokes
            .iter()
            .flat_map(|s| &s.samples)
            .map(|t| shift(&t.points)),
        strokes.iter().map(|s| shift(&s.mean.points)),
    );

    if options.profiles {
        let end = figure
            .strokes
            .iter()
            .map(|s| s.start + s.mean.points.len().saturating_sub(1) as f64 * s.dt)
            .fold(0.0, f64::max);
        let (t_step, _, t_decimals) = nice_ticks(end);
        // The time axis ends with the last stroke; its ticks stop at the last one within.
        let t_top = if end > 0.0 { end } else { 1.0 };
        let time = Axis {
            lo: 0.0,
            hi: t_top,
            from: PLOT_LEFT,
            to: width - PLOT_RIGHT,
        };
        let time_ticks = Ticks {
            step: t_step,
            top: t_top,
            decimals: t_decimals,
        };
        let speed_title = "speed (mm/s)".to_owned();
        let command_title = format!(
            "{}{}",
            if figure.command_label.is_empty() {
                "command magnitude"
            } else {
                &figure.command_label
            },
            if figure.command_unit.is_empty() {
                String::new()
            } else {
                format!(" ({})", figure.command_unit)
            }
        );
        let mut top = top_height;
        for (id, title, pick) in [
            ("speed", speed_title, Pick::Speeds),
            ("command", command_title, Pick::Commands),
        ] {
            let plot = Plot {
                id,
                title: &title,
                time,
                time_ticks,
                top: top + PLOT_TOP,
                height: options.profile_height,
                pick,
            };
            plot.draw(&mut svg, figure, &out)?;
            top += panel;
        }
        // The band of target times.
        svg.push_str("<g id=\"targets\">\n");
        let mut index = 0;
        for stroke in &figure.strokes {
            for g in &stroke.gaussians {
                let (a, b) = (
                    time.map(stroke.start + g.start),
                    time.map(stroke.start + g.end),
                );
                svg.push_str("<rect");
                let width = (b - a).max(0.0);
                out.attrs(
                    &mut svg,
                    &[
                        ("x", a),
                        ("y", top),
                        ("width", width),
                        ("height", BAND_HEIGHT),
                    ],
                );
                let _ = writeln!(svg, " fill=\"{}\"/>", target_colour(index));
                index += 1;
            }
        }
        svg.push_str("<text");
        out.attrs(
            &mut svg,
            &[("x", PLOT_LEFT - 1.5), ("y", top + 0.8 * BAND_HEIGHT)],
        );
        svg.push_str(" font-family=\"sans-serif\"");
        out.attrs(&mut svg, &[("font-size", LABEL_SIZE)]);
        svg.push_str(" fill=\"black\" text-anchor=\"end\">targets</text>\n</g>\n");
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}

/// Which profile a plot draws.
#[derive(Clone, Copy, Debug)]
enum Pick {
    Speeds,
    Commands,
}

impl Pick {
    fn of(self, trace: &Trace) -> &[f64] {
        match self {
            Pick::Speeds => &trace.speeds,
            Pick::Commands => &trace.commands,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Ticks {
    step: f64,
    top: f64,
    decimals: usize,
}

impl Ticks {
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        let n = (self.top / self.step + 1e-9).floor() as usize;
        (0..=n).map(move |i| i as f64 * self.step)
    }
}

/// One profile plot: a frame, ticks, labels, the samples and the mean.
struct Plot<'a> {
    id: &'static str,
    title: &'a str,
    time: Axis,
    time_ticks: Ticks,
    /// Top of the plot area, mm.
    top: f64,
    height: f64,
    pick: Pick,
}

impl Plot<'_> {
    /// The samples drawn: all for the speed; none for the command, whose samples are white
    /// noise around the mean (the exact sampler draws each control independently given the
    /// state) that would hide it and set the scale, as in Fig. 2 where only the mean's is shown.
    fn samples<'s>(&self, stroke: &'s FigureStroke) -> &'s [Trace] {
        match self.pick {
            Pick::Speeds => &stroke.samples,
            Pick::Commands => &[],
        }
    }

    fn draw(&self, svg: &mut String, figure: &Figure, out: &Out) -> Result<()> {
        let max = figure
            .strokes
            .iter()
            .flat_map(|s| std::iter::once(&s.mean).chain(self.samples(s)))
            .flat_map(|t| self.pick.of(t).iter().copied())
            .fold(0.0, f64::max);
        let (step, top, decimals) = nice_ticks(max);
        let values = Axis {
            lo: 0.0,
            hi: top,
            from: self.top + self.height,
            to: self.top,
        };
        let ticks = Ticks {
            step,
            top,
            decimals,
        };
        let bottom = self.top + self.height;
        let (left, right) = (self.time.from, self.time.to);
        let _ = writeln!(svg, "<g id=\"{}\">", self.id);
        // Axes: the left and bottom sides, with ticks.
        svg.push_str("<g class=\"axes\" stroke=\"black\" stroke-width=\"");
        out.num(svg, AXIS_WIDTH);
        svg.push_str("\">\n");
        out.path(svg, &[[left, self.top], [left, bottom], [right, bottom]]);
        for t in self.time_ticks.values() {
            let x = self.time.map(t);
            out.path(svg, &[[x, bottom], [x, bottom + TICK_LENGTH]]);
        }
        for v in ticks.values() {
            let y = values.map(v);
            out.path(svg, &[[left - TICK_LENGTH, y], [left, y]]);
        }
        svg.push_str(
            "</g>\n<g class=\"labels\" font-family=\"sans-serif\" fill=\"black\" font-size=\"",
        );
        out.num(svg, LABEL_SIZE);
        svg.push_str("\">\n");
        for t in self.time_ticks.values() {
            let x = self.time.map(t);
            label(
                svg,
                out,
                x,
                bottom + TICK_LENGTH + LABEL_SIZE,
                "middle",
                "time",
                t,
                self.time_ticks.decimals,
            );
        }
        for v in ticks.values() {
            let y = values.map(v);
            label(
                svg,
                out,
                left - TICK_LENGTH - 0.6,
                y + 0.35 * LABEL_SIZE,
                "end",
                "value",
                v,
                decimals,
            );
        }
        svg.push_str("<text class=\"axis-title\"");
        let y = bottom + TICK_LENGTH + 2.3 * LABEL_SIZE + 0.5;
        out.attrs(svg, &[("x", 0.5 * (left + right)), ("y", y)]);
        svg.push_str(" text-anchor=\"middle\">time (s)</text>\n");
        svg.push_str("<text class=\"title\"");
        let title = [
            ("x", left),
            ("y", self.top - 2.0),
            ("font-size", TITLE_SIZE),
        ];
        out.attrs(svg, &title);
        svg.push('>');
        text(svg, self.title, "command label")?;
        svg.push_str("</text>\n</g>\n");
        let curve = |trace: &Trace, stroke: &FigureStroke| -> Vec<[f64; 2]> {
            self.pick
                .of(trace)
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    [
                        self.time.map(stroke.start + i as f64 * stroke.dt),
                        values.map(v),
                    ]
                })
                .collect()
        };
        let drawn = |trace: &&Trace| !self.pick.of(trace).is_empty();
        let curve = &curve;
        let strokes = &figure.strokes;
        out.samples_and_means(
            svg,
            "class",
            strokes.iter().flat_map(|stroke| {
                let samples = self.samples(stroke).iter().filter(drawn);
                samples.map(move |trace| curve(trace, stroke))
            }),
            strokes
                .iter()
                .filter(|stroke| drawn(&&stroke.mean))
                .map(|stroke| curve(&stroke.mean, stroke)),
        );
        svg.push_str("</g>\n");
        Ok(())
    }
}

/// A tick label: `value` with `decimals` decimals at (x, y).
#[allow(
    clippy::too_many_arguments,
    reason = "one call per axis, all of it position"
)]
fn label(
    svg: &mut String,
    out: &Out,
    x: f64,
    y: f64,
    anchor: &str,
    class: &str,
    value: f64,
    decimals: usize,
) {
    let _ = write!(svg, "<text class=\"{class}\"");
    out.attrs(svg, &[("x", x), ("y", y)]);
    let _ = writeln!(svg, " text-anchor=\"{anchor}\">{value:.decimals$}</text>");
}

/// Number and path printing at a fixed precision.
struct Out {
    /// 10^precision.
    scale: f64,
    precision: usize,
    simplify: f64,
}

impl Out {
    /// `v` rounded to the precision (no `-0`). Values are bounded by the validation
    /// ([`MAX_COORDINATE`], [`MAX_PAGE_SIZE`]), so the scaled value is an exact integer.
    fn num(&self, svg: &mut String, v: f64) {
        let mut buf = [0u8; MAX_NUMBER_LEN];
        let q = (v * self.scale).round_ties_even() as i64;
        let end = put_fixed(&mut buf, 0, q, self.precision);
        svg.push_str(std::str::from_utf8(&buf[..end]).unwrap_or("0"));
    }

    /// `values` rounded as [`num`](Self::num) rounds them, separated by spaces.
    fn nums(&self, svg: &mut String, values: &[f64]) {
        for (k, &value) in values.iter().enumerate() {
            if k > 0 {
                svg.push(' ');
            }
            self.num(svg, value);
        }
    }

    /// ` name="value"` for each pair, the values rounded as [`num`](Self::num) rounds them.
    fn attrs(&self, svg: &mut String, pairs: &[(&str, f64)]) {
        for &(name, value) in pairs {
            let _ = write!(svg, " {name}=\"");
            self.num(svg, value);
            svg.push('"');
        }
    }

    /// The group of the samples (grey) then that of the means (black), named `samples` and `mean`
    /// by `attribute` (`id` or `class`), each polyline a path.
    fn samples_and_means(
        &self,
        svg: &mut String,
        attribute: &str,
        samples: impl IntoIterator<Item = Vec<[f64; 2]>>,
        means: impl IntoIterator<Item = Vec<[f64; 2]>>,
    ) {
        let _ = write!(svg, "<g {attribute}=\"samples\" stroke=\"{SAMPLE_COLOUR}\"");
        self.attrs(svg, &[("stroke-width", SAMPLE_WIDTH)]);
        svg.push_str(">\n");
        for points in samples {
            self.path(svg, &points);
        }
        let _ = write!(svg, "</g>\n<g {attribute}=\"mean\" stroke=\"black\"");
        self.attrs(svg, &[("stroke-width", MEAN_WIDTH)]);
        svg.push_str(">\n");
        for points in means {
            self.path(svg, &points);
        }
        svg.push_str("</g>\n");
    }

    /// One polyline as a `<path>` (simplified, rounded, repeated points dropped; one point left
    /// is a zero-length segment).
    fn path(&self, svg: &mut String, points: &[[f64; 2]]) {
        let kept = simplify(points, self.simplify);
        let mut fixed: Vec<[i64; 2]> = Vec::with_capacity(kept.len());
        push_rounded(&mut fixed, kept, self.scale);
        let mut line = Vec::with_capacity(16 + fixed.len() * 16);
        line.extend_from_slice(b"<path d=\"");
        if push_polyline(&mut line, &fixed, self.precision).is_none() {
            return;
        }
        line.extend_from_slice(b"\"/>\n");
        svg.push_str(std::str::from_utf8(&line).unwrap_or(""));
    }
}

/// Appends `value` XML-escaped as element text.
fn text(svg: &mut String, value: &str, what: &'static str) -> Result<()> {
    let mut bytes = Vec::with_capacity(value.len());
    escape(&mut bytes, value, what, false)?;
    svg.push_str(std::str::from_utf8(&bytes).unwrap_or(""));
    Ok(())
}

/// Checks the figure's data, naming what is wrong.
fn validate(figure: &Figure) -> Result<()> {
    let bad = |stroke: usize, reason: String| Err(Error::Figure { stroke, reason });
    if figure.strokes.is_empty() {
        return Err(Error::EmptyStroke { stroke: 0 });
    }
    for (s, stroke) in figure.strokes.iter().enumerate() {
        if !(stroke.dt.is_finite() && stroke.dt > 0.0) {
            return bad(s, format!("time step {} s; it must be positive", stroke.dt));
        }
        if !(stroke.start.is_finite() && (0.0..=MAX_COORDINATE).contains(&stroke.start)) {
            return bad(
                s,
                format!("start {} s; it must be finite and 0 or more", stroke.start),
            );
        }
        for (t, trace) in std::iter::once(&stroke.mean)
            .chain(&stroke.samples)
            .enumerate()
        {
            let which = if t == 0 {
                "the mean".to_owned()
            } else {
                format!("sample {}", t - 1)
            };
            check_points(s, &trace.points)?;
            let n = trace.points.len();
            if trace.speeds.len() != n || trace.commands.len() != n - 1 {
                return bad(
                    s,
                    format!(
                        "{which}: {n} points need {n} speeds and {} commands, found {} and {}",
                        n - 1,
                        trace.speeds.len(),
                        trace.commands.len()
                    ),
                );
            }
            if let Some(v) = trace
                .speeds
                .iter()
                .chain(&trace.commands)
                .find(|v| !(v.is_finite() && (0.0..=MAX_COORDINATE * 1e6).contains(*v)))
            {
                return bad(
                    s,
                    format!(
                        "{which}: a speed or command of {v}; they must be finite and 0 or more"
                    ),
                );
            }
        }
        for (i, g) in stroke.gaussians.iter().enumerate() {
            if !g
                .mean
                .iter()
                .all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE)
            {
                return bad(
                    s,
                    format!("target {i}: mean {:?} is not a finite point in mm", g.mean),
                );
            }
            if ellipse_axes(g.covariance, 1.0).is_none_or(|(rx, _, _)| rx > MAX_COORDINATE) {
                return bad(
                    s,
                    format!(
                        "target {i}: covariance {:?} is not symmetric positive definite \
                         (or wider than 100 m)",
                        g.covariance
                    ),
                );
            }
            if !(g.start.is_finite()
                && g.end.is_finite()
                && 0.0 <= g.start
                && g.start <= g.end
                && g.end <= MAX_COORDINATE)
            {
                return bad(
                    s,
                    format!(
                        "target {i}: times {} to {} s; they must be finite with 0 ≤ start ≤ end",
                        g.start, g.end
                    ),
                );
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
