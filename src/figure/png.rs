//! PNG figures from their SVG, in pure Rust: usvg parses the SVG, resvg
//! rasterises it with tiny-skia, tiny-skia's encoder writes the PNG. Text is
//! drawn in the shipped typeface ([`super::font`]) only.
//!
//! The figure writer (`svg`) places text on its baseline with
//! `text-anchor` (start, middle, end) and rotates axis titles by a
//! `transform`; usvg implements both as browsers do, so the PNG puts every
//! text where the SVG does.

use resvg::tiny_skia::{Color, Pixmap, Transform};
use resvg::usvg::{ImageHrefResolver, Options, Tree};

use super::font;

/// The most pixels a PNG may have: 2²⁸, 1 GiB of RGBA, far past any figure
/// and still an allocation that succeeds.
const MAX_PIXELS: u64 = 1 << 28;

/// Renders an SVG document to PNG bytes, `scale` output pixels per SVG pixel
/// (1 keeps the SVG's size; 2 suits high-density screens). The PNG is
/// `⌈width·scale⌉ × ⌈height·scale⌉` pixels.
///
/// The image is opaque: the SVG is drawn on white, as a browser shows it on
/// a blank page, so a viewer with a dark background does not show black text
/// on black, and white in the SVG stays exactly white. The bytes depend on
/// the SVG and the scale alone: no system font, no file (an `<image>` is
/// drawn only from a data URL), no time stamp.
///
/// Errors, as one line: a `scale` that is not a finite number > 0, an SVG
/// that does not parse or has no size, an image of more than 2²⁸ pixels.
pub fn png_from_svg(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(format!(
            "PNG scale must be a finite number > 0, got {scale}"
        ));
    }
    let options = Options {
        font_family: font::FAMILY.to_string(),
        fontdb: font::database(),
        // A file an `<image>` names would make the PNG depend on the
        // working directory and on what lies there.
        image_href_resolver: ImageHrefResolver {
            resolve_string: Box::new(|_, _| None),
            ..ImageHrefResolver::default()
        },
        ..Options::default()
    };
    let tree = Tree::from_str(svg, &options).map_err(|e| format!("cannot read the SVG: {e}"))?;
    let size = tree.size();
    let (width, height) = (
        (size.width() * scale).ceil(),
        (size.height() * scale).ceil(),
    );
    // Finite: the scale is, and usvg gives a finite size or an error.
    if f64::from(width) * f64::from(height) > MAX_PIXELS as f64 {
        return Err(format!(
            "a {width}×{height}-pixel PNG (SVG size × scale {scale}) is too large: \
             at most {MAX_PIXELS} pixels"
        ));
    }
    let mut pixmap = Pixmap::new(width as u32, height as u32)
        .ok_or_else(|| format!("cannot allocate a {width}×{height}-pixel PNG"))?;
    pixmap.fill(Color::WHITE);
    resvg::render(
        &tree,
        Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode the PNG: {e}"))
}
