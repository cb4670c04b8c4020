//! Copies a target's seeds (cut to its `max_len`) into a folder and prints its `max_len`: the
//! starting corpus of a libFuzzer run (`fuzz/run`).
//!
//! `cargo run -p ductus-fuzz --example seeds -- TARGET FOLDER`

use std::path::PathBuf;
use std::process::ExitCode;

use ductus_fuzz::{TARGETS, Target, mutate};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [name, folder] = args.as_slice() else {
        eprintln!("usage: seeds TARGET FOLDER");
        return ExitCode::FAILURE;
    };
    let Some(target) = Target::named(name) else {
        let names: Vec<_> = TARGETS.iter().map(|t| t.name).collect();
        eprintln!("no target {name}: the targets are {}", names.join(", "));
        return ExitCode::FAILURE;
    };
    let folder = PathBuf::from(folder);
    if let Err(e) = std::fs::create_dir_all(&folder) {
        eprintln!("{}: {e}", folder.display());
        return ExitCode::FAILURE;
    }
    for (path, mut data) in mutate::seeds(target) {
        data.truncate(target.max_len);
        // The folder's name too: two folders may hold files of the same name.
        let parent = path.parent().and_then(|p| p.file_name());
        let file = path.file_name().unwrap_or_default();
        let name = format!(
            "{}-{}",
            parent.unwrap_or_default().display(),
            file.display()
        );
        if let Err(e) = std::fs::write(folder.join(name), data) {
            eprintln!("{}: {e}", folder.display());
            return ExitCode::FAILURE;
        }
    }
    println!("{}", target.max_len);
    ExitCode::SUCCESS
}
