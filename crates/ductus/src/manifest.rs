//! A run's manifest: the files one part of a run wrote into its folder, each with its size and
//! SHA-256, and what identifies the run, so that the parts of a run split over machines can be
//! checked as one whole ([`verify`], `ductus verify`).
//!
//! A manifest is JSON beside the files it lists, named `ductus-manifest-I-of-N.json` for part
//! I of N ([`file_name`]):
//!
//! ```json
//! {
//!   "format": "ductus-manifest",
//!   "version": 1,
//!   "ductus": "0.1.0",
//!   "run": "<SHA-256 of what decides the bytes: text, glyph set, every option>",
//!   "shard": [2, 4],
//!   "variants": 100,
//!   "pages": 1,
//!   "files": [{ "name": "variant-026.svg", "bytes": 5071, "sha256": "…" }]
//! }
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::job::{Job, OutputFiles};
use crate::shard::Shard;
use crate::{Error, Result};

/// The `format` of a manifest.
pub const FORMAT: &str = "ductus-manifest";

/// The version of the manifest format this crate writes and reads.
pub const VERSION: u32 = 1;

/// Largest manifest read, bytes: a million files' entries, which is more than any run writes
/// ([`ductus_plan::stream::MAX_VARIANTS`] variants of a few pages).
pub const MAX_MANIFEST_BYTES: usize = 256 << 20;

/// The manifest of one part of a run.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// The version of ductus that wrote the files.
    pub ductus: String,
    /// What identifies the run ([`Job::run_id`]): every part of one run has the same.
    pub run: String,
    /// The part, `[I, N]`.
    pub shard: [u64; 2],
    /// The variants of the whole run.
    pub variants: u64,
    /// The pages of each variant.
    pub pages: u64,
    /// The part's files, in the order written.
    pub files: Vec<Entry>,
}

/// One file of a manifest.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// Its name in the manifest's folder.
    pub name: String,
    /// Its size, bytes.
    pub bytes: u64,
    /// Its SHA-256, lowercase hexadecimal.
    pub sha256: String,
}

/// The name of the manifest of `shard`: `ductus-manifest-I-of-N.json`.
pub fn file_name(shard: Shard) -> String {
    format!(
        "ductus-manifest-{}-of-{}.json",
        shard.number(),
        shard.count()
    )
}

impl Job<'_> {
    /// What decides the bytes of this run's files, hashed (SHA-256, hexadecimal): the ductus
    /// version, the text, the glyph set, the layout's, writer's and output's options, the
    /// page, margin, title, description and the count of variants; not the shard, the threads
    /// or where the files go. Two parts of one run have the same; a part of another run
    /// (another seed, text or set) has not.
    pub fn run_id(&self) -> String {
        let writer = self.stream_writer();
        let layout = writer.layout();
        let mut hash = Sha256::new();
        let mut part = |bytes: &[u8]| {
            hash.update((bytes.len() as u64).to_le_bytes());
            hash.update(bytes);
        };
        part(env!("CARGO_PKG_VERSION").as_bytes());
        part(self.text().as_bytes());
        part(layout.set().to_json().as_bytes());
        let options = format!(
            "{:?}\n{:?}\n{:?}\n{:?}\n{}\n{:?}",
            layout.options(),
            writer.options(),
            self.output(),
            self.page(),
            self.variants(),
            self.titles(),
        );
        part(options.as_bytes());
        hex(&hash.finalize())
    }

    /// Writes the manifest of the files [`Job::write_to_folder`] wrote into `dir`, reading
    /// them back to hash them; returns its path ([`file_name`], in `dir`). The manifest is
    /// moved into place once complete, like the files.
    pub fn write_manifest(&self, dir: &Path) -> Result<PathBuf> {
        let names = OutputFiles::folder(dir, self);
        let mut files = Vec::new();
        for v in self.written_variants() {
            for page in 0..self.pages() {
                let path = names.name(v, page);
                let (bytes, sha256) = hash_file(&path)?;
                let name = path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                files.push(Entry {
                    name,
                    bytes,
                    sha256,
                });
            }
        }
        let manifest = Manifest {
            format: FORMAT.to_owned(),
            version: VERSION,
            ductus: env!("CARGO_PKG_VERSION").to_owned(),
            run: self.run_id(),
            shard: [self.shard().number(), self.shard().count()],
            variants: self.variants(),
            pages: self.pages(),
            files,
        };
        let path = dir.join(file_name(self.shard()));
        crate::files::write_atomic(&path, manifest.to_json().as_bytes())?;
        Ok(path)
    }
}

