//! The motor-plan editor of `ductus edit`: a glyph set held in memory, edited one glyph at a
//! time through a small JSON API, and the page that draws it (one self-contained HTML document,
//! embedded, no build step and no network).
//!
//! [`Editor::handle`] answers one request as plain data ([`Request`] → [`Response`]); [`serve`]
//! runs it on a TCP listener, one request at a time, so that two tabs editing at once take turns
//! and the file is only ever written whole ([`crate::files::write_atomic`]). Every answer comes
//! from the library calls the command line makes: [`ductus_plan::glyph_figure`] for the glyph
//! (mean, samples, speed), the [`Job`] of `ductus write` for the preview line (its words kept
//! prepared from one preview to the next, [`ductus_plan::WordCache`], but those of an edited
//! glyph).
//!
//! The API, all JSON but the page and the preview:
//!
//! | request | answer |
//! |---|---|
//! | `GET /` | the page |
//! | `GET /api/set` | the set's name, metrics, characters, and where it saves |
//! | `GET /api/glyph/HEX` | the view of the glyph of code point `HEX` ([`Editor::view`]) |
//! | `POST /api/glyph/HEX` | replaces the glyph by the body (a glyph of the plan format), answers its view |
//! | `POST /api/preview` | `{"text", "neatness", "seed"}`: the line as `ductus write` writes it, plotter SVG |
//! | `POST /api/save` | `{}` or `{"as": "NAME.json"}`: validates the set and writes it |
//!
//! Refused requests get a 4xx status and `{"error": "…"}`, and change nothing.

use std::collections::BTreeMap;
use std::io::Read;
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use ductus_font::{GlyphSource, default_centerline_options, glyph_strokes};
use ductus_plan::measure::PolylineIndex;
use ductus_plan::{
    FigureOptions, GlyphPlan, GlyphSet, Join, LayoutOptions, StrokeFigure, StrokeKind, Variation,
    WordCache, WriteOptions, glyph_figure,
};
use kurbo::{PathEl, Point};
use serde_json::{Value, json};

use crate::{Error, Job, JobOptions, Layout, OutputOptions, Result, Writer};

/// Largest request body, bytes: a glyph of the plan format at its limits of strokes and targets
/// is a few hundred kilobytes.
pub const MAX_BODY_BYTES: usize = 1 << 20;

/// Most characters of the preview line: a line, not a page (the preview is redrawn after every
/// edit).
pub const MAX_PREVIEW_CHARS: usize = 200;

/// Samples of the trajectory distribution drawn per stroke, with the spread `ductus write`
/// gives them at its default neatness.
pub const SAMPLES: usize = 10;

/// The x-height of the preview line, mm.
const PREVIEW_X_HEIGHT: f64 = 8.0;

/// Tolerance of the flattening of source paths, font units.
const FLATTEN_TOLERANCE: f64 = 1.0;

/// The page, embedded in the binary.
const PAGE: &str = include_str!("edit/page.html");

/// One request: its method, its path (without the query) and its body.
#[derive(Clone, Copy, Debug)]
pub struct Request<'a> {
    /// `GET`, `POST`, …
    pub method: &'a str,
    /// The path, e.g. `/api/glyph/61`.
    pub path: &'a str,
    /// The body (empty for a `GET`).
    pub body: &'a [u8],
}

/// The answer to a [`Request`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Response {
    /// HTTP status: 200, or a 4xx for a refused request (500 when the file cannot be written).
    pub status: u16,
    /// Its media type.
    pub content_type: &'static str,
    /// Its body.
    pub body: Vec<u8>,
}

impl Response {
    fn json(status: u16, value: &Value) -> Self {
        Response {
            status,
            content_type: "application/json",
            body: value.to_string().into_bytes(),
        }
    }

    fn refused(status: u16, message: impl std::fmt::Display) -> Self {
        Response::json(status, &json!({ "error": message.to_string() }))
    }
}

