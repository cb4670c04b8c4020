//! Where a job's documents go, as `ductus write -o FILE` and `--out-dir DIR` send them: one
//! file of every variant, a file per page of a text of several pages, or a folder of a file per
//! variant and page; and what was written ([`Written`]).

use std::fmt;
use std::path::{Path, PathBuf};

use crate::files::StagedFile;
use crate::job::{Job, OutputFiles};
use crate::{Error, Result};

/// The files a job wrote ([`Job::write_to_file`], [`Job::write_to_folder`]). Its `Display`
/// names them as `ductus write` reports them: the file, `first … last` of the pages, the one
/// file of a folder, or `DIR (N files)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Written {
    /// Every variant in one file.
    File(PathBuf),
    /// The pages of one variant, a file each: the first and the last.
    Pages {
        /// The first page's file.
        first: PathBuf,
        /// The last page's file.
        last: PathBuf,
    },
    /// A file per variant and page in a folder.
    Folder {
        /// The folder.
        dir: PathBuf,
        /// How many files.
        files: u64,
        /// The first of them.
        first: PathBuf,
        /// Files of the folder named as this run names its own (`variant-….EXT`) that it did
        /// not write: an earlier run's, with more variants or pages. Left as they were.
        earlier: u64,
    },
}

impl fmt::Display for Written {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Written::File(path)
            | Written::Folder {
                files: 1,
                first: path,
                ..
            } => {
                write!(f, "{}", path.display())
            }
            Written::Pages { first, last } => write!(f, "{} … {}", first.display(), last.display()),
            Written::Folder { dir, files, .. } => write!(f, "{} ({files} files)", dir.display()),
        }
    }
}

impl Job<'_> {
    /// Writes the job to the file `path`, moved into place once complete ([`StagedFile`]):
    /// every variant in one document when the text fits on one page; the pages of a text of
    /// several, one variant only ([`Error::PagesOfVariants`] otherwise), each to its own file
    /// named after `path` ([`OutputFiles::pages`]). An error of the library names the file it
    /// was writing.
    pub fn write_to_file(&self, path: &Path) -> Result<Written> {
        let pages = self.pages();
        if pages > 1 {
            if self.variants() > 1 {
                return Err(Error::PagesOfVariants {
                    pages,
                    variants: self.variants(),
                });
            }
            let names = OutputFiles::pages(path, self);
            self.write_files(&names)?;
            let (first, last) = (names.name(0, 0), names.name(0, pages - 1));
            return Ok(Written::Pages { first, last });
        }
        let file = self
            .write_document(StagedFile::create(path)?)
            .map_err(|e| match e {
                // The writing's own errors (a glyph that cannot be solved, an interruption)
                // are not the file's: only the drawing's and the disk's name it.
                e @ Error::Plan(_) => e,
                e => e.at(path.display().to_string()),
            })?;
        file.commit()?;
        Ok(Written::File(path.to_owned()))
    }

    /// Writes each variant and page to its own file in `dir`, created if needed, named as
    /// [`OutputFiles::folder`] names them ([`Job::write_files`]).
    pub fn write_to_folder(&self, dir: &Path) -> Result<Written> {
        std::fs::create_dir_all(dir).map_err(|error| Error::File {
            path: dir.to_owned(),
            action: "cannot create the folder",
            error,
        })?;
        let names = OutputFiles::folder(dir, self);
        self.write_files(&names)?;
        let written = self.written_variants();
        Ok(Written::Folder {
            dir: dir.to_owned(),
            files: (written.end - written.start) * self.pages(),
            first: names.name(written.start, 0),
            earlier: self.earlier_files(dir, &names),
        })
    }

    /// How many files of `dir` are named like the outputs of `names` (`variant-….EXT`) but are
    /// none of the whole run's (other shards' files are the run's own).
    fn earlier_files(&self, dir: &Path, names: &OutputFiles) -> u64 {
        let ext = format!(".{}", self.output().format.extension());
        let Ok(entries) = std::fs::read_dir(dir) else {
            return 0;
        };
        let ours: std::collections::HashSet<std::ffi::OsString> = (0..self.variants())
            .flat_map(|v| (0..self.pages()).map(move |p| (v, p)))
            .filter_map(|(v, p)| names.name(v, p).file_name().map(|n| n.to_owned()))
            .collect();
        entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name())
            .filter(|n| {
                let n = n.to_string_lossy();
                n.starts_with("variant-") && n.ends_with(&ext)
            })
            .filter(|n| !ours.contains(n))
            .count() as u64
    }
}

