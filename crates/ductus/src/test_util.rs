//! Fixtures of the crate's unit tests.

use std::fs;
use std::path::{Path, PathBuf};

use ductus_plan::{GlyphSet, Layout, LayoutOptions, WriteOptions, Writer};

/// A fresh, empty directory under the system temporary directory.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ductus-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names in `dir`, sorted.
pub(crate) fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A file of the repository's `tests/fonts/`.
pub(crate) fn font(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fonts")
        .join(name)
}

/// The embedded cursive set.
pub(crate) fn scripts() -> GlyphSet {
    crate::glyphs::embedded("scripts").unwrap().set
}

/// The writer of `set` at the defaults, lines wrapped at 100 mm.
pub(crate) fn wrapping_writer(set: &GlyphSet) -> Writer<'_> {
    let width = Some(100.0);
    let layout = Layout::new(
        set,
        LayoutOptions {
            width,
            ..LayoutOptions::default()
        },
    );
    Writer::new(layout.unwrap(), WriteOptions::default()).unwrap()
}

/// The layout of `set` at the defaults.
pub(crate) fn default_layout(set: &GlyphSet) -> Layout<'_> {
    Layout::new(set, LayoutOptions::default()).unwrap()
}
