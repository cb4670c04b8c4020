//! Legibility by OCR, relative to the source font: sentences written by `ductus write` with each
//! embedded set are read by tesseract, and so are the same sentences typeset directly from the
//! font the set was fitted to (its own pen paths placed by advance and kerning, same x-height,
//! same pen width, same resolution, same tesseract settings). ductus should lose no legibility
//! against its source at the default neatness.
//!
//! Needs the `tesseract` binary with English data (Debian: `tesseract-ocr`, `tesseract-ocr-eng`;
//! `.ci/run` installs them). Without it the test fails rather than passing unseen.
//! docs/legibility.md explains the method and records the numbers.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use ductus_font::{GlyphSource, SourceFormat};
use kurbo::Affine;

use crate::{ductus, font, scratch, stderr};

/// Ordinary English, written for this test: capitals, lower case, commas, full stops, a question
/// and an exclamation mark, every letter of the alphabet somewhere. From no OCR corpus.
const SENTENCES: [&str; 8] = [
    "Please bring three small apples, two pears and a lemon.",
    "My neighbour paints her front door green every spring.",
    "We walked along the river until the rain stopped.",
    "Could you send the letter before Friday evening?",
    "Seven ships sailed north, but only one came back.",
    "Grandmother keeps her old recipes in a wooden box.",
    "Jack and Olivia visited London, Paris and Vienna.",
    "A quiet zebra mixed jam for the lazy wolves!",
];

/// x-height of the writing, mm: 6 mm is 71 px at [`DPI`], well above the 20–30 px x-height
/// below which tesseract's accuracy drops.
const SIZE_MM: f64 = 6.0;

/// Resolution of the images tesseract reads: the one its models are trained for.
const DPI: f64 = 300.0;

/// `ductus write`'s default pen width, mm; the reference is drawn with the same pen.
const STROKE_MM: f64 = 0.35;

/// `ductus write`'s default page margin, mm: the reference page has the same.
const MARGIN_MM: f64 = 10.0;

/// How much accuracy ductus may lose against its source at the default neatness, absolute.
/// Measured with tesseract 5.3.0 (docs/legibility.md): on average ductus reads better than its
/// source (cursive 0.840 over seeds 1–10 against 0.817, print 0.993 against 0.987), so the
/// margin is no allowance for a loss but for the seed-to-seed spread of the cursive set (one
/// seed: ±0.043, 0.726 at worst; three pooled, as here: 0.794 at worst of the 120 triples of
/// those ten seeds, above the 0.787 this margin allows). A change to ductus that keeps the
/// distribution of its writing but moves seed 1–3's draws passes; reading 0.03 below the
/// source, a loss that is real, fails.
const MARGIN: f64 = 0.03;

/// The print set must read almost perfectly at the default neatness, as its source does
/// (0.987; ductus 0.982 to 1.000 over seeds 1–10).
const READABILITY_FLOOR: f64 = 0.97;

/// One embedded set, the source font it was fitted from, and tesseract's page segmentation
/// mode for it (the same for ductus and for the source).
struct Set {
    name: &'static str,
    source: &'static str,
    format: SourceFormat,
    /// 7, "a single text line", for print. For joined cursive 13, "raw line": tesseract's own
    /// line finder drops most of a cursive word (one connected blob as wide as the word), so
    /// psm 6 and 7 read 0.2 of the source's characters and almost none of ductus's; raw line
    /// skips that layout analysis.
    psm: &'static str,
}

const SETS: [Set; 2] = [
    Set {
        name: "scripts",
        source: "hershey/scripts.jhf",
        format: SourceFormat::Jhf,
        psm: "13",
    },
    Set {
        name: "readability",
        source: "svg-fonts/EMSReadability.svg",
        format: SourceFormat::SvgFont,
        psm: "7",
    },
];

