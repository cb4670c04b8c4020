//! Fonts written here, read back by read-fonts and shaped by harfrust (HarfBuzz's algorithm).

use kurbo::{BezPath, Rect, Shape};
use read_fonts::{FontRef, TableProvider};

use super::*;

/// A font of the letters of `letters` and the space, each in `k` forms: form `j` of a letter
/// is a bar `j` units wider than the default, so glyphs tell their form by their outline too.
fn cycling_font(letters: &str, k: usize) -> FontSpec {
    let mut spec = FontSpec::new(Names::new("Test Cycle", "1.002"));
    for c in letters.chars().chain([' ']) {
        let mut cycle = Vec::new();
        for j in 0..k {
            let name = match (c, j) {
                (' ', 0) => "space".to_owned(),
                (' ', j) => format!("space.alt{j}"),
                (c, 0) => c.to_string(),
                (c, j) => format!("{c}.alt{j}"),
            };
            let outline = if c == ' ' {
                BezPath::new()
            } else {
                Rect::new(50.0, 0.0, 150.0 + j as f64, 500.0).to_path(0.1)
            };
            let id = spec.glyphs.len() as u16;
            spec.glyphs.push(Glyph::new(&name, outline, 250.0));
            cycle.push(id);
        }
        spec.characters.push((c, cycle[0]));
        spec.alternates.push(cycle);
    }
    spec
}

/// The glyph ids harfrust gives `text` with `features` (e.g. "-calt").
fn shape(font: &[u8], text: &str, features: &[&str]) -> Vec<u32> {
    super::shape(font, text, features)
        .unwrap()
        .into_iter()
        .map(|g| u32::from(g.glyph))
        .collect()
}

/// `calt` runs each letter through all K forms: six a's show min(K, 6) distinct glyphs in
/// cycle order; with `calt` off, the default form every time.
#[test]
fn repeated_letters_cycle_through_their_alternates() {
    for k in [2, 5, 8] {
        let font = ttf(&cycling_font("ab", k)).unwrap();
        let glyphs = shape(&font, "aaaaaa", &[]);
        let a = 1; // the first glyph after .notdef
        let expected: Vec<u32> = (0..6).map(|i| a + (i % k) as u32).collect();
        assert_eq!(glyphs, expected, "K = {k}");
        let distinct: BTreeSet<u32> = glyphs.iter().copied().collect();
        assert_eq!(distinct.len(), k.min(6), "K = {k}");
        assert_eq!(shape(&font, "aaaaaa", &["-calt"]), vec![a; 6], "K = {k}");
    }
}

/// The index carries across letters and spaces: two copies of a word differ, and the space
/// glyphs take part (so that browsers shape across words).
#[test]
fn repeated_words_take_different_forms() {
    let spec = cycling_font("ehlo", 5);
    let font = ttf(&spec).unwrap();
    let glyphs = shape(&font, "hello hello", &[]);
    assert_eq!(glyphs.len(), 11);
    assert_ne!(glyphs[..5], glyphs[6..], "{glyphs:?}");
    // The space takes its index from the letter before it, like a letter.
    let space_cycle = spec.alternates.last().unwrap();
    let short = shape(&font, "hel lo", &[]);
    assert_eq!(short[3], u32::from(space_cycle[3]), "{short:?}");
    // Index of glyph i: i mod 5, whatever the letters.
    for (i, g) in glyphs.iter().enumerate() {
        let cycle = spec
            .alternates
            .iter()
            .find(|c| c.contains(&(*g as u16)))
            .unwrap();
        let index = cycle.iter().position(|x| u32::from(*x) == *g).unwrap();
        assert_eq!(index, i % 5, "glyph {i} of {glyphs:?}");
    }
}

