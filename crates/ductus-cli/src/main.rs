//! The `ductus` command line.

mod bench;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// ductus: natural, connected handwriting from font outlines, by model predictive control.
///
/// This release carries the optimal-control core; turning fonts into motor plans, joining words
/// and rendering arrive with the next releases.
#[derive(Debug, Parser)]
#[command(name = "ductus", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Time the solvers and samplers on the fixed reference problem.
    ///
    /// The reference problem: an integrator chain of the given order in the plane, dt = 0.01,
    /// four Gaussian targets at (i, i mod 2) with variance 0.01 followed one after the other,
    /// R = 1e-6·I, the pen starting at rest at the origin and brought to rest at the end.
    /// Cases: iterative (Riccati + rollout), batch (least squares with its distribution),
    /// exact-sample (one O(N) sample after the shared backward pass) and eigen-sample (one sample
    /// from the top 9 eigenpairs after the decomposition). Times are medians on one thread.
    Bench(bench::BenchArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bench(args) => bench::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
