//! The glyph sets embedded in the binary (`glyphs/` of the repository).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use ductus_plan::GlyphSet;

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
        for set in SETS {
            let (_, parsed) = load(set.name)?;
            println!(
                "{:<12} {:>4} glyphs  glyphs/{:<22} {}",
                set.name,
                parsed.glyphs.len(),
                set.file,
                set.description
            );
        }
        return Ok(());
    };
    // Validated before it is written out.
    load(name)?;
    let json = SETS.iter().find(|s| s.name == name).map_or("", |s| s.json);
    write_output(args.output.as_deref(), json.as_bytes())
}

/// An embedded glyph set.
pub(crate) struct Embedded {
    /// The name given to `--glyphs`.
    pub(crate) name: &'static str,
    /// The file in `glyphs/`.
    pub(crate) file: &'static str,
    /// What it is.
    pub(crate) description: &'static str,
    json: &'static str,
}

/// The embedded sets; the first is the default.
pub(crate) const SETS: &[Embedded] = &[
    Embedded {
        name: "scripts",
        file: "hershey-scripts.json",
        description: "connected cursive from Hershey scripts.jhf (printable ASCII)",
        json: include_str!("../../../glyphs/hershey-scripts.json"),
    },
    Embedded {
        name: "readability",
        file: "ems-readability.json",
        description: "print letters from EMS Readability (ASCII and Latin-1)",
        json: include_str!("../../../glyphs/ems-readability.json"),
    },
];

/// The names, for help and error texts.
pub(crate) fn names() -> String {
    SETS.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// The embedded set called `name`, parsed and validated.
pub(crate) fn load(name: &str) -> Result<(String, GlyphSet)> {
    let set = SETS
        .iter()
        .find(|s| s.name == name)
        .with_context(|| format!("no embedded glyph set `{name}` (there are: {})", names()))?;
    let shown = format!("embedded glyphs/{}", set.file);
    let parsed = GlyphSet::from_json(set.json).context(shown.clone())?;
    Ok((shown, parsed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_set_is_valid_and_complete() {
        for set in SETS {
            let (_, parsed) = load(set.name).unwrap();
            for c in ('a'..='z')
                .chain('A'..='Z')
                .chain('0'..='9')
                .chain(" .,;:!?'\"-()".chars())
            {
                assert!(parsed.glyphs.contains_key(&c), "{} lacks {c:?}", set.name);
            }
            assert!(!parsed.licence.is_empty(), "{} has no licence", set.name);
        }
        assert!(
            load("gothic")
                .unwrap_err()
                .to_string()
                .contains("scripts, readability")
        );
    }
}
