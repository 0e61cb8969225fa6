//! The plot's pixel buffer: RGBA8 on white, drawn on through
//! `embedded-graphics`, whose primitives and mono fonts are compiled into
//! the binary, so the plot needs no system font on a bare machine.

use std::convert::Infallible;

use embedded_graphics::mono_font::{MonoFont, MonoTextStyle};
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::{Line, PrimitiveStyle};
use embedded_graphics::text::{Alignment, Baseline, Text, TextStyleBuilder};

/// An RGBA8 image, opaque, white where nothing is drawn.
pub(super) struct Canvas {
    width: u32,
    height: u32,
    rgba: Vec<u8>,
}

impl Canvas {
    /// A white `width × height` image.
    pub(super) fn new(width: u32, height: u32) -> Self {
        Canvas {
            width,
            height,
            rgba: vec![255; (width * height * 4) as usize],
        }
    }

    /// The pixels, row 0 at the top.
    pub(super) fn rgba(&self) -> &[u8] {
        &self.rgba
    }

    /// Draws `item`. Drawing on memory cannot fail: the error type is
    /// [`Infallible`].
    pub(super) fn draw<D: Drawable<Color = Rgb888>>(&mut self, item: &D) {
        match item.draw(self) {
            Ok(_) => {}
            Err(never) => match never {},
        }
    }

    /// A straight line `width` pixels wide.
    pub(super) fn line(&mut self, from: Point, to: Point, color: Rgb888, width: u32) {
        self.draw(&Line::new(from, to).into_styled(PrimitiveStyle::with_stroke(color, width)));
    }

    /// `text` in `font` with its top at `at.y`, starting, centred or ending
    /// at `at.x` as `alignment` says.
    pub(super) fn text(
        &mut self,
        text: &str,
        at: Point,
        font: &MonoFont<'_>,
        color: Rgb888,
        alignment: Alignment,
    ) {
        let style = TextStyleBuilder::new()
            .alignment(alignment)
            .baseline(Baseline::Top)
            .build();
        self.draw(&Text::with_text_style(
            text,
            at,
            MonoTextStyle::new(font, color),
            style,
        ));
    }
}

/// The width of `text` set in `font`, pixels.
pub(super) fn text_width(text: &str, font: &MonoFont<'_>) -> u32 {
    let n = text.chars().count() as u32;
    (n * (font.character_size.width + font.character_spacing))
        .saturating_sub(font.character_spacing)
}

impl OriginDimensions for Canvas {
    fn size(&self) -> Size {
        Size::new(self.width, self.height)
    }
}

impl DrawTarget for Canvas {
    type Color = Rgb888;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Infallible>
    where
        I: IntoIterator<Item = Pixel<Rgb888>>,
    {
        for Pixel(p, color) in pixels {
            // What falls outside the image is clipped.
            let (Ok(x), Ok(y)) = (u32::try_from(p.x), u32::try_from(p.y)) else {
                continue;
            };
            if x < self.width && y < self.height {
                let i = 4 * (y as usize * self.width as usize + x as usize);
                self.rgba[i..i + 3].copy_from_slice(&[color.r(), color.g(), color.b()]);
            }
        }
        Ok(())
    }
}
