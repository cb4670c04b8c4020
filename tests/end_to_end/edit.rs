//! `ductus edit` over real HTTP: the server the binary starts, asked as a browser (or a hostile
//! page) would ask it. Refused requests get a 4xx and leave the server running and the plan file
//! as it was; the preview is byte for byte what `ductus write` writes; two clients editing and
//! saving at once leave a whole, valid file; Ctrl-C ends the server cleanly.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Stdio};
use std::time::Duration;

use crate::{ductus, export_set, scratch, stderr};

/// A running `ductus edit`, killed when dropped (a failed assertion leaves no server behind).
pub(crate) struct Editor {
    child: Child,
    /// `127.0.0.1:PORT`.
    pub(crate) host: String,
}

impl Editor {
    /// Starts `ductus edit ARGS… --port 0` in `dir` and reads the address it prints.
    pub(crate) fn start(dir: &Path, args: &[&str]) -> Editor {
        let mut child = ductus()
            .arg("edit")
            .args(args)
            .args(["--port", "0"])
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start ductus edit");
        let mut line = String::new();
        let stdout = child.stdout.take().expect("piped stdout");
        BufReader::new(stdout).read_line(&mut line).unwrap();
        let host = line
            .split("http://")
            .nth(1)
            .and_then(|rest| rest.split('/').next())
            .unwrap_or_else(|| panic!("no address in {line:?}"))
            .to_owned();
        Editor { child, host }
    }

    /// Sends one request with `headers` (the Host is the server's unless given) and returns
    /// the status and body.
    pub(crate) fn request(
        &self,
        method: &str,
        path: &str,
        headers: &[(&str, &str)],
        body: &[u8],
    ) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(&self.host).expect("connect to the editor");
        stream
            .set_read_timeout(Some(Duration::from_secs(30)))
            .unwrap();
        let mut head = format!("{method} {path} HTTP/1.1\r\nConnection: close\r\n");
        if !headers.iter().any(|(h, _)| h.eq_ignore_ascii_case("host")) {
            head.push_str(&format!("Host: {}\r\n", self.host));
        }
        for (name, value) in headers {
            head.push_str(&format!("{name}: {value}\r\n"));
        }
        if !headers
            .iter()
            .any(|(h, _)| h.eq_ignore_ascii_case("content-length"))
        {
            head.push_str(&format!("Content-Length: {}\r\n", body.len()));
        }
        head.push_str("\r\n");
        stream.write_all(head.as_bytes()).unwrap();
        // A refused body may be cut short by the server: what it answers is what counts.
        let _ = stream.write_all(body);
        let mut answer = Vec::new();
        let _ = stream.read_to_end(&mut answer);
        let split = answer
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .unwrap_or_else(|| panic!("no HTTP answer: {}", String::from_utf8_lossy(&answer)));
        let status_line = String::from_utf8_lossy(&answer[..split]).into_owned();
        let status = status_line
            .split(' ')
            .nth(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no status in {status_line:?}"));
        (status, answer[split + 4..].to_vec())
    }

    pub(crate) fn get(&self, path: &str) -> (u16, Vec<u8>) {
        self.request("GET", path, &[], b"")
    }

    pub(crate) fn post(&self, path: &str, body: &[u8]) -> (u16, Vec<u8>) {
        self.request("POST", path, &[("Content-Type", "application/json")], body)
    }