/// Levenshtein distance between `a` and `b`, in characters (two-row dynamic programme).
fn levenshtein(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        current[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitute = previous[j] + usize::from(ca != cb);
            current[j + 1] = substitute.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// Runs of whitespace (newlines included) become one space; none at either end.
fn normalise(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Character accuracy of `read` against `truth`, sentence by sentence: 1 − (edit distances,
/// summed) / (characters of the truth, summed), after normalising whitespace; 0 at worst.
fn accuracy(read: &[String], truth: &[&str]) -> f64 {
    let (errors, total) = read.iter().zip(truth).fold((0, 0), |(e, t), (r, s)| {
        let s = normalise(s);
        (e + levenshtein(&normalise(r), &s), t + s.chars().count())
    });
    (1.0 - errors as f64 / total as f64).max(0.0)
}

/// Fails, with what to install, when tesseract is not on the PATH: a legibility test that
/// passes without its engine would check nothing. Gives tesseract's version line.
fn require_tesseract() -> String {
    match Command::new("tesseract").arg("--version").output() {
        Ok(out) if out.status.success() => {
            // Tesseract 4 and 5 print the version on stdout, 3 on stderr.
            let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), stderr(&out));
            text.lines().next().unwrap_or("tesseract").trim().to_owned()
        }
        _ => panic!(
            "the OCR legibility test needs tesseract on the PATH: install it (Debian/Ubuntu: \
             `apt-get install tesseract-ocr tesseract-ocr-eng`; .ci/run does this)"
        ),
    }
}

/// One sentence written by `ductus write` with `set` at `neatness` (`None`: the default, not
/// restated here so that the test follows it) and `seed`, kept as `<stem>.svg` in `dir`.
fn written(
    set: &str,
    neatness: Option<f64>,
    seed: u64,
    text: &str,
    dir: &Path,
    stem: &str,
) -> Vec<u8> {
    let svg = dir.join(format!("{stem}.svg"));
    let mut write = ductus();
    write
        .args(["write", text, "--glyphs", set, "--size"])
        .arg(SIZE_MM.to_string())
        .arg("--seed")
        .arg(seed.to_string())
        .arg("-o")
        .arg(&svg);
    if let Some(n) = neatness {
        write.arg("--neatness").arg(n.to_string());
    }
    let out = write.output().expect("run ductus write");
    assert!(
        out.status.success(),
        "ductus write failed: {}",
        stderr(&out)
    );
    std::fs::read(&svg).expect("read the written SVG")
}

/// One sentence typeset from the source font itself: each glyph's pen paths placed by advance
/// and kerning on a baseline, at `ductus write`'s x-height and margin, drawn with the same pen
/// as single-line paths.
fn typeset(source: &GlyphSource, line: &str) -> Vec<u8> {
    let m = &source.metrics;
    let scale = SIZE_MM / m.x_height.expect("the source's x-height");
    let baseline = MARGIN_MM + m.ascender * scale;
    let mut paths = String::new();
    let mut x = 0.0;
    let chars: Vec<char> = line.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        let glyph = source
            .glyph(c)
            .unwrap_or_else(|| panic!("the source lacks {c:?}"));
        // Font units (y up) to mm (y down), the pen at `x` on the baseline.
        let place = Affine::new([scale, 0.0, 0.0, -scale, MARGIN_MM + x * scale, baseline]);
        for path in &glyph.paths {
            writeln!(paths, r#"<path d="{}"/>"#, (place * path.clone()).to_svg()).unwrap();
        }
        x += glyph.advance;
        if let Some(&next) = chars.get(i + 1) {
            x += source.kerning(c, next);
        }
    }
    let width = x * scale + 2.0 * MARGIN_MM;
    let height = baseline - m.descender * scale + MARGIN_MM;
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.1}mm" height="{height:.1}mm" viewBox="0 0 {width:.1} {height:.1}" fill="none" stroke="black" stroke-width="{STROKE_MM}" stroke-linecap="round" stroke-linejoin="round">
{paths}</svg>
"#
    )
    .into_bytes()
}

/// Renders every SVG (one sentence each, in [`SENTENCES`] order) at [`DPI`] on white, keeps it
/// as `<stem>-<index>.pgm` in `dir`, and reads them all with one tesseract process (a list of
/// images as input: the English model is loaded once). Gives one text per image, whitespace
/// normalised.
///
/// The images are grey (`svg_to_gray`, the renderer of `svg_to_png` with the luma of its
/// pixels), written as binary PGM: tesseract reads them in less than half the time it takes
/// for the RGBA PNG of the same pixels, which it would turn grey itself.
fn read(svgs: &[Vec<u8>], dir: &Path, stem: &str, psm: &str) -> Vec<String> {
    let images: Vec<PathBuf> = svgs
        .iter()
        .enumerate()
        .map(|(i, svg)| {
            let image = ductus_render::svg_to_gray(svg, DPI).expect("render the SVG");
            let mut pgm = format!("P5\n{} {}\n255\n", image.width, image.height).into_bytes();
            pgm.extend_from_slice(&image.pixels);
            let path = dir.join(format!("{stem}-{i}.pgm"));
            std::fs::write(&path, pgm).expect("write the image");
            path
        })
        .collect();
    let list = dir.join(format!("{stem}.txt"));
    let names: String = images
        .iter()
        .map(|p| format!("{}\n", p.display()))
        .collect();
    std::fs::write(&list, names).expect("write the image list");
    let out = Command::new("tesseract")
        .arg(&list)
        .args(["stdout", "--psm", psm, "--dpi", "300", "-l", "eng"])
        // One thread per tesseract: the readings already run in parallel.
        .env("OMP_THREAD_LIMIT", "1")
        .output()
        .expect("run tesseract");
    assert!(
        out.status.success(),
        "tesseract failed on {}: {}",
        list.display(),
        stderr(&out)
    );
    // Tesseract puts a form feed between the pages' texts.
    let pages: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .split('\u{c}')
        .map(normalise)
        .collect();
    assert_eq!(pages.len(), svgs.len(), "one text per image from tesseract");
    pages
}

