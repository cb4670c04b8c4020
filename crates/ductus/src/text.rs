//! A text to write (`ductus write`): read within its limit, checked, its characters, and the
//! glyphs that write them with a policy for the characters a set lacks ([`Missing`]).

use std::io::Read;
use std::path::Path;

use ductus_plan::GlyphSet;
use ductus_plan::layout::find_control_character;
use ductus_plan::stream::MAX_TEXT_BYTES;

use crate::files::{read_limited, read_to_limit};
use crate::glyphs::load;
use crate::{Error, Result};

/// Reads a text file: at most [`MAX_TEXT_BYTES`], UTF-8. Errors name the file.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_limited(path, MAX_TEXT_BYTES, "a text")?;
    utf8(bytes).map_err(|e| e.at(path.display().to_string()))
}

/// Reads a text from `reader` (standard input) to its end: at most [`MAX_TEXT_BYTES`], UTF-8.
pub fn read_text_from(reader: impl Read) -> Result<String> {
    utf8(read_to_limit(reader, MAX_TEXT_BYTES, "a text")?)
}

/// The text of `bytes`, UTF-8, without the byte-order mark some editors put first (it is no
/// character of the text).
fn utf8(bytes: Vec<u8>) -> Result<String> {
    let mut text = String::from_utf8(bytes).map_err(|e| Error::NotUtf8 {
        offset: e.utf8_error().valid_up_to(),
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// Refuses a text with a control character other than a line break or a tab
/// ([`Error::ControlCharacter`], with its line and column).
pub fn check(text: &str) -> Result<()> {
    match find_control_character(text) {
        Some(at) => Err(Error::ControlCharacter(at)),
        None => Ok(()),
    }
}

/// Refuses a short text (a figure's, a trajectory's) that writes nothing (empty or only
/// whitespace, [`Error::EmptyText`]), has more than `limit` characters
/// ([`Error::TextTooLong`]) or a control character ([`check`]).
pub fn check_short(text: &str, limit: usize) -> Result<()> {
    if text.chars().all(char::is_whitespace) {
        return Err(Error::EmptyText);
    }
    let chars = text.chars().count();
    if chars > limit {
        return Err(Error::TextTooLong { chars, limit });
    }
    check(text)
}

/// The characters `text` writes: each once, in order, without whitespace (what a glyph set
/// for it must have, [`crate::glyphs::load`]'s `chars`).
pub fn chars_of(text: &str) -> Vec<char> {
    let mut chars: Vec<char> = text.chars().filter(|c| !c.is_whitespace()).collect();
    chars.sort_unstable();
    chars.dedup();
    chars
}

/// What to do with the characters of a text that its glyph set lacks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Missing {
    /// Leave them out ([`TextGlyphs::left_out`]).
    Skip,
    /// Refuse the text: [`Error::MissingGlyphs`] names every one.
    Fail,
    /// Take them from the fallback set, scaled to the first's x-height
    /// ([`GlyphSet::with_fallback`]), and leave out what that lacks too; without a fallback
    /// set, [`Error::NoFallback`] when a character is missing.
    Fallback,
}

impl Missing {
    /// The policy when none is given: [`Missing::Fallback`] when there is a fallback set,
    /// else [`Missing::Skip`].
    pub fn default_for(fallback: Option<&str>) -> Missing {
        if fallback.is_some() {
            Missing::Fallback
        } else {
            Missing::Skip
        }
    }
}

/// The glyph set that writes a text, and the text's characters it leaves out.
#[derive(Clone, Debug)]
pub struct TextGlyphs {
    /// The name to show for the (first) set in messages.
    pub shown: String,
    /// The set, with the fallback's glyphs added when [`Missing::Fallback`] took any.
    pub set: GlyphSet,
    /// The characters neither set has, each once, in the order of the `chars` asked for.
    pub left_out: Vec<char>,
}

impl TextGlyphs {
    /// `text` without the characters left out: what the set writes.
    pub fn keep(&self, text: &str) -> String {
        text.chars()
            .filter(|c| !self.left_out.contains(c))
            .collect()
    }
}

/// The glyphs of `spec` ([`crate::glyphs::load`]) for the characters `chars` (see
/// [`chars_of`]), the ones it lacks handled as `missing` says (`None`:
/// [`Missing::default_for`] the fallback): left out, refused, or taken from the set of
/// `fallback` (loaded, or fitted, for those characters only).
pub fn glyphs_for(
    spec: &str,
    fallback: Option<&str>,
    missing: Option<Missing>,
    chars: &[char],
) -> Result<TextGlyphs> {
    let missing = missing.unwrap_or(Missing::default_for(fallback));
    let loaded = load(spec, Some(chars))?;
    let (shown, mut set) = (loaded.shown, loaded.set);
    let wanted: String = chars.iter().collect();
    let mut left_out = set.missing(&wanted);
    if !left_out.is_empty() {
        match (missing, fallback) {
            (Missing::Skip, _) => {}
            (Missing::Fail, _) => {
                return Err(Error::MissingGlyphs {
                    set: shown,
                    chars: left_out,
                });
            }
            (Missing::Fallback, None) => return Err(Error::NoFallback),
            (Missing::Fallback, Some(spec)) => {
                let second = load(spec, Some(&left_out))?.set;
                set = set.with_fallback(&second, &left_out);
                left_out = set.missing(&wanted);
            }
        }
    }
    Ok(TextGlyphs {
        shown,
        set,
        left_out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The characters of a text are its distinct non-whitespace ones, sorted; a control
    /// character is refused where it stands.
    #[test]
    fn a_text_is_checked_and_its_characters_listed() {
        assert_eq!(chars_of("ba b\tc\na"), ['a', 'b', 'c']);
        assert!(chars_of(" \n\t").is_empty());
        assert!(check("ab\r\ncd\tef").is_ok());
        let e = check("ab\ncd\u{7}").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2, column 3: control character U+0007 (only newlines and tabs are allowed)"
        );
        let e = read_text_from(&b"caf\xe9"[..]).unwrap_err();
        assert_eq!(e.to_string(), "not UTF-8 text (invalid byte at offset 3)");
        assert_eq!(read_text_from(&b"caf\xc3\xa9"[..]).unwrap(), "café");
    }

    /// Skip leaves the missing characters out, Fail names them, Fallback borrows what the
    /// second set has and leaves out the rest.
    #[test]
    fn missing_characters_are_skipped_refused_or_borrowed() {
        let chars = chars_of("naïve ☃");
        assert_eq!(Missing::default_for(None), Missing::Skip);
        assert_eq!(Missing::default_for(Some("x")), Missing::Fallback);

        let font = crate::test_util::font("hershey/futural.jhf");
        let fitted = crate::glyphs::load_for_text(font.to_str().unwrap(), "ab\nba").unwrap();
        assert_eq!(fitted.set.glyphs.keys().collect::<String>(), " ab");

        let skip = glyphs_for("scripts", None, Some(Missing::Skip), &chars).unwrap();
        assert_eq!(skip.shown, "embedded glyphs/hershey-scripts.json");
        assert_eq!(skip.left_out, ['ï', '☃']);
        assert!(!skip.set.glyphs.contains_key(&'ï'));
        assert_eq!(skip.keep("naïve ☃!"), "nave !");

        let e = glyphs_for("scripts", None, Some(Missing::Fail), &chars).unwrap_err();
        assert_eq!(
            e.to_string(),
            "embedded glyphs/hershey-scripts.json: no glyph for 'ï' (U+00EF), '☃' (U+2603)"
        );
        let e = glyphs_for("scripts", None, Some(Missing::Fallback), &chars).unwrap_err();
        assert!(matches!(e, Error::NoFallback), "{e}");
        // Nothing missing: no fallback needed, whatever the policy.
        let all = glyphs_for("scripts", None, Some(Missing::Fallback), &chars_of("nave")).unwrap();
        assert!(all.left_out.is_empty());

        // Without a policy, a fallback set is taken when there is one, else nothing.
        assert_eq!(
            glyphs_for("scripts", None, None, &chars).unwrap().left_out,
            ['ï', '☃']
        );
        let borrowed = glyphs_for("scripts", Some("readability"), None, &chars).unwrap();
        assert_eq!(borrowed.left_out, ['☃']);
        assert!(borrowed.set.glyphs.contains_key(&'ï'));
        assert_eq!(borrowed.set.glyphs.len(), skip.set.glyphs.len() + 1);
    }
}
