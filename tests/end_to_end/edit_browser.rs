//! `ductus edit` in a real browser (headless Chromium driven over the DevTools protocol).
//!
//! The HTTP tests (`edit.rs`) ask the server what a page would ask; here the page itself runs,
//! with real mouse events and typing, so that what a person does reaches the server and comes
//! back drawn: dragging a target's mean moves the drawn mean and the fidelity figure, fast
//! enough to follow the mouse (the median time from a pointer move to the redraw with the
//! server's answer); only that target changes in the plan; the preview line joins each word
//! into one stroke; Save writes the set with that one number pair changed; Ctrl-C stops the
//! server cleanly.
//!
//! The DevTools client is the few lines below over a WebSocket: the browser's endpoint, one
//! page target attached with `flatten` so that page commands carry its session id.

use std::io::{BufRead, BufReader, Read};
use std::net::TcpStream;
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use tungstenite::{Message, WebSocket};

use crate::edit::Editor;
use crate::{export_set, scratch};

/// How long any wait for the browser or the page may take before the test fails.
const DEADLINE: Duration = Duration::from_secs(20);

/// How often a wait looks again.
const POLL: Duration = Duration::from_millis(25);

/// Headless Chromium in its own process group, killed with all its processes when dropped (a
/// failed assertion leaves no browser behind).
struct Browser {
    child: Child,
    /// The browser's DevTools endpoint, `ws://127.0.0.1:PORT/devtools/browser/ID`.
    endpoint: String,
}

impl Browser {
    /// Starts `chromium` with a window of 1400 × 900 pixels, a fresh profile in `dir`, and
    /// DevTools on a free port, and reads the endpoint it announces on standard error.
    fn start(chromium: &std::path::Path, dir: &std::path::Path) -> Browser {
        let mut child = Command::new(chromium)
            .args(crate::HEADLESS)
            .args(["--window-size=1400,900", "--remote-debugging-port=0"])
            .arg(format!("--user-data-dir={}", dir.join("profile").display()))
            .arg("about:blank")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()
            .expect("start chromium");
        let stderr = child.stderr.take().expect("piped stderr");
        let mut browser = Browser {
            child,
            endpoint: String::new(),
        };
        let line = first_line(
            stderr,
            "DevTools listening on ",
            "chromium's DevTools endpoint",
        );
        browser.endpoint = line["DevTools listening on ".len()..].trim().to_owned();
        browser
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        // The whole group: the browser's renderer and helper processes too.
        let group = format!("-{}", self.child.id());
        let _ = Command::new("kill").args(["-KILL", "--", &group]).status();
        let _ = self.child.wait();
    }
}

/// The first line of `stream` that starts with `start` (read on a thread that then drains the
/// rest, so that the child never blocks on a full pipe); fails after [`DEADLINE`] with what
/// came before it.
fn first_line(stream: impl Read + Send + 'static, start: &str, what: &str) -> String {
    let (send, lines) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stream).lines().map_while(Result::ok) {
            let _ = send.send(line);
        }
    });
    let begun = Instant::now();
    let mut before = Vec::new();
    while let Some(left) = DEADLINE.checked_sub(begun.elapsed()) {
        match lines.recv_timeout(left) {
            Ok(line) if line.starts_with(start) => return line,
            Ok(line) => before.push(line),
            Err(_) => break,
        }
    }
    panic!(
        "no {what} within {DEADLINE:?}; it said: {}",
        before.join("\n")
    );
}

/// A DevTools protocol connection: commands to the browser, or to the page once attached.
struct Cdp {
    socket: WebSocket<TcpStream>,
    id: u64,
    /// The page's session, once attached: page commands carry it.
    session: Option<String>,
}