/// `salt` (and `aalt`) give the first alternate; a font of one form has no GSUB. HarfBuzz
/// applies `rand` by default, so the font has none (it would break the cycle).
#[test]
fn stylistic_alternates_on_request() {
    let font = ttf(&cycling_font("ab", 3)).unwrap();
    let plain = shape(&font, "b", &["-calt"]);
    let alternate = shape(&font, "b", &["-calt", "salt"]);
    assert_eq!(alternate[0], plain[0] + 1);
    let aalt = shape(&font, "b", &["-calt", "aalt"]);
    assert_eq!(aalt, alternate);
    let read = FontRef::new(&font).unwrap();
    let tags: Vec<String> = read
        .gsub()
        .unwrap()
        .feature_list()
        .unwrap()
        .feature_records()
        .iter()
        .map(|r| r.feature_tag().to_string())
        .collect();
    assert_eq!(tags, ["aalt", "calt", "salt"]);
    let single = ttf(&cycling_font("ab", 1)).unwrap();
    let read = FontRef::new(&single).unwrap();
    assert!(read.gsub().is_err());
    assert_eq!(shape(&single, "aaa", &[]), vec![1, 1, 1]);
}

/// The tables a font needs are there and agree: glyph count, names, metrics that contain
/// every glyph, advances, the character map, the version.
#[test]
fn tables_agree_with_the_spec() {
    let mut spec = cycling_font("ab", 2);
    spec.metrics.ascender = 400.0; // lower than the glyphs: the font's metrics must grow
    spec.names.licence = Some("SIL Open Font License 1.1".into());
    spec.characters
        .push(('\u{a0}', spec.characters.last().unwrap().1));
    let bytes = ttf(&spec).unwrap();
    let font = FontRef::new(&bytes).unwrap();
    let maxp = font.maxp().unwrap();
    assert_eq!(usize::from(maxp.num_glyphs()), spec.glyphs.len());
    let head = font.head().unwrap();
    assert_eq!(head.units_per_em(), 1000);
    assert_eq!(head.y_max(), 700, "the .notdef box reaches the cap height");
    assert!((head.font_revision().to_f64() - 1.002).abs() < 1e-4);
    let hhea = font.hhea().unwrap();
    assert_eq!(hhea.ascender().to_i16(), 700);
    assert_eq!(hhea.descender().to_i16(), -200);
    let os2 = font.os2().unwrap();
    assert_eq!(os2.us_win_ascent(), 700);
    assert_eq!(os2.us_win_descent(), 200);
    assert_eq!(os2.s_typo_ascender(), 700);
    let post = font.post().unwrap();
    assert_eq!(
        post.glyph_name(read_fonts::types::GlyphId16::new(2)),
        Some("a.alt1")
    );
    let hmtx = font.hmtx().unwrap();
    assert_eq!(hmtx.advance(read_fonts::types::GlyphId::new(3)), Some(250));
    assert_eq!(
        hmtx.side_bearing(read_fonts::types::GlyphId::new(3)),
        Some(50)
    );
    let cmap = font.cmap().unwrap();
    assert_eq!(cmap.map_codepoint('b').map(|g| g.to_u32()), Some(3));
    assert_eq!(
        cmap.map_codepoint('\u{a0}'),
        cmap.map_codepoint(' '),
        "no-break space shows the space"
    );
    let name = font.name().unwrap();
    let strings: Vec<String> = name
        .name_record()
        .iter()
        .map(|r| r.string(name.string_data()).unwrap().to_string())
        .collect();
    assert!(strings.contains(&"Test Cycle".to_owned()), "{strings:?}");
    assert!(
        strings.contains(&"TestCycle-Regular".to_owned()),
        "{strings:?}"
    );
    assert!(strings.contains(&"SIL Open Font License 1.1".to_owned()));
}

/// The same spec gives the same bytes; WOFF2 is smaller and starts with its signature.
#[test]
fn bytes_are_reproducible_and_compress() {
    let spec = cycling_font("abcdefgh", 5);
    let one = ttf(&spec).unwrap();
    assert_eq!(one, ttf(&spec).unwrap());
    let web = woff2(&one).unwrap();
    assert_eq!(&web[..4], b"wOF2");
    assert!(web.len() < one.len(), "{} ≥ {}", web.len(), one.len());
    assert_eq!(web, woff2(&one).unwrap());
}

