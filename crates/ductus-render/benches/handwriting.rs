//! Rendering speed on real handwriting, written by ductus-plan from the embedded cursive set
//! (the writing itself is set up once, outside the timings):
//!
//! - `plotter SVG, 60-character line`: strokes → SVG bytes (the target: ≤ 0.2 ms);
//! - `animated SVG, 60-character line`: the same line, each stroke animated;
//! - `PNG 150 dpi, A5 page`: a full A5 page of writing, SVG → PNG through resvg, and the SVG
//!   writing before it (the target: ≤ 50 ms).
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ductus_plan::{
    Extent, GlyphSet, InkStroke, Layout, LayoutOptions, WriteOptions, Writer, place,
};
use ductus_render::{AnimatedSvgWriter, AnimationOptions, Page, SvgOptions, SvgWriter, svg_to_png};

fn scripts() -> GlyphSet {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../glyphs/hershey-scripts.json"
    );
    GlyphSet::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const PROSE: &str = "the quick brown fox jumps over the lazy dog while a wizard quietly \
    mixes seven bottles of strong jam and every zebra gives a polite wave to the moving \
    crowd of happy children who sing along ";

/// The strokes of the first page of `text` on a `page` with 10 mm margins, or of all of it on
/// one line when `one_line` is set.
fn written(set: &GlyphSet, text: &str, page: Page, one_line: bool) -> Vec<InkStroke> {
    let margin = 10.0;
    let layout = Layout::new(
        set,
        LayoutOptions {
            width: (!one_line).then_some(page.width - 2.0 * margin),
            ..LayoutOptions::default()
        },
    )
    .unwrap();
    let per_page = Extent::lines_per_page(&layout, page.height - 2.0 * margin);
    let block = page.width - 2.0 * margin;
    let slots: Vec<_> = place(&layout, text, margin, margin, block, Some(per_page))
        .take_while(|s| s.page == 0)
        .collect();
    let writer = Writer::new(layout.clone(), WriteOptions::default()).unwrap();
    let mut words = writer.write_block(&slots, 0..1).unwrap();
    words.remove(0).into_iter().flatten().collect()
}

fn svg(strokes: &[InkStroke], page: Page) -> Vec<u8> {
    let options = SvgOptions::default();
    let mut svg = SvgWriter::new(
        Vec::with_capacity(1 << 16),
        page,
        &options,
        Some("bench"),
        None,
    )
    .unwrap();
    svg.begin_layer("variant 1").unwrap();
    for stroke in strokes {
        svg.stroke(&stroke.points).unwrap();
    }
    svg.finish().unwrap()
}

fn render(c: &mut Criterion) {
    let set = scripts();
    let line_text: String = PROSE.chars().take(60).collect();
    let line = written(&set, &line_text, Page::A3, true);
    let a5 = Page {
        width: 148.0,
        height: 210.0,
    };
    let text = PROSE.repeat(12);
    let page = written(&set, &text, a5, false);
    let points = |s: &[InkStroke]| s.iter().map(|s| s.points.len()).sum::<usize>();
    eprintln!(
        "line: {} strokes, {} points; A5 page: {} strokes, {} points",
        line.len(),
        points(&line),
        page.len(),
        points(&page)
    );
    let mut group = c.benchmark_group("render");
    group.bench_function("plotter SVG, 60-character line", |b| {
        b.iter(|| svg(black_box(&line), Page::A4))
    });
    group.bench_function("animated SVG, 60-character line", |b| {
        b.iter(|| {
            let options = AnimationOptions::default();
            let mut svg = AnimatedSvgWriter::new(
                Vec::with_capacity(1 << 17),
                Page::A3,
                &SvgOptions::default(),
                &options,
                Some("bench"),
                None,
            )
            .unwrap();
            svg.begin_layer("variant 1").unwrap();
            for s in black_box(&line) {
                svg.stroke(s).unwrap();
            }
            svg.finish().unwrap()
        })
    });
    let page_svg = svg(&page, a5);
    group.bench_function("PNG 150 dpi, A5 page (SVG to PNG)", |b| {
        b.iter(|| svg_to_png(black_box(&page_svg), 150.0).unwrap())
    });
    group.bench_function("PNG 150 dpi, A5 page (strokes to PNG)", |b| {
        b.iter(|| svg_to_png(&svg(black_box(&page), a5), 150.0).unwrap())
    });
    group.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
