//! Brush SVG speed: a 60-character line of real handwriting (the embedded cursive set, one
//! variant), from timed strokes to SVG bytes: one unioned outline per word, one filled path
//! each. The solver runs once, outside the measurement. Target: ≤ 5 ms per line.
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ductus_plan::{GlyphSet, InkStroke, Layout, LayoutOptions, WriteOptions, Writer, place};
use ductus_render::brush::{Brush, Nib, SpeedBrush, outline};
use ductus_render::{Page, SvgOptions, SvgWriter};

/// The words of a 60-character line, each a group of strokes.
fn line_of_handwriting() -> Vec<Vec<InkStroke>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    let set = GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let layout = Layout::new(
        &set,
        LayoutOptions {
            width: Some(190.0),
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let writer = Writer::new(layout.clone(), WriteOptions::default()).unwrap();
    let line = "The quick brown fox jumps over the lazy dog, then naps a bit";
    assert_eq!(line.chars().count(), 60);
    let words: Vec<_> = place(&layout, line, 10.0, 10.0, 190.0, None).collect();
    writer.write_block(&words, 0..1).unwrap().remove(0)
}

fn write(words: &[Vec<InkStroke>], brush: &Brush) -> Vec<u8> {
    let out = Vec::with_capacity(256 * 1024);
    let page = Page {
        width: 210.0,
        height: 40.0,
    };
    let mut svg = SvgWriter::new(out, page, &SvgOptions::default(), Some("bench"), None).unwrap();
    svg.begin_layer("variant 1").unwrap();
    for word in words {
        svg.fill(&outline(word, brush).unwrap()).unwrap();
    }
    svg.finish().unwrap()
}

fn line(c: &mut Criterion) {
    let words = line_of_handwriting();
    let points: usize = words.iter().flatten().map(|s| s.points.len()).sum();
    let mut group = c.benchmark_group("brush svg of a 60-character line");
    group.throughput(Throughput::Elements(points as u64));
    for (name, brush) in [
        ("speed brush", Brush::Speed(SpeedBrush::default())),
        ("broad nib", Brush::Nib(Nib::default())),
    ] {
        let bytes = write(&words, &brush).len();
        eprintln!("{name}: {points} samples, {bytes} bytes");
        group.bench_function(name, |b| b.iter(|| write(black_box(&words), &brush)));
    }
    group.finish();
}

criterion_group!(benches, line);
criterion_main!(benches);