#[test]
fn levenshtein_counts_edits() {
    assert_eq!(levenshtein("", ""), 0);
    assert_eq!(levenshtein("kitten", "sitting"), 3);
    assert_eq!(levenshtein("abc", ""), 3);
    assert_eq!(levenshtein("", "ab"), 2);
    assert_eq!(levenshtein("flaw", "lawn"), 2);
    assert_eq!(levenshtein("café", "cafe"), 1);
    assert_eq!(accuracy(&[" a  b\nc ".into()], &["a b c"]), 1.0);
    assert_eq!(
        accuracy(&[String::new(), "ab".into()], &["abcd", "ab"]),
        1.0 - 4.0 / 6.0
    );
    assert_eq!(accuracy(&["a much longer guess".into()], &["ab"]), 0.0);
}

/// `ductus write`'s seeds read at the default neatness, pooled: one seed's accuracy on the
/// cursive set varies by ±0.04 from seed to seed (docs/legibility.md); three cut that to ±0.025.
const SEEDS: [u64; 3] = [1, 2, 3];

/// One set of images to read: a set (index in [`SETS`]), how it is drawn, and the seed of
/// `ductus write` (0 for the source font).
struct Job {
    set: usize,
    kind: &'static str,
    seed: u64,
    svgs: Vec<Vec<u8>>,
}

#[test]
fn ocr_reads_ductus_as_well_as_the_source_font() {
    let version = require_tesseract();
    let dir = scratch("ocr");
    eprintln!("{version}, {DPI} dpi, x-height {SIZE_MM} mm, pen {STROKE_MM} mm");
    // Per set: the source font; ductus at the default neatness, seeds 1–3; ductus at neatness
    // 0, seed 1 (reported, not checked). All images are drawn first, then read in parallel.
    let mut jobs = Vec::new();
    for (index, set) in SETS.iter().enumerate() {
        let bytes = std::fs::read(font(set.source)).expect("read the source font");
        let source = ductus_font::read(&bytes, set.format).expect("parse the source font");
        let svgs = SENTENCES.iter().map(|s| typeset(&source, s)).collect();
        jobs.push(Job {
            set: index,
            kind: "source",
            seed: 0,
            svgs,
        });
        let cases = SEEDS.map(|seed| ("neatness-default", None, seed));
        for (kind, neatness, seed) in cases.into_iter().chain([("neatness-0", Some(0.0), 1)]) {
            let svgs = SENTENCES
                .iter()
                .enumerate()
                .map(|(k, s)| {
                    let stem = format!("{}-{kind}-seed-{seed}-{k}", set.name);
                    written(set.name, neatness, seed, s, &dir, &stem)
                })
                .collect();
            jobs.push(Job {
                set: index,
                kind,
                seed,
                svgs,
            });
        }
    }
    let pages: Vec<Vec<String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|job| {
                let set = &SETS[job.set];
                let stem = match job.seed {
                    0 => format!("{}-{}", set.name, job.kind),
                    seed => format!("{}-{}-seed-{seed}", set.name, job.kind),
                };
                let dir = &dir;
                scope.spawn(move || read(&job.svgs, dir, &stem, set.psm))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("an OCR thread"))
            .collect()
    });
    for (index, set) in SETS.iter().enumerate() {
        // Pooled accuracy of every reading of `kind` for this set, and what tesseract read.
        let measure = |kind: &str| {
            let (mut read, mut truth) = (Vec::new(), Vec::new());
            for (job, pages) in jobs.iter().zip(&pages) {
                if job.set == index && job.kind == kind {
                    read.extend(pages.iter().cloned());
                    truth.extend(SENTENCES);
                }
            }
            let score = accuracy(&read, &truth);
            eprintln!(
                "{:<12} {kind:<17} psm {:<3} accuracy {score:.3} ({} sentences)",
                set.name,
                set.psm,
                read.len()
            );
            (score, read.join("\n"))
        };
        let (reference, _) = measure("source");
        let (default, text) = measure("neatness-default");
        measure("neatness-0");
        // At the default neatness: no loss against the source, up to the margin.
        assert!(
            default >= reference - MARGIN,
            "{}: tesseract reads ductus at {default:.3}, the source font at {reference:.3} \
             (margin {MARGIN}); it read:\n{text}\n(images in {})",
            set.name,
            dir.display()
        );
        // The print set reads almost perfectly. Tesseract is trained on print, not on joined
        // cursive (the Hershey source itself reads about 0.8): for the script set only the
        // relative check above is meaningful.
        if set.name == "readability" {
            assert!(
                default >= READABILITY_FLOOR,
                "readability at the default neatness reads {default:.3} < \
                 {READABILITY_FLOOR}:\n{text}"
            );
        }
    }
}
