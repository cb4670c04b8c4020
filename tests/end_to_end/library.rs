//! The library writes what the binary writes: the same options through `ductus` (the facade
//! crate) and through `ductus write` give the same bytes, format by format.

use std::path::Path;

use ductus::render::brush::SpeedBrush;
use ductus::render::timed::Pressure;
use ductus::{Format, Job, JobOptions, Layout, LayoutOptions, OutputOptions, WriteOptions, Writer};

use crate::{ductus, scratch, stderr};

/// What `ductus write TEXT -o FILE ARGS` writes.
fn cli_bytes(dir: &Path, text: &str, file: &str, args: &[&str]) -> Vec<u8> {
    let out = ductus()
        .current_dir(dir)
        .args(["write", text, "-o", file])
        .args(args)
        .output()
        .expect("run ductus");
    assert!(
        out.status.success(),
        "ductus write failed: {}",
        stderr(&out)
    );
    std::fs::read(dir.join(file)).expect("the CLI's output")
}

/// What the library writes for `text` with the CLI's defaults (seed 1, neatness 0.7, 10 mm
/// margins, the embedded cursive) and `variants`, `output`.
fn library_bytes(text: &str, variants: u64, output: OutputOptions) -> Vec<u8> {
    let set = ductus::glyphs::load("scripts", None).unwrap().set;
    let writer = cli_writer(&set);
    let options = JobOptions {
        variants,
        output,
        description: Some(ductus::description(&set.name, 1, Some(0.7))),
        ..JobOptions::default()
    };
    let job = Job::new(&writer, text, options).unwrap();
    job.write_document(Vec::new()).unwrap()
}

/// The writer of `ductus write` with its defaults (seed 1) for `set`.
fn cli_writer(set: &ductus::GlyphSet) -> Writer<'_> {
    let layout = Layout::new(set, LayoutOptions::default()).unwrap();
    let options = WriteOptions {
        seed: 1,
        ..WriteOptions::default()
    };
    Writer::new(layout, options).unwrap()
}

/// The README's two examples, and the other formats: byte for byte what the binary writes.
#[test]
fn the_library_writes_the_bytes_the_binary_writes() {
    let dir = scratch("library-bytes");
    let brush = OutputOptions {
        format: Format::Brush,
        guides: true,
        ..OutputOptions::default()
    };
    let cli = cli_bytes(
        &dir,
        "minimum",
        "brush.svg",
        &["--format", "brush", "--guides"],
    );
    let lib = library_bytes("minimum", 1, brush);
    assert!(
        cli.len() > 10_000,
        "a brush SVG of a word: {} bytes",
        cli.len()
    );
    assert!(
        cli == lib,
        "brush SVG with guides: the CLI's and the library's bytes differ"
    );

    let inkml = OutputOptions {
        format: Format::Inkml,
        ..OutputOptions::default()
    };
    let cli = cli_bytes(&dir, "hello", "ink.inkml", &["-k", "100"]);
    let lib = library_bytes("hello", 100, inkml);
    assert_eq!(
        String::from_utf8_lossy(&cli).matches("<traceGroup").count(),
        100 * 2,
        "a trace group per variant and per word"
    );
    assert!(cli == lib, "100 variants of InkML: the bytes differ");

    let csv = OutputOptions {
        format: Format::Csv,
        pressure: Some(Pressure::default()),
        ..OutputOptions::default()
    };
    let cli = cli_bytes(&dir, "ink", "ink.csv", &["-k", "3", "--pressure"]);
    assert!(
        cli == library_bytes("ink", 3, csv),
        "CSV with pressure: the bytes differ"
    );

    let png = OutputOptions {
        format: Format::Png,
        dpi: 100.0,
        pen: ductus::PngPen::Brush,
        brush: SpeedBrush {
            full: 1.0,
            ..SpeedBrush::default()
        },
        ..OutputOptions::default()
    };
    let cli = cli_bytes(
        &dir,
        "on",
        "sheet.png",
        &[
            "-k",
            "4",
            "--dpi",
            "100",
            "--pen",
            "brush",
            "--brush-width",
            "1",
        ],
    );
    assert!(cli.starts_with(b"\x89PNG"));
    assert!(
        cli == library_bytes("on", 4, png),
        "a PNG contact sheet: the bytes differ"
    );
}

