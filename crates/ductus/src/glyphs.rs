//! Glyph sets by name, plan file or font: the embedded sets, reading plans and sources with
//! their size limits, and fitting a source on the fly.

use std::io::Read;
use std::path::Path;

use ductus_font::{GlyphSource, MAX_SOURCE_BYTES, SourceFormat, ttf};
use ductus_plan::{FitOptions, GlyphSet, Layout, LayoutOptions, Size, fit_source};

use crate::files::{read_limited, read_to_limit};
use crate::{Error, Result};

/// Largest glyph-set (plan) file read, bytes: the embedded sets are under 1 MB, a whole CJK font
/// fitted is about 100 MB.
pub const MAX_PLAN_BYTES: usize = 256 << 20;

/// A glyph set embedded in the library (`glyphs/` of the repository).
#[derive(Clone, Copy, Debug)]
pub struct Embedded {
    /// Its name (`--glyphs NAME`).
    pub name: &'static str,
    /// Its file in `glyphs/`.
    pub file: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The set, as JSON.
    pub json: &'static str,
}

/// The embedded sets; the first is the default.
pub const EMBEDDED: &[Embedded] = &[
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

/// The embedded sets' names, comma-separated, for help and error texts.
pub fn names() -> String {
    EMBEDDED
        .iter()
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A glyph set loaded, with the name to show for it in messages (a path, or "embedded
/// glyphs/FILE").
#[derive(Clone, Debug)]
pub struct Loaded {
    /// Where it came from, for messages.
    pub shown: String,
    /// The set.
    pub set: GlyphSet,
}

impl Loaded {
    /// The layout at x-height `size` mm (the other options at their defaults) for writing
    /// `text`, for which the set must have a glyph for every character but whitespace
    /// ([`Error::MissingGlyphs`] names the set and every character it lacks).
    pub fn layout_for(&self, text: &str, size: f64) -> Result<Layout<'_>> {
        let chars = self.set.missing(&text.replace(char::is_whitespace, ""));
        if !chars.is_empty() {
            let set = self.shown.clone();
            return Err(Error::MissingGlyphs { set, chars });
        }
        let size = Size::XHeight(size);
        let options = LayoutOptions {
            size,
            ..LayoutOptions::default()
        };
        Ok(Layout::new(&self.set, options)?)
    }
}

/// The embedded set called `name`, parsed and validated.
pub fn embedded(name: &str) -> Result<Loaded> {
    let set = EMBEDDED
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| Error::UnknownSet {
            name: name.to_owned(),
        })?;
    let shown = format!("embedded glyphs/{}", set.file);
    let parsed = GlyphSet::from_json(set.json).map_err(|e| Error::from(e).at(&shown))?;
    Ok(Loaded { shown, set: parsed })
}

/// The JSON of the embedded set called `name`, as its file in `glyphs/` holds it, once it has
/// parsed and validated ([`embedded`]): a starting point to edit (`ductus glyphs NAME`).
pub fn embedded_json(name: &str) -> Result<&'static str> {
    embedded(name)?;
    Ok(EMBEDDED
        .iter()
        .find(|s| s.name == name)
        .map_or("", |s| s.json))
}

/// A glyph set by `spec`: an embedded set's name, a glyph-set file (`.json`, from `ductus
/// plan`), or a font or drawing fitted on the fly at the default options — only the characters
/// of `chars` (and the space) when given, in parallel on the current rayon pool.
pub fn load(spec: &str, chars: Option<&[char]>) -> Result<Loaded> {
    let path = Path::new(spec);
    let is_file = path.extension().is_some() || path.exists();
    if !is_file {
        return embedded(spec);
    }
    let is_plan = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_plan {
        return read_plan(path);
    }
    let source = read_source(path, 0, &[])?;
    fit_read(path, &source, chars)
}

/// The set fitted from `source`, read from `path`, for `chars` (all when `None`; the space
/// joins them when the source has one), as [`load`] fits a font.
pub(crate) fn fit_read(
    path: &Path,
    source: &GlyphSource,
    chars: Option<&[char]>,
) -> Result<Loaded> {
    let shown = path.display().to_string();
    let wanted: Option<Vec<char>> = chars.map(|chars| {
        let mut wanted: Vec<char> = chars
            .iter()
            .copied()
            .filter(|c| source.glyphs.contains_key(c))
            .collect();
        if source.glyphs.contains_key(&' ') {
            wanted.push(' ');
        }
        wanted
    });
    if wanted.as_ref().is_some_and(Vec::is_empty) {
        return Err(Error::NoneOfTheChars {
            path: path.to_owned(),
        });
    }
    let fit = fit_source(source, wanted.as_deref(), &FitOptions::default())
        .map_err(|e| Error::from(e).at(&shown))?;
    Ok(Loaded {
        shown,
        set: fit.set,
    })
}

/// A glyph set by `spec` for writing `text`: [`load`] for the characters of the text
/// ([`crate::text::chars_of`]), so that a font is fitted for those only.
pub fn load_for_text(spec: &str, text: &str) -> Result<Loaded> {
    load(spec, Some(&crate::text::chars_of(text)))
}

/// Reads and validates a glyph-set file.
pub fn read_plan(path: &Path) -> Result<Loaded> {
    let shown = path.display().to_string();
    let bytes = read_limited(path, MAX_PLAN_BYTES, "a glyph set")?;
    let set = plan_from_bytes(&bytes).map_err(|e| e.at(&shown))?;
    Ok(Loaded { shown, set })
}

/// Reads and validates a glyph set from `reader` (standard input) to its end, refusing more
/// than [`MAX_PLAN_BYTES`].
pub fn read_plan_from(reader: impl Read) -> Result<GlyphSet> {
    plan_from_bytes(&read_to_limit(reader, MAX_PLAN_BYTES, "a glyph set")?)
}

