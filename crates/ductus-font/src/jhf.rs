//! Hershey `.jhf` stroke fonts.
//!
//! # The format
//!
//! Each glyph is one record: columns 0–4 hold a glyph number, columns 5–7 the vertex count
//! (including the margin pair), then that many pairs of characters; a coordinate is the byte
//! minus `b'R'`. The first pair is the left and right margin, the pair `" R"` lifts the pen.
//! A long record may continue over several physical lines: the reader reads by the vertex
//! count and takes a following line as a continuation unless it starts like a record (its first
//! eight bytes are all digits or spaces, which no continuation can be: a space is only allowed
//! in the pen-up pair `" R"`).
//!
//! Record k of the file maps to the character U+0020 + k, so the 95 printable ASCII characters
//! come first. The distributed files carry a 96th record (at the place of DEL, a filled block or
//! a circle): records past `~` are checked but not mapped.
//!
//! # Units and orientation
//!
//! Hershey coordinates grow downwards, with the baseline of the "roman simplex" convention at
//! y = 9 and capitals reaching y = −12 (measured on `futural.jhf` and `scripts.jhf`: `H` spans
//! y = −12…9, `x` y = −5…9 in futural and 0…9 in scripts). The reader flips y and moves the
//! baseline to 0 (y' = 9 − y), and shifts x so that the left margin is at x = 0
//! (x' = x − left). One font unit is one Hershey unit; [`UNITS_PER_EM`] is 32, the height of the
//! Hershey glyph cell (coordinates `B`…`b`, −16…16), so futural capitals are 21/32 em tall.
//! The ascender and descender are the top and bottom of the letters A–Z and a–z (all glyphs when
//! the file has no letters), x-height the top of `x`, cap height the top of `H`.
//!
//! ```
//! let jhf = "12345  6JZNFNM RVFVM\n";
//! let font = ductus_font::jhf::read(jhf)?;
//! let quote = font.glyph(' ').expect("record 0 maps to the space");
//! assert_eq!(quote.advance, 16.0);
//! assert_eq!(quote.paths.len(), 2);
//! # Ok::<(), ductus_font::Error>(())
//! ```

use std::collections::BTreeMap;

use kurbo::{BezPath, Point};

use crate::{Error, GlyphSource, MAX_GLYPHS, Metrics, Result, SourceFormat, SourceGlyph};

/// Units per em of the glyph sets this reader returns: the 32-unit Hershey glyph cell.
pub const UNITS_PER_EM: f64 = 32.0;

/// The baseline in Hershey coordinates (y down), mapped to y = 0.
pub const BASELINE: i32 = 9;

/// The character of the first record; record k maps to `FIRST_CHAR + k`.
pub const FIRST_CHAR: char = ' ';

/// The last character mapped: records after `~` (the distributed files have one, at DEL) are
/// checked but not mapped.
pub const LAST_CHAR: char = '~';

/// The byte that encodes coordinate 0.
const ORIGIN: u8 = b'R';

/// Width of the record header: five columns of glyph number, three of vertex count.
const HEADER_LEN: usize = 8;

/// The name of every glyph set read from `.jhf`: the format carries no family name.
const SET_NAME: &str = "Hershey";

/// Reads a Hershey `.jhf` file.
///
/// Errors: [`Error::Jhf`] with the 1-based line where a malformed record starts (non-digit
/// count, a coordinate byte outside `!`…`~`, an unpaired space, fewer vertices than the count,
/// characters after the record, non-ASCII text), [`Error::NoGlyphs`] for a file without
/// records, [`Error::TooLarge`] for more than [`MAX_GLYPHS`] records.
pub fn read(text: &str) -> Result<GlyphSource> {
    let records = records(text)?;
    if records.is_empty() {
        return Err(Error::NoGlyphs {
            reason: "the .jhf file has no glyph records".to_owned(),
        });
    }
    let mut glyphs = BTreeMap::new();
    for (record, c) in records.iter().zip(FIRST_CHAR..=LAST_CHAR) {
        glyphs.insert(c, record.to_glyph());
    }
    let metrics = measure(&glyphs);
    Ok(GlyphSource {
        name: SET_NAME.to_owned(),
        format: SourceFormat::Jhf,
        licence: None,
        metrics,
        glyphs,
        kerning: BTreeMap::new(),
        filled: false,
    })
}

/// One vertex of a record after the margins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Vertex {
    /// A point in Hershey coordinates (y down).
    Point(i32, i32),
    /// Pen up.
    PenUp,
}

/// One glyph record as stored.
#[derive(Clone, Debug)]
struct Record {
    /// The glyph number of columns 0–4, trimmed.
    number: String,
    /// Left margin.
    left: i32,
    /// Right margin.
    right: i32,
    /// The vertices after the margin pair.
    vertices: Vec<Vertex>,
}

