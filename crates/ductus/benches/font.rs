//! `ductus font` speed: the embedded sets as fonts of five alternates (every form of every glyph
//! written five times, outlined, encoded), TTF and WOFF2, and the cursive as a single-line font.
//! Targets (issue 14): cursive ≤ 10 s, print ≤ 5 s on two cores.
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ductus::typeface::{FontFormat, FontOptions, FontPen, write_font};

fn fonts(c: &mut Criterion) {
    let mut group = c.benchmark_group("font");
    group.sample_size(10);
    for (name, label) in [("scripts", "cursive"), ("readability", "print")] {
        let set = ductus::glyphs::embedded(name).unwrap().set;
        let options = FontOptions::default();
        for (format, suffix) in [(FontFormat::Ttf, "ttf"), (FontFormat::Woff2, "woff2")] {
            group.bench_function(format!("{label} k=5 {suffix}"), |b| {
                b.iter(|| write_font(black_box(&set), &options, format).unwrap())
            });
        }
    }
    // The single-line font: the centerlines in an OpenType-SVG table beside the outlines.
    let set = ductus::glyphs::embedded("scripts").unwrap().set;
    let options = FontOptions {
        pen: FontPen::SingleLine,
        ..FontOptions::default()
    };
    group.bench_function("cursive single-line ttf", |b| {
        b.iter(|| write_font(black_box(&set), &options, FontFormat::Ttf).unwrap())
    });
    group.finish();
}

criterion_group!(benches, fonts);
criterion_main!(benches);
