//! Files in and out: size-limited reads and atomic writes, named by the caller.
//!
//! Every output is first written in full to a hidden temporary file beside it, flushed to disk,
//! then renamed over the destination: an error (or a kill) never leaves a truncated file under
//! the destination's name, and several outputs of one run ([`write_atomic_all`]) are renamed
//! only once all of them are written. Nothing here picks a path: every one is the caller's.
//!
//! A destination that is a symbolic link stays one: the file it names is replaced, beside
//! itself. A destination that exists and is not a regular file — a device such as `/dev/null`,
//! a FIFO — cannot be replaced without destroying it, so it is written in place, as a stream
//! ([`Target::InPlace`]).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Reads a whole file, refusing files larger than `limit` bytes before reading them (and files
/// that grow past it while being read). `what` names the content in the error ("a glyph set").
pub fn read_limited(path: &Path, limit: usize, what: &'static str) -> Result<Vec<u8>> {
    let file = File::open(path).map_err(file_error(path, "cannot open"))?;
    let len = file
        .metadata()
        .map_err(file_error(path, "cannot read its metadata"))?
        .len();
    if len > limit as u64 {
        return Err(too_large(path, what, len, limit));
    }
    let data = read_to_limit(file, limit, what).map_err(|e| match e {
        Error::Stream { action, error } => Error::File {
            path: path.to_owned(),
            action,
            error,
        },
        Error::StreamTooLarge { .. } => too_large(path, what, limit as u64 + 1, limit),
        e => e,
    })?;
    Ok(data)
}

/// Reads `reader` (standard input, a pipe) to the end, refusing more than `limit` bytes.
pub fn read_to_limit(reader: impl Read, limit: usize, what: &'static str) -> Result<Vec<u8>> {
    let mut data = Vec::new();
    reader
        .take(limit as u64 + 1)
        .read_to_end(&mut data)
        .map_err(|error| Error::Stream {
            action: "cannot read",
            error,
        })?;
    if data.len() > limit {
        return Err(Error::StreamTooLarge { what, limit });
    }
    Ok(data)
}

/// Writes `bytes` to `path` atomically: on error nothing is left behind and `path` is unchanged.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_all(&[(path, bytes)])
}

/// Writes several files atomically: all are staged as temporary files first, and renamed into
/// place only when every one is written. On error every temporary file is removed. A path given
/// twice is refused before anything is written.
pub fn write_atomic_all(files: &[(&Path, &[u8])]) -> Result<()> {
    for (i, (a, _)) in files.iter().enumerate() {
        if files[..i].iter().any(|(b, _)| b == a) {
            return Err(Error::SameOutput {
                path: a.to_path_buf(),
            });
        }
    }
    let mut staged: Vec<(PathBuf, PathBuf, &Path)> = Vec::with_capacity(files.len());
    let mut in_place: Vec<(&Path, &[u8])> = Vec::new();
    let mut result = Ok(());
    for (path, bytes) in files {
        let target = match Target::of(path) {
            Target::Replace(target) => target,
            Target::InPlace => {
                in_place.push((path, bytes));
                continue;
            }
        };
        match stage(&target, bytes) {
            Ok(temp) => staged.push((temp, target, path)),
            Err(error) => {
                result = Err(file_error(path, "cannot write")(error));
                break;
            }
        }
    }
    if result.is_ok() {
        for (i, (temp, target, path)) in staged.iter().enumerate() {
            if let Err(error) = fs::rename(temp, target) {
                result = Err(file_error(path, "cannot move the finished file")(error));
                // The ones already renamed are complete files; remove the rest.
                staged.drain(..i);
                break;
            }
        }
        if result.is_ok() {
            staged.clear();
        }
    }
    for (temp, _, _) in &staged {
        let _ = fs::remove_file(temp);
    }
    result?;
    // Devices and FIFOs last, once every replaceable file is in place.
    for (path, bytes) in in_place {
        let mut file = open_in_place(path).map_err(file_error(path, "cannot write"))?;
        file.write_all(bytes)
            .and_then(|()| file.flush())
            .map_err(file_error(path, "cannot write"))?;
    }
    Ok(())
}

/// How an output reaches its destination.
#[derive(Debug, PartialEq, Eq)]
pub enum Target {
    /// A new file, or a regular one replaced whole: the path to rename onto (a symbolic link
    /// followed to the file it names, so that the link stays a link).
    Replace(PathBuf),
    /// An existing file that is not a regular file (a device, a FIFO, a socket): written in
    /// place, since replacing it would destroy it.
    InPlace,
}

