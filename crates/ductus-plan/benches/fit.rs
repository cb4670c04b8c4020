//! Fitting speed: a–z of single-line and filled fonts to motor plans, on one thread (the
//! target's measure) and, for the embedded sets, on every core (`fit_source` fits glyphs in
//! parallel).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ductus_font::SourceFormat;
use ductus_plan::{FitOptions, fit_source};

#[path = "../examples/common/mod.rs"]
mod common;
use common::font;

fn a_to_z(c: &mut Criterion) {
    let chars: Vec<char> = ('a'..='z').collect();
    // `fit_source` spreads the glyphs over rayon's pool: the one-core figures run in a pool of
    // one thread, whatever the machine has.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("fit a-z");
    group.sample_size(10);
    group.throughput(Throughput::Elements(chars.len() as u64));
    for (name, file) in [
        ("hershey-scripts", "hershey/scripts.jhf"),
        ("hershey-futural", "hershey/futural.jhf"),
        ("ems-allure", "svg-fonts/EMSAllure.svg"),
        ("ems-readability", "svg-fonts/EMSReadability.svg"),
        // Filled fonts: centerlines, then the fit of the traced strokes.
        ("dejavu-sans (filled)", "outline/DejaVuSans.ttf"),
        ("allura (filled)", "outline/Allura-Regular.ttf"),
    ] {
        let source = font(file);
        group.bench_function(format!("{name}, one thread"), |b| {
            b.iter(|| {
                one.install(|| fit_source(&source, Some(&chars), &FitOptions::default()).unwrap())
            })
        });
    }
    for (name, file) in [
        ("hershey-scripts", "hershey/scripts.jhf"),
        ("ems-readability", "svg-fonts/EMSReadability.svg"),
    ] {
        let source = font(file);
        group.bench_function(format!("{name}, all threads"), |b| {
            b.iter(|| fit_source(&source, Some(&chars), &FitOptions::default()).unwrap())
        });
    }
    group.finish();
}

fn reading(c: &mut Criterion) {
    let mut group = c.benchmark_group("read");
    for (name, file) in [
        ("hershey-scripts", "hershey/scripts.jhf"),
        ("ems-allure", "svg-fonts/EMSAllure.svg"),
        ("dancing-script-otf", "outline/DancingScript-Regular.otf"),
    ] {
        let path = format!("{}/../../tests/fonts/{file}", env!("CARGO_MANIFEST_DIR"));
        let data = std::fs::read(&path).unwrap();
        let format = SourceFormat::detect(file.rsplit('.').next(), &data).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| ductus_font::read(&data, format).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, a_to_z, reading);
criterion_main!(benches);
