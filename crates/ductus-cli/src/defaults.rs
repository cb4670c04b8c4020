//! `ductus glyphs`: the glyph sets embedded in the library (`glyphs/` of the repository).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use ductus::glyphs::{EMBEDDED, embedded, embedded_json};

use crate::files::{write_output, write_stdout};

/// `ductus glyphs`: list the embedded sets, or write one out.
#[derive(Debug, Args)]
pub(crate) struct GlyphsArgs {
    /// The set to write (scripts, readability); without it, list the sets.
    name: Option<String>,
    /// Write the set to this file (default, or `-`: standard output), atomically.
    #[arg(short, long, value_name = "FILE", requires = "name")]
    output: Option<PathBuf>,
}

pub(crate) fn run(args: &GlyphsArgs) -> Result<()> {
    let Some(name) = &args.name else {
        // The list written at once, as every output is: a closed pipe (`| head`) ends it
        // quietly, a full device is an error, neither a panic.
        let mut list = String::new();
        for set in EMBEDDED {
            let loaded = embedded(set.name)?;
            list.push_str(&format!(
                "{:<12} {:>4} glyphs  glyphs/{:<22} {}\n",
                set.name,
                loaded.set.glyphs.len(),
                set.file,
                set.description
            ));
        }
        return write_stdout(list.as_bytes());
    };
    // Validated before it is written out.
    write_output(args.output.as_deref(), embedded_json(name)?.as_bytes())
}
