//! Captions on a pixmap: DejaVu Sans (shipped in assets/, the font of the figures too)
//! rasterised glyph by glyph and blended onto the pixels.

use super::colours::Rgb;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use std::sync::OnceLock;
use tiny_skia::Pixmap;

/// The shipped font's bytes.
pub const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).expect("the shipped font parses"))
}

/// Draws `text` at `height` px with its top-left corner at (x, y), clipped to the
/// pixmap, which must be opaque (its premultiplied pixels are then its colours).
pub fn draw_text(pixmap: &mut Pixmap, text: &str, x: f32, y: f32, height: f32, colour: Rgb) {
    let font = font().as_scaled(PxScale::from(height));
    let baseline = y + font.ascent();
    let (width, rows) = (pixmap.width() as i32, pixmap.height() as i32);
    let data = pixmap.data_mut();
    let mut caret = x;
    let mut previous = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = previous {
            caret += font.kern(p, id);
        }
        previous = Some(id);
        let glyph = id.with_scale_and_position(font.scale(), point(caret, baseline));
        caret += font.h_advance(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i32 + gx as i32;
            let py = bounds.min.y as i32 + gy as i32;
            if px < 0 || py < 0 || px >= width || py >= rows {
                return;
            }
            let k = 4 * (py * width + px) as usize;
            let under = Rgb([data[k], data[k + 1], data[k + 2]]);
            let Rgb(blended) = colour.over(under, coverage.clamp(0.0, 1.0));
            data[k..k + 3].copy_from_slice(&blended);
        });
    }
}

/// The width in px of `text` at `height` px.
pub fn text_width(text: &str, height: f32) -> f32 {
    let font = font().as_scaled(PxScale::from(height));
    text.chars().map(|c| font.h_advance(font.glyph_id(c))).sum()
}