impl Cdp {
    /// Connects to the browser's endpoint, opens `url` in a new page and attaches to it.
    fn open(endpoint: &str, url: &str) -> Cdp {
        let address = endpoint
            .strip_prefix("ws://")
            .and_then(|rest| rest.split('/').next())
            .unwrap_or_else(|| panic!("not a ws:// endpoint: {endpoint}"));
        let stream = TcpStream::connect(address).expect("connect to chromium's DevTools");
        stream.set_read_timeout(Some(DEADLINE)).unwrap();
        let (socket, _) = tungstenite::client(endpoint, stream)
            .unwrap_or_else(|e| panic!("the DevTools WebSocket handshake: {e}"));
        let mut cdp = Cdp {
            socket,
            id: 0,
            session: None,
        };
        let target = cdp.call("Target.createTarget", json!({ "url": url }))["targetId"].clone();
        let attached = cdp.call(
            "Target.attachToTarget",
            json!({ "targetId": target, "flatten": true }),
        );
        cdp.session = attached["sessionId"].as_str().map(str::to_owned);
        assert!(cdp.session.is_some(), "no session: {attached}");
        cdp
    }

    /// Sends `method` with `params` and waits for its answer (events in between are skipped):
    /// its `result`, or its `error`.
    fn try_call(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        self.id += 1;
        let mut command = json!({ "id": self.id, "method": method, "params": params });
        if let Some(session) = &self.session {
            command["sessionId"] = json!(session);
        }
        self.socket
            .send(Message::text(command.to_string()))
            .unwrap_or_else(|e| panic!("{method}: {e}"));
        loop {
            let message = self
                .socket
                .read()
                .unwrap_or_else(|e| panic!("{method}: no answer from chromium: {e}"));
            let Message::Text(text) = message else {
                continue;
            };
            let answer: Value = serde_json::from_str(&text).expect("DevTools messages are JSON");
            if answer["id"] != json!(self.id) {
                continue;
            }
            return match answer.get("error") {
                Some(error) => Err(error.clone()),
                None => Ok(answer["result"].clone()),
            };
        }
    }

    /// [`Cdp::try_call`] that fails the test on a protocol error.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.try_call(method, params)
            .unwrap_or_else(|e| panic!("{method}: {e}"))
    }

    /// The value of a JavaScript expression in the page (promises awaited), or what went wrong.
    fn eval(&mut self, expression: &str) -> Result<Value, String> {
        let params =
            json!({ "expression": expression, "returnByValue": true, "awaitPromise": true });
        let result = self
            .try_call("Runtime.evaluate", params)
            .map_err(|e| e.to_string())?;
        match result.get("exceptionDetails") {
            Some(e) => Err(e.to_string()),
            None => Ok(result["result"]["value"].clone()),
        }
    }

    /// [`Cdp::eval`] that fails the test when the expression throws.
    fn value(&mut self, expression: &str) -> Value {
        self.eval(expression)
            .unwrap_or_else(|e| panic!("{expression}: {e}"))
    }

    /// Waits until `condition` is true in the page; fails after [`DEADLINE`] saying `what` and
    /// the page's status line.
    fn wait(&mut self, what: &str, condition: &str) {
        let begun = Instant::now();
        while self.eval(condition) != Ok(Value::Bool(true)) {
            if begun.elapsed() > DEADLINE {
                let status = self.eval("document.getElementById('status').textContent");
                panic!("{what}: not within {DEADLINE:?}; the page's status: {status:?}");
            }
            std::thread::sleep(POLL);
        }
    }

    /// Waits until the page has no edit in flight or waiting, then lets it settle.
    fn wait_idle(&mut self) {
        let idle = "!window.ductus.inFlight && !window.ductus.pending";
        self.wait("the edits answered", idle);
        std::thread::sleep(Duration::from_millis(100));
        self.wait("the edits answered", idle);
    }

    /// The centre of the element `selector` in the window's pixels, checked to be what a
    /// click there hits (nothing drawn over it).
    fn centre(&mut self, selector: &str) -> [f64; 2] {
        let expression = format!(
            "(() => {{ const e = document.querySelector({s}); if (!e) return null; \
             const r = e.getBoundingClientRect(), x = r.x + r.width / 2, y = r.y + r.height / 2; \
             return [x, y, document.elementFromPoint(x, y) === e]; }})()",
            s = json!(selector)
        );
        let found = self.value(&expression);
        assert!(found.is_array(), "no {selector} in the page");
        assert_eq!(
            found[2], true,
            "{selector} is covered by another element at its centre"
        );
        [found[0].as_f64().unwrap(), found[1].as_f64().unwrap()]
    }

    /// One mouse event at `at` with the left button (`pressed`: held down during it).
    fn mouse(&mut self, kind: &str, at: [f64; 2], pressed: bool) {
        let params = json!({
            "type": kind, "x": at[0], "y": at[1], "button": "left",
            "buttons": u8::from(pressed), "clickCount": 1,
        });
        self.call("Input.dispatchMouseEvent", params);
    }

    /// A left click on the centre of `selector`.
    fn click(&mut self, selector: &str) {
        let at = self.centre(selector);
        self.mouse("mouseMoved", at, false);
        self.mouse("mousePressed", at, true);
        self.mouse("mouseReleased", at, false);
    }
}

