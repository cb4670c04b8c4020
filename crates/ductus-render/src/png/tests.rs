use super::*;
use crate::svg::{Page, SvgOptions, SvgWriter};

/// A page of `page` with the given strokes, default options.
fn page_svg(page: Page, strokes: &[&[[f64; 2]]]) -> Vec<u8> {
    let mut svg = SvgWriter::new(Vec::new(), page, &SvgOptions::default(), None, None).unwrap();
    svg.begin_layer("ink").unwrap();
    for stroke in strokes {
        svg.stroke(stroke).unwrap();
    }
    svg.finish().unwrap()
}

/// Decodes a PNG to luma (BT.601 as in `svg_to_gray`), checking it is opaque.
fn decode(png: &[u8]) -> GrayImage {
    let pixmap = Pixmap::decode_png(png).unwrap();
    let pixels = pixmap
        .pixels()
        .iter()
        .map(|p| {
            assert_eq!(p.alpha(), 255, "white paper is opaque");
            let l =
                299 * u32::from(p.red()) + 587 * u32::from(p.green()) + 114 * u32::from(p.blue());
            ((l + 500) / 1000) as u8
        })
        .collect();
    GrayImage {
        width: pixmap.width(),
        height: pixmap.height(),
        pixels,
    }
}

/// Pixel centres (x, y) in mm of the pixels darker than half grey.
fn dark_pixels(image: &GrayImage, dpi: f64) -> Vec<[f64; 2]> {
    let mm = 25.4 / dpi;
    let mut dark = Vec::new();
    for y in 0..image.height {
        for x in 0..image.width {
            if image.get(x, y).unwrap() < 128 {
                dark.push([(f64::from(x) + 0.5) * mm, (f64::from(y) + 0.5) * mm]);
            }
        }
    }
    dark
}

#[test]
fn a_horizontal_stroke_lands_on_its_row() {
    let page = Page {
        width: 50.0,
        height: 30.0,
    };
    // 10 mm long, 15 mm from the top, from x = 20 mm to 30 mm.
    let (x0, x1, y) = (20.0, 30.0, 15.0);
    let svg = page_svg(page, &[&[[x0, y], [x1, y]]]);
    for dpi in [96.0, 300.0, 600.0] {
        let png = svg_to_png(&svg, dpi).unwrap();
        let image = decode(&png);
        assert_eq!(image, svg_to_gray(&svg, dpi).unwrap(), "PNG and grey agree");
        for (got, mm) in [(image.width, page.width), (image.height, page.height)] {
            let want = mm / 25.4 * dpi;
            assert!(
                (f64::from(got) - want).abs() <= 1.0,
                "{got} px for {mm} mm at {dpi} dpi"
            );
        }
        let pixel = 25.4 / dpi;
        // Ink only within half a pen width (and a pixel of antialiasing) of the stroke.
        let reach = 0.35 / 2.0 + pixel;
        let dark = dark_pixels(&image, dpi);
        assert!(!dark.is_empty());
        for [px, py] in &dark {
            assert!(
                (py - y).abs() <= reach && *px >= x0 - reach && *px <= x1 + reach,
                "ink at ({px:.2}, {py:.2}) mm at {dpi} dpi"
            );
        }
        // And ink all along it, on the row through the stroke's centre line.
        let row = (y / pixel) as u32;
        let mut x = x0 + 0.5;
        while x < x1 - 0.5 {
            let luma = image.get((x / pixel) as u32, row).unwrap();
            assert!(
                luma < 128,
                "no ink at x = {x} mm at {dpi} dpi (luma {luma})"
            );
            x += pixel;
        }
        // Paper elsewhere.
        assert_eq!(image.get(0, 0), Some(255));
        assert_eq!(image.get(image.width - 1, image.height - 1), Some(255));
    }
}

#[test]
fn a_dot_is_drawn() {
    let svg = page_svg(Page::A4, &[&[[100.0, 100.0]]]);
    let image = svg_to_gray(&svg, 300.0).unwrap();
    let dark = dark_pixels(&image, 300.0);
    assert!(!dark.is_empty(), "a one-point stroke leaves ink");
    for [x, y] in dark {
        assert!(
            ductus_maths::hypot(x - 100.0, y - 100.0) < 0.35,
            "ink at ({x}, {y}) mm"
        );
    }
}

