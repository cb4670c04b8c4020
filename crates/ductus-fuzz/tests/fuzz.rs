//! The fuzz targets in the test build.
//!
//! `every_corpus_file_runs_clean` runs every seed of every target once (the regression test of
//! every input a fuzzer found a bug with), in every `cargo test`. The `fuzz_*` tests, ignored
//! by default, run the seeded mutation fuzzer on one target each for `DUCTUS_FUZZ_SECONDS`
//! seconds (30 by default) with the seed `DUCTUS_FUZZ_SEED` (the day's by default, printed):
//! `.ci/run` runs them with `--ignored`, two at a time.

use std::time::{Duration, SystemTime, UNIX_EPOCH};

use ductus_fuzz::mutate::{self, Failure};
use ductus_fuzz::{TARGETS, Target};

fn env_u64(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// Where a failing input is written for `cargo fuzz run TARGET FILE` or this test to replay.
fn keep(target: &Target, failure: &Failure) -> String {
    let dir = mutate::repository().join("target/fuzz/failures");
    let _ = std::fs::create_dir_all(&dir);
    let hash = failure
        .input
        .iter()
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        });
    let path = dir.join(format!("{}-{hash:016x}", target.name));
    match std::fs::write(&path, &failure.input) {
        Ok(()) => path.display().to_string(),
        Err(e) => format!("(not written: {e})"),
    }
}

#[test]
fn every_corpus_file_runs_clean() {
    for target in TARGETS {
        let seeds = mutate::seeds(target);
        assert!(!seeds.is_empty(), "{}: no seeds", target.name);
        for (path, data) in seeds {
            let data = &data[..data.len().min(target.max_len)];
            if let Err(failure) = mutate::run_one(target, data) {
                panic!("{} on {}: {}", target.name, path.display(), failure.reason);
            }
        }
    }
}

fn fuzz(name: &str) {
    let Some(target) = Target::named(name) else {
        panic!("no target {name}");
    };
    let seconds = env_u64("DUCTUS_FUZZ_SECONDS").unwrap_or(30);
    let day = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400);
    let seed = env_u64("DUCTUS_FUZZ_SEED").unwrap_or(day);
    let seeds = mutate::seeds(target).into_iter().map(|(_, d)| d).collect();
    match mutate::fuzz(target, seeds, Duration::from_secs(seconds), seed) {
        Ok(report) => eprintln!(
            "fuzz {name}: {} executions in {seconds} s ({} seeds, seed {seed}), slowest {:?}, peak RSS {} MiB",
            report.executions,
            report.seeds,
            report.slowest,
            report.peak_rss >> 20
        ),
        Err(failure) => panic!(
            "fuzz {name} (seed {seed}): {}; the input is in {}",
            failure.reason,
            keep(target, &failure)
        ),
    }
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_opentype() {
    fuzz("opentype");
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_svg_font() {
    fuzz("svg_font");
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_svg_drawing() {
    fuzz("svg_drawing");
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_jhf() {
    fuzz("jhf");
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_plan_json() {
    fuzz("plan_json");
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_text() {
    fuzz("text");
}

#[test]
#[ignore = "a timed fuzzing run: .ci/run runs it with --ignored"]
fn fuzz_write_plan() {
    fuzz("write_plan");
}
