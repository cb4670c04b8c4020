//! Animated SVG in a real browser: a line of handwriting written by the library (the embedded
//! cursive set, `Writer`), animated by `AnimatedSvgWriter`, played by headless Chromium.
//! After the animation's end Chromium's screenshot is the static plotter drawing (resvg's render
//! of `SvgWriter`'s file of the same strokes); half way through it clearly is not.
//!
//! Needs Debian's `chromium` (`.ci/run` installs it). Without it the test says so and passes,
//! unless `CI` is set: then a missing Chromium is a failure.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use ductus_plan::{
    Extent, GlyphSet, InkStroke, Layout, LayoutOptions, WriteOptions, Writer, place,
};
use ductus_render::animate::{AnimatedSvgWriter, AnimationOptions};
use ductus_render::ink::Clock;
use ductus_render::{Page, SvgOptions, SvgWriter, svg_to_gray};
use resvg::tiny_skia::Pixmap;

use crate::scratch;

/// The sentence of the writing benchmark: 60 characters.
const LINE: &str = "The quick brown fox jumps over the lazy dog, then naps a bit";

/// Chromium draws at this many device pixels per CSS pixel: 2, so that a 0.35 mm pen is
/// 2.6 px wide instead of 1.3 (thin lines are mostly anti-aliasing at 1).
const SCALE: u32 = 2;

/// The resolution resvg draws the reference at: Chromium's 96 CSS px per inch times [`SCALE`].
const DPI: f64 = 96.0 * SCALE as f64;

/// A page side is a whole number of these, mm: 6.35 mm = 24 CSS px, so the page is a whole
/// number of pixels in both renderers and Chromium's window is exactly the page.
const PAGE_STEP_MM: f64 = 6.35;

/// Luma below which a pixel is ink (of 255): half way, on white paper.
const INK: u8 = 128;

/// The agreement asked of the finished animation: at least this fraction of each image's ink
/// lies within one pixel of the other's ink. Anti-aliasing of the two renderers differs at
/// the edges of a 2.6-px line; a stroke missing or misplaced by more than a pixel does not.
const AGREEMENT: f64 = 0.95;

/// Half way through, the screenshot must hold less than this fraction of the reference's ink.
/// Measured: about half.
const HALF_WAY_AT_MOST: f64 = 0.75;

/// Playback speed of the test: 4. The plans write this line in about 116 s of real time, and
/// headless Chromium's virtual time stops advancing the SMIL time line at about 60 s (measured
/// with Chromium 156: a budget of 80 s or 200 s shows what 60 s shows). At 4× the animation
/// lasts about 29 s, and the speed factor is exercised in the browser too.
const SPEED: f64 = 4.0;

/// Virtual time past the animation's end before the screenshot, ms.
const AFTER_END_MS: u64 = 500;

/// Screenshots of the finished animation tried before the test fails.
const CHROMIUM_ATTEMPTS: u32 = 3;

/// Longest a Chromium run may take, in real time, before the test fails.
const CHROMIUM_TIMEOUT: Duration = Duration::from_secs(120);

