//! `ductus bench`: median timings of the solvers and samplers on the reference problem.

use std::hint::black_box;
use std::io::Write;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::Args;
use ductus::mpc::reference::{self, batch_max_steps, check};

/// Step counts of `--sweep`.
const SWEEP_STEPS: [usize; 7] = [50, 100, 200, 400, 800, 1600, 3200];
/// Orders of `--sweep`.
const SWEEP_ORDERS: [usize; 5] = [2, 3, 4, 5, 6];
/// The batch cases are O(N³): above this many steps the sweep leaves them out (one solve at
/// N = 3200 takes seconds and half a gigabyte).
const SWEEP_BATCH_MAX_STEPS: usize = 1600;
/// Time spent measuring each case.
const BUDGET: Duration = Duration::from_millis(300);

#[derive(Debug, Args)]
pub(crate) struct BenchArgs {
    /// Print one JSON object per line instead of a table.
    #[arg(long)]
    json: bool,
    /// Order of the integrator chain (1–8).
    #[arg(long, default_value_t = 4)]
    order: usize,
    /// Number of time steps N (at least 2).
    #[arg(long, default_value_t = 200)]
    steps: usize,
    /// Time every order 2–6 at N = 50 … 3200 (the batch cases up to N = 1600).
    #[arg(long)]
    sweep: bool,
}

pub(crate) fn run(args: &BenchArgs) -> Result<()> {
    let grid: Vec<(usize, usize)> = if args.sweep {
        SWEEP_ORDERS
            .iter()
            .flat_map(|&o| SWEEP_STEPS.iter().map(move |&n| (o, n)))
            .collect()
    } else {
        vec![(args.order, args.steps)]
    };
    let problem = |order, steps| format!("reference problem of order {order}, {steps} steps");
    // The batch cases are O(N³) and refused beyond the batch solver's limit: left out there
    // (with a note), and beyond SWEEP_BATCH_MAX_STEPS in a sweep.
    let with_batch = |steps: usize| {
        steps <= batch_max_steps() && (!args.sweep || steps <= SWEEP_BATCH_MAX_STEPS)
    };
    // Validate every case before printing anything, without building it: a bad argument leaves
    // no partial table and costs no work.
    for &(order, steps) in &grid {
        check(order, steps, with_batch(steps)).with_context(|| problem(order, steps))?;
    }
    if !args.sweep && !with_batch(args.steps) {
        note!(
            "note: the batch cases are left out: they solve at most {} steps",
            batch_max_steps()
        );
    }
    let mut out = std::io::stdout().lock();
    if !args.json {
        writeln!(
            out,
            "{:<14} {:>5} {:>6} {:>14} {:>7}  end",
            "case", "order", "steps", "median", "runs"
        )?;
    }
    for (order, steps) in grid {
        let (cases, left_out) = reference::cases(order, steps, with_batch(steps))
            .with_context(|| problem(order, steps))?;
        if let Some(e) = left_out {
            // A nearly white position covariance has no well-separated top eigenpairs.
            note!("note: eigen-sample left out for order {order}, {steps} steps: {e}");
        }
        for mut case in cases {
            let (median_us, runs) = time(|| case.run());
            let [x, y] = case.end;
            if args.json {
                let line = serde_json::json!({
                    "case": case.name, "order": order, "steps": steps,
                    // To the nanosecond: the shortest decimal of the rounded value, not of
                    // the binary fraction (3.413, not 3.4130000000000003).
                    "median_us": (median_us * 1e3).round() / 1e3, "runs": runs, "end": case.end,
                });
                writeln!(out, "{line}")?;
            } else {
                writeln!(
                    out,
                    "{:<14} {order:>5} {steps:>6} {median_us:>11.1} µs {runs:>7}  ({x:.6}, {y:.6})",
                    case.name
                )?;
            }
        }
    }
    Ok(())
}

/// Median wall time of `f` in microseconds and the number of runs, measured for about
/// [`BUDGET`] (at least 3 runs) after one warm-up run.
fn time<T>(mut f: impl FnMut() -> T) -> (f64, usize) {
    black_box(f());
    let start = Instant::now();
    let mut samples = Vec::new();
    while samples.len() < 3 || (start.elapsed() < BUDGET && samples.len() < 100_000) {
        let t = Instant::now();
        black_box(f());
        samples.push(t.elapsed().as_secs_f64() * 1e6);
    }
    samples.sort_by(f64::total_cmp);
    (samples[samples.len() / 2], samples.len())
}