/// Bad specifications are refused with the reason, before anything is written.
#[test]
fn bad_specs_are_refused() {
    type Change = Box<dyn Fn(&mut FontSpec)>;
    let cases: Vec<(&str, Change)> = vec![
        (
            "family name is empty",
            Box::new(|s| s.names.family = " ".into()),
        ),
        (
            "version must be a number",
            Box::new(|s| s.names.version = "one".into()),
        ),
        ("units per em", Box::new(|s| s.metrics.units_per_em = 8)),
        ("used twice", Box::new(|s| s.glyphs[2].name = "a".into())),
        (
            "glyph name is 1 to 63",
            Box::new(|s| s.glyphs[1].name = "a b".into()),
        ),
        (
            "advance must be",
            Box::new(|s| s.glyphs[1].advance = f64::NAN),
        ),
        ("beyond the", Box::new(|s| s.characters.push(('z', 999)))),
        ("mapped twice", Box::new(|s| s.characters.push(('a', 1)))),
        (
            "same length",
            Box::new(|s| s.alternates[0].pop().map(drop).unwrap_or(())),
        ),
        ("two cycles", Box::new(|s| s.alternates.push(vec![1, 2]))),
        (
            "glyph 0 must be .notdef",
            Box::new(|s| s.glyphs[0].name = "zero".into()),
        ),
        (
            "control characters",
            Box::new(|s| s.names.designer = Some("a\u{7}".into())),
        ),
        (
            "the name table holds at most",
            Box::new(|s| s.names.licence = Some("x".repeat(40_000))),
        ),
        (
            "16-bit range",
            Box::new(|s| s.glyphs[1].outline = Rect::new(0.0, 0.0, 1e6, 1.0).to_path(0.1)),
        ),
    ];
    for (expected, change) in cases {
        let mut spec = cycling_font("ab", 2);
        change(&mut spec);
        let error = ttf(&spec).expect_err(expected).to_string();
        assert!(error.contains(expected), "{expected:?} not in {error:?}");
    }
}

/// `.notdef` is a box with a hole: two contours, the hole inside.
#[test]
fn notdef_is_a_hollow_box() {
    let spec = FontSpec::new(Names::new("Empty", "1.000"));
    let bytes = ttf(&spec).unwrap();
    let font = FontRef::new(&bytes).unwrap();
    let loca = font.loca(None).unwrap();
    let glyf = font.glyf().unwrap();
    let glyph = loca
        .get_glyf(read_fonts::types::GlyphId::new(0), &glyf)
        .unwrap()
        .unwrap();
    let read_fonts::tables::glyf::Glyph::Simple(simple) = glyph else {
        panic!("a simple glyph");
    };
    assert_eq!(simple.end_pts_of_contours().len(), 2);
    assert_eq!((simple.x_min(), simple.y_max()), (50, 700));
}

/// Kerning by classes: every form of the left character moves closer to every form of the
/// right one, by the pair's adjustment; other pairs keep their advances.
#[test]
fn kerning_applies_to_every_form() {
    let mut spec = cycling_font("AV", 3);
    let (a, v) = (spec.alternates[0].clone(), spec.alternates[1].clone());
    spec.kerning.push(Kern {
        left: a.clone(),
        right: v.clone(),
        adjust: -80,
    });
    let font = ttf(&spec).unwrap();
    let shaped = super::shape(&font, "AVAVAA", &[]).unwrap();
    let advances: Vec<i32> = shaped.iter().map(|g| g.advance).collect();
    assert_eq!(advances, [170, 250, 170, 250, 250, 250]);
    // The forms were cycled too: A, V.alt1, A.alt2, V, A.alt1, A.alt2.
    let glyphs: Vec<u16> = shaped.iter().map(|g| g.glyph).collect();
    assert_eq!(glyphs, [a[0], v[1], a[2], v[0], a[1], a[2]]);
    let off = super::shape(&font, "AV", &["-kern"]).unwrap();
    assert_eq!(off[0].advance, 250);
    spec.kerning.push(Kern {
        left: a[..1].to_vec(),
        right: v.clone(),
        adjust: 5,
    });
    let error = ttf(&spec).unwrap_err().to_string();
    assert!(error.contains("two left kerning classes"), "{error}");
}

