//! Fonts of the embedded sets, read back by read-fonts and shaped by harfrust.

use std::collections::BTreeSet;

use read_fonts::{FontRef, TableProvider};

use super::*;
use crate::glyphs;

fn scripts() -> GlyphSet {
    glyphs::embedded("scripts").unwrap().set
}

fn options(chars: &str, k: usize) -> FontOptions {
    FontOptions {
        alternates: k,
        chars: Some(chars.chars().collect()),
        ..FontOptions::default()
    }
}

/// Glyph names harfrust gives `text` (`features` such as "-calt").
fn shaped(font: &[u8], text: &str, features: &[&str]) -> Vec<String> {
    let read = FontRef::new(font).unwrap();
    let post = read.post().unwrap();
    let ids = ductus_opentype::shape(font, text, features).unwrap();
    ids.into_iter()
        .map(|g| {
            let id = read_fonts::types::GlyphId16::new(g.glyph);
            post.glyph_name(id).unwrap().to_owned()
        })
        .collect()
}

/// The embedded cursive as a font of five forms: six a's show five forms in cycle order,
/// "hello hello" two different sequences, and without `calt` the plain forms.
#[test]
fn the_cursive_font_cycles_its_forms() {
    let font = write_font(&scripts(), &options("ehloa", 5), FontFormat::Ttf).unwrap();
    let a = shaped(&font, "aaaaaa", &[]);
    assert_eq!(a, ["a", "a.alt1", "a.alt2", "a.alt3", "a.alt4", "a"]);
    let hello = shaped(&font, "hello hello", &[]);
    assert_ne!(hello[..5], hello[6..], "{hello:?}");
    assert_eq!(hello[5], "space");
    assert_eq!(hello[6], "h.alt1", "the index runs on through the space");
    assert_eq!(
        shaped(&font, "hello", &["-calt"]),
        ["h", "e", "l", "l", "o"]
    );
}

/// Each form is its own writing of the letter: outlines differ from one alternate to the next
/// by more than rounding, all stay within the letter's box, and advances are the plan's.
#[test]
fn alternates_are_different_writings_of_the_letter() {
    let set = scripts();
    let spec = font_spec(&set, &options("o", 4)).unwrap();
    let names: Vec<&str> = spec.glyphs.iter().map(|g| g.name.as_str()).collect();
    assert_eq!(
        names,
        [
            ".notdef",
            "o",
            "o.alt1",
            "o.alt2",
            "o.alt3",
            "space",
            "space.alt1",
            "space.alt2",
            "space.alt3"
        ]
    );
    let per_unit = f64::from(UNITS_PER_EM) / set.units_per_em;
    let x_height = set.metrics.x_height.unwrap() * per_unit;
    let boxes: Vec<kurbo::Rect> = spec.glyphs[1..5]
        .iter()
        .map(|g| kurbo::Shape::bounding_box(&g.outline))
        .collect();
    for (j, b) in boxes.iter().enumerate() {
        // An o: about an x-height tall, sitting on the baseline (within the hand's jitter).
        assert!(
            (b.height() - x_height).abs() < 0.25 * x_height,
            "o.alt{j}: {b:?} against x-height {x_height}"
        );
        assert!(b.y0.abs() < 0.2 * x_height, "o.alt{j}: {b:?}");
        assert_eq!(
            spec.glyphs[1 + j].advance,
            set.glyphs[&'o'].advance * per_unit
        );
    }
    for j in 1..4 {
        let moved = (boxes[j].x0 - boxes[0].x0).abs()
            + (boxes[j].x1 - boxes[0].x1).abs()
            + (boxes[j].y1 - boxes[0].y1).abs();
        assert!(moved > 3.0, "o.alt{j} is a copy of o: {boxes:?}");
    }
    // The space cycle has empty outlines and the space's advance.
    assert!(spec.glyphs[5].outline.elements().is_empty());
    assert_eq!(spec.alternates.len(), 2);
}

/// The same options give the same bytes, whatever the number of threads.
#[test]
fn fonts_are_reproducible_at_any_thread_count() {
    let set = scripts();
    let opts = options("abc", 3);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| write_font(&set, &opts, FontFormat::Woff2).unwrap());
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| write_font(&set, &opts, FontFormat::Woff2).unwrap());
    assert_eq!(one, many);
    let other_seed = FontOptions { seed: 1, ..opts };
    assert_ne!(
        one,
        write_font(&set, &other_seed, FontFormat::Woff2).unwrap()
    );
}

