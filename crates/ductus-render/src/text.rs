//! Numbers and text for the hand-written formats (the plan preview, trajectory rows): the one
//! way of printing each. The streaming writers print integers of the last decimal instead
//! ([`crate::svg`]'s `put_fixed`), which is exact and faster; these take any `f64`.

/// `v` with `decimals` decimals, never `-0.000` (a negative value that rounds to zero prints
/// as zero). Rounds the exact binary value, as `format!` does.
///
/// ```
/// assert_eq!(ductus_render::text::fixed(-0.00001, 4), "0.0000");
/// assert_eq!(ductus_render::text::fixed(2.5, 3), "2.500");
/// assert_eq!(ductus_render::text::fixed(-1.25, 1), "-1.2");
/// ```
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_owned(),
        _ => s,
    }
}

/// `text` escaped for XML character data and attribute values (`&<>"'`); control characters,
/// which XML 1.0 cannot hold, are left out.
///
/// ```
/// assert_eq!(ductus_render::text::escape_xml("a<b & 'c'\u{7}"), "a&lt;b &amp; &apos;c&apos;");
/// ```
pub fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out
}
