//! The panels' captions: each panel's [`label`](crate::lecture::scene::Panel::label),
//! drawn on the CPU into a frame's 8-bit codes after read-back.
//!
//! The captions are not part of the rendering. The Vulkan flow and the
//! cross-check ([`crate::lecture::cross_check`]) see the frame without them;
//! the default job draws them just before it writes `lecture.png`. Each goes
//! in its panel's top-left corner, which the lecture's spheres leave as
//! background, and `tests/captions.rs` proves it: every pixel a caption
//! changes is one the cross-check found uncovered.
//!
//! The text is drawn with `embedded-graphics` in its `FONT_10X20`, a bitmap
//! font compiled into the crate, so no system font is needed. The font
//! draws through a [`DrawTarget`]; here that is `PanelCanvas`, one panel's
//! rectangle of the frame's RGBA8 codes, which also keeps a caption from
//! spilling into the next panel.

use std::convert::Infallible;

use embedded_graphics::mono_font::ascii::FONT_10X20;
use embedded_graphics::mono_font::MonoTextStyle;
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::{Dimensions, DrawTarget, Drawable, Pixel, Point, RgbColor, Size};
use embedded_graphics::primitives::Rectangle;
use embedded_graphics::text::{Baseline, Text};

use crate::error::{Error, Result};
use crate::lecture::scene::Scene;
use crate::vulkan::offscreen::{Frame, Pixels, Rect};

/// How far a caption sits from its panel's top and left edges, in pixels.
pub const MARGIN: u32 = 8;

/// The caption colour: white, which the black background shows best.
const COLOR: Rgb888 = Rgb888::WHITE;

/// Draws every panel's label in its top-left corner ([`position`]) into the
/// frame's 8-bit codes.
///
/// Only the glyphs' pixels change: the font draws no background box, so the
/// picture shows between the letters.
pub fn draw_labels(scene: &Scene, frame: &mut Frame) -> Result<()> {
    let codes = scene_codes(scene, frame)?;
    for panel in &scene.panels {
        let at = position(panel.viewport);
        draw(codes, scene.width, panel.viewport, &panel.label, at);
    }
    Ok(())
}

/// Where a panel's caption goes, in image pixels: the top-left corner of
/// its glyph box, [`MARGIN`] in from the panel's top and left edges.
#[must_use]
pub fn position(panel: Rect) -> Point {
    pixel_point(panel.x + MARGIN, panel.y + MARGIN)
}

/// Draws `text` with its top-left corner at `at` (image pixels) into the
/// RGBA8 `codes` of an image `image_width` pixels wide, clipped to `panel`.
pub fn draw(codes: &mut [u8], image_width: u32, panel: Rect, text: &str, at: Point) {
    let mut canvas = PanelCanvas {
        codes,
        image_width,
        panel,
    };
    let style = MonoTextStyle::new(&FONT_10X20, COLOR);
    // Drawing into memory cannot fail: the error type is `Infallible`.
    let Ok(_end) = Text::with_baseline(text, at, style, Baseline::Top).draw(&mut canvas);
}

/// The frame's colour codes, checked to be RGBA8 and of the scene's size.
fn scene_codes<'a>(scene: &Scene, frame: &'a mut Frame) -> Result<&'a mut [u8]> {
    let (width, height) = (frame.width, frame.height);
    let codes = match frame.attachments.first_mut() {
        Some(Pixels::Unorm8(codes)) => codes,
        Some(Pixels::Float(_)) | None => {
            return Err(Error::InvalidParameter(
                "captions are drawn into 8-bit codes; the frame has none".into(),
            ))
        }
    };
    let pixels = u64::from(width) * u64::from(height);
    if (width, height) != (scene.width, scene.height) || codes.len() as u64 != 4 * pixels {
        return Err(Error::InvalidParameter(format!(
            "captions for a {}x{} scene cannot go on a {width}x{height} frame of {} codes",
            scene.width,
            scene.height,
            codes.len()
        )));
    }
    Ok(codes)
}

/// A pixel position as embedded-graphics takes it. Vulkan bounds an image's
/// side far below `i32::MAX`, so a framebuffer coordinate always fits.
fn pixel_point(x: u32, y: u32) -> Point {
    Point::new(
        i32::try_from(x).unwrap_or(i32::MAX),
        i32::try_from(y).unwrap_or(i32::MAX),
    )
}

/// One panel of a frame's RGBA8 codes, as a surface embedded-graphics draws
/// on. Points are image pixels; the ones outside the panel are dropped.
struct PanelCanvas<'a> {
    /// The whole image's codes, 4 per pixel, row 0 at the top.
    codes: &'a mut [u8],
    /// The image's width in pixels (its row length).
    image_width: u32,
    /// The part of the image this canvas may write.
    panel: Rect,
}

impl Dimensions for PanelCanvas<'_> {
    fn bounding_box(&self) -> Rectangle {
        Rectangle::new(
            pixel_point(self.panel.x, self.panel.y),
            Size::new(self.panel.width, self.panel.height),
        )
    }
}

impl DrawTarget for PanelCanvas<'_> {
    type Color = Rgb888;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> std::result::Result<(), Infallible>
    where
        I: IntoIterator<Item = Pixel<Rgb888>>,
    {
        let panel = self.bounding_box();
        for Pixel(point, color) in pixels {
            if !panel.contains(point) {
                continue;
            }
            // Inside the panel, so both coordinates are non-negative.
            let (x, y) = (point.x.unsigned_abs(), point.y.unsigned_abs());
            let i = 4 * (y as usize * self.image_width as usize + x as usize);
            if let Some(pixel) = self.codes.get_mut(i..i + 4) {
                pixel.copy_from_slice(&[color.r(), color.g(), color.b(), 255]);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 40×24 image of two 20-pixel-wide panels, all codes 0.
    fn two_panels() -> (Vec<u8>, Rect, Rect) {
        let rect = |x| Rect {
            x,
            y: 0,
            width: 20,
            height: 24,
        };
        (vec![0; 40 * 24 * 4], rect(0), rect(20))
    }

    #[test]
    fn a_caption_stays_inside_its_panel() {
        let (mut codes, left, _) = two_panels();
        // Far too long for 20 pixels: the rest is clipped, not spilled.
        draw(&mut codes, 40, left, "Blinn-Phong", position(left));
        let lit: Vec<(usize, usize)> = (0..40 * 24)
            .filter(|i| codes[4 * i..4 * i + 4] != [0; 4])
            .map(|i| (i % 40, i / 40))
            .collect();
        assert!(!lit.is_empty(), "the caption drew nothing");
        assert!(lit.iter().all(|&(x, y)| x < 20 && y < 24), "{lit:?}");
        assert!(lit
            .iter()
            .all(|&(x, y)| codes[4 * (y * 40 + x)..][..4] == [255; 4]));
    }

    #[test]
    fn position_is_the_panels_corner_plus_the_margin() {
        let (_, _, right) = two_panels();
        assert_eq!(position(right), Point::new(28, 8));
    }
}
