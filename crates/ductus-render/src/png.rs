//! Pixels from an SVG: PNG files and grey images, on white paper.
//!
//! The SVG is read by usvg, which honours real units (a `width="210mm"` page is 210 mm wide),
//! and drawn by resvg at the resolution asked for, on an opaque white background: plotter
//! strokes are ink on transparent otherwise, and white paper is what OCR and people expect.
//! Without resvg's `text` and `raster-images` features, `<text>` and bitmap `<image>`
//! elements are not drawn; images are never loaded from files (only the CLI touches the file
//! system).

use resvg::tiny_skia::{Color, Pixmap, Transform};
use resvg::usvg;

use crate::{Error, Result};

#[cfg(test)]
mod tests;

/// Highest resolution, dots per inch: 2400, that of photo imagesetters, eight times what OCR
/// wants (300). Beyond it the number is a mistake (dots per millimetre or per metre).
pub const MAX_DPI: f64 = 2400.0;

/// Largest image, pixels: 100 million, 400 MB of RGBA while drawing, an A4 page at 1000 dpi.
/// Larger is a mistake rather than a picture, and would exhaust memory in a batch.
pub const MAX_PIXELS: u64 = 100_000_000;

/// usvg's own unit: CSS pixels, 96 to the inch.
const CSS_DPI: f64 = 96.0;

/// A grey image, one byte per pixel, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrayImage {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `width × height` luma values (0 black, 255 white), row after row.
    pub pixels: Vec<u8>,
}

impl GrayImage {
    /// The luma of the pixel in column `x`, row `y`, or `None` outside the image.
    pub fn get(&self, x: u32, y: u32) -> Option<u8> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let index = y as usize * self.width as usize + x as usize;
        self.pixels.get(index).copied()
    }
}

/// Draws `svg` at `dpi` dots per inch on white and encodes it as an 8-bit RGBA PNG.
///
/// The image is `width × dpi / 25.4` pixels wide for a page `width` mm wide (rounded, at least
/// one pixel); the same for the height. Errors: bytes that are not an SVG (with usvg's
/// reason), a `dpi` that is not positive or beyond [`MAX_DPI`], an image beyond
/// [`MAX_PIXELS`].
///
/// ```
/// use ductus_render::png::svg_to_png;
///
/// let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="25.4mm" height="10mm"
///     viewBox="0 0 25.4 10"><path d="M 2,5 L 23,5" stroke="black"/></svg>"#;
/// let png = svg_to_png(svg, 300.0)?;
/// assert!(png.starts_with(b"\x89PNG"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn svg_to_png(svg: &[u8], dpi: f64) -> Result<Vec<u8>> {
    render(svg, dpi)?
        .encode_png()
        .map_err(|e| Error::Png(e.to_string()))
}

/// Draws `svg` at `dpi` dots per inch on white, as [`svg_to_png`] does, and gives the luma of
/// every pixel (ITU-R BT.601 weights, as the `L` mode of common imaging libraries).
pub fn svg_to_gray(svg: &[u8], dpi: f64) -> Result<GrayImage> {
    let pixmap = render(svg, dpi)?;
    // Opaque after the white fill: premultiplied and straight colours are the same.
    let pixels = pixmap
        .pixels()
        .iter()
        .map(|p| {
            let luma = 299 * u32::from(p.red())
                + 587 * u32::from(p.green())
                + 114 * u32::from(p.blue())
                + 500;
            // At most 255: the weights sum to 1000.
            (luma / 1000) as u8
        })
        .collect();
    Ok(GrayImage {
        width: pixmap.width(),
        height: pixmap.height(),
        pixels,
    })
}

/// Parses and draws `svg` on a white pixmap at `dpi`.
fn render(svg: &[u8], dpi: f64) -> Result<Pixmap> {
    if !(dpi.is_finite() && dpi > 0.0 && dpi <= MAX_DPI) {
        return Err(Error::Option {
            name: "dpi",
            reason: format!("{dpi} dpi; the resolution must be positive and at most {MAX_DPI}"),
        });
    }
    let options = usvg::Options {
        image_href_resolver: usvg::ImageHrefResolver {
            resolve_string: Box::new(|_, _| None),
            ..usvg::ImageHrefResolver::default()
        },
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_data(svg, &options).map_err(|e| Error::Svg(e.to_string()))?;
    let scale = dpi / CSS_DPI;
    let size = tree.size();
    let side = |css_px: f32| (f64::from(css_px) * scale).round().max(1.0);
    let (width, height) = (side(size.width()), side(size.height()));
    // Compared as floats first: a side of 10³⁰ px does not fit any integer.
    if width * height > MAX_PIXELS as f64 {
        return Err(Error::TooManyPixels {
            width: width as u64,
            height: height as u64,
            dpi,
            limit: MAX_PIXELS,
        });
    }
    // Both sides are at most MAX_PIXELS, which fits u32.
    let (width, height) = (width as u32, height as u32);
    let mut pixmap = Pixmap::new(width, height)
        .ok_or_else(|| Error::Png(format!("cannot make an image of {width} × {height} px")))?;
    pixmap.fill(Color::WHITE);
    let scale = scale as f32;
    resvg::render(
        &tree,
        Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}