/// A glyph set open for editing.
#[derive(Debug)]
pub struct Editor {
    set: GlyphSet,
    /// The set as opened: what the fidelity is measured against when no source is known.
    opened: GlyphSet,
    /// The source's pen strokes per character (font units), when the set was fitted from one.
    strokes: BTreeMap<char, Vec<Vec<Point>>>,
    /// The mean movement of each glyph as opened, solved once when first asked for: the
    /// reference of glyphs without source strokes.
    opened_means: std::cell::RefCell<BTreeMap<char, Vec<Vec<Point>>>>,
    /// The source's paths per character as SVG path data (font units, y up).
    outlines: BTreeMap<char, Vec<String>>,
    /// The name to show for the set.
    shown: String,
    /// Where [`Editor::save`] writes, if anywhere.
    save: Option<PathBuf>,
    /// The preview's prepared words: an edit forgets those of its glyph, so the preview
    /// prepares again only the words that use it.
    words: WordCache,
}

impl Editor {
    /// An editor of `set` (shown as `shown` in the page), fitted from `source` when that is
    /// known (its paths are drawn under each glyph and the fidelity measured against its pen
    /// strokes), saving to `save`.
    pub fn new(
        shown: String,
        set: GlyphSet,
        source: Option<&GlyphSource>,
        save: Option<PathBuf>,
    ) -> Self {
        let mut strokes = BTreeMap::new();
        let mut outlines = BTreeMap::new();
        if let Some(source) = source {
            for c in set.glyphs.keys() {
                let Some(glyph) = source.glyph(*c) else {
                    continue;
                };
                outlines.insert(*c, glyph.paths.iter().map(|p| p.to_svg()).collect());
                // A glyph whose centerlines fail is measured against the set as opened.
                if let Ok(pen) = glyph_strokes(source, glyph, &default_centerline_options()) {
                    let lines = pen.iter().map(|s| flatten(&s.path)).collect();
                    strokes.insert(*c, lines);
                }
            }
        }
        Editor {
            opened: set.clone(),
            set,
            strokes,
            opened_means: Default::default(),
            outlines,
            shown,
            save,
            words: WordCache::new(),
        }
    }

    /// The editor of `spec` as `ductus edit` opens it: an embedded set, a plan file (saved back
    /// to it unless `save` says otherwise) or a font or drawing (fitted, `chars` only when
    /// given; its paths drawn and its pen strokes the fidelity's reference). A font is never the
    /// file saved to ([`Error::IsTheSource`]).
    pub fn open(spec: &str, chars: Option<&[char]>, save: Option<PathBuf>) -> Result<Self> {
        let path = Path::new(spec);
        let is_file = path.extension().is_some() || path.exists();
        let is_plan = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        // Refused before the set is loaded (a font is fitted first).
        if is_file
            && !is_plan
            && let Some(out) = &save
        {
            crate::files::refuse_source([out.as_path()], path)?;
        }
        // A font is read once: fitted, and kept for its paths and pen strokes.
        let (loaded, source) = if is_file && !is_plan {
            let source = crate::glyphs::read_source(path, 0, &[])?;
            (crate::glyphs::fit_read(path, &source, chars)?, Some(source))
        } else {
            (crate::glyphs::load(spec, chars)?, None)
        };
        let save = save.or_else(|| is_plan.then(|| path.to_owned()));
        Ok(Self::new(loaded.shown, loaded.set, source.as_ref(), save))
    }

    /// The set as edited so far.
    pub fn set(&self) -> &GlyphSet {
        &self.set
    }

