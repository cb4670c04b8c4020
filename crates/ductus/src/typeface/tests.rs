//! Fonts of the embedded sets, read back by read-fonts and shaped by harfrust.

use std::collections::BTreeSet;

use kurbo::Shape;

use read_fonts::{FontRef, TableProvider};

use super::names::is_ofl;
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

/// The embedded cursive as a font of five forms: six a's show five alternates in cycle order,
/// each in the form its neighbours ask for (initial, medial, final); "hello hello" two
/// different sequences; "the" a ligature and a final form; without `calt` the plain forms
/// (and without `liga` the plain letters); without joins, the plain forms cycle.
#[test]
fn the_cursive_font_cycles_its_forms() {
    let set = scripts();
    let font = write_font(&set, &options("ehloat", 5), FontFormat::Ttf).unwrap();
    let joins = FontJoins::of(&set).unwrap();
    let a = joins.entries[&'a'].group + 1;
    let medial = format!("a.medi.1.{a}");
    let expected: Vec<String> = [
        format!("a.init.{a}"),
        format!("{medial}.alt1"),
        format!("{medial}.alt2"),
        format!("{medial}.alt3"),
        format!("{medial}.alt4"),
        "a.fina.1".to_owned(),
    ]
    .into();
    assert_eq!(shaped(&font, "aaaaaa", &[]), expected);
    let hello = shaped(&font, "hello hello", &[]);
    assert_eq!(hello.len(), 11, "{hello:?}");
    assert_ne!(hello[..5], hello[6..], "{hello:?}");
    assert!(hello[0].starts_with("h.init."), "{hello:?}");
    // Glyph i takes alternate i mod 5, but the space steps back by one: the second word
    // starts where the first ended.
    let alternates: Vec<usize> = hello
        .iter()
        .map(|name| name.split(".alt").nth(1).map_or(0, |j| j.parse().unwrap()))
        .collect();
    assert_eq!(alternates, [0, 1, 2, 3, 4, 3, 4, 0, 1, 2, 3], "{hello:?}");
    assert!(hello[5].starts_with("space"), "{hello:?}");
    assert_eq!(
        shaped(&font, "hello", &["-calt"]),
        ["h", "e", "l", "l", "o"]
    );
    // "th" is a ligature (its joined movement is not its forms'), "he" is not (the pair's
    // own movement knots into the e): "the" is two glyphs; without `liga`, three.
    let the = shaped(&font, "the", &[]);
    assert_eq!(the.len(), 2, "{the:?}");
    assert!(
        the[0].starts_with("t_h.init.") && the[1].starts_with("e.fina."),
        "{the:?}"
    );
    assert_eq!(shaped(&font, "the", &["-calt", "-liga"]), ["t", "h", "e"]);
    let unjoined = FontOptions {
        join: false,
        ..options("ehloa", 5)
    };
    let font = write_font(&set, &unjoined, FontFormat::Ttf).unwrap();
    let a = shaped(&font, "aaaaaa", &[]);
    assert_eq!(a, ["a", "a.alt1", "a.alt2", "a.alt3", "a.alt4", "a"]);
}

/// A joined word's glyphs are the forms its neighbours ask for: each letter after a letter
/// that leaves, entered from that letter's band; each letter before one that can be entered,
/// leaving into that letter's group; a word's first letter from rest, its last to rest.
#[test]
fn joined_words_take_the_forms_their_neighbours_ask_for() {
    let set = scripts();
    let joins = FontJoins::of(&set).unwrap();
    let text = "minimum cursive banana";
    let spec = font_spec(&set, &options("abcimnuvrse", 2)).unwrap();
    let font = ductus_opentype::ttf(&spec).unwrap();
    let glyphs = shaped(&font, text, &[]);
    let chars: Vec<char> = text.chars().collect();
    // Each glyph stands for a letter or a ligature's two (its name says which).
    let mut i = 0;
    for name in &glyphs {
        let c = chars[i];
        let base = name.split(".alt").next().unwrap();
        let ligature = base.split('.').next().unwrap().contains('_');
        let len = if ligature { 2 } else { 1 };
        if c == ' ' {
            assert!(name.starts_with("space"), "{name}");
            i += 1;
            continue;
        }
        let last = chars[i + len - 1];
        let before = i.checked_sub(1).map(|k| chars[k]).filter(|p| *p != ' ');
        let after = chars.get(i + len).copied().filter(|n| *n != ' ');
        let entered = joins.entries.get(&c);
        let entry = before
            .and_then(|p| joins.exits.get(&p).copied())
            .filter(|b| entered.is_some_and(|e| e.bands.contains(b)));
        let exit = after
            .filter(|_| joins.exits.contains_key(&last))
            .and_then(|n| joins.entries.get(&n))
            .filter(|e| e.bands.contains(&joins.exits[&last]))
            .map(|e| e.group);
        let form = Form {
            next: ligature.then_some(last),
            entry,
            exit,
            ..Form::plain(c)
        };
        assert_eq!(base, form_name(form, 0), "{text:?} at {i}: {glyphs:?}");
        i += len;
    }
    assert_eq!(i, chars.len(), "{glyphs:?}");
    // Every letter of these words joins on both sides but at the ends.
    assert!(
        glyphs[1].contains(".medi.") && glyphs[0].contains(".init."),
        "{glyphs:?}"
    );
    assert!(
        glyphs.iter().filter(|g| g.contains(".fina.")).count() == 3,
        "{glyphs:?}"
    );
    // The ligatures the font has are made wherever their letters meet.
    for ligature in &spec.ligatures {
        let name = |g: u16| spec.glyphs[usize::from(g)].name.clone();
        let pair = format!(
            "{}{}",
            name(ligature.components[0]),
            name(ligature.components[1])
        );
        let seen = glyphs.iter().any(|g| g.starts_with(&name(ligature.glyph)));
        assert_eq!(text.contains(&pair), seen, "{pair}: {glyphs:?}");
    }
}