/// Names and licences: the default family, the source's notice in the licence, the OFL with its
/// URL, and a Reserved Font Name refused (or avoided in the default name).
#[test]
fn names_follow_the_source_licence() {
    let scripts = scripts();
    let cursive = names(&scripts, None).unwrap();
    assert_eq!(cursive.family, "Ductus Hershey Script Simplex");
    let licence = cursive.licence.unwrap();
    assert!(licence.contains("Dr. A. V. Hershey"), "{licence}");
    assert_eq!(cursive.licence_url, None);

    let print = glyphs::embedded("readability").unwrap().set;
    let mine = names(&print, Some("My Hand")).unwrap();
    assert_eq!(mine.family, "My Hand");
    assert_eq!(mine.licence_url.as_deref(), Some(OFL_URL));
    assert!(
        mine.licence
            .unwrap()
            .starts_with("This Font Software is licensed under the SIL")
    );

    let mut reserved = print.clone();
    reserved.name = "Quill".into();
    reserved.licence = "Copyright 2020 A. Writer, with Reserved Font Name \"Quill\".\n\
                        This Font Software is licensed under the SIL Open Font License"
        .into();
    assert_eq!(reserved_font_names(&reserved.licence), ["Quill"]);
    let error = names(&reserved, Some("quill hand"))
        .unwrap_err()
        .to_string();
    assert!(error.contains("Reserved Font Name"), "{error}");
    assert_eq!(names(&reserved, None).unwrap().family, FALLBACK_FAMILY);
    // The OFL's own template is not a name.
    let template =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../glyphs/OFL.txt"))
            .unwrap();
    assert!(reserved_font_names(&template).is_empty());
    // Case folding that changes a character's length before the phrase does not shift it.
    assert_eq!(
        reserved_font_names("İİ Copyright, with Reserved Font Name Quill."),
        ["Quill"]
    );
    // "OFL" as a word, not inside another.
    assert!(is_ofl("Licensed under the OFL 1.1") && !is_ofl("profligate use is permitted"));
}

/// Glyph names: letters by themselves, AGL names for digits and the space, uniXXXX otherwise.
#[test]
fn glyph_names() {
    assert_eq!(glyph_name('a', 0), "a");
    assert_eq!(glyph_name('Q', 3), "Q.alt3");
    assert_eq!(glyph_name('7', 0), "seven");
    assert_eq!(glyph_name(' ', 1), "space.alt1");
    assert_eq!(glyph_name('é', 0), "uni00E9");
    assert_eq!(glyph_name('𝒜', 2), "u1D49C.alt2");
}

/// Bad options are refused before any glyph is written, naming the option.
#[test]
fn bad_options_are_refused() {
    let set = scripts();
    let ranges = [
        (0, 1.0, "alternates must be 1 to 64"),
        (65, 1.0, "alternates must be 1 to 64"),
        (5, f64::NAN, "weight must be between"),
        (5, 9.0, "weight must be between"),
    ];
    let mut cases: Vec<(FontOptions, &str)> = ranges
        .into_iter()
        .map(|(alternates, weight, expected)| {
            let opts = FontOptions {
                alternates,
                weight,
                ..FontOptions::default()
            };
            (opts, expected)
        })
        .collect();
    cases.push((options("aé☃", 2), "no glyph for 'é', '☃'"));
    cases.push((
        options(" ", 2),
        "font characters hold nothing to write but the space",
    ));
    for (opts, expected) in cases {
        let error = write_font(&set, &opts, FontFormat::Ttf)
            .unwrap_err()
            .to_string();
        assert!(error.contains(expected), "{expected:?} not in {error:?}");
    }
    let distinct: BTreeSet<char> = characters(&set, None).unwrap().into_iter().collect();
    assert!(distinct.contains(&' ') && distinct.contains(&'a'));
    // More glyphs than 16-bit ids can name, refused before any is written.
    let mut big = set.clone();
    let template = big.glyphs[&'a'].clone();
    for i in 0..2000u32 {
        big.glyphs
            .insert(char::from_u32(0x4E00 + i).unwrap(), template.clone());
    }
    let too_many = FontOptions {
        alternates: 40,
        ..FontOptions::default()
    };
    let error = font_spec(&big, &too_many).unwrap_err().to_string();
    assert!(error.contains("a font holds at most 65535"), "{error}");
}