impl Target {
    /// The target of an output to `path`.
    pub fn of(path: &Path) -> Target {
        match fs::metadata(path) {
            Ok(m) if !m.is_file() && !m.is_dir() => Target::InPlace,
            Ok(_) => Target::Replace(fs::canonicalize(path).unwrap_or_else(|_| path.to_owned())),
            Err(_) => Target::Replace(path.to_owned()),
        }
    }
}

/// Opens an existing device or FIFO for writing, as it is.
fn open_in_place(path: &Path) -> io::Result<File> {
    OpenOptions::new().write(true).open(path)
}

/// Refuses every output of `outputs` that names the existing file `source`, whatever the path
/// that names it ([`Error::IsTheSource`]): a run never replaces what it reads.
pub fn refuse_source<'a>(outputs: impl IntoIterator<Item = &'a Path>, source: &Path) -> Result<()> {
    let Ok(source) = fs::canonicalize(source) else {
        return Ok(());
    };
    match outputs
        .into_iter()
        .find(|p| fs::canonicalize(p).is_ok_and(|p| p == source))
    {
        Some(path) => Err(Error::IsTheSource {
            path: path.to_path_buf(),
        }),
        None => Ok(()),
    }
}

/// An output written as a stream: a temporary file beside its destination that becomes the
/// destination on [`StagedFile::commit`] and is removed if dropped before (an error, an
/// interruption), so that only complete files ever carry the destination's name.
#[derive(Debug)]
pub struct StagedFile {
    /// The temporary file; empty once moved, or for a destination written in place.
    temp: PathBuf,
    /// The destination as given.
    path: PathBuf,
    /// Where the temporary file is renamed to ([`Target::Replace`]).
    target: PathBuf,
    file: Option<io::BufWriter<File>>,
}

impl StagedFile {
    /// Creates the temporary file for `path`, empty (or, for a device or FIFO, opens `path`
    /// itself: [`Target::InPlace`]).
    pub fn create(path: &Path) -> Result<Self> {
        let cannot_write = file_error(path, "cannot write");
        let (temp, target, file) = match Target::of(path) {
            Target::Replace(target) => {
                let (temp, file) = create_temp(&target).map_err(cannot_write)?;
                (temp, target, file)
            }
            Target::InPlace => {
                let file = open_in_place(path).map_err(cannot_write)?;
                (PathBuf::new(), path.to_owned(), file)
            }
        };
        Ok(Self {
            temp,
            path: path.to_owned(),
            target,
            file: Some(io::BufWriter::new(file)),
        })
    }

    /// The destination.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the file to disk and moves it into place.
    pub fn commit(mut self) -> Result<()> {
        let cannot_write = file_error(&self.path, "cannot write");
        let in_place = self.temp.as_os_str().is_empty();
        if let Some(writer) = self.file.take() {
            let file = writer
                .into_inner()
                .map_err(|e| cannot_write(e.into_error()))?;
            // (A device or FIFO has nothing to sync.)
            if !in_place {
                file.sync_all().map_err(cannot_write)?;
            }
        }
        if in_place {
            return Ok(());
        }
        fs::rename(&self.temp, &self.target)
            .map_err(file_error(&self.path, "cannot move the finished file"))?;
        // Moved: nothing to remove on drop.
        self.temp = PathBuf::new();
        Ok(())
    }
}

