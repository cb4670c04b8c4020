//! The JSON form of a [`GlyphSet`]: reading with strict validation, writing.

use crate::model::{Dynamics, GlyphPlan, GlyphSet, Metrics, StrokePlan, Target};
use crate::{Error, FORMAT, Result, VERSION};

/// Most glyphs in one set (a full Unicode plane has 65 536 code points).
pub const MAX_GLYPHS: usize = 65_536;

/// Most strokes in one glyph: the most complex CJK characters have about 60.
pub const MAX_STROKES_PER_GLYPH: usize = 256;

/// Most targets in one stroke: a fitted stroke has tens; a thousand is far beyond any letter.
pub const MAX_TARGETS_PER_STROKE: usize = 1024;

/// Longest target duration, seconds: no sub-movement of handwriting lasts a minute.
pub const MAX_TARGET_DURATION: f64 = 60.0;

/// Largest `units_per_em` (fonts use 1000–16 384).
pub const MAX_UNITS_PER_EM: f64 = 1e6;

/// Largest time step, seconds (a pen sampled slower than 10 Hz is not a pen).
pub const MAX_DT: f64 = 0.1;

impl GlyphSet {
    /// Reads and validates a glyph set from JSON text.
    ///
    /// Unknown fields, wrong types, NaN, non-positive durations, non-positive-definite
    /// covariances, a foreign `format` or a newer `version` are errors naming the JSON path. A
    /// version 1 set is upgraded to [`VERSION`] (see there).
    pub fn from_json(text: &str) -> Result<Self> {
        let mut de = serde_json::Deserializer::from_str(text);
        let set: GlyphSet = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            Error::Json {
                path,
                reason: e.into_inner().to_string(),
            }
        })?;
        de.end().map_err(|e| Error::Json {
            path: ".".into(),
            reason: e.to_string(),
        })?;
        let mut set = set;
        set.validate()?;
        if set.version == 1 {
            set.upgrade();
        }
        Ok(set)
    }

    /// A version 1 set as version 2: each stroke's entry point moves to its first mean, where
    /// version 1 started the pen, and its last target's duration loses the
    /// [`crate::SETTLE_TIME`] version 2 adds (down to one time step), so that every movement
    /// stays the same.
    fn upgrade(&mut self) {
        let dt = self.dynamics.dt;
        for glyph in self.glyphs.values_mut() {
            for stroke in &mut glyph.strokes {
                if let Some(first) = stroke.targets.first() {
                    stroke.entry.point = first.mean;
                }
                if let Some(last) = stroke.targets.last_mut() {
                    last.duration = (last.duration - crate::SETTLE_TIME).max(dt);
                }
            }
        }
        self.version = VERSION;
    }

    /// Writes the set as pretty-printed JSON (keys in a fixed order, so files diff cleanly).
    pub fn to_json(&self) -> String {
        // A GlyphSet has only string keys and finite numbers once validated; serialisation of
        // such a tree cannot fail.
        let mut text = compact_arrays(&serde_json::to_string_pretty(self).unwrap_or_default());
        text.push('\n');
        text
    }

    /// Checks every value; the first problem found is returned with its JSON path.
    pub fn validate(&self) -> Result<()> {
        if self.format != FORMAT {
            return invalid(
                "format",
                format!("expected \"{FORMAT}\", found {:?}", self.format),
            );
        }
        if self.version == 0 || self.version > VERSION {
            return invalid(
                "version",
                format!(
                    "version {} is not supported (this ductus reads 1..={VERSION})",
                    self.version
                ),
            );
        }
        if self.name.trim().is_empty() {
            return invalid("name", "must not be empty".into());
        }
        positive("units_per_em", self.units_per_em)?;
        if self.units_per_em > MAX_UNITS_PER_EM {
            return invalid(
                "units_per_em",
                format!("{} exceeds {MAX_UNITS_PER_EM}", self.units_per_em),
            );
        }
        validate_metrics(&self.metrics)?;
        validate_dynamics(&self.dynamics)?;
        at_most("glyphs", self.glyphs.len(), MAX_GLYPHS, "glyphs")?;
        for (c, glyph) in &self.glyphs {
            validate_glyph(&format!("glyphs.{}", json_key(*c)), glyph, &self.dynamics)?;
        }
        Ok(())
    }
}

/// Longest group put on one line.
const COMPACT_WIDTH: usize = 120;

/// Puts small groups on one line: arrays and objects (points, covariances, ellipses, metrics,
/// targets) whose one-line form fits in [`COMPACT_WIDTH`] characters. The file reads as one line
/// per target, not one per number.
fn compact_arrays(pretty: &str) -> String {
    let mut out = String::with_capacity(pretty.len());
    let mut i = 0;
    while i < pretty.len() {
        let rest = &pretty[i..];
        let Some(k) = rest.find(['"', '[', '{']) else {
            out.push_str(rest);
            break;
        };
        out.push_str(&rest[..k]);
        i += k;
        let bytes = pretty.as_bytes();
        if bytes[i] == b'"' {
            let end = string_end(bytes, i);
            out.push_str(&pretty[i..end]);
            i = end;
            continue;
        }
        match group_end(bytes, i, 4 * COMPACT_WIDTH) {
            Some(end) => {
                let line = collapse(&pretty[i..end]);
                if line.len() <= COMPACT_WIDTH {
                    out.push_str(&line);
                    i = end;
                    continue;
                }
                out.push(char::from(bytes[i]));
                i += 1;
            }
            None => {
                out.push(char::from(bytes[i]));
                i += 1;
            }
        }
    }
    out
}