/// The SVG font reads back through our own SVG-font reader into the same glyphs: every
/// character once (the alternates, without `unicode`, are skipped), its advance, one open path
/// per pen-down stroke whose points are the centerline's within the tolerance and the printed
/// precision; the metrics and the licence come back too.
#[test]
fn the_svg_font_reads_back_into_the_same_glyphs() {
    let set = scripts();
    let opts = options("ix", 3);
    let svg = String::from_utf8(write_font(&set, &opts, FontFormat::Svg).unwrap()).unwrap();
    let read = ductus_font::svg_font::read(&svg).unwrap();
    assert_eq!(read.glyphs.keys().collect::<String>(), " ix");
    assert_eq!(svg.matches("<glyph ").count(), 1 + 2 * 3);
    assert!(svg.contains("glyph-name=\"x.alt2\""));
    let forms = write_forms(&set, &opts).unwrap();
    for (i, c) in forms.chars.iter().enumerate() {
        let glyph = read.glyph(*c).unwrap();
        assert_eq!(
            glyph.advance,
            (set.glyphs[c].advance * forms.per_unit * 10.0).round() / 10.0
        );
        let strokes = &forms.written[0][i];
        assert_eq!(glyph.paths.len(), strokes.len(), "{c}: one path per stroke");
        for (path, stroke) in glyph.paths.iter().zip(strokes) {
            let centerline: Vec<kurbo::Point> = stroke
                .points
                .iter()
                .map(|&[x, y]| kurbo::Point::new(x * forms.per_mm, -y * forms.per_mm))
                .collect();
            let ends = |p: &kurbo::BezPath| {
                let s = kurbo::ParamCurve::start(&p.segments().next().unwrap());
                let e = kurbo::ParamCurve::end(&p.segments().last().unwrap());
                (s, e)
            };
            let (start, end) = ends(path);
            assert!(
                start.distance(centerline[0]) < 0.1,
                "{c}: starts at {start:?}"
            );
            assert!(
                end.distance(*centerline.last().unwrap()) < 0.1,
                "{c}: ends at {end:?}"
            );
            // Every sample of the pen is within the tolerance of the read path.
            for p in &centerline {
                let near = path
                    .segments()
                    .map(|s| kurbo::ParamCurveNearest::nearest(&s, *p, 1e-6).distance_sq)
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                assert!(
                    near <= SVG_TOLERANCE + 0.1,
                    "{c}: a pen sample {near} units off"
                );
            }
        }
    }
    assert_eq!(read.metrics.units_per_em, f64::from(UNITS_PER_EM));
    assert!(read.licence.unwrap().contains("Hershey"));
}

/// The set's kerning becomes GPOS kerning between every form of the two letters: a shaper
/// moves "o" closer to "v" by the kerning in font units, whatever forms the cycle picks.
#[test]
fn the_sets_kerning_is_the_fonts() {
    let mut set = scripts();
    set.glyphs.get_mut(&'o').unwrap().kerning.insert('v', -3.0);
    let font = write_font(&set, &options("ov", 3), FontFormat::Ttf).unwrap();
    let per_unit = f64::from(UNITS_PER_EM) / set.units_per_em;
    let plain = (set.glyphs[&'o'].advance * per_unit).round() as i32;
    let kerned = plain + (-3.0 * per_unit).round() as i32;
    let shaped = ductus_opentype::shape(&font, "ovovoo", &[]).unwrap();
    // The SVG font carries it as <hkern>, which our reader reads back in the set's sign.
    let svg = write_font(&set, &options("ov", 1), FontFormat::Svg).unwrap();
    let read = ductus_font::svg_font::read(std::str::from_utf8(&svg).unwrap()).unwrap();
    let kern = read.kerning[&('o', 'v')];
    assert!(
        (kern - -3.0 * per_unit).abs() <= 0.05,
        "{kern}: one decimal of the kerning"
    );
    assert_eq!(read.kerning.len(), 1);
    let advances: Vec<i32> = shaped.iter().map(|g| g.advance).collect();
    let v = (set.glyphs[&'v'].advance * per_unit).round() as i32;
    assert_eq!(advances, [kerned, v, kerned, v, plain, plain]);
}
