//! SVG writing speed: a line of handwriting, 60 strokes of 100 points (a 60-character line).
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ductus_render::{Page, SvgOptions, SvgWriter};

/// 60 letter-sized loops along a baseline 50 mm from the top, 3 mm apart, 100 points each.
fn line_of_text() -> Vec<Vec<[f64; 2]>> {
    (0..60)
        .map(|letter| {
            let x0 = 10.0 + 3.0 * f64::from(letter);
            (0..100)
                .map(|i| {
                    let t = f64::from(i) / 99.0 * std::f64::consts::TAU;
                    let wobble = 0.2 * ductus_maths::sin(f64::from(letter) + 3.0 * t);
                    [
                        x0 + 2.5 * t / std::f64::consts::TAU + 0.8 * ductus_maths::sin(t),
                        50.0 - 2.0 * ductus_maths::sin(1.5 * t).abs() - wobble,
                    ]
                })
                .collect()
        })
        .collect()
}

fn write(strokes: &[Vec<[f64; 2]>], options: &SvgOptions) -> Vec<u8> {
    let out = Vec::with_capacity(64 * 1024);
    let mut svg = SvgWriter::new(out, Page::A4, options, Some("bench"), None).unwrap();
    svg.begin_layer("variant 1").unwrap();
    for stroke in strokes {
        svg.stroke(stroke).unwrap();
    }
    svg.finish().unwrap()
}

fn line(c: &mut Criterion) {
    let strokes = line_of_text();
    let points: usize = strokes.iter().map(Vec::len).sum();
    let mut group = c.benchmark_group("svg line of 60 strokes x 100 points");
    group.throughput(Throughput::Elements(points as u64));
    let no_simplify = SvgOptions {
        simplify: 0.0,
        ..SvgOptions::default()
    };
    for (name, options) in [
        ("default", SvgOptions::default()),
        ("simplify 0", no_simplify),
    ] {
        let bytes = write(&strokes, &options).len();
        eprintln!("{name}: {bytes} bytes");
        group.bench_function(name, |b| b.iter(|| write(black_box(&strokes), &options)));
    }
    group.finish();
}

criterion_group!(benches, line);
criterion_main!(benches);
