//! Writing speed: words → pen movements on the page with the embedded cursive set.
//!
//! - `100 variants of a 60-character line`: the target (≤ 0.5 s on 2 cores), rayon's
//!   default pool (one thread per core), every variant sharing each word's backward passes;
//! - `one variant, one thread` at 750–6000 characters of fresh words (no word repeats, so no
//!   backward pass is shared): the cost per character, and its linearity.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ductus_plan::{GlyphSet, Layout, LayoutOptions, WordSlot, WriteOptions, Writer, place};

fn scripts() -> GlyphSet {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `chars` characters of pseudo-words (syllables drawn by a fixed LCG), none repeated.
fn fresh_text(chars: usize) -> String {
    const SYLLABLES: [&str; 24] = [
        "ka", "lo", "mi", "ne", "ru", "sa", "te", "vo", "wi", "ba", "de", "fu", "ga", "hi", "jo",
        "pe", "qua", "ri", "so", "tu", "ve", "xi", "yo", "ze",
    ];
    let mut state: u64 = 12345;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as usize
    };
    let mut text = String::new();
    while text.len() < chars {
        let syllables = 1 + next() % 3;
        for _ in 0..syllables {
            text.push_str(SYLLABLES[next() % SYLLABLES.len()]);
        }
        text.push(' ');
    }
    text.truncate(chars);
    text
}

fn slots<'a>(layout: &'a Layout<'a>, text: &'a str) -> Vec<WordSlot> {
    place(layout, text, 10.0, 10.0, 180.0, None).collect()
}

fn write(c: &mut Criterion) {
    let set = scripts();
    let layout = Layout::new(
        &set,
        LayoutOptions {
            width: Some(180.0),
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let writer = Writer::new(layout.clone(), WriteOptions::default()).unwrap();

    let mut group = c.benchmark_group("write");
    group.sample_size(10);
    let line = "The quick brown fox jumps over the lazy dog, then naps a bit";
    assert_eq!(line.chars().count(), 60);
    let words = slots(&layout, line);
    group.throughput(Throughput::Elements(100));
    group.bench_function("100 variants of a 60-character line", |b| {
        b.iter(|| writer.write_block(&words, 0..100).unwrap())
    });
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for chars in [750, 1500, 3000, 6000] {
        let text = fresh_text(chars);
        let words = slots(&layout, &text);
        group.throughput(Throughput::Elements(chars as u64));
        group.bench_function(
            format!("one variant, one thread, {chars} characters"),
            |b| b.iter(|| one.install(|| writer.write_block(&words, 0..1).unwrap())),
        );
    }
    group.finish();
}

criterion_group!(benches, write);
criterion_main!(benches);