impl Manifest {
    /// The manifest as JSON, a file's entry on each line (so that manifests diff cleanly).
    pub fn to_json(&self) -> String {
        // Strings and integers only: serialising them cannot fail.
        let string = |s: &str| serde_json::to_string(s).unwrap_or_default();
        let entry = |e: &Entry| serde_json::to_string(e).unwrap_or_default();
        let files: Vec<String> = self
            .files
            .iter()
            .map(|e| format!("    {}", entry(e)))
            .collect();
        let files = if files.is_empty() {
            "[]".to_owned()
        } else {
            format!("[\n{}\n  ]", files.join(",\n"))
        };
        format!(
            "{{\n  \"format\": {},\n  \"version\": {},\n  \"ductus\": {},\n  \"run\": {},\n  \
             \"shard\": [{}, {}],\n  \"variants\": {},\n  \"pages\": {},\n  \"files\": {files}\n}}\n",
            string(&self.format),
            self.version,
            string(&self.ductus),
            string(&self.run),
            self.shard[0],
            self.shard[1],
            self.variants,
            self.pages,
        )
    }
}

/// The size and SHA-256 of the file at `path`: a regular file (a FIFO or a device, which an
/// output may be, has no bytes to list and could block the read forever).
fn hash_file(path: &Path) -> Result<(u64, String)> {
    let cannot_open = |error| Error::File {
        path: path.to_owned(),
        action: "cannot open",
        error,
    };
    let metadata = std::fs::metadata(path).map_err(cannot_open)?;
    if !metadata.is_file() {
        return Err(cannot_open(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        )));
    }
    let mut file = std::fs::File::open(path).map_err(cannot_open)?;
    let mut hash = Sha256::new();
    let mut buffer = vec![0; 1 << 16];
    let mut bytes = 0;
    loop {
        let n = file.read(&mut buffer).map_err(|error| Error::File {
            path: path.to_owned(),
            action: "cannot read",
            error,
        })?;
        if n == 0 {
            break;
        }
        hash.update(&buffer[..n]);
        bytes += n as u64;
    }
    Ok((bytes, hex(&hash.finalize())))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl Manifest {
    /// The manifest of the file at `path`: a clear error when it is not one.
    pub fn read(path: &Path) -> Result<Self> {
        let at = |error| Error::At {
            at: path.display().to_string(),
            error: Box::new(error),
        };
        let bytes = crate::files::read_limited(path, MAX_MANIFEST_BYTES, "a manifest")?;
        let manifest: Manifest = serde_json::from_slice(&bytes).map_err(|e| {
            at(Error::Manifest {
                reason: e.to_string(),
            })
        })?;
        manifest.check().map_err(at)?;
        Ok(manifest)
    }

    /// The part this manifest lists.
    pub fn shard(&self) -> Result<Shard> {
        Shard::new(self.shard[0], self.shard[1])
    }

    fn check(&self) -> Result<()> {
        let bad = |reason: String| Err(Error::Manifest { reason });
        if self.format != FORMAT {
            return bad(format!(
                "format \"{}\" (expected \"{FORMAT}\")",
                self.format
            ));
        }
        if self.version != VERSION {
            return bad(format!(
                "version {} (this ductus reads version {VERSION})",
                self.version
            ));
        }
        self.shard().map_err(|e| Error::Manifest {
            reason: e.to_string(),
        })?;
        for entry in &self.files {
            let plain = Path::new(&entry.name)
                .file_name()
                .is_some_and(|n| n == entry.name.as_str());
            if !plain {
                return bad(format!(
                    "the file name \"{}\" is not a plain name in the manifest's folder",
                    entry.name
                ));
            }
            let hex = entry.sha256.len() == 64
                && entry
                    .sha256
                    .bytes()
                    .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b));
            if !hex {
                return bad(format!(
                    "{}: \"{}\" is not a SHA-256",
                    entry.name, entry.sha256
                ));
            }
        }
        Ok(())
    }
}

