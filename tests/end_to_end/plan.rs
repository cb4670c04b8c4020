//! `ductus plan`: sources fitted into glyph-set files, previews, errors that write nothing.

use ductus_plan::fit::DEFAULT_FIDELITY;
use ductus_plan::{FitOptions, GlyphSet, fit_source};

use crate::{ductus, entries, font, scratch, stderr};

fn targets(set: &GlyphSet) -> usize {
    set.glyphs
        .values()
        .flat_map(|g| &g.strokes)
        .map(|s| s.targets.len())
        .sum()
}

#[test]
fn a_jhf_subset_becomes_the_set_fit_source_builds() {
    let dir = scratch("plan-subset");
    let out_path = dir.join("script.json");
    let licence = font("hershey/COPYRIGHT");
    let out = ductus()
        .arg("plan")
        .arg(font("hershey/scripts.jhf"))
        .args(["--chars", "abca", "--name", "Hershey Script", "-o"])
        .arg(&out_path)
        .arg("--licence-file")
        .arg(&licence)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty(), "-o writes nothing to stdout");
    let summary = stderr(&out);
    assert!(summary.contains("planned 3 glyphs"), "{summary}");
    assert!(!summary.contains("warning"), "{summary}");
    let text = std::fs::read_to_string(&out_path).unwrap();
    let set = GlyphSet::from_json(&text).unwrap();
    assert_eq!(set.glyphs.keys().collect::<String>(), "abc");
    assert_eq!(set.source, "scripts.jhf", "the file name, not the path");
    assert_eq!(set.name, "Hershey Script");
    let copyright = std::fs::read_to_string(&licence).unwrap();
    assert_eq!(set.licence, copyright.trim());
    assert_eq!(entries(&dir), ["script.json"], "no temporary file left");

    // Byte for byte what the library's sequential `fit_source` builds, with the CLI's metadata.
    let data = std::fs::read(font("hershey/scripts.jhf")).unwrap();
    let source = ductus_font::read(&data, ductus_font::SourceFormat::Jhf).unwrap();
    let mut expected = fit_source(&source, Some(&['a', 'b', 'c']), &FitOptions::default())
        .unwrap()
        .set;
    expected.source = "scripts.jhf".into();
    expected.name = "Hershey Script".into();
    expected.licence = copyright.trim().into();
    assert_eq!(text, expected.to_json());
}