/// The JSON paths at which `a` and `b` differ (`glyphs.a.strokes[0].targets[2].mean[0]`):
/// objects key by key, arrays of one length element by element, anything else whole.
fn differences(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys = x.keys().chain(y.keys().filter(|k| !x.contains_key(*k)));
            for key in keys {
                let inner = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                match (x.get(key), y.get(key)) {
                    (Some(u), Some(v)) => differences(u, v, &inner, out),
                    _ => out.push(inner),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                differences(u, v, &format!("{path}[{i}]"), out);
            }
        }
        _ if a != b => out.push(path.to_owned()),
        _ => {}
    }
}

/// Asserts that `a` and `b` differ at `mean[0]`, and at most also at `mean[1]`, under `mean`.
fn only_the_mean_differs(a: &Value, b: &Value, mean: &str, what: &str) {
    let mut found = Vec::new();
    differences(a, b, "", &mut found);
    let (x, y) = (format!("{mean}[0]"), format!("{mean}[1]"));
    assert!(
        found.first() == Some(&x) && found.iter().skip(1).all(|p| *p == y) && found.len() <= 2,
        "{what}: expected {mean} alone to change, found {found:?}"
    );
}

/// The middle of some numbers (the mean of the two middle ones for an even count).
fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    (sorted[(n - 1) / 2] + sorted[n / 2]) / 2.0
}