/// Splits the file into records, reading each by its vertex count.
fn records(text: &str) -> Result<Vec<Record>> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l)).peekable();
    let mut records = Vec::new();
    while let Some((line_no, line)) = lines.next() {
        check_ascii(line_no, line)?;
        if line.trim().is_empty() {
            continue;
        }
        if records.len() >= MAX_GLYPHS {
            return Err(Error::TooLarge {
                what: "the number of .jhf records".to_owned(),
                limit: MAX_GLYPHS,
            });
        }
        let (number, count) = header(line_no, line)?;
        let err = |reason: String| Error::Jhf {
            line: line_no,
            reason,
        };
        // The header is 8 ASCII bytes, so this slice is on a char boundary.
        let mut data: Vec<u8> = line.as_bytes().get(HEADER_LEN..).unwrap_or(&[]).to_vec();
        let needed = count.saturating_mul(2);
        while data.len() < needed {
            match lines.peek() {
                Some((next_no, next)) if !looks_like_header(next) => {
                    check_ascii(*next_no, next)?;
                    data.extend_from_slice(next.as_bytes());
                    lines.next();
                }
                _ => {
                    return Err(err(format!(
                        "the record declares {count} vertices but holds only {}{}",
                        data.len() / 2,
                        if data.len() % 2 == 1 {
                            " and a half"
                        } else {
                            ""
                        }
                    )));
                }
            }
        }
        let (pairs, rest) = data.split_at(needed);
        if let Some(extra) = rest.iter().position(|b| !b.is_ascii_whitespace()) {
            return Err(err(format!(
                "unexpected characters after the {count} declared vertices (at byte {} of the \
                 record data)",
                needed + extra
            )));
        }
        records.push(parse_record(number, pairs).map_err(err)?);
    }
    Ok(records)
}

/// Rejects non-ASCII lines, so that all later slicing is on byte = char boundaries.
fn check_ascii(line_no: usize, line: &str) -> Result<()> {
    match line.char_indices().find(|(_, c)| !c.is_ascii()) {
        Some((at, c)) => Err(Error::Jhf {
            line: line_no,
            reason: format!("non-ASCII character {c:?} at byte {at}: .jhf files are ASCII"),
        }),
        None => Ok(()),
    }
}

/// Whether a line starts like a record (eight digits or spaces) rather than a continuation.
fn looks_like_header(line: &str) -> bool {
    line.as_bytes()
        .get(..HEADER_LEN)
        .is_some_and(|h| h.iter().all(|b| b.is_ascii_digit() || *b == b' '))
}

/// Reads the glyph number and vertex count of a record's first line.
fn header(line_no: usize, line: &str) -> Result<(String, usize)> {
    let err = |reason: String| Error::Jhf {
        line: line_no,
        reason,
    };
    let bytes = line.as_bytes();
    let (Some(number), Some(count)) = (bytes.get(..5), bytes.get(5..HEADER_LEN)) else {
        return Err(err(format!(
            "a record starts with 5 columns of glyph number and 3 of vertex count; the line has \
             only {} characters",
            bytes.len()
        )));
    };
    let number = std::str::from_utf8(number).unwrap_or_default().trim();
    if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
        return Err(err(format!(
            "columns 1–5 must be a glyph number, found {:?}",
            String::from_utf8_lossy(bytes.get(..5).unwrap_or(&[]))
        )));
    }
    let count_text = std::str::from_utf8(count).unwrap_or_default().trim();
    let count: usize = count_text
        .parse()
        .ok()
        .filter(|_| count_text.bytes().all(|b| b.is_ascii_digit()))
        .ok_or_else(|| {
            err(format!(
                "columns 6–8 must be the vertex count, found {:?}",
                String::from_utf8_lossy(count)
            ))
        })?;
    if count == 0 {
        return Err(err(
            "the vertex count is 0: every record has at least the margin pair".to_owned(),
        ));
    }
    Ok((number.to_owned(), count))
}

/// Decodes one coordinate byte, `!`…`~`.
fn coordinate(byte: u8) -> Option<i32> {
    (b'!'..=b'~')
        .contains(&byte)
        .then(|| i32::from(byte) - i32::from(ORIGIN))
}

/// Decodes the `2 × count` data bytes of a record.
fn parse_record(number: String, pairs: &[u8]) -> std::result::Result<Record, String> {
    let mut chunks = pairs.chunks_exact(2).enumerate();
    let Some((_, &[l, r])) = chunks.next() else {
        return Err("the record has no margin pair".to_owned());
    };
    let bad = |index: usize, pair: &[u8]| {
        format!(
            "vertex {index} {:?} is not a coordinate pair (bytes `!`…`~`) or the pen-up \" R\"",
            String::from_utf8_lossy(pair)
        )
    };
    let (Some(left), Some(right)) = (coordinate(l), coordinate(r)) else {
        return Err(bad(0, &[l, r]));
    };
    if right < left {
        return Err(format!(
            "the right margin {right} lies left of the left margin {left}"
        ));
    }
    let mut vertices = Vec::with_capacity(pairs.len() / 2);
    for (index, pair) in chunks {
        let vertex = match *pair {
            [b' ', b'R'] => Vertex::PenUp,
            [x, y] => match (coordinate(x), coordinate(y)) {
                (Some(x), Some(y)) => Vertex::Point(x, y),
                _ => return Err(bad(index, pair)),
            },
            _ => return Err(bad(index, pair)),
        };
        vertices.push(vertex);
    }
    Ok(Record {
        number,
        left,
        right,
        vertices,
    })
}