    /// Answers one request (see the [module](self) for the API).
    pub fn handle(&mut self, request: &Request<'_>) -> Response {
        let route = request.path.trim_end_matches('/');
        match (request.method, route) {
            ("GET", "") => Response {
                status: 200,
                content_type: "text/html; charset=utf-8",
                body: PAGE.as_bytes().to_vec(),
            },
            ("GET", "/api/set") => Response::json(200, &self.summary()),
            (method, path) if path.starts_with("/api/glyph/") => {
                let Some(c) = glyph_char(&path["/api/glyph/".len()..]) else {
                    return Response::refused(404, format!("{path}: not a code point"));
                };
                match method {
                    "GET" => self.answer(self.view(c)),
                    "POST" => {
                        let result = self.edit(c, request.body);
                        self.answer(result)
                    }
                    _ => Response::refused(405, format!("{method} {path}: GET or POST")),
                }
            }
            ("POST", "/api/preview") => match self.preview_request(request.body) {
                Ok(svg) => Response {
                    status: 200,
                    content_type: "image/svg+xml",
                    body: svg,
                },
                Err(e) => Response::refused(400, e),
            },
            ("POST", "/api/save") => self.save_request(request.body),
            (_, "/api/set" | "/api/preview" | "/api/save") => Response::refused(
                405,
                format!("{} {}: not allowed", request.method, request.path),
            ),
            _ => Response::refused(404, format!("{}: no such page", request.path)),
        }
    }

    /// The status of a result: 404 for a glyph the set lacks, 400 for anything else refused.
    fn answer(&self, result: Result<Value>) -> Response {
        match result {
            Ok(value) => Response::json(200, &value),
            Err(e @ Error::MissingGlyphs { .. }) => Response::refused(404, e),
            Err(e) => Response::refused(400, e),
        }
    }

    /// The set's name, metrics and characters (in order), and the file it saves to.
    fn summary(&self) -> Value {
        let chars: Vec<String> = self.set.glyphs.keys().map(|c| c.to_string()).collect();
        let m = &self.set.metrics;
        json!({
            "name": self.set.name,
            "shown": self.shown,
            "units_per_em": self.set.units_per_em,
            "ascender": m.ascender,
            "descender": m.descender,
            "x_height": m.x_height,
            "chars": chars,
            "neatness": ductus_plan::DEFAULT_NEATNESS,
            "save": self.save.as_ref().map(|p| p.display().to_string()),
        })
    }

    /// The view of the glyph of `c` as edited: the plan itself, per stroke the targets with
    /// their times, the mean movement, [`SAMPLES`] samples and the speed profile, the reference
    /// it is measured against (the source's pen strokes, or the glyph as opened), the source's
    /// paths, the fidelity (symmetric Hausdorff distance to the reference, % em) and the count
    /// of targets.
    pub fn view(&self, c: char) -> Result<Value> {
        let glyph = self.glyph(c)?;
        let options = FigureOptions {
            join: Join::Never,
            letter_spacing: 0.0,
            samples: SAMPLES,
            variability: Variation::default().sampling,
            seed: 0,
        };
        let strokes = glyph_figure(&self.set, c, glyph, 0, &options)?;
        let (reference, kind) = match self.strokes.get(&c) {
            Some(lines) => (lines.clone(), "source"),
            None => {
                let known = self.opened_means.borrow().get(&c).cloned();
                let lines = match known {
                    Some(lines) => lines,
                    None => {
                        let opened = self.opened.glyphs.get(&c).unwrap_or(glyph);
                        let options = FigureOptions {
                            samples: 0,
                            ..options
                        };
                        let figure = glyph_figure(&self.opened, c, opened, 0, &options)?;
                        let lines = means(&figure);
                        self.opened_means.borrow_mut().insert(c, lines.clone());
                        lines
                    }
                };
                (lines, "opened")
            }
        };
        let fidelity = hausdorff(&means(&strokes), &reference) / self.set.units_per_em * 100.0;
        let points =
            |line: &[Point]| -> Vec<[f64; 2]> { line.iter().map(|p| [p.x, p.y]).collect() };
        Ok(json!({
            "c": c.to_string(),
            "glyph": serde_json::to_value(glyph).map_err(|e| Error::Edit(e.to_string()))?,
            "strokes": strokes.iter().map(stroke_view).collect::<Vec<_>>(),
            "reference": reference.iter().map(|l| points(l)).collect::<Vec<_>>(),
            "reference_kind": kind,
            "outline": self.outlines.get(&c).cloned().unwrap_or_default(),
            "fidelity": fidelity.is_finite().then_some(fidelity),
            "targets": glyph.strokes.iter().map(|s| s.targets.len()).sum::<usize>(),
        }))
    }