/// Dragging target 2's mean in glyph "a" with the mouse moves the drawn mean and the fidelity,
/// each pointer move answered and redrawn within 50 ms (median); the preview joins each word;
/// Save writes exactly that target's new mean; Ctrl-C ends the editor with status 0.
#[test]
fn a_dragged_target_is_drawn_previewed_and_saved() {
    let Some(chromium) = crate::chromium("the browser test of ductus edit") else {
        return;
    };
    let dir = scratch("edit-browser");
    export_set(&dir, "scripts", "scripts.json");
    let exported: Value =
        serde_json::from_slice(&std::fs::read(dir.join("scripts.json")).unwrap()).unwrap();
    // The words of the preview, each one pen-down stroke as `ductus write` writes them.
    let words = "hello summer";
    crate::write::ok(&[words, "-g", "scripts.json", "-o", "words.svg"], &dir);
    let written = std::fs::read_to_string(dir.join("words.svg")).unwrap();
    assert_eq!(
        crate::write::layers(&written).0,
        [("variant 1".to_owned(), 2)]
    );

    // 1. The editor, and the page in Chromium.
    let editor = Editor::start(&dir, &["scripts.json"]);
    let browser = Browser::start(&chromium, &dir);
    let mut page = Cdp::open(&browser.endpoint, &format!("http://{}/", editor.host));
    page.wait("the page ready", "!!(window.ductus && window.ductus.ready)");
    assert_eq!(page.value("window.ductus.c"), "a");

    // 2. Glyph "a" as opened, then target 2's mean dragged 40 px to the right in 10 moves 8 ms
    // apart (a mouse reporting at about 120 Hz).
    let drawn = "({ points: document.getElementById('mean-0').getAttribute('points'), \
                 fidelity: document.getElementById('fidelity').textContent, \
                 glyph: window.ductus.glyph })";
    let before = page.value(drawn);
    assert_eq!(before["fidelity"], "0.00", "an unedited glyph");
    let handle = r#"circle.handle.mean[data-stroke="0"][data-target="2"]"#;
    // The redraw time is measured over a drag; on a machine busy with other tests a drag may be
    // slow by chance, so up to three drags are made and the best median counts: an editor that
    // is slow misses the target in all three.
    let mut best: Option<(f64, usize)> = None;
    for _ in 0..3 {
        page.value("window.ductus.timings = []");
        let [x, y] = page.centre(handle);
        page.mouse("mouseMoved", [x, y], false);
        page.mouse("mousePressed", [x, y], true);
        for step in 1..=10 {
            page.mouse("mouseMoved", [x + 4.0 * f64::from(step), y], true);
            std::thread::sleep(Duration::from_millis(8));
        }
        page.mouse("mouseReleased", [x + 40.0, y], false);
        page.wait_idle();
        let timings: Vec<f64> = page
            .value("window.ductus.timings")
            .as_array()
            .expect("timings")
            .iter()
            .filter_map(Value::as_f64)
            .collect();
        assert!(
            timings.len() >= 3,
            "{} redraws in a drag of 10 moves",
            timings.len()
        );
        let middle = median(&timings);
        eprintln!(
            "edit_browser: {} redraws, median {middle:.1} ms from pointer move to redraw",
            timings.len()
        );
        if best.is_none_or(|(b, _)| middle < b) {
            best = Some((middle, timings.len()));
        }
        if middle <= 50.0 {
            break;
        }
    }

    // 3. The mean redrawn, the fidelity measured, the redraws timed, one target changed.
    let after = page.value(drawn);
    assert_ne!(
        after["points"], before["points"],
        "the drawn mean did not move"
    );
    let fidelity: f64 = after["fidelity"]
        .as_str()
        .and_then(|f| f.parse().ok())
        .unwrap_or_else(|| panic!("fidelity {}", after["fidelity"]));
    assert!(
        fidelity > 0.0 && fidelity < 20.0,
        "fidelity {fidelity} % em"
    );
    // (A server that writes an answer's head and body apart without TCP_NODELAY waits for the
    // browser's delayed acknowledgement, 40 ms, on every request after a connection's first.)
    let (middle, count) = best.expect("a drag");
    assert!(
        middle <= 50.0,
        "best median {middle:.1} ms from move to redraw over three drags ({count} redraws)"
    );
    let mean = "strokes[0].targets[2].mean";
    only_the_mean_differs(&before["glyph"], &after["glyph"], mean, "the page's plan");
    let moved = |v: &Value| {
        v["glyph"]["strokes"][0]["targets"][2]["mean"][0]
            .as_f64()
            .unwrap()
    };
    assert!(moved(&after) > moved(&before), "the mean went left");

    // 4. The preview line typed over the old one: one stroke per word.
    page.value("(() => { const t = document.getElementById('text'); t.focus(); t.select(); })()");
    page.call("Input.insertText", json!({ "text": words }));
    page.wait(
        "the preview of the typed text",
        &format!(
            "window.ductus.previewReady && window.ductus.previewSvg.includes({})",
            json!(format!("<title>{words}</title>"))
        ),
    );
    let preview = page.value("window.ductus.previewSvg");
    let layers = crate::write::layers(preview.as_str().unwrap()).0;
    assert_eq!(
        layers,
        [("variant 1".to_owned(), 2)],
        "paths of \"{words}\""
    );

    // 5. Save, clicked: the file has that one target's new mean and loads.
    page.click("#save");
    page.wait(
        "the save",
        "document.getElementById('status').textContent.startsWith('saved')",
    );
    let saved: Value =
        serde_json::from_slice(&std::fs::read(dir.join("scripts.json")).unwrap()).unwrap();
    let mean = format!("glyphs.a.{mean}");
    only_the_mean_differs(&exported, &saved, &mean, "the saved file");
    crate::write::ok(&["-g", "scripts.json", "a", "-o", "out.svg"], &dir);

    // 6. Ctrl-C: the editor stops with status 0.
    drop(page);
    drop(browser);
    editor.interrupt();
}
