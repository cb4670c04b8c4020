//! `ductus bench` prints one valid JSON object per case with the end point of the mean.

use crate::{ductus, stderr};

#[test]
fn bench_json_reports_every_case_with_its_end_point() {
    let out = ductus()
        .args(["bench", "--json", "--order", "3", "--steps", "120"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let cases: Vec<&str> = lines.iter().map(|l| l["case"].as_str().unwrap()).collect();
    assert_eq!(
        cases,
        ["iterative", "exact-sample", "batch", "eigen-sample"]
    );
    for line in &lines {
        assert_eq!(line["order"], 3);
        assert_eq!(line["steps"], 120);
        assert!(line["median_us"].as_f64().unwrap() > 0.0);
    }
    // Iterative and batch means end at the same point, near the last target (3, 1).
    let end = |i: usize| {
        [
            lines[i]["end"][0].as_f64().unwrap(),
            lines[i]["end"][1].as_f64().unwrap(),
        ]
    };
    let (it, batch) = (end(0), end(2));
    assert!(
        (it[0] - batch[0]).abs() < 1e-6 && (it[1] - batch[1]).abs() < 1e-6,
        "{it:?} vs {batch:?}"
    );
    assert!(
        (it[0] - 3.0).abs() < 0.2 && (it[1] - 1.0).abs() < 0.2,
        "{it:?}"
    );
}

#[test]
fn bench_rejects_bad_arguments_with_a_clear_error() {
    for args in [
        &["bench", "--order", "0"][..],
        &["bench", "--steps", "1"],
        &["bench", "--order", "12"],
    ] {
        let out = ductus().args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?} must fail");
        let err = stderr(&out);
        assert!(
            err.starts_with("error: reference problem"),
            "{args:?}: {err}"
        );
        assert!(out.stdout.is_empty(), "{args:?}: no partial output");
    }
    let out = ductus()
        .args(["bench", "--steps", "many"])
        .output()
        .unwrap();
    assert!(!out.status.success());
}