/// A glyph set from the bytes of its JSON file.
pub fn plan_from_bytes(bytes: &[u8]) -> Result<GlyphSet> {
    let text = std::str::from_utf8(bytes).map_err(|e| Error::NotUtf8 {
        offset: e.valid_up_to(),
    })?;
    Ok(GlyphSet::from_json(text)?)
}

/// A variation-axis setting of a variable font written `TAG=VALUE` (`wght=700`, as font tools
/// take them): a tag of four ASCII characters and a finite value, for [`read_source`]'s
/// `variations`.
pub fn parse_axis(s: &str) -> Result<(String, f32)> {
    let (tag, value) = s.split_once('=').ok_or_else(|| Error::AxisSyntax {
        found: s.to_owned(),
    })?;
    if tag.len() != 4 || !tag.bytes().all(|b| b.is_ascii_graphic() || b == b' ') {
        let tag = tag.to_owned();
        return Err(Error::AxisTag { tag });
    }
    let v: f32 = value.trim().parse().map_err(|e| Error::AxisValue {
        tag: tag.to_owned(),
        value: value.to_owned(),
        reason: format!("{e}"),
    })?;
    if !v.is_finite() {
        let tag = tag.to_owned();
        return Err(Error::AxisNotFinite { tag });
    }
    Ok((tag.to_owned(), v))
}

/// Reads a glyph source (font, SVG font or drawing, Hershey file), checking its size before
/// reading it. `face` and `variations` choose the face of a collection and the instance of a
/// variable font (OpenType only).
pub fn read_source(path: &Path, face: u32, variations: &[(String, f32)]) -> Result<GlyphSource> {
    let shown = path.display().to_string();
    let data = read_limited(path, MAX_SOURCE_BYTES, "a source file")?;
    let ext = path.extension().and_then(|e| e.to_str());
    let read = || -> Result<GlyphSource> {
        let format = SourceFormat::detect(ext, &data)?;
        if format != SourceFormat::OpenType && (face != 0 || !variations.is_empty()) {
            return Err(Error::NotOpenType {
                format: format!("{format:?}"),
            });
        }
        Ok(match format {
            SourceFormat::OpenType => ttf::read(
                &data,
                &ttf::Options {
                    index: face,
                    variations: variations.to_vec(),
                },
            )?,
            other => ductus_font::read(&data, other)?,
        })
    };
    read().map_err(|e| e.at(shown))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_set_is_valid_and_complete() {
        for set in EMBEDDED {
            let loaded = embedded(set.name).unwrap();
            for c in ('a'..='z')
                .chain('A'..='Z')
                .chain('0'..='9')
                .chain(" .,;:!?'\"-()".chars())
            {
                assert!(
                    loaded.set.glyphs.contains_key(&c),
                    "{} lacks {c:?}",
                    set.name
                );
            }
            assert!(
                !loaded.set.licence.is_empty(),
                "{} has no licence",
                set.name
            );
        }
        assert_eq!(embedded_json("readability").unwrap(), EMBEDDED[1].json);
        assert!(embedded_json("gothic").is_err());
        let unknown = embedded("gothic").unwrap_err().to_string();
        assert_eq!(
            unknown,
            "no embedded glyph set `gothic` (there are: scripts, readability)"
        );
    }

    /// A set read from a stream is the embedded one it copies; a stream that is not a set says
    /// why.
    #[test]
    fn sets_are_read_from_streams() {
        let set = read_plan_from(EMBEDDED[1].json.as_bytes()).unwrap();
        assert_eq!(
            set.to_json(),
            embedded("readability").unwrap().set.to_json()
        );
        let e = read_plan_from(&b"\xff"[..]).unwrap_err().to_string();
        assert_eq!(e, "not UTF-8 text (invalid byte at offset 0)");
        assert!(read_plan_from(&b"{}"[..]).is_err());
    }

    /// An axis setting is a four-character tag and a finite number; each fault is named.
    #[test]
    fn axis_settings_are_tag_equals_value() {
        assert_eq!(parse_axis("wght=700").unwrap(), ("wght".to_owned(), 700.0));
        assert_eq!(parse_axis("opsz= 9.5 ").unwrap(), ("opsz".to_owned(), 9.5));
        let e = |s| parse_axis(s).unwrap_err().to_string();
        assert_eq!(
            e("wght"),
            "expected TAG=VALUE (e.g. wght=700), found `wght`"
        );
        assert_eq!(
            e("toolong=3"),
            "the axis tag `toolong` is not four ASCII characters (e.g. wght, wdth, slnt)"
        );
        assert_eq!(
            e("wght=bold"),
            "the value `bold` of axis `wght`: invalid float literal"
        );
        assert_eq!(e("wght=inf"), "the value of axis `wght` must be finite");
    }

    #[test]
    fn files_over_their_limit_are_refused_before_they_are_read() {
        let dir = std::env::temp_dir().join(format!("ductus-read-limited-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.json");
        std::fs::write(&path, vec![b' '; 100]).unwrap();
        let e = read_limited(&path, 99, "a glyph set")
            .unwrap_err()
            .to_string();
        assert!(
            e.ends_with("big.json: a glyph set of 100 bytes exceeds the limit of 99 bytes"),
            "{e}"
        );
        assert_eq!(read_limited(&path, 100, "a glyph set").unwrap().len(), 100);
        let e = read_limited(&dir.join("absent.json"), 99, "a glyph set")
            .unwrap_err()
            .to_string();
        assert!(e.contains("absent.json: cannot open: "), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
