//! A source fitted into the glyph set `ductus plan` writes: the set labelled after its file
//! (source, name, licence), a licence file read within its limit, and the fit in one line.

use std::path::Path;

use ductus_font::GlyphSource;
use ductus_plan::{GlyphSet, SetFit};

use crate::files::read_limited;
use crate::{Error, Result, label};

/// Largest licence file [`read_licence`] reads, bytes: licence texts are a few kilobytes.
pub const MAX_LICENCE_BYTES: usize = 1 << 20;

/// The licence a set gets when neither its source nor its maker gives one.
pub const UNKNOWN_LICENCE: &str = "unknown";

/// Reads a licence file (at most [`MAX_LICENCE_BYTES`]), trimmed; an empty one is refused
/// ([`Error::EmptyLicence`]). Errors name the file.
pub fn read_licence(path: &Path) -> Result<String> {
    let bytes = read_limited(path, MAX_LICENCE_BYTES, "a licence file")?;
    let at = || path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| Error::LicenceNotUtf8(e).at(at()))?;
    match text.trim() {
        "" => Err(Error::EmptyLicence.at(at())),
        trimmed => Ok(trimmed.to_owned()),
    }
}

/// Labels `set`, fitted from the file `path` whose glyphs `source` read, as `ductus plan`
/// writes it: its source the file's name, its name `name` (when given, else the source's), its
/// licence `licence` or else the source's, trimmed. Returns false when there was none, and the
/// licence is [`UNKNOWN_LICENCE`].
pub fn label_set(
    set: &mut GlyphSet,
    path: &Path,
    source: &GlyphSource,
    name: Option<&str>,
    licence: Option<&str>,
) -> bool {
    set.source = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    if let Some(name) = name {
        set.name = name.to_owned();
    }
    let licence = licence
        .or(source.licence.as_deref())
        .map(str::trim)
        .filter(|l| !l.is_empty());
    set.licence = licence.unwrap_or(UNKNOWN_LICENCE).to_owned();
    licence.is_some()
}

/// The fit in one line: glyphs, strokes, targets and the worst deviation (in % of the em) and
/// where ("planned 95 glyphs, 104 strokes, 1210 targets, worst deviation 1.93 % em ('@')").
pub fn fit_summary(fit: &SetFit) -> String {
    let em = fit.set.units_per_em;
    let (strokes, targets) = (fit.stroke_count(), fit.target_count());
    let worst = match fit.worst() {
        Some((c, d)) => format!("worst deviation {:.2} % em ({})", 100.0 * d / em, label(c)),
        None => "no strokes to fit".to_owned(),
    };
    format!(
        "planned {} glyphs, {strokes} strokes, {targets} targets, {worst}",
        fit.glyphs.len()
    )
}

#[cfg(test)]
mod tests {
    use ductus_plan::{FitOptions, fit_source};

    use super::*;
    use crate::glyphs::read_source;
    use crate::test_util::{font, scratch};

    /// The set is labelled after its file, the name and licence given or the source's, and
    /// "unknown" when there is no licence at all.
    #[test]
    fn fitted_sets_are_labelled_after_their_source() {
        let path = font("hershey/futural.jhf");
        let mut source = read_source(&path, 0, &[]).unwrap();
        source.licence = Some("  CC0 \n".into());
        let chars = ['l', 'o'];
        let mut fit = fit_source(&source, Some(&chars), &FitOptions::default()).unwrap();
        let path = Path::new("fonts/futural.jhf");
        assert!(label_set(&mut fit.set, path, &source, None, None));
        assert_eq!(
            (fit.set.source.as_str(), fit.set.licence.as_str()),
            ("futural.jhf", "CC0")
        );
        let given = Some("MIT");
        assert!(label_set(&mut fit.set, path, &source, Some("mine"), given));
        assert_eq!(
            (fit.set.name.as_str(), fit.set.licence.as_str()),
            ("mine", "MIT")
        );
        source.licence = Some(" ".into());
        assert!(!label_set(&mut fit.set, path, &source, None, None));
        assert_eq!(fit.set.licence, UNKNOWN_LICENCE);
        assert_eq!(fit.set.name, "mine");
        fit.set.validate().unwrap();

        let summary = fit_summary(&fit);
        let (c, d) = fit.worst().unwrap();
        let expected = format!(
            "planned 2 glyphs, 2 strokes, {} targets, worst deviation {:.2} % em ('{c}')",
            fit.target_count(),
            100.0 * d / fit.set.units_per_em
        );
        assert_eq!(summary, expected);
        // (Today: 10 targets, 1.40 % em at the 'o'.)
        assert!(fit.target_count() >= 4, "{summary}");
        assert!(summary.contains(" % em ('") && !summary.contains("deviation 0.00"));
        let space = fit_source(&source, Some(&[' ']), &FitOptions::default()).unwrap();
        assert_eq!(
            fit_summary(&space),
            "planned 1 glyphs, 0 strokes, 0 targets, no strokes to fit"
        );
    }

    /// A licence file is read trimmed; an empty one or one that is not text is refused with its
    /// name.
    #[test]
    fn licence_files_are_trimmed_and_checked() {
        let dir = scratch("licence");
        let file = |name: &str, bytes: &[u8]| {
            let path = dir.join(name);
            std::fs::write(&path, bytes).unwrap();
            path
        };
        let ok = file("ok.txt", b"\n  Copyright (c) someone\n\n");
        assert_eq!(read_licence(&ok).unwrap(), "Copyright (c) someone");
        let empty = file("empty.txt", b" \n\t");
        let e = read_licence(&empty).unwrap_err().to_string();
        assert_eq!(e, format!("{}: the licence file is empty", empty.display()));
        let latin1 = file("latin1.txt", b"caf\xe9");
        let e = read_licence(&latin1).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: not UTF-8 text: incomplete utf-8 byte sequence from index 3",
                latin1.display()
            )
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