#[test]
fn sizes_in_pixels() {
    // A4 at common resolutions: the figures of any print dialog.
    for (dpi, width, height) in [
        (72.0, 595, 842),
        (96.0, 794, 1123),
        (150.0, 1240, 1754),
        (300.0, 2480, 3508),
    ] {
        let image = svg_to_gray(&page_svg(Page::A4, &[]), dpi).unwrap();
        assert_eq!((image.width, image.height), (width, height), "{dpi} dpi");
        assert!(image.pixels.iter().all(|&p| p == 255));
        assert_eq!(image.pixels.len(), (width * height) as usize);
    }
    // A tiny page at a low resolution still has a pixel.
    let tiny = Page {
        width: 0.1,
        height: 0.1,
    };
    let image = svg_to_gray(&page_svg(tiny, &[]), 1.0).unwrap();
    assert_eq!((image.width, image.height), (1, 1));
}

#[test]
fn bad_input_is_an_error_that_says_what_and_why() {
    let good = page_svg(Page::A4, &[&[[1.0, 1.0], [2.0, 2.0]]]);
    let a0 = page_svg(
        Page {
            width: 841.0,
            height: 1189.0,
        },
        &[],
    );
    let huge = br#"<svg xmlns="http://www.w3.org/2000/svg" width="1e30mm" height="1e30mm"/>"#;
    let cases: Vec<(&str, &[u8], f64, &str)> = vec![
        ("empty", b"", 96.0, "invalid SVG"),
        ("garbage", b"\x00\x01garbage \xff\xfe", 96.0, "invalid SVG"),
        ("not UTF-8", b"<svg \xff\xfe/>", 96.0, "invalid SVG"),
        ("text", b"hello, world", 96.0, "invalid SVG"),
        ("truncated", &good[..good.len() / 2], 96.0, "invalid SVG"),
        ("gzip", b"\x1f\x8b\x08\x00garbage", 96.0, "invalid SVG"),
        (
            "zero size",
            br#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="5"/>"#,
            96.0,
            "invalid SVG",
        ),
        ("zero dpi", &good, 0.0, "option `dpi`: 0 dpi"),
        ("negative dpi", &good, -300.0, "option `dpi`"),
        ("NaN dpi", &good, f64::NAN, "option `dpi`"),
        ("infinite dpi", &good, f64::INFINITY, "option `dpi`"),
        ("absurd dpi", &good, 1e6, "at most 2400"),
        (
            "A0 at the highest dpi",
            &a0,
            MAX_DPI,
            "beyond the limit of 100000000 pixels",
        ),
        ("a page of 10^30 mm", huge, 1.0, "beyond the limit"),
    ];
    for (name, svg, dpi, message) in cases {
        for result in [
            svg_to_png(svg, dpi).map(drop),
            svg_to_gray(svg, dpi).map(drop),
        ] {
            let text = result.expect_err(name).to_string();
            assert!(text.contains(message), "{name}: {text:?} lacks {message:?}");
        }
    }
    // The largest resolution is allowed where the image stays within bounds.
    let small = page_svg(
        Page {
            width: 20.0,
            height: 10.0,
        },
        &[],
    );
    assert!(svg_to_png(&small, MAX_DPI).is_ok());
}

#[test]
fn images_are_never_read_from_files() {
    // A black square in a file, named by an <image>: usvg's default options would read it.
    let path = std::env::temp_dir().join(format!("ductus-render-{}-black.svg", std::process::id()));
    std::fs::write(
        &path,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><rect width="10" height="10"/></svg>"#,
    )
    .unwrap();
    let svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"
            width="10mm" height="10mm" viewBox="0 0 10 10"><image xlink:href="{}" width="10" height="10"/></svg>"#,
        path.display()
    );
    let default = usvg::Tree::from_str(&svg, &usvg::Options::default());
    let image = svg_to_gray(svg.as_bytes(), 96.0);
    std::fs::remove_file(&path).unwrap();
    fn loaded(g: &usvg::Group) -> bool {
        g.children().iter().any(|n| match n {
            usvg::Node::Image(_) => true,
            usvg::Node::Group(g) => loaded(g),
            _ => false,
        })
    }
    assert!(
        loaded(default.unwrap().root()),
        "the control: usvg reads the file by default"
    );
    assert!(image.unwrap().pixels.iter().all(|&p| p == 255));
}
