//! Timed-ink writing speed on real handwriting: a 60-character line of the embedded cursive
//! (written once, outside the timings) → InkML, JSON and CSV bytes, with derived pressure.
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ductus_plan::{GlyphSet, InkStroke, Layout, LayoutOptions, WriteOptions, Writer, place};
use ductus_render::{
    CsvInkWriter, InkOptions, InkmlWriter, JsonInkWriter, Pressure, TimedInkWriter,
};

/// 60 characters.
const LINE: &str = "the quick brown fox jumps over the lazy dog while a wizard q";

fn written() -> Vec<InkStroke> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    let set = GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let layout = Layout::new(&set, LayoutOptions::default()).unwrap();
    let slots: Vec<_> = place(&layout, LINE, 10.0, 10.0, 400.0, None).collect();
    let writer = Writer::new(layout.clone(), WriteOptions::default()).unwrap();
    writer
        .write_block(&slots, 0..1)
        .unwrap()
        .remove(0)
        .into_iter()
        .flatten()
        .collect()
}

fn write<T: TimedInkWriter<Output = Vec<u8>>>(mut w: T, strokes: &[InkStroke]) -> Vec<u8> {
    w.begin_variant("variant 1").unwrap();
    for s in strokes {
        w.stroke(s).unwrap();
    }
    w.finish().unwrap()
}

fn line(c: &mut Criterion) {
    assert_eq!(LINE.chars().count(), 60);
    let strokes = written();
    let samples: usize = strokes.iter().map(|s| s.points.len()).sum();
    let options = InkOptions {
        pressure: Some(Pressure::default()),
        ..InkOptions::default()
    };
    let out = || Vec::with_capacity(1 << 20);
    let mut group = c.benchmark_group("timed ink, 60-character line");
    let inkml = || {
        write(
            InkmlWriter::new(out(), &options, Some(LINE)).unwrap(),
            &strokes,
        )
    };
    let json = || {
        write(
            JsonInkWriter::new(out(), &options, Some(LINE)).unwrap(),
            &strokes,
        )
    };
    let csv = || {
        write(
            CsvInkWriter::new(out(), &options, Some(LINE)).unwrap(),
            &strokes,
        )
    };
    eprintln!(
        "{} strokes, {samples} samples: InkML {} bytes, JSON {} bytes, CSV {} bytes",
        strokes.len(),
        inkml().len(),
        json().len(),
        csv().len()
    );
    group.bench_function("InkML", |b| b.iter(|| black_box(inkml())));
    group.bench_function("JSON", |b| b.iter(|| black_box(json())));
    group.bench_function("CSV", |b| b.iter(|| black_box(csv())));
    group.finish();
}

criterion_group!(benches, line);
criterion_main!(benches);
