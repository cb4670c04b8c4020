//! The target of the text input path: bytes as a text to write (line breaks, Unicode spaces,
//! characters the set lacks), through the facade's checks and the writer into a document.

use std::sync::OnceLock;

use ductus::text::{Missing, chars_of, check, read_text_from};
use ductus::{
    Align, Format, GlyphSet, Layout, LayoutOptions, Page, Size, WriteOptions, Writer, wrap_width,
};

/// Longest text tried, bytes: a few lines, written in milliseconds. Longer texts only repeat
/// what the writer does for a line (the run limits of a text are the library's,
/// `ductus::plan::stream`).
pub const MAX_TEXT_INPUT: usize = 256;

/// The embedded sets, read once per process: the cursive and, as the fallback, the print set.
fn sets() -> &'static (GlyphSet, GlyphSet) {
    static SETS: OnceLock<(GlyphSet, GlyphSet)> = OnceLock::new();
    SETS.get_or_init(|| {
        let set = |name| match ductus::glyphs::embedded(name) {
            Ok(loaded) => loaded.set,
            Err(e) => panic!("the embedded set {name}: {e}"),
        };
        (set("scripts"), set("readability"))
    })
}

/// A text as `ductus write` takes it: UTF-8 without a byte-order mark, checked for control
/// characters; the characters the cursive lacks skipped, refused or taken from the print set
/// (as the text's hash picks); written on a page of its own size or wrapped on an A6 page, in
/// one of the formats. Output is a document, or an error.
pub fn text(data: &[u8]) {
    let data = &data[..data.len().min(MAX_TEXT_INPUT)];
    let Ok(text) = read_text_from(data) else {
        return;
    };
    if check(&text).is_err() {
        return;
    }
    let pick = hash(data);
    let (scripts, readability) = sets();
    let chars = chars_of(&text);
    let wanted: String = chars.iter().collect();
    let missing = scripts.missing(&wanted);
    let policy = [Missing::Skip, Missing::Fail, Missing::Fallback][(pick % 3) as usize];
    let borrowed;
    let set = match policy {
        _ if missing.is_empty() => scripts,
        Missing::Fail => return,
        Missing::Skip => scripts,
        Missing::Fallback => {
            borrowed = scripts.with_fallback(readability, &missing);
            &borrowed
        }
    };
    let kept: String = text
        .chars()
        .filter(|c| set.glyphs.contains_key(c) || c.is_whitespace())
        .collect();
    let page = (pick >> 2 & 1 == 1).then_some(Page {
        width: 105.0,
        height: 148.0,
    });
    let margin = 10.0;
    let options = LayoutOptions {
        size: Size::XHeight(2.0 + (pick >> 3 & 3) as f64),
        width: wrap_width(page, margin),
        align: [Align::Left, Align::Center, Align::Right][(pick >> 5 & 3) as usize % 3],
        ..LayoutOptions::default()
    };
    let Ok(layout) = Layout::new(set, options) else {
        return;
    };
    let seed = pick >> 8;
    let Ok(writer) = Writer::new(
        layout,
        WriteOptions {
            seed,
            ..WriteOptions::default()
        },
    ) else {
        return;
    };
    let format = Format::ALL[(pick >> 16) as usize % Format::ALL.len()];
    crate::check_document(&writer, &kept, format, page, margin);
}

/// FNV-1a of `data`: the text's options, the same for the same text.
fn hash(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}