/// Joined forms by context, then the cycle: in "ab ab" each a and b is a cycle of 3 forms,
/// and each letter has a word-initial, medial and final form (cycles of their own). The
/// rules pick the form from the neighbours, the cycle then its alternate; with `calt` off,
/// the plain forms.
#[test]
fn contextual_forms_follow_the_neighbours_then_cycle() {
    let mut spec = cycling_font("ab", 3);
    // Glyph ids of the plain cycles: a 1..=3, b 4..=6, space 7..=9.
    let plain = |c: usize| spec.alternates[c][0];
    let (a, b) = (plain(0), plain(1));
    let mut forms = Vec::new();
    for (c, name) in [(0usize, "a"), (1, "b")] {
        let mut ids = Vec::new();
        for form in ["init", "medi", "fina"] {
            let mut cycle = Vec::new();
            for j in 0..3 {
                let id = spec.glyphs.len() as u16;
                let outline = Rect::new(0.0, 0.0, 200.0 + j as f64, 400.0).to_path(0.1);
                spec.glyphs
                    .push(Glyph::new(&format!("{name}.{form}.alt{j}"), outline, 250.0));
                cycle.push(id);
            }
            ids.push(cycle[0]);
            spec.alternates.push(cycle);
        }
        forms.push((spec.alternates[c][0], ids));
    }
    let letters: Vec<u16> = spec.alternates[..2]
        .iter()
        .chain(&spec.alternates[3..])
        .flatten()
        .copied()
        .collect();
    let rule = |after: bool, before: bool, form: usize| Contextual {
        after: after.then(|| letters.clone()),
        before: before.then(|| vec![a, b]),
        substitutions: forms
            .iter()
            .map(|(plain, ids)| (*plain, ids[form]))
            .collect(),
    };
    spec.contextual = vec![
        rule(true, true, 1),
        rule(true, false, 2),
        rule(false, true, 0),
    ];
    let font = ttf(&spec).unwrap();
    let name = |g: u32| spec.glyphs[g as usize].name.clone();
    let names: Vec<String> = shape(&font, "abab ab b", &[])
        .into_iter()
        .map(name)
        .collect();
    assert_eq!(
        names,
        [
            "a.init.alt0",
            "b.medi.alt1",
            "a.medi.alt2",
            "b.fina.alt0",
            "space.alt1",
            "a.init.alt2",
            "b.fina.alt0",
            "space.alt1",
            "b.alt2"
        ],
    );
    let plain: Vec<String> = shape(&font, "abab", &["-calt"])
        .into_iter()
        .map(name)
        .collect();
    assert_eq!(plain, ["a", "b", "a", "b"]);
    // A rule naming a glyph beyond the font is refused.
    spec.contextual[0].before = Some(vec![999]);
    assert!(matches!(ttf(&spec), Err(Error::Spec(reason)) if reason.contains("999")));
}

/// Glyphs with an SVG drawing get a document each in the `SVG ` table (read back by
/// read-fonts), with the `glyphN` id OpenType-SVG asks for; glyphs without get none; a drawing
/// that is not well-formed XML is refused.
#[test]
fn svg_drawings_go_into_the_svg_table() {
    let mut spec = cycling_font("ab", 2);
    let drawing = "<path d=\"M 50 0 L 150 -500\" fill=\"none\" stroke=\"currentColor\"/>";
    spec.glyphs[1].svg = Some(drawing.to_owned());
    spec.glyphs[3].svg = Some(String::new());
    let font = ttf(&spec).unwrap();
    let read = FontRef::new(&font).unwrap();
    let svg = read.svg().unwrap();
    let doc = |g: u32| {
        svg.glyph_data(read_fonts::types::GlyphId::new(g))
            .map(|d| String::from_utf8(d.to_vec()).unwrap())
    };
    let first = doc(1).unwrap();
    assert!(
        first.contains("<g id=\"glyph1\">") && first.contains(drawing),
        "{first}"
    );
    assert!(
        first.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""),
        "{first}"
    );
    assert!(doc(3).unwrap().contains("<g id=\"glyph3\"></g>"));
    assert_eq!(doc(2), None);
    // Without drawings there is no table.
    let plain = ttf(&cycling_font("ab", 2)).unwrap();
    assert!(FontRef::new(&plain).unwrap().svg().is_err());
    spec.glyphs[1].svg = Some("<path d=\"M 0 0\"".to_owned());
    let error = ttf(&spec).unwrap_err().to_string();
    assert!(
        error.contains("'a'") && error.contains("well-formed"),
        "{error}"
    );
}

