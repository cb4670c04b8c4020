//! Fixed-point numbers, as the writers print coordinates and times: points rounded to integers in
//! units of the last decimal ([`push_rounded`]), each written with exactly `precision` decimals
//! and no floating-point formatting ([`put_fixed`], [`push_fixed`]), and polylines of them as
//! path data ([`push_polyline`]).

/// Longest number [`put_fixed`] writes: a sign, the 19 digits of an `i64` and a point.
pub(crate) const MAX_NUMBER_LEN: usize = 21;

/// Appends `points` (mm, checked) rounded to units of the last decimal (`scale` is
/// `10^precision`) to `fixed`, leaving out each that rounds to the one before.
pub(crate) fn push_rounded(
    fixed: &mut Vec<[i64; 2]>,
    points: impl IntoIterator<Item = [f64; 2]>,
    scale: f64,
) {
    for [x, y] in points {
        // Exact: |x| · scale ≤ 10¹¹ < 2⁵³ (MAX_COORDINATE, MAX_PRECISION).
        let q = [
            (x * scale).round_ties_even() as i64,
            (y * scale).round_ties_even() as i64,
        ];
        if fixed.last() != Some(&q) {
            fixed.push(q);
        }
    }
}

/// Appends the path data of a polyline in units of the last decimal: `M x,y L x,y …`, or
/// `M x,y l 0,0` for a single point (a zero-length segment, which renders as a round dot and
/// makes plotters put the pen down). Returns whether it was a single point; `None`, and nothing
/// appended, for no points.
pub(crate) fn push_polyline(
    line: &mut Vec<u8>,
    fixed: &[[i64; 2]],
    precision: usize,
) -> Option<bool> {
    let (first, rest) = fixed.split_first()?;
    line.extend_from_slice(b"M ");
    push_points(line, std::slice::from_ref(first), precision);
    if rest.is_empty() {
        line.extend_from_slice(b" l ");
        push_points(line, &[[0, 0]], precision);
    } else {
        line.extend_from_slice(b" L ");
        push_points(line, rest, precision);
    }
    Some(rest.is_empty())
}

/// Appends `value / 10^precision` with exactly `precision` decimals ([`put_fixed`]).
pub(crate) fn push_fixed(line: &mut Vec<u8>, value: i64, precision: usize) {
    let start = line.len();
    line.resize(start + MAX_NUMBER_LEN, 0);
    let end = put_fixed(line, start, value, precision);
    line.truncate(end);
}

/// Appends `x,y x,y …`, points in units of the last decimal.
fn push_points(line: &mut Vec<u8>, points: &[[i64; 2]], precision: usize) {
    // Room for the longest pairs (two numbers, the comma, the space before), then cut to what
    // was written: one bounds check per number instead of a copy.
    let start = line.len();
    line.resize(start + points.len() * (2 * MAX_NUMBER_LEN + 2), 0);
    let mut pos = start;
    for (k, &[x, y]) in points.iter().enumerate() {
        if k > 0 {
            line[pos] = b' ';
            pos += 1;
        }
        pos = put_fixed(line, pos, x, precision);
        line[pos] = b',';
        pos = put_fixed(line, pos + 1, y, precision);
    }
    line.truncate(pos);
}

/// Writes `value / 10^precision` with exactly `precision` decimals at `buf[pos..]` (0 has no
/// sign) and returns the position after it. `buf` has room for [`MAX_NUMBER_LEN`] bytes there;
/// `precision` is at most 18 (coordinates use at most [`MAX_PRECISION`](super::MAX_PRECISION),
/// time steps 9).
pub(crate) fn put_fixed(buf: &mut [u8], pos: usize, value: i64, precision: usize) -> usize {
    let mut magnitude = value.unsigned_abs();
    let digits = magnitude
        .checked_ilog10()
        .map_or(1, |log| log as usize + 1)
        .max(precision + 1);
    let len = usize::from(value < 0) + digits + usize::from(precision > 0);
    let text = &mut buf[pos..pos + len];
    // From the last digit back.
    let mut k = len;
    for digit in 0..digits {
        if digit == precision && precision > 0 {
            k -= 1;
            text[k] = b'.';
        }
        k -= 1;
        text[k] = b'0' + (magnitude % 10) as u8;
        magnitude /= 10;
    }
    if value < 0 {
        text[0] = b'-';
    }
    pos + len
}
