//! `ductus verify`: the manifests of a run's parts checked as one whole run
//! ([`ductus::manifest::verify`]).

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;

/// `ductus verify`'s arguments.
#[derive(Debug, Args)]
pub(crate) struct VerifyArgs {
    /// The manifests of every part of the run (`ductus write --shard I/N` or `--manifest`
    /// writes `ductus-manifest-I-of-N.json` into its --out-dir).
    #[arg(value_name = "MANIFEST", required = true)]
    manifests: Vec<PathBuf>,
}

pub(crate) fn run(args: &VerifyArgs) -> Result<()> {
    let verification = ductus::manifest::verify(&args.manifests)?;
    if !verification.is_ok() {
        for problem in &verification.problems {
            note!("{problem}");
        }
        let problems = ductus::counted(verification.problems.len() as u64, "problem");
        bail!("the run is not whole and as written: {problems}");
    }
    crate::files::write_stdout(format!("{verification}\n").as_bytes())
}
