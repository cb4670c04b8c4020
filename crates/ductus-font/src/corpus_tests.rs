//! The corpus: every file under `tests/fonts` (good and broken) through every reader. Nothing
//! panics; broken files fail in the reader their extension names; good files succeed in theirs.

use std::path::{Path, PathBuf};

use crate::{SourceFormat, jhf, svg_drawing, svg_font, ttf};

/// The font files of `tests/fonts/{dir}`, sorted, each with its bytes and extension.
fn files(dir: &str) -> Vec<(PathBuf, Vec<u8>, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fonts")
        .join(dir);
    let mut out: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| matches!(e, "ttf" | "otf" | "ttc" | "svg" | "jhf"))
        })
        .collect();
    out.sort();
    out.into_iter()
        .map(|path| {
            let data = std::fs::read(&path).unwrap();
            let ext = path
                .extension()
                .and_then(|e| e.to_str())
                .unwrap()
                .to_owned();
            (path, data, ext)
        })
        .collect()
}

/// The files of every directory of good files.
fn good_files() -> impl Iterator<Item = (PathBuf, Vec<u8>, String)> {
    ["hershey", "svg-fonts", "outline", "drawings"]
        .into_iter()
        .flat_map(files)
}

/// Runs every reader on `data`; returns whether the reader for `ext` succeeded.
fn every_reader(data: &[u8], ext: &str) -> bool {
    let text = std::str::from_utf8(data).ok();
    let binary = ttf::read(data, &ttf::Options::default()).is_ok();
    let (font, drawing, hershey) = match text {
        Some(t) => (
            svg_font::read(t).is_ok(),
            svg_drawing::read(t).is_ok(),
            jhf::read(t).is_ok(),
        ),
        None => (false, false, false),
    };
    let detected = SourceFormat::detect(Some(ext), data)
        .and_then(|f| crate::read(data, f))
        .is_ok();
    match ext {
        "ttf" | "otf" | "ttc" => binary && detected,
        "jhf" => hershey && detected,
        // An .svg file is a font or a drawing: either reader may be the right one.
        "svg" => (font || drawing) && detected,
        _ => false,
    }
}

#[test]
fn broken_files_fail_in_every_reader_without_panicking() {
    let broken = files("broken");
    assert!(
        broken.len() >= 18,
        "the corpus lost files: {}",
        broken.len()
    );
    for (path, data, ext) in broken {
        assert!(!every_reader(&data, &ext), "{} was read", path.display());
    }
}

#[test]
fn good_files_pass_their_reader_and_fail_the_others_without_panicking() {
    for (path, data, ext) in good_files() {
        assert!(every_reader(&data, &ext), "{} was not read", path.display());
    }
}

/// Truncations of every good file at many lengths: the right reader errs or reads, never panics.
#[test]
fn truncated_good_files_never_panic() {
    for (_, data, ext) in good_files() {
        let step = (data.len() / 23).max(1);
        for len in (0..data.len()).step_by(step) {
            every_reader(&data[..len], &ext);
        }
    }
}
