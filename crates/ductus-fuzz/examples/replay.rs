//! Runs one target on files, in the ordinary build, and prints each one's time: a crash or a
//! slow input found by a fuzzer, replayed under a debugger or a profiler.
//!
//! `cargo run -p ductus-fuzz --example replay -- TARGET FILE...`

use std::process::ExitCode;
use std::time::Instant;

use ductus_fuzz::Target;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((name, files)) = args.split_first() else {
        eprintln!("usage: replay TARGET FILE...");
        return ExitCode::FAILURE;
    };
    let Some(target) = Target::named(name) else {
        eprintln!("no target {name}");
        return ExitCode::FAILURE;
    };
    for file in files {
        let data = match std::fs::read(file) {
            Ok(data) => data,
            Err(e) => {
                eprintln!("{file}: {e}");
                return ExitCode::FAILURE;
            }
        };
        let started = Instant::now();
        (target.run)(&data);
        println!("{file}: {:?}", started.elapsed());
    }
    ExitCode::SUCCESS
}