/// The index just past the JSON string starting at `start` (a `"`).
fn string_end(bytes: &[u8], start: usize) -> usize {
    let mut i = start + 1;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// The index just past the group (array or object) starting at `start`, if it ends within
/// `limit` bytes.
fn group_end(bytes: &[u8], start: usize, limit: usize) -> Option<usize> {
    let mut depth = 0usize;
    let mut i = start;
    while i < bytes.len().min(start + limit) {
        match bytes[i] {
            b'"' => {
                i = string_end(bytes, i);
                continue;
            }
            b'[' | b'{' => depth += 1,
            b']' | b'}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i + 1);
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// A pretty-printed group on one line: whitespace outside strings dropped, `, ` and `: ` kept.
fn collapse(group: &str) -> String {
    let bytes = group.as_bytes();
    let mut out = String::with_capacity(group.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                let end = string_end(bytes, i);
                out.push_str(&group[i..end]);
                i = end;
                continue;
            }
            b',' => out.push_str(", "),
            b':' => out.push_str(": "),
            b if b.is_ascii_whitespace() => {}
            _ => {
                // Multi-byte characters only occur inside strings.
                out.push(char::from(bytes[i]));
            }
        }
        i += 1;
    }
    out
}

/// A character as it appears in a path: printable as is, others as a JSON escape.
fn json_key(c: char) -> String {
    if c.is_alphanumeric() {
        c.to_string()
    } else {
        serde_json::to_string(&c.to_string()).unwrap_or_default()
    }
}

fn invalid<T>(path: impl Into<String>, reason: String) -> Result<T> {
    Err(Error::Invalid {
        path: path.into(),
        reason,
    })
}

fn finite(path: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        invalid(path, format!("{v} is not a finite number"))
    }
}

fn positive(path: &str, v: f64) -> Result<()> {
    finite(path, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        invalid(path, format!("must be positive, found {v}"))
    }
}

/// At most `max` of the `things` at `path`, of which there are `count`.
fn at_most(path: &str, count: usize, max: usize, things: &str) -> Result<()> {
    if count > max {
        return invalid(path, format!("{count} {things} exceed {max}"));
    }
    Ok(())
}

fn finite_pair(path: &str, v: [f64; 2]) -> Result<()> {
    finite(&format!("{path}[0]"), v[0])?;
    finite(&format!("{path}[1]"), v[1])
}

fn validate_metrics(m: &Metrics) -> Result<()> {
    finite("metrics.ascender", m.ascender)?;
    finite("metrics.descender", m.descender)?;
    if m.ascender <= m.descender {
        return invalid(
            "metrics",
            format!(
                "ascender {} must lie above descender {}",
                m.ascender, m.descender
            ),
        );
    }
    if let Some(x) = m.x_height {
        positive("metrics.x_height", x)?;
    }
    if let Some(c) = m.cap_height {
        positive("metrics.cap_height", c)?;
    }
    Ok(())
}

fn validate_dynamics(d: &Dynamics) -> Result<()> {
    if !(1..=ductus_mpc::MAX_ORDER).contains(&d.order) {
        return invalid(
            "dynamics.order",
            format!("must be 1..={}, found {}", ductus_mpc::MAX_ORDER, d.order),
        );
    }
    positive("dynamics.dt", d.dt)?;
    if d.dt > MAX_DT {
        return invalid("dynamics.dt", format!("{} s exceeds {MAX_DT} s", d.dt));
    }
    positive("dynamics.max_displacement", d.max_displacement)?;
    positive("dynamics.segment_time", d.segment_time)
}

impl GlyphPlan {
    /// Checks one glyph as [`GlyphSet::validate`] checks each of the set's, under the set's
    /// `dynamics`: errors name the field from `path` on (`glyphs.a` for the set's `a`).
    pub fn validate(&self, path: &str, dynamics: &Dynamics) -> Result<()> {
        validate_glyph(path, self, dynamics)
    }
}

fn validate_glyph(path: &str, glyph: &GlyphPlan, dynamics: &Dynamics) -> Result<()> {
    finite(&format!("{path}.advance"), glyph.advance)?;
    for (c, k) in &glyph.kerning {
        finite(&format!("{path}.kerning.{}", json_key(*c)), *k)?;
    }
    let strokes = glyph.strokes.len();
    at_most(
        &format!("{path}.strokes"),
        strokes,
        MAX_STROKES_PER_GLYPH,
        "strokes",
    )?;
    for (i, stroke) in glyph.strokes.iter().enumerate() {
        validate_stroke(&format!("{path}.strokes[{i}]"), stroke, dynamics)?;
    }
    Ok(())
}

fn validate_stroke(path: &str, stroke: &StrokePlan, dynamics: &Dynamics) -> Result<()> {
    finite_pair(&format!("{path}.entry.point"), stroke.entry.point)?;
    finite_pair(&format!("{path}.entry.tangent"), stroke.entry.tangent)?;
    finite_pair(&format!("{path}.exit.point"), stroke.exit.point)?;
    finite_pair(&format!("{path}.exit.tangent"), stroke.exit.tangent)?;
    if let Some(width) = stroke.width {
        positive(&format!("{path}.width"), width)?;
    }
    if stroke.targets.is_empty() {
        return invalid(
            format!("{path}.targets"),
            "a stroke needs at least one target".into(),
        );
    }
    let targets = stroke.targets.len();
    at_most(
        &format!("{path}.targets"),
        targets,
        MAX_TARGETS_PER_STROKE,
        "targets",
    )?;
    let mut total = 0.0;
    for (i, target) in stroke.targets.iter().enumerate() {
        let path = format!("{path}.targets[{i}]");
        validate_target(&path, target)?;
        let steps = (target.duration / dynamics.dt).round();
        if steps < 1.0 {
            return invalid(
                format!("{path}.duration"),
                format!(
                    "{} s is shorter than one time step ({} s)",
                    target.duration, dynamics.dt
                ),
            );
        }
        total += target.duration;
    }
    let steps = total / dynamics.dt;
    if steps > ductus_mpc::MAX_STEPS as f64 {
        return invalid(
            format!("{path}.targets"),
            format!(
                "{total} s is {steps:.0} steps, beyond {}",
                ductus_mpc::MAX_STEPS
            ),
        );
    }
    Ok(())
}

fn validate_target(path: &str, target: &Target) -> Result<()> {
    finite_pair(&format!("{path}.mean"), target.mean)?;
    positive(&format!("{path}.duration"), target.duration)?;
    if target.duration > MAX_TARGET_DURATION {
        return invalid(
            format!("{path}.duration"),
            format!("{} s exceeds {MAX_TARGET_DURATION} s", target.duration),
        );
    }
    match (&target.ellipse, &target.covariance) {
        (Some(_), Some(_)) => {
            return invalid(
                path,
                "give either `ellipse` or `covariance`, not both".into(),
            );
        }
        (None, None) => return invalid(path, "a target needs `ellipse` or `covariance`".into()),
        (Some(e), None) => {
            finite(&format!("{path}.ellipse.theta"), e.theta)?;
            positive(&format!("{path}.ellipse.a"), e.a)?;
            positive(&format!("{path}.ellipse.b"), e.b)?;
            let ratio = ductus_maths::powi((e.a / e.b).max(e.b / e.a), 2);
            if ratio > MAX_CONDITION {
                return invalid(
                    format!("{path}.ellipse"),
                    format!(
                        "covariance is near singular (axes {} and {}: condition number {ratio:e})",
                        e.a, e.b
                    ),
                );
            }
            // The covariance must be positive definite in floating point too.
            check_spd(&format!("{path}.ellipse"), e.covariance())?;
        }
        (None, Some(c)) => {
            let p = format!("{path}.covariance");
            for (r, row) in c.iter().enumerate() {
                finite_pair(&format!("{p}[{r}]"), *row)?;
            }
            let scale = c[0][0].abs().max(c[1][1].abs()).max(f64::MIN_POSITIVE);
            if (c[0][1] - c[1][0]).abs() > 1e-9 * scale {
                return invalid(p, format!("not symmetric: {} ≠ {}", c[0][1], c[1][0]));
            }
            check_spd(&p, *c)?;
        }
    }
    if let Some(v) = &target.velocity {
        finite_pair(&format!("{path}.velocity.mean"), v.mean)?;
        positive(&format!("{path}.velocity.sd"), v.sd)?;
    }
    Ok(())
}

/// Largest condition number of a covariance: beyond it, its inverse (the precision) carries
/// fewer than four significant digits in double precision.
pub const MAX_CONDITION: f64 = 1e12;

/// Positive definite with a condition number of at most [`MAX_CONDITION`].
fn check_spd(path: &str, c: [[f64; 2]; 2]) -> Result<()> {
    let (a, b, d) = (c[0][0], 0.5 * (c[0][1] + c[1][0]), c[1][1]);
    let mean = 0.5 * (a + d);
    let radius = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let hi = mean + radius;
    // The small eigenvalue from the determinant: no cancellation.
    let lo = (a * d - b * b) / hi;
    if !(lo > 0.0 && lo.is_finite() && hi.is_finite()) {
        return invalid(
            path,
            format!("covariance is not positive definite (eigenvalues {lo:e}, {hi:e})"),
        );
    }
    if hi / lo > MAX_CONDITION {
        return invalid(
            path,
            format!(
                "covariance is near singular (condition number {:e})",
                hi / lo
            ),
        );
    }
    Ok(())
}
