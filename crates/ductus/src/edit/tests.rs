use super::*;

fn scripts() -> Editor {
    let set = crate::test_util::scripts();
    Editor::new("embedded scripts".into(), set, None, None)
}

fn get(editor: &mut Editor, path: &str) -> Response {
    editor.handle(&Request {
        method: "GET",
        path,
        body: b"",
    })
}

fn post(editor: &mut Editor, path: &str, body: &[u8]) -> Response {
    editor.handle(&Request {
        method: "POST",
        path,
        body,
    })
}

fn json_of(response: &Response) -> Value {
    serde_json::from_slice(&response.body).unwrap()
}

/// The glyph `c`'s plan as the view gives it.
fn glyph_of(editor: &mut Editor, c: char) -> Value {
    let view = get(editor, &format!("/api/glyph/{:x}", u32::from(c)));
    assert_eq!(view.status, 200);
    json_of(&view)["glyph"].clone()
}

fn mean_of(view: &Value) -> Vec<Vec<f64>> {
    serde_json::from_value(view["strokes"][0]["mean"].clone()).unwrap()
}

#[test]
fn the_page_the_set_and_a_glyph_are_served() {
    let mut editor = scripts();
    let page = get(&mut editor, "/");
    assert_eq!(page.status, 200);
    assert!(page.content_type.starts_with("text/html"));
    assert!(String::from_utf8_lossy(&page.body).contains("ductus edit"));
    let set = json_of(&get(&mut editor, "/api/set"));
    assert_eq!(set["units_per_em"], 32.0);
    assert!(set["chars"].as_array().unwrap().iter().any(|c| c == "a"));
    assert!(set["save"].is_null());
    let view = json_of(&get(&mut editor, "/api/glyph/61"));
    let strokes = view["strokes"].as_array().unwrap();
    assert_eq!(strokes.len(), 1);
    let plan_targets = view["glyph"]["strokes"][0]["targets"]
        .as_array()
        .unwrap()
        .len();
    // One drawn target per target of the plan, so the page can map them back.
    assert_eq!(
        strokes[0]["targets"].as_array().unwrap().len(),
        plan_targets
    );
    assert_eq!(view["targets"], plan_targets);
    assert_eq!(strokes[0]["samples"].as_array().unwrap().len(), SAMPLES);
    let mean = mean_of(&view);
    assert_eq!(strokes[0]["speeds"].as_array().unwrap().len(), mean.len());
    // Unedited, the glyph is its own reference: no deviation at all.
    assert_eq!(view["reference_kind"], "opened");
    assert!(
        view["fidelity"].as_f64().unwrap() < 1e-9,
        "{}",
        view["fidelity"]
    );
}

/// Moving one target moves the mean movement near it and costs fidelity; the edit stays, and
/// the set saved has it.
#[test]
fn an_edit_moves_the_movement_and_is_kept() {
    let mut editor = scripts();
    let before = json_of(&get(&mut editor, "/api/glyph/61"));
    let mut glyph = before["glyph"].clone();
    let mean = glyph["strokes"][0]["targets"][2]["mean"].clone();
    let (x, y) = (mean[0].as_f64().unwrap(), mean[1].as_f64().unwrap());
    glyph["strokes"][0]["targets"][2]["mean"] = json!([x + 4.0, y]);
    let body = glyph.to_string();
    let after = post(&mut editor, "/api/glyph/61", body.as_bytes());
    assert_eq!(
        after.status,
        200,
        "{}",
        String::from_utf8_lossy(&after.body)
    );
    let after = json_of(&after);
    let (a, b) = (mean_of(&before), mean_of(&after));
    let moved = a
        .iter()
        .zip(&b)
        .map(|(p, q)| ductus_maths::hypot(p[0] - q[0], p[1] - q[1]))
        .fold(0.0, f64::max);
    // A 4-unit move of a target (an eighth of the em) moves the pen by a unit or more, and
    // never by more than the target moved.
    assert!((1.0..=4.0).contains(&moved), "{moved}");
    let fidelity = after["fidelity"].as_f64().unwrap();
    assert!((1.0..15.0).contains(&fidelity), "{fidelity} % em");
    assert_eq!(glyph_of(&mut editor, 'a'), glyph);
    let set = editor.set();
    assert_eq!(set.glyphs[&'a'].strokes[0].targets[2].mean, [x + 4.0, y]);
    // The other glyphs are untouched.
    let opened = crate::test_util::scripts();
    assert_eq!(set.glyphs[&'b'], opened.glyphs[&'b']);
}