    fn glyph(&self, c: char) -> Result<&GlyphPlan> {
        self.set.glyphs.get(&c).ok_or_else(|| Error::MissingGlyphs {
            set: self.shown.clone(),
            chars: vec![c],
        })
    }

    /// Replaces the glyph of `c` by `body` (a glyph of the plan format, as [`Editor::view`]
    /// gives it) once it is valid and solves, and answers its view; a refused glyph changes
    /// nothing.
    pub fn edit(&mut self, c: char, body: &[u8]) -> Result<Value> {
        self.glyph(c)?;
        let glyph: GlyphPlan =
            serde_json::from_slice(body).map_err(|e| Error::Edit(format!("the glyph: {e}")))?;
        glyph.validate(&format!("glyphs.{c}"), &self.set.dynamics)?;
        let before = self.set.glyphs.insert(c, glyph);
        let view = self.view(c);
        match (&view, before) {
            (Err(_), Some(before)) => {
                self.set.glyphs.insert(c, before);
            }
            _ => self.words.forget(c),
        }
        view
    }

    /// The line `text` written with the set as edited, as `ductus write` writes it (plotter
    /// SVG, one variant, joins as the set's script asks, the variability of `neatness`): the
    /// same bytes. Words prepared for an earlier preview are taken again unless an edit
    /// changed one of their glyphs.
    pub fn preview(&self, text: &str, neatness: f64, seed: u64) -> Result<Vec<u8>> {
        crate::text::check_short(text, MAX_PREVIEW_CHARS)?;
        let missing = self.set.missing(&text.replace(char::is_whitespace, ""));
        if !missing.is_empty() {
            let set = self.shown.clone();
            return Err(Error::MissingGlyphs {
                set,
                chars: missing,
            });
        }
        let options = LayoutOptions {
            size: ductus_plan::Size::XHeight(PREVIEW_X_HEIGHT),
            ..LayoutOptions::default()
        };
        let layout = Layout::new(&self.set, options)?;
        let options = WriteOptions {
            join: Join::Auto,
            variation: Variation::from_neatness(neatness)?,
            seed,
            tempo: 1.0,
        };
        let writer = Writer::new(layout, options)?.with_cache(&self.words);
        let description = crate::description(&self.set.name, seed, Some(neatness));
        let options = JobOptions {
            description: Some(description),
            output: OutputOptions::default(),
            ..JobOptions::default()
        };
        Job::new(&writer, text, options)?.write_document(Vec::new())
    }

    fn preview_request(&self, body: &[u8]) -> Result<Vec<u8>> {
        let request: Value = serde_json::from_slice(body)
            .map_err(|e| Error::Edit(format!("the preview request: {e}")))?;
        let text = request["text"]
            .as_str()
            .ok_or_else(|| Error::Edit("the preview request has no \"text\"".into()))?;
        let neatness = match &request["neatness"] {
            Value::Null => ductus_plan::DEFAULT_NEATNESS,
            v => v
                .as_f64()
                .ok_or_else(|| Error::Edit("\"neatness\" is not a number".into()))?,
        };
        let seed = match &request["seed"] {
            Value::Null => 1,
            v => v
                .as_u64()
                .ok_or_else(|| Error::Edit("\"seed\" is not a whole number ≥ 0".into()))?,
        };
        self.preview(text, neatness, seed)
    }

