//! The file system side of the CLI: size-limited reads and atomic writes.
//!
//! Every output file is first written in full to a temporary file beside it, then renamed over
//! the destination: an error (or a kill) never leaves a truncated file, and several outputs of
//! one run are renamed only once all of them are written.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Reads a whole file, refusing files larger than `limit` bytes before reading them (and files
/// that grow past it while being read).
pub(crate) fn read_limited(path: &Path, limit: usize, what: &str) -> Result<Vec<u8>> {
    let file = File::open(path).context("cannot open")?;
    let len = file.metadata().context("cannot read its metadata")?.len();
    if len > limit as u64 {
        bail!("{what} of {len} bytes exceeds the limit of {limit} bytes");
    }
    read_to_limit(file, limit, what)
}

/// Reads `reader` to the end, refusing more than `limit` bytes.
pub(crate) fn read_to_limit(reader: impl Read, limit: usize, what: &str) -> Result<Vec<u8>> {
    let mut data = Vec::new();
    reader
        .take(limit as u64 + 1)
        .read_to_end(&mut data)
        .context("cannot read")?;
    if data.len() > limit {
        bail!("{what} exceeds the limit of {limit} bytes");
    }
    Ok(data)
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, flushed to disk,
/// then renamed over `path`. On error nothing is left behind and `path` is unchanged.
/// Writes `bytes` to standard output. A reader that stops early (`ductus … | head`) is not an
/// error: the broken pipe ends the output quietly.
pub(crate) fn write_stdout(bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(e).context("cannot write to standard output")
        }
        _ => Ok(()),
    }
}

/// Writes to `path` atomically, or to standard output when `path` is `None` or `-`.
pub(crate) fn write_output(path: Option<&Path>, bytes: &[u8]) -> Result<()> {
    match path.filter(|p| p.as_os_str() != "-") {
        Some(path) => write_atomic(path, bytes),
        None => write_stdout(bytes),
    }
}

pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_all(&[(path, bytes)])
}

/// Writes several files atomically: all are staged as temporary files first, and renamed into
/// place only when every one is written. On error every temporary file is removed.
pub(crate) fn write_atomic_all(files: &[(&Path, &[u8])]) -> Result<()> {
    for (i, (a, _)) in files.iter().enumerate() {
        if files[..i].iter().any(|(b, _)| b == a) {
            bail!("{}: given as two different outputs", a.display());
        }
    }
    let mut staged: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    let mut result = Ok(());
    for (path, bytes) in files {
        match stage(path, bytes) {
            Ok(temp) => staged.push((temp, path)),
            Err(e) => {
                result = Err(e.context(format!("{}: cannot write", path.display())));
                break;
            }
        }
    }
    if result.is_ok() {
        for (i, (temp, path)) in staged.iter().enumerate() {
            if let Err(e) = fs::rename(temp, path) {
                result = Err(anyhow::Error::new(e)
                    .context(format!("{}: cannot move the finished file", path.display())));
                // The ones already renamed are complete files; remove the rest.
                staged.drain(..i);
                break;
            }
        }
        if result.is_ok() {
            staged.clear();
        }
    }
    for (temp, _) in &staged {
        let _ = fs::remove_file(temp);
    }
    result
}

/// Writes `bytes` to a new temporary file beside `path` and returns its name.
fn stage(path: &Path, bytes: &[u8]) -> Result<PathBuf> {
    let (temp, mut file) = create_temp(path)?;
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    if let Err(e) = written {
        let _ = fs::remove_file(&temp);
        return Err(e.into());
    }
    Ok(temp)
}

/// A new, empty temporary file in the directory of `path` (hidden, named after it).
fn create_temp(path: &Path) -> Result<(PathBuf, File)> {
    let name = path
        .file_name()
        .with_context(|| "not a file name".to_owned())?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut attempt = 0u32;
    loop {
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".{}.{attempt}.tmp", std::process::id()));
        let temp = dir.join(temp_name);
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(f) => return Ok((temp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
            Err(e) => return Err(e.into()),
        }
    }
}

/// An output written as a stream: a temporary file beside its destination that becomes the
/// destination on [`Staged::commit`] and is removed if dropped before (an error, an
/// interruption), so that only complete files ever carry the destination's name.
#[derive(Debug)]
pub(crate) struct Staged {
    temp: PathBuf,
    path: PathBuf,
    committed: bool,
}

impl Staged {
    /// Creates the temporary file for `path` and returns it with a buffered writer on it.
    pub(crate) fn create(path: &Path) -> Result<(Self, io::BufWriter<File>)> {
        let (temp, file) =
            create_temp(path).with_context(|| format!("{}: cannot write", path.display()))?;
        let staged = Self {
            temp,
            path: path.to_owned(),
            committed: false,
        };
        Ok((staged, io::BufWriter::new(file)))
    }

    /// Flushes `writer` to disk and moves the file into place.
    pub(crate) fn commit(mut self, writer: io::BufWriter<File>) -> Result<()> {
        let shown = self.path.display().to_string();
        let file = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("{shown}: cannot write"))?;
        file.sync_all()
            .with_context(|| format!("{shown}: cannot write"))?;
        drop(file);
        fs::rename(&self.temp, &self.path)
            .with_context(|| format!("{shown}: cannot move the finished file"))?;
        self.committed = true;
        Ok(())
    }
}

/// A [`Staged`] file with its writer, as one `io::Write`: written, then committed.
#[derive(Debug)]
pub(crate) struct StagedFile {
    staged: Staged,
    file: io::BufWriter<File>,
}

impl StagedFile {
    /// Creates the temporary file for `path` ([`Staged::create`]).
    pub(crate) fn create(path: &Path) -> Result<Self> {
        let (staged, file) = Staged::create(path)?;
        Ok(Self { staged, file })
    }

    /// Flushes the file to disk and moves it into place ([`Staged::commit`]).
    pub(crate) fn commit(self) -> Result<()> {
        self.staged.commit(self.file)
    }
}

impl Write for StagedFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty directory under the system temporary directory.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ductus-files-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn write_atomic_replaces_the_file_and_leaves_no_temporary() {
        let dir = scratch("replace");
        let path = dir.join("out.json");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second, longer").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second, longer");
        assert_eq!(entries(&dir), ["out.json"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn write_atomic_into_a_missing_directory_fails_and_writes_nothing() {
        let dir = scratch("missing");
        let path = dir.join("no-such-dir").join("out.json");
        let err = write_atomic(&path, b"data").unwrap_err();
        assert!(format!("{err:#}").contains("out.json"), "{err:#}");
        assert!(!path.exists());
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failing_second_output_leaves_neither() {
        let dir = scratch("pair");
        let good = dir.join("plan.json");
        let bad = dir.join("nope").join("sheet.svg");
        assert!(write_atomic_all(&[(&good, b"plan"), (&bad, b"svg")]).is_err());
        assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
        assert!(write_atomic_all(&[(&good, b"a"), (&good, b"b")]).is_err());
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reads_are_limited() {
        let dir = scratch("limit");
        let path = dir.join("big");
        fs::write(&path, [0u8; 100]).unwrap();
        assert_eq!(read_limited(&path, 100, "a file").unwrap().len(), 100);
        let err = read_limited(&path, 99, "a file").unwrap_err();
        assert!(err.to_string().contains("exceeds the limit of 99"), "{err}");
        assert!(read_to_limit(&[0u8; 10][..], 9, "input").is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