/// Bad requests get a 4xx with a message and change nothing.
#[test]
fn bad_requests_are_refused_and_change_nothing() {
    let mut editor = scripts();
    let glyph = glyph_of(&mut editor, 'a');
    let mut negative = glyph.clone();
    negative["strokes"][0]["targets"][0]["duration"] = json!(-0.1);
    let mut no_targets = glyph.clone();
    no_targets["strokes"][0]["targets"] = json!([]);
    let mut unknown = glyph.clone();
    unknown["colour"] = json!("red");
    let cases: Vec<(&str, &str, Vec<u8>, u16, &str)> = vec![
        (
            "POST",
            "/api/glyph/61",
            b"{\"advance\": ".to_vec(),
            400,
            "the glyph",
        ),
        (
            "POST",
            "/api/glyph/61",
            b"{\"advance\": NaN}".to_vec(),
            400,
            "the glyph",
        ),
        (
            "POST",
            "/api/glyph/61",
            negative.to_string().into_bytes(),
            400,
            "duration",
        ),
        (
            "POST",
            "/api/glyph/61",
            no_targets.to_string().into_bytes(),
            400,
            "target",
        ),
        (
            "POST",
            "/api/glyph/61",
            unknown.to_string().into_bytes(),
            400,
            "colour",
        ),
        (
            "POST",
            "/api/glyph/20ac",
            glyph.to_string().into_bytes(),
            404,
            "'€'",
        ),
        ("GET", "/api/glyph/110000", vec![], 404, "not a code point"),
        ("GET", "/api/glyph/xyz", vec![], 404, "not a code point"),
        ("DELETE", "/api/glyph/61", vec![], 405, "GET or POST"),
        ("GET", "/api/save", vec![], 405, "not allowed"),
        ("GET", "/etc/passwd", vec![], 404, "no such page"),
        ("POST", "/api/preview", b"{}".to_vec(), 400, "no \"text\""),
        (
            "POST",
            "/api/preview",
            b"{\"text\": \"\"}".to_vec(),
            400,
            "nothing to write",
        ),
        (
            "POST",
            "/api/preview",
            b"{\"text\": \"a\", \"neatness\": 2}".to_vec(),
            400,
            "neatness",
        ),
        (
            "POST",
            "/api/preview",
            b"{\"text\": \"a\\u0007\"}".to_vec(),
            400,
            "control",
        ),
        (
            "POST",
            "/api/save",
            b"{}".to_vec(),
            409,
            "no file to save to",
        ),
        (
            "POST",
            "/api/save",
            b"[]".to_vec(),
            400,
            "not a JSON object",
        ),
    ];
    for (method, path, body, status, what) in cases {
        let response = editor.handle(&Request {
            method,
            path,
            body: &body,
        });
        let message = json_of(&response)["error"]
            .as_str()
            .unwrap_or("")
            .to_owned();
        assert_eq!(response.status, status, "{method} {path}: {message}");
        assert!(message.contains(what), "{method} {path}: {message}");
    }
    assert_eq!(editor.set(), &crate::test_util::scripts());
}

/// The preview is what `ductus write` writes: a plotter SVG, one pen-down path per joined word
/// of the cursive, and it follows the edit.
#[test]
fn the_preview_is_the_line_as_written() {
    let mut editor = scripts();
    let request = br#"{"text": "minimum mum", "neatness": 1, "seed": 3}"#;
    let first = post(&mut editor, "/api/preview", request);
    assert_eq!(first.status, 200);
    assert_eq!(first.content_type, "image/svg+xml");
    let svg = String::from_utf8(first.body.clone()).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let paths = doc.descendants().filter(|n| n.has_tag_name("path")).count();
    // "minimum": one body and the dots of its two i's; "mum": one body.
    assert_eq!(paths, 4, "{svg}");
    let mut glyph = glyph_of(&mut editor, 'm');
    glyph["strokes"][0]["targets"][1]["mean"][1] = json!(12.0);
    let body = glyph.to_string();
    assert_eq!(
        post(&mut editor, "/api/glyph/6d", body.as_bytes()).status,
        200
    );
    let second = post(&mut editor, "/api/preview", request);
    assert_ne!(first.body, second.body);
}