    /// Ctrl-C: the server stops and exits 0.
    pub(crate) fn interrupt(mut self) {
        let pid = self.child.id().to_string();
        let sent = std::process::Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap();
        assert!(sent.success());
        for _ in 0..100 {
            if let Some(status) = self.child.try_wait().unwrap() {
                assert!(status.success(), "ductus edit exited with {status}");
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!("ductus edit did not stop on SIGINT within 5 s");
    }
}

impl Drop for Editor {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn json(body: &[u8]) -> serde_json::Value {
    serde_json::from_slice(body)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(body)))
}

#[test]
fn hostile_requests_are_refused_and_the_server_carries_on() {
    let dir = scratch("edit-http");
    export_set(&dir, "scripts", "scripts.json");
    let original = std::fs::read(dir.join("scripts.json")).unwrap();
    let editor = Editor::start(&dir, &["scripts.json"]);
    let (status, page) = editor.get("/");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("<title>ductus edit</title>"));
    // No external resource: the page is whole (the only URL it holds is the SVG namespace).
    let page = String::from_utf8(page).unwrap();
    let urls = page.matches("http").count();
    let namespace = page.matches("\"http://www.w3.org/2000/svg\"").count();
    assert_eq!(urls, namespace, "the page loads nothing from the network");

    let big = vec![b' '; 2 << 20];
    let glyph = json(&editor.get("/api/glyph/61").1)["glyph"].to_string();
    // (method, path, headers, body, the status wanted)
    type Case<'a> = (&'a str, &'a str, Vec<(&'a str, &'a str)>, Vec<u8>, u16);
    let cases: Vec<Case<'_>> = vec![
        // Another site's page (DNS rebinding, or a form posted from elsewhere).
        (
            "GET",
            "/api/set",
            vec![("Host", "evil.example:80")],
            vec![],
            403,
        ),
        (
            "POST",
            "/api/save",
            vec![("Origin", "http://evil.example")],
            b"{}".to_vec(),
            403,
        ),
        ("POST", "/api/glyph/61", vec![], big, 413),
        (
            "POST",
            "/api/glyph/61",
            vec![],
            b"{\"advance\": 1".to_vec(),
            400,
        ),
        (
            "POST",
            "/api/glyph/61",
            vec![],
            b"{\"advance\": NaN}".to_vec(),
            400,
        ),
        (
            "POST",
            "/api/glyph/61",
            vec![],
            glyph
                .replacen("\"duration\":", "\"duration\":-", 1)
                .into_bytes(),
            400,
        ),
        ("GET", "/api/glyph/d800", vec![], vec![], 404),
        (
            "POST",
            "/api/glyph/7fff",
            vec![],
            glyph.clone().into_bytes(),
            404,
        ),
        ("GET", "/../../etc/passwd", vec![], vec![], 404),
        ("PUT", "/api/save", vec![], b"{}".to_vec(), 405),
        (
            "POST",
            "/api/save",
            vec![],
            br#"{"as": "../x.json"}"#.to_vec(),
            400,
        ),
        (
            "POST",
            "/api/preview",
            vec![],
            br#"{"text": "a\u0000"}"#.to_vec(),
            400,
        ),
    ];
    for (method, path, headers, body, want) in cases {
        let (status, answer) = editor.request(method, path, &headers, &body);
        assert_eq!(
            status,
            want,
            "{method} {path}: {}",
            String::from_utf8_lossy(&answer)
        );
        let message = json(&answer)["error"].as_str().unwrap_or("").to_owned();
        assert!(!message.is_empty(), "{method} {path}: no message");
    }
    // Still serving, the file untouched, nothing else written.
    assert_eq!(editor.get("/api/set").0, 200);
    assert_eq!(std::fs::read(dir.join("scripts.json")).unwrap(), original);
    assert_eq!(crate::entries(&dir), ["scripts.json"]);
    editor.interrupt();
}