/// What [`verify`] found: the run, its parts and files, and every problem.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Verification {
    /// The run's identifier (the first manifest's).
    pub run: String,
    /// Parts of the run, and how many of them the manifests hold.
    pub shards: (u64, u64),
    /// Files checked and found as their manifest says.
    pub files: u64,
    /// Every problem, one sentence each (empty: the run is whole and every file as written).
    pub problems: Vec<String>,
}

impl Verification {
    /// Whether the run is whole and every file is as its manifest says.
    pub fn is_ok(&self) -> bool {
        self.problems.is_empty()
    }
}

impl fmt::Display for Verification {
    /// "4 of 4 shards, 100 files as written (run 3f2a…)" (the run's first 12 digits), then a
    /// problem a line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} of {}, {} as written (run {})",
            self.shards.1,
            crate::counted(self.shards.0, "shard"),
            crate::counted(self.files, "file"),
            self.run.get(..12).unwrap_or(&self.run)
        )?;
        for problem in &self.problems {
            write!(f, "\n{problem}")?;
        }
        Ok(())
    }
}

/// Checks the manifests at `paths` as the parts of one run: that they are of one run, that
/// every part 1 to N is there once, that each lists the files of its variants and pages, and
/// that every file (in its manifest's folder) has the size and SHA-256 the manifest gives. An
/// unreadable or malformed manifest is an error; what is wrong with the run is a problem of the
/// [`Verification`].
pub fn verify(paths: &[PathBuf]) -> Result<Verification> {
    let mut manifests = Vec::with_capacity(paths.len());
    for path in paths {
        manifests.push((path, Manifest::read(path)?));
    }
    let Some((_, first)) = manifests.first() else {
        return Err(Error::Manifest {
            reason: "no manifest given".into(),
        });
    };
    let mut out = Verification {
        run: first.run.clone(),
        shards: (first.shard[1], 0),
        ..Verification::default()
    };
    let mut seen: BTreeMap<u64, &PathBuf> = BTreeMap::new();
    for (path, manifest) in &manifests {
        let shown = path.display();
        if manifest.run != first.run
            || manifest.shard[1] != first.shard[1]
            || manifest.variants != first.variants
            || manifest.pages != first.pages
        {
            out.problems.push(format!(
                "{shown}: a part of another run (run {}, shard {}/{}, {} variants) than {} \
                 (run {}, {} shards, {} variants)",
                manifest.run.get(..12).unwrap_or(&manifest.run),
                manifest.shard[0],
                manifest.shard[1],
                manifest.variants,
                paths[0].display(),
                first.run.get(..12).unwrap_or(&first.run),
                first.shard[1],
                first.variants
            ));
            continue;
        }
        if let Some(earlier) = seen.insert(manifest.shard[0], path) {
            out.problems.push(format!(
                "{shown}: shard {}/{} again (also {})",
                manifest.shard[0],
                manifest.shard[1],
                earlier.display()
            ));
            continue;
        }
        check_files(path, manifest, &mut out);
    }
    out.shards.1 = seen.len() as u64;
    let missing: Vec<String> = (1..=first.shard[1])
        .filter(|i| !seen.contains_key(i))
        .map(|i| format!("{i}/{}", first.shard[1]))
        .collect();
    if !missing.is_empty() {
        let shown = if missing.len() > 10 {
            format!("{} … ({} in all)", missing[..10].join(", "), missing.len())
        } else {
            missing.join(", ")
        };
        out.problems.push(format!("missing shards: {shown}"));
    }
    Ok(out)
}