fn scripts() -> GlyphSet {
    let path = crate::repo().join("glyphs/hershey-scripts.json");
    GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Variant 0 of `LINE` at the default size and neatness, seed 1, on a page with a 10 mm margin
/// rounded up to [`PAGE_STEP_MM`]: the strokes in writing order, and the page.
fn handwriting() -> (Vec<InkStroke>, Page) {
    let set = scripts();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let extent = Extent::of(&layout, LINE);
    let margin = 10.0;
    let words: Vec<_> = place(&layout, LINE, margin, margin, extent.block(&layout), None).collect();
    let writer = Writer::new(
        layout.clone(),
        WriteOptions {
            seed: 1,
            ..WriteOptions::default()
        },
    )
    .unwrap();
    let strokes: Vec<InkStroke> = writer
        .write_block(&words, 0..1)
        .unwrap()
        .remove(0)
        .into_iter()
        .flatten()
        .collect();
    let side = |mm: f64| (mm / PAGE_STEP_MM).ceil() * PAGE_STEP_MM;
    let page = Page {
        width: side(extent.block(&layout) + 2.0 * margin),
        height: side(extent.height(&layout) + 2.0 * margin),
    };
    (strokes, page)
}

/// The animated SVG of the strokes and its duration, s.
fn animated(strokes: &[InkStroke], page: Page, options: &AnimationOptions) -> (Vec<u8>, f64) {
    let mut svg = AnimatedSvgWriter::new(
        Vec::new(),
        page,
        &SvgOptions::default(),
        options,
        Some(LINE),
        None,
    )
    .unwrap();
    svg.begin_layer("variant 1").unwrap();
    for stroke in strokes {
        svg.stroke(stroke).unwrap();
    }
    let duration = svg.duration();
    (svg.finish().unwrap(), duration)
}

/// The plotter SVG of the same strokes.
fn plotter(strokes: &[InkStroke], page: Page) -> Vec<u8> {
    let mut svg =
        SvgWriter::new(Vec::new(), page, &SvgOptions::default(), Some(LINE), None).unwrap();
    svg.begin_layer("variant 1").unwrap();
    for stroke in strokes {
        svg.timed_stroke(stroke).unwrap();
    }
    svg.finish().unwrap()
}

/// A mask of the inked pixels, row after row.
struct Mask {
    width: usize,
    height: usize,
    ink: Vec<bool>,
}

impl Mask {
    fn count(&self) -> usize {
        self.ink.iter().filter(|&&b| b).count()
    }

    /// Whether (x, y) or one of its 8 neighbours is ink.
    fn near(&self, x: usize, y: usize) -> bool {
        let (x0, y0) = (x.saturating_sub(1), y.saturating_sub(1));
        let (x1, y1) = ((x + 1).min(self.width - 1), (y + 1).min(self.height - 1));
        (y0..=y1).any(|j| (x0..=x1).any(|i| self.ink[j * self.width + i]))
    }

    /// The fraction of this mask's ink within one pixel of `other`'s.
    fn within_one_pixel_of(&self, other: &Mask) -> f64 {
        assert_eq!((self.width, self.height), (other.width, other.height));
        let mut inked = 0usize;
        let mut near = 0usize;
        for y in 0..self.height {
            for x in 0..self.width {
                if self.ink[y * self.width + x] {
                    inked += 1;
                    near += usize::from(other.near(x, y));
                }
            }
        }
        near as f64 / inked.max(1) as f64
    }
}

fn reference_mask(svg: &[u8]) -> Mask {
    let image = svg_to_gray(svg, DPI).unwrap();
    Mask {
        width: image.width as usize,
        height: image.height as usize,
        ink: image.pixels.iter().map(|&p| p < INK).collect(),
    }
}

fn screenshot_mask(png: &Path) -> Mask {
    let pixmap = Pixmap::load_png(png).unwrap();
    let ink = pixmap
        .pixels()
        .iter()
        .map(|p| {
            // Opaque white behind, as on paper: composite whatever alpha Chromium left.
            let c = p.demultiply();
            let a = u32::from(c.alpha());
            let over = |v: u8| (u32::from(v) * a + 255 * (255 - a)) / 255;
            let luma = (299 * over(c.red()) + 587 * over(c.green()) + 114 * over(c.blue())) / 1000;
            luma < u32::from(INK)
        })
        .collect();
    Mask {
        width: pixmap.width() as usize,
        height: pixmap.height() as usize,
        ink,
    }
}

/// Plays `svg` in headless Chromium for `budget_ms` of virtual time and screenshots it at
/// `width × height` CSS px into `png`; the real time it took.
fn screenshot(
    chromium: &Path,
    svg: &Path,
    png: &Path,
    width: u32,
    height: u32,
    budget_ms: u64,
) -> Duration {
    let profile = png.with_extension("profile");
    let _ = std::fs::remove_dir_all(&profile);
    let started = Instant::now();
    let mut child = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--force-device-scale-factor={SCALE}"))
        .arg(format!("--window-size={width},{height}"))
        .arg(format!("--virtual-time-budget={budget_ms}"))
        .arg(format!("--screenshot={}", png.display()))
        .arg(format!("file://{}", svg.display()))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    loop {
        if let Some(status) = child.try_wait().expect("wait for chromium") {
            let output = child.wait_with_output().expect("chromium's output");
            assert!(
                status.success() && png.exists(),
                "chromium failed ({status}): {}",
                String::from_utf8_lossy(&output.stderr)
            );
            break;
        }
        if started.elapsed() > CHROMIUM_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium took more than {CHROMIUM_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = std::fs::remove_dir_all(&profile);
    started.elapsed()
}

/// Without SMIL, the animated file of real handwriting draws as the plotter file does.
#[test]
fn animated_handwriting_without_smil_is_the_plotter_drawing() {
    let (strokes, page) = handwriting();
    let options = AnimationOptions::default();
    let (svg, duration) = animated(&strokes, page, &options);
    // The animation lasts until the last stroke ends on the writer's clock.
    let mut clock = Clock::new(options.lift);
    for stroke in &strokes {
        clock.start_stroke(stroke);
    }
    assert!((duration - clock.now()).abs() < 1e-9, "{duration} s");
    let a = svg_to_gray(&svg, DPI).unwrap();
    let b = svg_to_gray(&plotter(&strokes, page), DPI).unwrap();
    assert_eq!((a.width, a.height), (b.width, b.height));
    assert!(
        a.pixels == b.pixels,
        "the static form differs from the plotter drawing"
    );
}

#[test]
fn chromium_plays_the_animation_to_the_static_drawing() {
    let Some(chromium) = crate::chromium("the animation test") else {
        return;
    };
    let dir = scratch("animation-chromium");
    let (strokes, page) = handwriting();
    let options = AnimationOptions {
        speed: SPEED,
        ..AnimationOptions::default()
    };
    let (svg, duration) = animated(&strokes, page, &options);
    let file = dir.join("line.svg");
    std::fs::write(&file, &svg).unwrap();
    let real_time = animated(&strokes, page, &AnimationOptions::default())
        .0
        .len();
    eprintln!(
        "animated 60-character line: {} bytes at {SPEED}x ({real_time} bytes in real time, \
         {} bytes static), {duration:.2} s, {} strokes",
        svg.len(),
        plotter(&strokes, page).len(),
        strokes.len()
    );
    let css_px = |mm: f64| (mm / 25.4 * 96.0).round() as u32;
    let (width, height) = (css_px(page.width), css_px(page.height));
    let reference = reference_mask(&plotter(&strokes, page));
    assert_eq!(
        (reference.width, reference.height),
        ((width * SCALE) as usize, (height * SCALE) as usize)
    );

    let end_ms = (duration * 1e3).ceil() as u64 + AFTER_END_MS;
    let end_png = dir.join("end.png");
    // On a loaded machine headless Chromium now and then takes its screenshot before virtual
    // time has run (a nearly blank page, seen under a full parallel test run): a few attempts,
    // the first that agrees kept. A wrong drawing fails every attempt.
    let mut attempt = 0;
    let (end, ours, theirs) = loop {
        attempt += 1;
        let took = screenshot(&chromium, &file, &end_png, width, height, end_ms);
        eprintln!("chromium, {end_ms} ms of virtual time, attempt {attempt}: {took:?}");
        let end = screenshot_mask(&end_png);
        let (ours, theirs) = (
            end.within_one_pixel_of(&reference),
            reference.within_one_pixel_of(&end),
        );
        if (ours >= AGREEMENT && theirs >= AGREEMENT) || attempt == CHROMIUM_ATTEMPTS {
            break (end, ours, theirs);
        }
    };
    eprintln!(
        "end: {} inked px against {} (resvg); {ours:.4} of Chromium's within 1 px of resvg's, \
         {theirs:.4} of resvg's within 1 px of Chromium's",
        end.count(),
        reference.count()
    );
    assert!(
        ours >= AGREEMENT && theirs >= AGREEMENT,
        "{ours} and {theirs}"
    );

    let half_ms = (duration * 1e3 / 2.0).round() as u64;
    let half_png = dir.join("half.png");
    let took = screenshot(&chromium, &file, &half_png, width, height, half_ms);
    let half = screenshot_mask(&half_png);
    let covered = reference.within_one_pixel_of(&half);
    eprintln!(
        "half way ({half_ms} ms, {took:?}): {} inked px; {covered:.4} of resvg's within 1 px",
        half.count()
    );
    assert!(
        covered < HALF_WAY_AT_MOST,
        "half way already covers {covered}"
    );
    assert!((half.count() as f64) < HALF_WAY_AT_MOST * reference.count() as f64);
    // What is drawn half way is part of the finished drawing.
    assert!(half.within_one_pixel_of(&reference) >= AGREEMENT);
}