/// Save writes the set whole and valid, to the plan file or a name beside it, never elsewhere.
#[test]
fn save_writes_the_plan_file_and_nowhere_else() {
    let dir = crate::test_util::scratch("edit-save");
    let plan = dir.join("scripts.json");
    let set = crate::test_util::scripts();
    std::fs::write(&plan, set.to_json()).unwrap();
    let mut editor = Editor::new("scripts.json".into(), set.clone(), None, Some(plan.clone()));
    let mut glyph = glyph_of(&mut editor, 'o');
    glyph["strokes"][0]["targets"][0]["duration"] = json!(0.2);
    let body = glyph.to_string();
    assert_eq!(
        post(&mut editor, "/api/glyph/6f", body.as_bytes()).status,
        200
    );
    for name in [
        "../escape.json",
        "/tmp/abs.json",
        ".hidden.json",
        "x.txt",
        "a/b.json",
        "",
    ] {
        let body = json!({ "as": name }).to_string();
        let response = post(&mut editor, "/api/save", body.as_bytes());
        assert_eq!(response.status, 400, "{name}");
    }
    assert_eq!(std::fs::read_to_string(&plan).unwrap(), set.to_json());
    let saved = post(&mut editor, "/api/save", b"{}");
    assert_eq!(saved.status, 200);
    let written = GlyphSet::from_json(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    assert_eq!(written.glyphs[&'o'].strokes[0].targets[0].duration, 0.2);
    assert_eq!(&written, editor.set());
    let copy = post(&mut editor, "/api/save", br#"{"as": "copy.json"}"#);
    assert_eq!(copy.status, 200);
    assert_eq!(
        std::fs::read(dir.join("copy.json")).unwrap(),
        std::fs::read(&plan).unwrap()
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["copy.json", "scripts.json"]);
}

/// The preview keeps its words prepared: a second preview prepares nothing and writes the same
/// bytes; an edit forgets only the words of its glyph, and the bytes follow the edit as a fresh
/// editor writes them.
#[test]
fn the_preview_prepares_again_only_the_words_an_edit_touches() {
    let mut editor = scripts();
    let request = br#"{"text": "moon and sun", "neatness": 0.7, "seed": 2}"#;
    let first = post(&mut editor, "/api/preview", request);
    assert_eq!(first.status, 200);
    let prepared = editor.words.len();
    // Three words, each at one or more smoothness levels.
    assert!(prepared >= 3, "{prepared}");
    assert_eq!(post(&mut editor, "/api/preview", request), first);
    assert_eq!(editor.words.len(), prepared);
    // An edit of 'b', which no word holds, keeps them all.
    let body = glyph_of(&mut editor, 'b').to_string();
    assert_eq!(
        post(&mut editor, "/api/glyph/62", body.as_bytes()).status,
        200
    );
    assert_eq!(editor.words.len(), prepared);
    // An edit of 'o' forgets "moon" only.
    let mut glyph = glyph_of(&mut editor, 'o');
    glyph["strokes"][0]["targets"][0]["mean"][0] = json!(3.0);
    let body = glyph.to_string();
    assert_eq!(
        post(&mut editor, "/api/glyph/6f", body.as_bytes()).status,
        200
    );
    let left = editor.words.len();
    assert!(left < prepared && left > 0, "{left} of {prepared}");
    let edited = post(&mut editor, "/api/preview", request);
    assert_ne!(edited.body, first.body);
    // The same bytes as an editor that prepares everything afresh.
    let mut fresh = Editor::new("fresh".into(), editor.set().clone(), None, None);
    assert_eq!(post(&mut fresh, "/api/preview", request), edited);
}