/// The preview is the bytes of `ductus write` with the same text, size, neatness and seed.
#[test]
fn the_preview_is_what_ductus_write_writes() {
    let dir = scratch("edit-preview");
    let editor = Editor::start(&dir, &[]);
    let body = br#"{"text": "Dear Ada, minimum", "neatness": 0.4, "seed": 7}"#;
    let (status, preview) = editor.post("/api/preview", body);
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&preview));
    let out = ductus()
        .args([
            "write",
            "Dear Ada, minimum",
            "--size",
            "8",
            "--neatness",
            "0.4",
        ])
        .args(["--seed", "7", "-o", "line.svg"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(preview, std::fs::read(dir.join("line.svg")).unwrap());
    // Without a plan file there is nowhere to save: a 409 that says how to get one.
    let (status, answer) = editor.post("/api/save", b"{}");
    assert_eq!(status, 409);
    assert!(
        json(&answer)["error"]
            .as_str()
            .unwrap()
            .contains("-o PLAN.json")
    );
    editor.interrupt();
}

/// Two clients editing different glyphs and saving at once: the server takes them in turn, so
/// the file is always one whole, valid set that holds the edits saved.
#[test]
fn two_clients_at_once_leave_a_whole_file() {
    let dir = scratch("edit-two");
    export_set(&dir, "scripts", "scripts.json");
    let editor = Editor::start(&dir, &["scripts.json", "-o", "edited.json"]);
    let edit = |c: &str, dy: f64, rounds: usize| {
        let path = format!("/api/glyph/{c}");
        for round in 0..rounds {
            let mut glyph = json(&editor.get(&path).1)["glyph"].clone();
            let y = glyph["strokes"][0]["targets"][1]["mean"][1]
                .as_f64()
                .unwrap();
            glyph["strokes"][0]["targets"][1]["mean"][1] = serde_json::json!(y + dy);
            let (status, answer) = editor.post(&path, glyph.to_string().as_bytes());
            assert_eq!(status, 200, "{}", String::from_utf8_lossy(&answer));
            if round % 2 == 1 {
                assert_eq!(editor.post("/api/save", b"{}").0, 200);
            }
        }
    };
    std::thread::scope(|s| {
        s.spawn(|| edit("6f", 0.25, 8));
        s.spawn(|| edit("75", -0.25, 8));
    });
    let saved = std::fs::read_to_string(dir.join("edited.json")).unwrap();
    let set = json(saved.as_bytes());
    let exported = json(&std::fs::read(dir.join("scripts.json")).unwrap());
    let y = |set: &serde_json::Value, c: &str| {
        set["glyphs"][c]["strokes"][0]["targets"][1]["mean"][1]
            .as_f64()
            .unwrap()
    };
    assert!((y(&set, "o") - (y(&exported, "o") + 2.0)).abs() < 1e-9);
    assert!((y(&set, "u") - (y(&exported, "u") - 2.0)).abs() < 1e-9);
    let out = ductus()
        .args(["write", "you", "-g", "edited.json", "-o", "you.svg"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        crate::entries(&dir),
        ["edited.json", "scripts.json", "you.svg"]
    );
    editor.interrupt();
}

/// A font opened for editing is fitted first; saving onto the font itself is refused before
/// anything is served.
#[test]
fn a_font_is_fitted_and_never_overwritten() {
    let dir = scratch("edit-font");
    let font = crate::font("hershey/futural.jhf");
    std::fs::copy(&font, dir.join("futural.jhf")).unwrap();
    let out = ductus()
        .args(["edit", "futural.jhf", "-o", "futural.jhf", "--chars", "ab"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("is the source"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read(dir.join("futural.jhf")).unwrap(),
        std::fs::read(&font).unwrap()
    );
    let editor = Editor::start(&dir, &["futural.jhf", "--chars", "ab", "-o", "ab.json"]);
    let set = json(&editor.get("/api/set").1);
    let chars: Vec<&str> = set["chars"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|c| c.as_str())
        .collect();
    assert!(chars.contains(&"a") && chars.contains(&"b"), "{chars:?}");
    let view = json(&editor.get("/api/glyph/62").1);
    // Measured against the source's own pen strokes, which the fit follows within its
    // tolerance (2.5 % em at the default fidelity, with slack for the stroke ends).
    assert_eq!(view["reference_kind"], "source");
    let fidelity = view["fidelity"].as_f64().unwrap();
    assert!((0.1..4.0).contains(&fidelity), "{fidelity}");
    assert!(!view["outline"].as_array().unwrap().is_empty());
    editor.interrupt();
}
