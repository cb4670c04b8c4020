//! `ductus glyphs`: the glyph sets embedded in the library (`glyphs/` of the repository).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use ductus::glyphs::{EMBEDDED, embedded, embedded_json};

use crate::files::write_output;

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
        for set in EMBEDDED {
            let loaded = embedded(set.name)?;
            println!(
                "{:<12} {:>4} glyphs  glyphs/{:<22} {}",
                set.name,
                loaded.set.glyphs.len(),
                set.file,
                set.description
            );
        }
        return Ok(());
    };
    // Validated before it is written out.
    write_output(args.output.as_deref(), embedded_json(name)?.as_bytes())
}