impl Record {
    /// The glyph in font units: y up, baseline at 0, left margin at x = 0.
    fn to_glyph(&self) -> SourceGlyph {
        let to_point =
            |x: i32, y: i32| Point::new(f64::from(x - self.left), f64::from(BASELINE - y));
        let mut paths = Vec::new();
        for stroke in self.vertices.split(|v| *v == Vertex::PenUp) {
            let mut points = stroke.iter().filter_map(|v| match v {
                Vertex::Point(x, y) => Some(to_point(*x, *y)),
                Vertex::PenUp => None,
            });
            let Some(first) = points.next() else {
                continue;
            };
            let mut path = BezPath::new();
            path.move_to(first);
            let mut drawn = false;
            for p in points {
                path.line_to(p);
                drawn = true;
            }
            if !drawn {
                // A lone vertex is a dot: keep it as a zero-length line the pen can draw.
                path.line_to(first);
            }
            paths.push(path);
        }
        SourceGlyph {
            name: Some(self.number.clone()),
            advance: f64::from(self.right - self.left),
            paths,
        }
    }
}

/// Vertical extent (bottom, top) of a glyph's vertices, if it has any.
fn extent(glyph: &SourceGlyph) -> Option<(f64, f64)> {
    glyph
        .paths
        .iter()
        .flat_map(|p| p.elements().iter().filter_map(|e| e.end_point()))
        .fold(None, |acc, p| match acc {
            None => Some((p.y, p.y)),
            Some((lo, hi)) => Some((f64::min(lo, p.y), f64::max(hi, p.y))),
        })
}

/// Measures the metrics on the glyphs (see the module documentation).
fn measure(glyphs: &BTreeMap<char, SourceGlyph>) -> Metrics {
    let letters = glyphs
        .iter()
        .filter(|(c, _)| c.is_ascii_alphabetic())
        .filter_map(|(_, g)| extent(g));
    let all = glyphs.values().filter_map(extent);
    let union = |acc: Option<(f64, f64)>, (lo, hi): (f64, f64)| match acc {
        None => Some((lo, hi)),
        Some((a, b)) => Some((a.min(lo), b.max(hi))),
    };
    let (descender, ascender) = letters
        .fold(None, union)
        .or_else(|| all.fold(None, union))
        .unwrap_or((0.0, 0.0));
    let top = |c: char| glyphs.get(&c).and_then(extent).map(|(_, hi)| hi);
    Metrics {
        units_per_em: UNITS_PER_EM,
        ascender,
        descender,
        x_height: top('x'),
        cap_height: top('H'),
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn one_record_per_line_maps_from_space() {
        let font = read("12345  1JZ\n12345  9MWRFRT RRYQZR[SZRY\n").unwrap();
        assert_eq!(font.glyphs.len(), 2);
        let bang = font.glyph('!').unwrap();
        assert_eq!(bang.advance, 10.0);
        assert_eq!(bang.paths.len(), 2);
        // R F (0, -12) with left margin M (-5): x = 5, y = 9 + 12 = 21.
        assert_eq!(
            bang.paths[0].elements()[0].end_point(),
            Some(Point::new(5.0, 21.0))
        );
    }

    #[test]
    fn a_record_continues_on_the_next_line() {
        let font = read("12345  9MWRFRT R\nRYQZR[SZRY\n").unwrap();
        assert_eq!(font.glyphs.len(), 1);
        assert_eq!(font.glyph(' ').unwrap().paths.len(), 2);
    }

    #[test]
    fn a_short_record_followed_by_a_record_is_an_error() {
        let err = read("12345  1JZ\n12345  9MWRFRT R\n12345  1JZ\n").unwrap_err();
        assert!(matches!(err, Error::Jhf { line: 2, .. }), "{err}");
    }

    #[test]
    fn a_lone_vertex_is_a_dot() {
        let font = read("12345  2JZRR\n").unwrap();
        let path = &font.glyph(' ').unwrap().paths[0];
        assert_eq!(path.elements().len(), 2);
    }

    #[test]
    fn bad_inputs_name_the_line() {
        for (text, line) in [
            ("12345  1JZ\n12345 x9MW\n", 2),
            ("12345  2JZ\u{e9}R\n", 1),
            ("12345  2JZ R\n12345  2JZ\tR\n", 2),
            ("12345  1JZ\n\n12345  1JZ extra\n", 3),
            ("12345  0\n", 1),
            ("123\n", 1),
            ("12345  1ZJ\n", 1),
        ] {
            match read(text) {
                Err(Error::Jhf { line: l, .. }) => assert_eq!(l, line, "{text:?}"),
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn empty_is_no_glyphs() {
        assert!(matches!(read(""), Err(Error::NoGlyphs { .. })));
        assert!(matches!(read("\n  \n"), Err(Error::NoGlyphs { .. })));
    }
}