/// `ductus trajectory` is `ductus::trajectory`: the same mean movements, the same JSON, and
/// the files of `ductus write --out-dir` are `Job::write_files`'.
#[test]
fn trajectories_and_folders_are_the_librarys_too() {
    let dir = scratch("library-trajectory");
    let out = ductus()
        .current_dir(&dir)
        .args([
            "trajectory",
            "--text",
            "ink it",
            "-o",
            "ink.json",
            "--size",
            "6",
        ])
        .output()
        .expect("run ductus");
    assert!(out.status.success(), "{}", stderr(&out));
    let cli = std::fs::read(dir.join("ink.json")).unwrap();
    let set = ductus::glyphs::load("scripts", None).unwrap().set;
    let layout = Layout::new(
        &set,
        LayoutOptions {
            size: ductus::Size::XHeight(6.0),
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let text: Vec<char> = "ink it".chars().collect();
    let glyphs = ductus::trajectory::mean_motions(&set, &text, 1.0).unwrap();
    let options = ductus::render::timed::InkOptions::default();
    let lib = ductus::trajectory::write(
        Vec::new(),
        Format::Json,
        &options,
        &layout,
        "ink it",
        &glyphs,
    )
    .unwrap();
    assert!(cli.len() > 10_000, "{} bytes", cli.len());
    assert!(
        cli == lib,
        "trajectory JSON: the CLI's and the library's bytes differ"
    );

    // Three variants in a folder, by the binary and by the library.
    let out = ductus()
        .current_dir(&dir)
        .args([
            "write",
            "ink",
            "-k",
            "3",
            "--format",
            "csv",
            "--out-dir",
            "cli",
        ])
        .output()
        .expect("run ductus");
    assert!(out.status.success(), "{}", stderr(&out));
    let writer = cli_writer(&set);
    let options = JobOptions {
        variants: 3,
        output: OutputOptions {
            format: Format::Csv,
            ..OutputOptions::default()
        },
        ..JobOptions::default()
    };
    let job = Job::new(&writer, "ink", options).unwrap();
    let names = ductus::OutputFiles::folder(&dir.join("lib"), &job);
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    job.write_files(&names).unwrap();
    for v in 0..3 {
        let name = format!("variant-{}.csv", v + 1);
        let (cli, lib) = (dir.join("cli").join(&name), dir.join("lib").join(&name));
        assert_eq!(names.name(v, 0), lib);
        assert!(
            std::fs::read(&cli).unwrap() == std::fs::read(&lib).unwrap(),
            "{name}: the bytes differ"
        );
    }
    assert_eq!(crate::entries(&dir.join("lib")).len(), 3);
}

/// `ductus font` is `ductus::typeface::write_font`: the same bytes for the same options.
#[test]
fn fonts_are_the_librarys_too() {
    use ductus::typeface::{FontFormat, FontOptions, FontPen, write_font};
    let dir = scratch("library-font");
    let out = ductus()
        .args([
            "font",
            "-g",
            "readability",
            "-k",
            "3",
            "--pen",
            "nib",
            "--seed",
            "4",
        ])
        .args(["--chars", "abc", "--name", "Lib Hand", "-o", "lib.woff2"])
        .env_remove("SOURCE_DATE_EPOCH")
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let set = ductus::glyphs::embedded("readability").unwrap().set;
    let options = FontOptions {
        family: Some("Lib Hand".into()),
        alternates: 3,
        seed: 4,
        pen: FontPen::Nib,
        chars: Some("abc".chars().collect()),
        ..FontOptions::default()
    };
    let library = write_font(&set, &options, FontFormat::Woff2).unwrap();
    assert_eq!(std::fs::read(dir.join("lib.woff2")).unwrap(), library);
}
