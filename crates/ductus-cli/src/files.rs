//! Standard output, and outputs that go to a file or to it. The files themselves are the
//! library's ([`ductus::files`]: size-limited reads, atomic writes).

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use ductus::files::{refuse_source, write_atomic};

/// Writes `bytes` to standard output. A reader that stops early (`ductus … | head`) is not an
/// error: the broken pipe ends the output quietly.
pub(crate) fn write_stdout(bytes: &[u8]) -> Result<()> {
    write_stdout_whole(bytes).map(|_| ())
}

/// [`write_stdout`], saying whether the reader took every byte (`false`: it stopped early).
pub(crate) fn write_stdout_whole(bytes: &[u8]) -> Result<bool> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(false),
        Err(e) => Err(e).context("cannot write to standard output"),
    }
}

/// Writes to `path` atomically, or to standard output when `path` is `None` or `-`.
pub(crate) fn write_output(path: Option<&Path>, bytes: &[u8]) -> Result<()> {
    match path.filter(|p| p.as_os_str() != "-") {
        Some(path) => Ok(write_atomic(path, bytes)?),
        None => write_stdout(bytes),
    }
}

/// Refuses an `output` (a file, not `-`) that is one of the run's `inputs` — the text, the glyph
/// set, the font — by whatever path names it: a run never replaces what it reads. Inputs that
/// are not files (an embedded set's name, `-`) pass.
pub(crate) fn refuse_inputs(output: Option<&Path>, inputs: &[Option<&Path>]) -> Result<()> {
    let Some(output) = output.filter(|p| p.as_os_str() != "-") else {
        return Ok(());
    };
    for input in inputs.iter().flatten() {
        refuse_source([output], input)?;
    }
    Ok(())
}