/// `liga` makes the ligature wherever its components meet, before `calt`: the ligature then
/// takes its place in the cycle (and may take a contextual form); with `liga` off, the letters.
/// Its caret goes into `GDEF`.
#[test]
fn ligatures_come_before_the_cycle() {
    let mut spec = cycling_font("ab", 2);
    let id = spec.glyphs.len() as u16;
    let outline = Rect::new(0.0, 0.0, 400.0, 500.0).to_path(0.1);
    spec.glyphs.push(Glyph::new("a_b", outline.clone(), 500.0));
    spec.glyphs.push(Glyph::new("a_b.alt1", outline, 500.0));
    spec.alternates.push(vec![id, id + 1]);
    let (a, b) = (spec.alternates[0][0], spec.alternates[1][0]);
    spec.ligatures = vec![Ligature {
        components: vec![a, b],
        glyph: id,
    }];
    let font = ttf(&spec).unwrap();
    let name = |g: u32| spec.glyphs[g as usize].name.clone();
    let names: Vec<String> = shape(&font, "aab ab", &[]).into_iter().map(name).collect();
    assert_eq!(names, ["a", "a_b.alt1", "space", "a_b.alt1"]);
    let plain: Vec<String> = shape(&font, "ab", &["-liga"])
        .into_iter()
        .map(name)
        .collect();
    assert_eq!(plain, ["a", "b.alt1"]);
    // The caret between the two letters, in GDEF, the ligature glyphs classed as ligatures.
    spec.carets.insert(id, vec![250]);
    spec.carets.insert(id + 1, vec![251]);
    let font = ttf(&spec).unwrap();
    let read = FontRef::new(&font).unwrap();
    let gdef = read.gdef().unwrap();
    let list = gdef.lig_caret_list().unwrap().unwrap();
    let covered: Vec<u32> = list
        .coverage()
        .unwrap()
        .iter()
        .map(|g| g.to_u32())
        .collect();
    assert_eq!(covered, [u32::from(id), u32::from(id) + 1]);
    let second = list.lig_glyphs().get(1).unwrap();
    match second.caret_values().get(0).unwrap() {
        read_fonts::tables::gdef::CaretValue::Format1(c) => assert_eq!(c.coordinate(), 251),
        _ => panic!("the caret is not a coordinate"),
    }
    let classes = gdef.glyph_class_def().unwrap().unwrap();
    assert_eq!(classes.get(read_fonts::types::GlyphId16::new(id)), 2);
    assert_eq!(classes.get(read_fonts::types::GlyphId16::new(a)), 1);
    spec.carets.insert(id, Vec::new());
    assert!(matches!(ttf(&spec), Err(Error::Spec(reason)) if reason.contains("carets")));
    spec.carets.clear();
    spec.ligatures[0].components = vec![a];
    assert!(matches!(ttf(&spec), Err(Error::Spec(reason)) if reason.contains("components")));
}

/// A cycle can step by more than one: with the space stepping back by one (K − 1), a word
/// starts at its predecessor's last index, so "abcd abcd" (which a step of one repeats when
/// K = 5) takes different forms; a step of 0 or K is refused.
#[test]
fn cycles_step_as_told() {
    let mut spec = cycling_font("abcd", 5);
    let space = spec.alternates.last().unwrap().clone();
    let font = ttf(&spec).unwrap();
    let same = shape(&font, "abcd abcd", &[]);
    assert_eq!(
        same[..4],
        same[5..],
        "a step of one repeats four-letter words"
    );
    spec.steps.insert(space[0], 4);
    let font = ttf(&spec).unwrap();
    let glyphs = shape(&font, "abcd abcd", &[]);
    assert_ne!(glyphs[..4], glyphs[5..], "{glyphs:?}");
    // a b c d at 0..3, the space at 3 + 4 = 2, then a at 3.
    assert_eq!(glyphs[4], u32::from(space[2]), "{glyphs:?}");
    assert_eq!(glyphs[5], u32::from(spec.alternates[0][3]), "{glyphs:?}");
    for bad in [0, 5] {
        spec.steps.insert(space[0], bad);
        assert!(matches!(ttf(&spec), Err(Error::Spec(r)) if r.contains("steps by")));
    }
}