/// Each form is its own writing of the letter: outlines differ from one alternate to the next
/// by more than rounding, all stay within the letter's box, and advances are the plan's.
#[test]
fn alternates_are_different_writings_of_the_letter() {
    let set = scripts();
    let unjoined = FontOptions {
        join: false,
        ..options("o", 4)
    };
    let spec = font_spec(&set, &unjoined).unwrap();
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
            + (boxes[j].y0 - boxes[0].y0).abs()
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
    // Joined forms and the ligatures th, an, en; and the single-line pen's SVG table.
    let opts = options("abcehnt", 3);
    let on = |threads: usize, opts: &FontOptions| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| write_font(&set, opts, FontFormat::Woff2).unwrap())
    };
    let one = on(1, &opts);
    assert_eq!(one, on(3, &opts));
    let single = FontOptions {
        pen: FontPen::SingleLine,
        ..opts.clone()
    };
    assert_eq!(on(1, &single), on(3, &single));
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
    let forms = write_forms(&set, &opts, false).unwrap();
    assert!(forms.forms.iter().all(Form::is_plain));
    for (i, c) in forms.plain() {
        let glyph = read.glyph(c).unwrap();
        assert_eq!(
            glyph.advance,
            (set.glyphs[&c].advance * forms.per_unit * 10.0).round() / 10.0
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

/// Every join of the cursive font meets: for every letter leaving into a group and every
/// letter of that group entered from its band, in every alternate, the pen's centerlines meet
/// within a twentieth of a font unit (the outline is rounded to whole units) with no turn, and both outlines cover the junction and
/// the pen's path for [`JOIN_OVERLAP`] on either side of it.
#[test]
fn joined_forms_meet_in_position_tangent_and_ink() {
    let set = scripts();
    let opts = options("abcdefghijklmnopqrstuvwxyz", 2);
    let forms = write_forms(&set, &opts, true).unwrap();
    let spec = font_spec(&set, &opts).unwrap();
    let joins = &forms.joins;
    let outline = |f: usize, j: usize| {
        let name = form_name(forms.forms[f], j);
        &spec.glyphs.iter().find(|g| g.name == name).unwrap().outline
    };
    let to_font = |p: [f64; 2]| kurbo::Point::new(p[0] * forms.per_mm, -p[1] * forms.per_mm);
    let (mut gap, mut turn, mut pairs): (f64, f64, usize) = (0.0, 0.0, 0);
    for j in 0..2 {
        let strokes = &forms.written[j];
        for (fa, a) in forms.forms.iter().enumerate() {
            let Some(group) = a.exit else { continue };
            // A ligature's advance is its two letters' (the embedded sets have no kerning).
            let advance: f64 = a
                .letters()
                .iter()
                .map(|c| set.glyphs[c].advance)
                .sum::<f64>()
                * forms.per_unit;
            let last = strokes[fa].iter().rfind(|s| !s.delayed).unwrap();
            let end = to_font(*last.points.last().unwrap());
            let v = last.velocities.last().unwrap();
            let out = kurbo::Vec2::new(v[0], -v[1]).normalize();
            for (fb, b) in forms.forms.iter().enumerate() {
                let Some(entered) = joins.entries.get(&b.letter) else {
                    continue;
                };
                if b.entry != Some(joins.exits[&a.last()]) || entered.group != group {
                    continue;
                }
                let first = strokes[fb].iter().find(|s| !s.delayed).unwrap();
                let start = to_font(first.points[0]) + kurbo::Vec2::new(advance, 0.0);
                let v = first.velocities[0];
                let into = kurbo::Vec2::new(v[0], -v[1]).normalize();
                gap = gap.max(start.distance(end));
                turn = turn.max(
                    ductus_maths::atan2(out.cross(into), out.dot(into))
                        .abs()
                        .to_degrees(),
                );
                pairs += 1;
                // The ink of both glyphs covers the junction and the path either side of it.
                let next = kurbo::Affine::translate((advance, 0.0)) * outline(fb, j).clone();
                for s in [-0.9, 0.0, 0.9] {
                    let p = end + out * (s * JOIN_OVERLAP);
                    assert_ne!(outline(fa, j).winding(p), 0, "{a:?} at {p:?}");
                    assert_ne!(next.winding(p), 0, "{b:?} at {p:?}");
                }
            }
        }
    }
    eprintln!("{pairs} joins: centerlines within {gap} units, turning {turn}°");
    assert!(pairs > 2 * 26 * 20, "{pairs} joins");
    assert!(gap < 0.05, "the centerlines are {gap} units apart");
    assert!(turn < 0.01, "the pen turns {turn}° at a join");
}

/// A single-line font: each glyph's OpenType-SVG drawing is its centerline (y down, whole
/// units, within the SVG tolerance and the rounding), stroked [`LINE_WIDTH`] wide, and the
/// `glyf` fallback is the line pen's outline.
#[test]
fn single_line_fonts_draw_the_centerlines_in_svg() {
    let set = scripts();
    let opts = FontOptions {
        pen: FontPen::SingleLine,
        ..options("ox", 2)
    };
    let spec = font_spec(&set, &opts).unwrap();
    let forms = write_forms(&set, &opts, true).unwrap();
    let width = format!("stroke-width=\"{:.1}\"", LINE_WIDTH * forms.per_mm);
    for (f, form) in forms.forms.iter().enumerate() {
        for j in 0..2 {
            let name = form_name(*form, j);
            let glyph = spec.glyphs.iter().find(|g| g.name == name).unwrap();
            let svg = glyph.svg.as_deref().unwrap();
            assert!(
                svg.contains(&width) && svg.contains("fill=\"none\""),
                "{name}: {svg}"
            );
            assert!(
                !glyph.outline.elements().is_empty(),
                "{name}: no fallback outline"
            );
            let d = svg.split("d=\"").nth(1).unwrap().split('"').next().unwrap();
            let strokes = &forms.written[j][f];
            assert_eq!(
                d.matches('M').count(),
                strokes.len(),
                "{name}: a subpath per stroke"
            );
            // The segments of each subpath: "Mx y" then relative "l dx dy dx dy …" (whole
            // font units, y down).
            let mut segments: Vec<kurbo::Line> = Vec::new();
            for subpath in d.split('M').filter(|p| !p.trim().is_empty()) {
                // After the first pair, an explicit `l`: bare pairs would be absolute.
                let pairs = subpath.split(' ').filter(|t| !t.is_empty()).count();
                assert!(pairs <= 2 || subpath.contains('l'), "{name}: {subpath}");
                let numbers: Vec<f64> = subpath
                    .replace('l', " ")
                    .split(' ')
                    .filter(|t| !t.is_empty())
                    .map(|t| t.parse().unwrap())
                    .collect();
                let mut at = kurbo::Point::new(numbers[0], numbers[1]);
                let mut points = vec![at];
                for step in numbers[2..].chunks(2) {
                    at += kurbo::Vec2::new(step[0], step[1]);
                    points.push(at);
                }
                segments.extend(points.windows(2).map(|w| kurbo::Line::new(w[0], w[1])));
            }
            // Every sample of the pen lies near the drawn polyline.
            for stroke in strokes {
                for &[x, y] in &stroke.points {
                    let p = kurbo::Point::new(x * forms.per_mm, y * forms.per_mm);
                    let near = segments
                        .iter()
                        .map(|s| kurbo::ParamCurveNearest::nearest(s, p, 1e-6).distance_sq)
                        .fold(f64::INFINITY, f64::min)
                        .sqrt();
                    assert!(near < SVG_TOLERANCE + 1.0, "{name}: {p:?} is {near} away");
                }
            }
        }
    }
    // The other pens draw no SVG.
    let brush = font_spec(&set, &options("o", 1)).unwrap();
    assert!(brush.glyphs.iter().all(|g| g.svg.is_none()));
}
