//! Centerline speed: a–z of filled fonts to their pen paths, one thread.
//!
//! The split of the time between the stages (fill, distance, skeleton, graph) is printed by
//! `cargo test --release -p ductus-font stage_times -- --ignored --nocapture`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ductus_font::{CenterlineOptions, GlyphSource, centerlines, ttf};

fn font(file: &str) -> GlyphSource {
    let path = format!(
        "{}/../../tests/fonts/outline/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    ttf::read(&data, &ttf::Options::default()).unwrap()
}

fn a_to_z(c: &mut Criterion) {
    let mut group = c.benchmark_group("centerlines a-z");
    for (name, file) in [
        ("dancing-script", "DancingScript-Regular.otf"),
        ("ecolier", "Ecolier-court.ttf"),
    ] {
        let source = font(file);
        let em = source.metrics.units_per_em;
        let glyphs: Vec<_> = ('a'..='z').filter_map(|c| source.glyph(c)).collect();
        group.throughput(Throughput::Elements(glyphs.len() as u64));
        let options = CenterlineOptions::default();
        group.bench_function(name, |b| {
            b.iter(|| {
                for glyph in &glyphs {
                    std::hint::black_box(centerlines(&glyph.paths, em, &options).unwrap());
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, a_to_z);
criterion_main!(benches);