/// Checks that `manifest` lists the files of its part, and that each is as listed.
fn check_files(path: &Path, manifest: &Manifest, out: &mut Verification) {
    let shown = path.display();
    let dir = path.parent().unwrap_or(Path::new(""));
    let Ok(shard) = manifest.shard() else {
        return;
    };
    let expected = shard.variants(manifest.variants);
    let count = (expected.end - expected.start).saturating_mul(manifest.pages);
    if manifest.files.len() as u64 != count {
        out.problems.push(format!(
            "{shown}: lists {} where shard {shard} of {} variants of {} writes {count}",
            crate::counted(manifest.files.len() as u64, "file"),
            manifest.variants,
            crate::counted(manifest.pages, "page"),
        ));
    }
    // The names the part writes (`variant-07.svg`, `variant-07-page-2.svg`).
    let ext = manifest.files.first().map_or(String::new(), |e| {
        Path::new(&e.name)
            .extension()
            .map_or(String::new(), |x| x.to_string_lossy().into_owned())
    });
    let naming = OutputFiles::in_folder(Path::new(""), &ext, manifest.variants, manifest.pages);
    let ours: BTreeSet<PathBuf> = expected
        .flat_map(|v| (0..manifest.pages).map(move |p| (v, p)))
        .map(|(v, p)| naming.name(v, p))
        .collect();
    let mut names = BTreeSet::new();
    for entry in &manifest.files {
        if !ours.contains(Path::new(&entry.name)) {
            out.problems.push(format!(
                "{shown}: lists {}, which is no file of shard {shard}",
                entry.name
            ));
            continue;
        }
        if !names.insert(&entry.name) {
            out.problems
                .push(format!("{shown}: lists {} twice", entry.name));
            continue;
        }
        let file = dir.join(&entry.name);
        match hash_file(&file) {
            Err(e) => out.problems.push(e.to_string()),
            Ok((bytes, sha256)) if bytes != entry.bytes || sha256 != entry.sha256 => {
                out.problems.push(format!(
                    "{}: differs from {shown} ({bytes} bytes, SHA-256 {}…; listed: {} bytes, {}…)",
                    file.display(),
                    &sha256[..12],
                    entry.bytes,
                    entry.sha256.get(..12).unwrap_or(&entry.sha256)
                ));
            }
            Ok(_) => out.files += 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::fs;

    use ductus_plan::WriteOptions;

    use super::*;
    use crate::test_util::{entries, scratch, scripts};
    use crate::{Format, JobOptions, Layout, LayoutOptions, OutputOptions, Page, Writer};

    /// A job of `variants` variants of a text of two pages, as InkML.
    fn job<'a>(writer: &'a Writer<'a>, variants: u64) -> Job<'a> {
        let options = JobOptions {
            variants,
            page: Some(Page {
                width: 90.0,
                height: 45.0,
            }),
            output: OutputOptions {
                format: Format::Inkml,
                ..OutputOptions::default()
            },
            ..JobOptions::default()
        };
        Job::new(writer, "a line of ink\nand another one", options).unwrap()
    }

    fn writer(set: &crate::GlyphSet, seed: u64) -> Writer<'_> {
        let layout = Layout::new(
            set,
            LayoutOptions {
                width: Some(70.0),
                ..LayoutOptions::default()
            },
        )
        .unwrap();
        Writer::new(
            layout,
            WriteOptions {
                seed,
                ..WriteOptions::default()
            },
        )
        .unwrap()
    }

    /// The parts of a run write, between them, the whole run's files byte for byte, and their
    /// manifests verify; the whole run's own manifest lists the same files.
    #[test]
    fn the_parts_of_a_run_are_the_whole_run() {
        let set = scripts();
        let writer = writer(&set, 5);
        let (whole, parts) = (scratch("manifest-whole"), scratch("manifest-parts"));
        let job5 = job(&writer, 5);
        let pages = job5.pages();
        assert!(pages > 1, "{pages}");
        job5.write_to_folder(&whole).unwrap();
        let whole_manifest = job5.write_manifest(&whole).unwrap();
        let mut manifests = Vec::new();
        for i in 1..=3 {
            let part = job(&writer, 5).sharded(Shard::new(i, 3).unwrap());
            let written = part.write_to_folder(&parts).unwrap();
            assert!(
                matches!(written, crate::Written::Folder { earlier: 0, .. }),
                "{written:?}"
            );
            manifests.push(part.write_manifest(&parts).unwrap());
            assert_eq!(part.run_id(), job5.run_id());
        }
        let files: Vec<String> = entries(&whole)
            .into_iter()
            .filter(|n| n.starts_with("variant-"))
            .collect();
        assert_eq!(files.len() as u64, 5 * pages, "{files:?}");
        for name in &files {
            assert_eq!(
                fs::read(whole.join(name)).unwrap(),
                fs::read(parts.join(name)).unwrap(),
                "{name}"
            );
        }
        let verification = verify(&manifests).unwrap();
        assert!(verification.is_ok(), "{verification}");
        assert_eq!(
            (verification.shards, verification.files),
            ((3, 3), 5 * pages)
        );
        let whole = verify(&[whole_manifest]).unwrap();
        assert!(whole.is_ok() && whole.files == 5 * pages, "{whole}");
        assert_eq!(whole.run, verification.run);
    }

    /// A missing part, a changed or missing file, a part of another run and a part given
    /// twice are each a problem that names it; a manifest that is not one is an error.
    #[test]
    fn what_is_wrong_with_a_run_is_named() {
        let set = scripts();
        let (writer1, writer2) = (writer(&set, 1), writer(&set, 2));
        let dir = scratch("manifest-problems");
        let mut manifests = Vec::new();
        for i in 1..=2 {
            let part = job(&writer1, 4).sharded(Shard::new(i, 2).unwrap());
            part.write_to_folder(&dir).unwrap();
            manifests.push(part.write_manifest(&dir).unwrap());
        }
        assert!(verify(&manifests).unwrap().is_ok());

        let only_first = verify(&manifests[..1]).unwrap();
        assert_eq!(only_first.problems, ["missing shards: 2/2"]);

        let twice = verify(&[manifests[0].clone(), manifests[0].clone()]).unwrap();
        assert!(twice.problems.iter().any(|p| p.contains("shard 1/2 again")));

        let other_dir = scratch("manifest-other-run");
        let other = job(&writer2, 4).sharded(Shard::new(2, 2).unwrap());
        other.write_to_folder(&other_dir).unwrap();
        let other = other.write_manifest(&other_dir).unwrap();
        let mixed = verify(&[manifests[0].clone(), other]).unwrap();
        assert!(
            mixed.problems[0].contains("a part of another run"),
            "{mixed}"
        );

        let changed = dir.join("variant-3-page-2.inkml");
        let mut bytes = fs::read(&changed).unwrap();
        bytes.push(b'\n');
        fs::write(&changed, bytes).unwrap();
        fs::remove_file(dir.join("variant-1-page-1.inkml")).unwrap();
        let broken = verify(&manifests).unwrap();
        assert_eq!(broken.problems.len(), 2, "{broken}");
        assert!(broken.problems[0].contains("variant-1-page-1.inkml: cannot open"));
        assert!(broken.problems[1].contains("variant-3-page-2.inkml: differs from"));
        assert_eq!(broken.files, 4 * job(&writer1, 4).pages() - 2);

        // Not manifests: another JSON, a path out of the folder, a bad hash, no file at all.
        let text = fs::read_to_string(&manifests[0]).unwrap();
        let cases = [
            ("{\"format\": \"x\"}".to_owned(), "not a ductus manifest"),
            (
                text.replace(
                    "\"variant-1-page-1.inkml\"",
                    "\"../variant-1-page-1.inkml\"",
                ),
                "is not a plain name",
            ),
            (
                text.replacen("\"sha256\":\"", "\"sha256\":\"zz", 1),
                "is not a SHA-256",
            ),
            (
                text.replace("\"version\": 1", "\"version\": 2"),
                "version 2",
            ),
        ];
        for (i, (text, expected)) in cases.iter().enumerate() {
            let path = dir.join(format!("bad-{i}.json"));
            fs::write(&path, text).unwrap();
            let e = verify(std::slice::from_ref(&path)).unwrap_err().to_string();
            assert!(e.starts_with(&path.display().to_string()), "{e}");
            assert!(e.contains(expected), "{e}");
        }
        let e = verify(&[dir.join("none.json")]).unwrap_err().to_string();
        assert!(e.contains("none.json: cannot open"), "{e}");
        assert!(verify(&[]).is_err());
    }

    /// A part with no variants (more parts than variants) writes no file and an empty
    /// manifest; the run still verifies as a whole.
    #[test]
    fn a_part_may_be_empty() {
        let set = scripts();
        let writer = writer(&set, 1);
        let dir = scratch("manifest-empty");
        let mut manifests = Vec::new();
        for i in 1..=3 {
            let part = job(&writer, 1).sharded(Shard::new(i, 3).unwrap());
            part.write_to_folder(&dir).unwrap();
            manifests.push(part.write_manifest(&dir).unwrap());
        }
        let empty = Manifest::read(&manifests[0]).unwrap();
        assert!(empty.files.is_empty());
        let verification = verify(&manifests).unwrap();
        assert!(verification.is_ok(), "{verification}");
        let pages = job(&writer, 1).pages();
        assert_eq!(verification.files, pages);
        assert_eq!(
            verification.to_string(),
            format!(
                "3 of 3 shards, {pages} files as written (run {})",
                &verification.run[..12]
            )
        );
    }
}