#[cfg(test)]
mod tests {
    use std::fs;

    use ductus_render::svg::Page;

    use super::*;
    use crate::test_util::{entries, scratch, scripts, wrapping_writer};
    use crate::{Format, JobOptions, OutputOptions};

    /// One file of every variant, the pages of a long text beside it, or a folder; a text of
    /// several pages in several variants does not go into one file.
    #[test]
    fn jobs_go_to_a_file_its_pages_or_a_folder() {
        let dir = scratch("destination");
        let set = scripts();
        let writer = wrapping_writer(&set);
        let csv = OutputOptions {
            format: Format::Csv,
            ..OutputOptions::default()
        };
        let job = |text, variants, page| {
            let options = JobOptions {
                variants,
                page,
                margin: 5.0,
                output: csv.clone(),
                ..JobOptions::default()
            };
            Job::new(&writer, text, options).unwrap()
        };

        let one = job("ink", 2, None);
        let written = one.write_to_file(&dir.join("one.csv")).unwrap();
        assert_eq!(written, Written::File(dir.join("one.csv")));
        assert_eq!(
            written.to_string(),
            dir.join("one.csv").display().to_string()
        );
        let bytes = fs::read(dir.join("one.csv")).unwrap();
        assert_eq!(bytes, one.write_document(Vec::new()).unwrap());

        let page = Some(Page {
            width: 120.0,
            height: 50.0,
        });
        let text = "the quick brown fox jumps over the lazy dog";
        let long = job(text, 1, page);
        assert_eq!(long.pages(), 2);
        let written = long.write_to_file(&dir.join("long.csv")).unwrap();
        let (first, last) = (dir.join("long-page-1.csv"), dir.join("long-page-2.csv"));
        let shown = format!("{} … {}", first.display(), last.display());
        assert_eq!(written, Written::Pages { first, last });
        assert_eq!(written.to_string(), shown);

        let e = job(text, 2, page).write_to_file(&dir.join("x.csv"));
        assert!(matches!(
            e,
            Err(Error::PagesOfVariants {
                pages: 2,
                variants: 2
            })
        ));

        let written = job(text, 2, page)
            .write_to_folder(&dir.join("sub/dir"))
            .unwrap();
        assert_eq!(
            written.to_string(),
            format!("{} (4 files)", dir.join("sub/dir").display())
        );
        assert_eq!(entries(&dir.join("sub/dir")).len(), 4);
        let written = one.write_to_folder(&dir.join("single")).unwrap();
        let first = dir.join("single/variant-1.csv");
        assert_eq!(
            written.to_string(),
            format!("{} (2 files)", dir.join("single").display())
        );
        let only = job("ink", 1, None)
            .write_to_folder(&dir.join("only"))
            .unwrap();
        assert_eq!(
            only.to_string(),
            dir.join("only/variant-1.csv").display().to_string()
        );
        assert!(first.exists());
        assert_eq!(
            entries(&dir),
            [
                "long-page-1.csv",
                "long-page-2.csv",
                "one.csv",
                "only",
                "single",
                "sub"
            ]
        );

        fs::write(dir.join("a-file"), "").unwrap();
        let e = one.write_to_folder(&dir.join("a-file/sub")).unwrap_err();
        assert!(
            e.to_string()
                .contains("a-file/sub: cannot create the folder: "),
            "{e}"
        );
        fs::remove_dir_all(&dir).unwrap();
    }
}