impl Write for StagedFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.file {
            Some(file) => file.write(buf),
            None => Err(io::ErrorKind::BrokenPipe.into()),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.file {
            Some(file) => file.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for StagedFile {
    fn drop(&mut self) {
        if !self.temp.as_os_str().is_empty() {
            self.file = None;
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// Writes `bytes` to a new temporary file beside `path` and returns its name.
fn stage(path: &Path, bytes: &[u8]) -> io::Result<PathBuf> {
    let (temp, mut file) = create_temp(path)?;
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    if let Err(e) = written {
        let _ = fs::remove_file(&temp);
        return Err(e);
    }
    Ok(temp)
}

/// What the name of every temporary file holds, after the output's name: a file left by a run
/// killed outright (SIGKILL, a power cut), which no handler can remove, says what it is —
/// `.variant-1.svg.ductus-unfinished.PID.N.tmp`.
pub const UNFINISHED: &str = "ductus-unfinished";

/// A new, empty temporary file in the directory of `path` (hidden, named after it and marked
/// [`UNFINISHED`]).
fn create_temp(path: &Path) -> io::Result<(PathBuf, File)> {
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut attempt = 0u32;
    loop {
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(
            ".{UNFINISHED}.{}.{attempt}.tmp",
            std::process::id()
        ));
        let temp = dir.join(temp_name);
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(f) => return Ok((temp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
            Err(e) => return Err(e),
        }
    }
}

fn file_error<'a>(path: &'a Path, action: &'static str) -> impl Fn(io::Error) -> Error + 'a {
    move |error| Error::File {
        path: path.to_owned(),
        action,
        error,
    }
}

fn too_large(path: &Path, what: &'static str, bytes: u64, limit: usize) -> Error {
    Error::TooLarge {
        path: path.to_owned(),
        what,
        bytes,
        limit,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{entries, scratch};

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
        let err = write_atomic(&path, b"data").unwrap_err().to_string();
        assert!(err.contains("out.json: cannot write: "), "{err}");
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
        let err = write_atomic_all(&[(&good, b"a"), (&good, b"b")]).unwrap_err();
        assert!(
            err.to_string()
                .ends_with("plan.json: given as two different outputs")
        );
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A streamed file carries its name only once committed; dropped, it leaves nothing.
    #[test]
    fn a_staged_file_appears_on_commit_only() {
        let dir = scratch("staged");
        let path = dir.join("page.svg");
        let mut file = StagedFile::create(&path).unwrap();
        file.write_all(b"<svg/>").unwrap();
        assert!(!path.exists());
        assert_eq!(file.path(), path);
        file.commit().unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"<svg/>");
        let mut dropped = StagedFile::create(&dir.join("half.svg")).unwrap();
        dropped.write_all(b"<svg").unwrap();
        drop(dropped);
        assert_eq!(entries(&dir), ["page.svg"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    /// An output naming the source, by any path, is refused; others and absent files pass.
    #[test]
    fn the_source_is_never_an_output() {
        let dir = scratch("source");
        let source = dir.join("font.jhf");
        fs::write(&source, b"font").unwrap();
        let other = dir.join("plan.json");
        let again = dir.join(".").join("font.jhf");
        assert!(refuse_source([other.as_path()], &source).is_ok());
        let err = refuse_source([other.as_path(), &again], &source).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "{}: is the source; refusing to overwrite it",
                again.display()
            )
        );
        assert!(refuse_source([source.as_path()], &dir.join("absent")).is_ok());
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A symbolic link stays a link (the file it names is replaced, beside itself); a device or
    /// a FIFO is written in place, never replaced by a regular file.
    #[test]
    fn links_devices_and_fifos_keep_what_they_are() {
        use std::os::unix::fs::{FileTypeExt, symlink};
        let dir = scratch("special");
        fs::create_dir(dir.join("real")).unwrap();
        let real = dir.join("real").join("out.svg");
        fs::write(&real, b"old").unwrap();
        let link = dir.join("link.svg");
        symlink(&real, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read(&real).unwrap(), b"new");
        assert_eq!(entries(&dir.join("real")), ["out.svg"]);
        // A link to the null device, written whole and streamed.
        let null = dir.join("null.svg");
        symlink("/dev/null", &null).unwrap();
        write_atomic(&null, b"gone").unwrap();
        let mut staged = StagedFile::create(&null).unwrap();
        staged.write_all(b"streamed").unwrap();
        staged.commit().unwrap();
        assert!(
            fs::symlink_metadata(&null)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(
            fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
        // A FIFO with a reader: the reader gets the bytes, the FIFO stays a FIFO.
        let fifo = dir.join("pipe.svg");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        let mut names = entries(&dir);
        names.sort();
        assert_eq!(names, ["link.svg", "null.svg", "pipe.svg", "real"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reads_are_limited() {
        let dir = scratch("limit");
        let path = dir.join("big");
        fs::write(&path, [0u8; 100]).unwrap();
        assert_eq!(read_limited(&path, 100, "a file").unwrap().len(), 100);
        let err = read_limited(&path, 99, "a file").unwrap_err().to_string();
        assert!(
            err.ends_with("big: a file of 100 bytes exceeds the limit of 99 bytes"),
            "{err}"
        );
        let err = read_to_limit(&[0u8; 10][..], 9, "input").unwrap_err();
        assert_eq!(err.to_string(), "input exceeds the limit of 9 bytes");
        let err = read_limited(&dir.join("absent"), 9, "a file").unwrap_err();
        assert!(err.to_string().contains("absent: cannot open: "), "{err}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