#[test]
fn without_chars_every_glyph_is_planned_to_stdout() {
    let path = font("drawings/id-named.svg");
    let out = ductus().arg("plan").arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let set = GlyphSet::from_json(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
    let data = std::fs::read(&path).unwrap();
    let source = ductus_font::read(&data, ductus_font::SourceFormat::SvgDrawing).unwrap();
    assert_eq!(
        set.glyphs.keys().collect::<String>(),
        source.glyphs.keys().collect::<String>()
    );
    assert!(set.glyphs.len() >= 4, "{:?}", set.glyphs.keys());
    assert_eq!(set.source, "id-named.svg");
    assert_eq!(set.units_per_em, 100.0);
    // The drawing carries no licence: "unknown", with a warning.
    assert_eq!(set.licence, "unknown");
    assert!(stderr(&out).contains("warning: "), "{}", stderr(&out));
}

#[test]
fn missing_characters_are_listed_and_nothing_is_written() {
    let dir = scratch("plan-missing");
    let out = ductus()
        .arg("plan")
        .arg(font("hershey/scripts.jhf"))
        .args(["--chars", "aé€é", "-o"])
        .arg(dir.join("plan.json"))
        .arg("--preview")
        .arg(dir.join("sheet.svg"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains("scripts.jhf"), "{err}");
    assert!(
        err.contains("no glyph for 'é' (U+00E9), '€' (U+20AC)\n"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[test]
fn unreadable_sources_fail_naming_the_file() {
    let dir = scratch("plan-broken");
    let garbage = dir.join("garbage.ttf");
    std::fs::write(&garbage, b"\0\x01\0\0 this is not a font at all").unwrap();
    // Sparse: the size check must refuse it from its metadata, before reading 64 MiB.
    let huge = dir.join("huge.jhf");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(ductus_font::MAX_SOURCE_BYTES as u64 + 1)
        .unwrap();
    let cases = [
        (garbage, "not a readable TrueType/OpenType font"),
        (huge, "exceeds the limit"),
        (dir.join("absent.jhf"), "cannot open"),
        (font("broken/jhf-truncated.jhf"), "line 3"),
        (font("broken/jhf-empty.jhf"), "no usable glyphs"),
        (font("broken/svg-malformed.svg"), "not a usable SVG drawing"),
        (font("broken/svgfont-bad-d.svg"), "glyph b"),
    ];
    for (path, reason) in cases {
        let output = dir.join("plan.json");
        let out = ductus()
            .arg("plan")
            .arg(&path)
            .arg("-o")
            .arg(&output)
            .output()
            .unwrap();
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{path:?}: {err}");
        let first = err.lines().find(|l| l.starts_with("error: ")).unwrap_or("");
        assert!(
            first.starts_with(&format!("error: {}: ", path.display())),
            "{err}"
        );
        assert!(first.contains(reason), "{path:?}: {err}");
        assert!(!output.exists());
    }
}

#[test]
fn bad_options_and_unwritable_outputs_fail() {
    let dir = scratch("plan-options");
    let jhf = font("hershey/scripts.jhf");
    let run = |args: &[&str]| ductus().arg("plan").arg(&jhf).args(args).output().unwrap();
    // Argument errors are usage errors (exit 2).
    for args in [
        &["--fidelity", "1.5"][..],
        &["--fidelity", "x"],
        &["--variation", "wght"],
        &["--variation", "toolong=3"],
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
    let out = run(&["--face", "1"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("OpenType fonts only"),
        "{}",
        stderr(&out)
    );
    let out = run(&["--chars", ""]);
    assert_eq!(out.status.code(), Some(1));
    let empty = dir.join("empty-licence.txt");
    std::fs::write(&empty, " \n").unwrap();
    let out = ductus()
        .arg("plan")
        .arg(&jhf)
        .arg("--licence-file")
        .arg(&empty)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("licence file is empty"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_file(&empty).unwrap();

    // A directory that does not exist, for the plan or for the preview: neither file is written.
    let good = dir.join("plan.json");
    let missing = dir.join("no-such-dir");
    for (plan, preview) in [
        (missing.join("plan.json"), dir.join("sheet.svg")),
        (good.clone(), missing.join("sheet.svg")),
    ] {
        let out = ductus()
            .arg("plan")
            .arg(&jhf)
            .args(["--chars", "ab", "-o"])
            .arg(&plan)
            .arg("--preview")
            .arg(&preview)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        assert!(stderr(&out).contains("no-such-dir"), "{}", stderr(&out));
        assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    }
    // An output that is the source itself is refused, and the source stays as it was.
    let copy = dir.join("copy.jhf");
    std::fs::copy(&jhf, &copy).unwrap();
    let out = ductus()
        .arg("plan")
        .arg(&copy)
        .args(["--chars", "a", "--preview"])
        .arg(&copy)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("is the source"), "{}", stderr(&out));
    assert_eq!(std::fs::read(&copy).unwrap(), std::fs::read(&jhf).unwrap());
    assert!(
        (0.0..=1.0).contains(&DEFAULT_FIDELITY),
        "the help's default is in range"
    );
}

#[test]
fn the_preview_parses_and_shows_one_ellipse_per_target() {
    let dir = scratch("plan-preview");
    let (plan, sheet) = (dir.join("plan.json"), dir.join("sheet.svg"));
    let out = ductus()
        .arg("plan")
        .arg(font("hershey/scripts.jhf"))
        .args(["--chars", "ijg&<", "-o"])
        .arg(&plan)
        .arg("--preview")
        .arg(&sheet)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let set = GlyphSet::from_json(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    let svg = std::fs::read_to_string(&sheet).unwrap();
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    assert!(tree.size().width() > 0.0);
    assert!(svg.contains(r#"width="125.000mm" height="25.000mm" viewBox="0 0 125.000 25.000""#));
    assert_eq!(svg.matches("<ellipse ").count(), targets(&set));
    let strokes = || set.glyphs.values().flat_map(|g| &g.strokes);
    assert_eq!(svg.matches("<polyline ").count(), strokes().count());
    let delayed = strokes()
        .filter(|s| s.kind == ductus_plan::StrokeKind::Delayed)
        .count();
    assert_eq!(svg.matches("stroke-dasharray").count(), delayed);
    assert_eq!(svg.matches(r#"<g id="glyph-"#).count(), 5);
    assert!(
        svg.contains("&amp;") && svg.contains("&lt;"),
        "labels escaped"
    );
    // The source paths are drawn even before the fit has strokes.
    assert!(svg.contains("<path d=\"M"), "grey source paths");
}

#[test]
fn output_is_byte_identical_at_one_and_two_threads() {
    let dir = scratch("plan-threads");
    let run = |threads: &str| {
        let sheet = dir.join(format!("sheet-{threads}.svg"));
        let out = ductus()
            .env("RAYON_NUM_THREADS", threads)
            .arg("plan")
            .arg(font("hershey/scripts.jhf"))
            .args(["--chars", "abdefghijkltxyzABQ019"])
            .arg("--preview")
            .arg(&sheet)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        (out.stdout, std::fs::read(&sheet).unwrap())
    };
    let (one, two) = (run("1"), run("2"));
    assert!(one.0 == two.0, "the plan differs between 1 and 2 threads");
    assert!(
        one.1 == two.1,
        "the preview differs between 1 and 2 threads"
    );
}

/// Fidelity once `ductus_font::pen_strokes` returns strokes: every glyph of a stroke font gets
/// strokes and targets, and the worst deviation stays within the tolerance `--fidelity` asks for
/// (a few glyphs may hit the target cap; the summary names the worst).
#[test]
fn glyphs_have_strokes_within_the_tolerance() {
    let out = ductus()
        .arg("plan")
        .arg(font("hershey/scripts.jhf"))
        .args(["--chars", "abcdefg", "--fidelity", "0.5"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let set = GlyphSet::from_json(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
    for (c, g) in &set.glyphs {
        assert!(!g.strokes.is_empty(), "{c:?} has no strokes");
    }
    assert!(targets(&set) >= 2 * set.glyphs.len());
    // "worst deviation X % em ('c')": within the 1.7 % em tolerance of fidelity 0.5, with slack
    // (the tolerance is a goal: where no target helps, a glyph keeps its closest plan, `a` at
    // 2.7 %).
    let summary = stderr(&out);
    let worst: f64 = summary
        .split("worst deviation ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{summary}"));
    let tolerance = 100.0
        * FitOptions {
            fidelity: 0.5,
            ..FitOptions::default()
        }
        .tolerance();
    assert!(worst <= 2.0 * tolerance, "{summary}");
}

/// Faces, variations and broken fonts once the TrueType reader and its fixtures
/// (`tests/fonts/outline/`, `tests/fonts/broken/*.ttf` of branch `font-ttf`) are merged.
#[test]
fn faces_and_variations_reach_the_reader() {
    let plan = |args: &[&str]| ductus().arg("plan").args(args).output().unwrap();
    let path = |name: &str| font(name).to_string_lossy().into_owned();
    let ttc = path("outline/SingleLine.ttc");
    let out = plan(&[&ttc, "--face", "1", "--chars", "o"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        !stderr(&out).contains("note: "),
        "a single-line font is not filled"
    );
    let out = plan(&[&ttc, "--face", "5", "--chars", "o"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("face index 5"), "{}", stderr(&out));

    let vf = path("outline/Stems-VF.otf");
    let light = plan(&[&vf, "--chars", "l"]);
    let bold = plan(&[&vf, "--chars", "l", "--variation", "wght=800"]);
    assert!(light.status.success() && bold.status.success());
    assert!(
        light.stdout != bold.stdout,
        "the variation changes the plan"
    );
    let out = plan(&[&vf, "--variation", "wdth=80"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("`wdth`"), "{}", stderr(&out));

    // Kerning pairs among the planned characters, as `fit_source` carries them over.
    let inter = path("outline/Inter-roman-subset.var.ttf");
    let out = plan(&[&inter, "--chars", "AVTo"]);
    assert!(out.status.success(), "{}", stderr(&out));
    // A filled font: its strokes are centerlines, with the outline's stroke width.
    let planned = String::from_utf8(out.stdout.clone()).unwrap();
    assert!(planned.contains("\"width\""), "{planned}");
    let source = ductus_font::read(
        &std::fs::read(&inter).unwrap(),
        ductus_font::SourceFormat::OpenType,
    )
    .unwrap();
    let mut expected = fit_source(&source, Some(&['A', 'V', 'T', 'o']), &FitOptions::default())
        .unwrap()
        .set;
    assert!(expected.glyphs.values().any(|g| !g.kerning.is_empty()));
    expected.source = "Inter-roman-subset.var.ttf".into();
    let set = GlyphSet::from_json(std::str::from_utf8(&out.stdout).unwrap()).unwrap();
    expected.licence = set.licence.clone();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), expected.to_json());

    for broken in ["broken/random-bytes.ttf", "broken/empty.ttf"] {
        let out = plan(&[&path(broken)]);
        assert_eq!(out.status.code(), Some(1), "{broken}");
        let err = stderr(&out);
        assert!(
            err.starts_with(&format!("error: {}: ", path(broken))),
            "{err}"
        );
    }
}

/// Every mapped glyph of every filled test font plans without error (DejaVu Sans: 5 918 glyphs
/// of Latin, Greek, Cyrillic and symbols), and the sets validate.
#[test]
fn every_glyph_of_every_filled_font_plans() {
    let dir = scratch("plan-filled-all");
    for name in [
        "DejaVuSans.ttf",
        "DancingScript-Regular.otf",
        "Allura-Regular.ttf",
        "Ecolier-court.ttf",
    ] {
        let path = font(&format!("outline/{name}"));
        let out = ductus()
            .args(["plan", path.to_str().unwrap(), "-o", "all.json"])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let set = ductus_plan::GlyphSet::from_json(
            &std::fs::read_to_string(dir.join("all.json")).unwrap(),
        )
        .unwrap();
        let source = ductus_font::read(
            &std::fs::read(&path).unwrap(),
            ductus_font::SourceFormat::OpenType,
        )
        .unwrap();
        assert_eq!(set.glyphs.len(), source.glyphs.len(), "{name}");
    }
}
