//! `ductus edit` speed, in process: an edit of a letter answered with its view (the mean, 10
//! samples and the speed profile solved again) and the preview line redrawn. Targets (issue
//! 15): an edit ≤ 10 ms median for a letter of the embedded sets, a 40-character preview line
//! ≤ 30 ms.
#![allow(missing_docs, reason = "criterion emits undocumented functions")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ductus::edit::{Editor, Request};

fn edits(c: &mut Criterion) {
    let mut group = c.benchmark_group("edit");
    for name in ["scripts", "readability"] {
        let loaded = ductus::glyphs::embedded(name).unwrap();
        let mut editor = Editor::new(loaded.shown, loaded.set, None, None);
        // Every lower-case letter in turn, each sent back as it is: the server parses,
        // validates and solves it as for any edit.
        let bodies: Vec<(String, Vec<u8>)> = ('a'..='z')
            .map(|c| {
                let view = editor.view(c).unwrap();
                let path = format!("/api/glyph/{:x}", u32::from(c));
                (path, view["glyph"].to_string().into_bytes())
            })
            .collect();
        let mut next = 0;
        group.bench_function(format!("{name}: edit a letter"), |b| {
            b.iter(|| {
                let (path, body) = &bodies[next % bodies.len()];
                next += 1;
                let request = Request {
                    method: "POST",
                    path,
                    body,
                };
                let response = editor.handle(black_box(&request));
                assert_eq!(response.status, 200);
                response
            })
        });
        let line = "The quick brown fox jumps over the dog.";
        let line = format!("{line} ");
        assert_eq!(line.chars().count(), 40);
        // Its words prepared by the preview before: the writing alone.
        group.bench_function(format!("{name}: preview of 40 characters"), |b| {
            b.iter(|| editor.preview(black_box(&line), 0.7, 1).unwrap())
        });
        // What follows each edit in the page: the glyph, then the line with the words that hold
        // it prepared again ("brown", "fox", "over", "dog").
        let o = editor.view('o').unwrap()["glyph"].to_string().into_bytes();
        let edit = Request {
            method: "POST",
            path: "/api/glyph/6f",
            body: &o,
        };
        group.bench_function(format!("{name}: edit of 'o', then the preview"), |b| {
            b.iter(|| {
                assert_eq!(editor.handle(black_box(&edit)).status, 200);
                editor.preview(black_box(&line), 0.7, 1).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, edits);
criterion_main!(benches);