    /// Validates the set as edited and writes it, atomically: to the editor's file, or with `as`
    /// to the file of that name in the same folder (a plain name ending in `.json`, not hidden).
    /// Returns the file written.
    pub fn save(&self, name: Option<&str>) -> Result<PathBuf> {
        let Some(path) = &self.save else {
            return Err(Error::NoSavePath);
        };
        let path = match name {
            None => path.clone(),
            Some(name) => {
                let plain = !name.is_empty()
                    && !name.starts_with('.')
                    && name.ends_with(".json")
                    && Path::new(name).file_name() == Some(name.as_ref())
                    && !name.contains(['/', '\\', '\0']);
                if !plain {
                    return Err(Error::Edit(format!(
                        "save as \"{name}\": give a plain file name ending in .json, saved \
                         beside {}",
                        path.display()
                    )));
                }
                path.with_file_name(name)
            }
        };
        self.set.validate()?;
        crate::files::write_atomic(&path, self.set.to_json().as_bytes())?;
        Ok(path)
    }

    fn save_request(&self, body: &[u8]) -> Response {
        let request: Value = match serde_json::from_slice(body) {
            Ok(v @ Value::Object(_)) => v,
            Ok(_) => return Response::refused(400, "the save request is not a JSON object"),
            Err(e) => return Response::refused(400, format!("the save request: {e}")),
        };
        let name = match &request["as"] {
            Value::Null => None,
            Value::String(s) => Some(s.as_str()),
            _ => return Response::refused(400, "\"as\" is not a file name"),
        };
        match self.save(name) {
            Ok(path) => Response::json(200, &json!({ "saved": path.display().to_string() })),
            Err(e @ Error::NoSavePath) => Response::refused(409, e),
            Err(e @ (Error::File { .. } | Error::Write(_))) => Response::refused(500, e),
            Err(e) => Response::refused(400, e),
        }
    }
}

/// The character of a code point in hexadecimal (`61` for `a`).
fn glyph_char(hex: &str) -> Option<char> {
    if hex.is_empty() || hex.len() > 6 {
        return None;
    }
    char::from_u32(u32::from_str_radix(hex, 16).ok()?)
}

/// One stroke of a view: its kind, targets, mean, samples and speed profile (font units, s).
fn stroke_view(stroke: &StrokeFigure) -> Value {
    let targets: Vec<Value> = stroke
        .targets
        .iter()
        .map(|t| json!({ "mean": t.mean, "covariance": t.covariance, "start": t.start, "end": t.end }))
        .collect();
    let samples: Vec<&Vec<[f64; 2]>> = stroke.samples.iter().map(|s| &s.positions).collect();
    json!({
        "kind": if stroke.kind == StrokeKind::Delayed { "delayed" } else { "main" },
        "dt": stroke.dt,
        "targets": targets,
        "mean": stroke.mean.positions,
        "speeds": stroke.mean.speeds,
        "samples": samples,
    })
}

/// The mean movement of every stroke, as points.
fn means(strokes: &[StrokeFigure]) -> Vec<Vec<Point>> {
    strokes
        .iter()
        .map(|s| {
            s.mean
                .positions
                .iter()
                .map(|p| Point::new(p[0], p[1]))
                .collect()
        })
        .collect()
}

/// The symmetric Hausdorff distance between two sets of polylines (every vertex of each to the
/// nearest polyline of the other); infinite when either is empty.
fn hausdorff(a: &[Vec<Point>], b: &[Vec<Point>]) -> f64 {
    let directed = |from: &[Vec<Point>], to: &[Vec<Point>]| -> f64 {
        let indices: Vec<PolylineIndex> = to.iter().map(|l| PolylineIndex::new(l)).collect();
        let mut worst: f64 = if from.iter().all(Vec::is_empty) {
            f64::INFINITY
        } else {
            0.0
        };
        for p in from.iter().flatten() {
            let d = indices
                .iter()
                .map(|i| i.distance(*p))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
        worst
    };
    directed(a, b).max(directed(b, a))
}

/// A path flattened to one polyline per subpath, joined (pen strokes have one).
fn flatten(path: &kurbo::BezPath) -> Vec<Point> {
    let mut out = Vec::new();
    kurbo::flatten(path, FLATTEN_TOLERANCE, |el| match el {
        PathEl::MoveTo(p) | PathEl::LineTo(p) => out.push(p),
        PathEl::ClosePath => {
            if let Some(&first) = out.first() {
                out.push(first);
            }
        }
        _ => {}
    });
    out
}

/// How often [`serve`] looks at its stop flag while no request comes.
const POLL: Duration = Duration::from_millis(100);

/// Serves `editor` on `listener` until `stop` is raised: one request at a time, each body at
/// most [`MAX_BODY_BYTES`]. Requests whose `Host` is not the listener's own address (a page of
/// another site that found the port, DNS rebinding) or whose `Origin` is another site's are
/// refused with 403.
pub fn serve(listener: TcpListener, editor: &mut Editor, stop: &AtomicBool) -> Result<()> {
    let port = listener.local_addr().map_err(Error::Write)?.port();
    // tiny_http sends an answer's head and its body as two writes: with Nagle's algorithm the
    // body then waits for the browser's delayed acknowledgement of the head, 40 ms on Linux, on
    // every request of a kept-alive connection after its first. Accepted sockets inherit this.
    socket2::SockRef::from(&listener)
        .set_tcp_nodelay(true)
        .map_err(Error::Write)?;
    let server = tiny_http::Server::from_listener(listener, None)
        .map_err(|e| Error::Edit(format!("cannot serve: {e}")))?;
    let hosts = [format!("127.0.0.1:{port}"), format!("localhost:{port}")];
    while !stop.load(Ordering::Relaxed) {
        let mut request = match server.recv_timeout(POLL) {
            Ok(Some(request)) => request,
            Ok(None) => continue,
            Err(e) => return Err(Error::Write(e)),
        };
        let header = |name: &'static str| {
            request
                .headers()
                .iter()
                .find(|h| h.field.equiv(name))
                .map(|h| h.value.as_str().to_owned())
        };
        let host_ok = header("Host").is_some_and(|h| hosts.contains(&h));
        let origin_ok =
            header("Origin").is_none_or(|o| hosts.iter().any(|h| o == format!("http://{h}")));
        let response = if !(host_ok && origin_ok) {
            Response::refused(403, "requests come from the editor's own page only")
        } else if request.body_length().is_some_and(|n| n > MAX_BODY_BYTES) {
            Response::refused(413, format!("a body over {MAX_BODY_BYTES} bytes"))
        } else {
            let mut body = Vec::new();
            let read = request
                .as_reader()
                .take(MAX_BODY_BYTES as u64 + 1)
                .read_to_end(&mut body);
            if read.is_err() {
                Response::refused(400, "the body could not be read")
            } else if body.len() > MAX_BODY_BYTES {
                Response::refused(413, format!("a body over {MAX_BODY_BYTES} bytes"))
            } else {
                let url = request.url().to_owned();
                let path = url.split(['?', '#']).next().unwrap_or("");
                let method = request.method().as_str().to_owned();
                editor.handle(&Request {
                    method: &method,
                    path,
                    body: &body,
                })
            }
        };
        // Every answer is whole and sized (`Content-Length`), never chunked.
        let mut answer = tiny_http::Response::from_data(response.body)
            .with_status_code(response.status)
            .with_chunked_threshold(usize::MAX);
        let headers = [
            ("Content-Type", response.content_type),
            ("Cache-Control", "no-store"),
        ];
        for (name, value) in headers {
            if let Ok(h) = tiny_http::Header::from_bytes(name, value) {
                answer = answer.with_header(h);
            }
        }
        // A client that went away gets no answer; the editor carries on.
        let _ = request.respond(answer);
    }
    Ok(())
}

#[cfg(test)]
mod tests;
