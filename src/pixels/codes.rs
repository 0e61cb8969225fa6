//! Pixels as stored: Vulkan's UNORM rule that turns a value into an 8-bit
//! code, and the readers of one pixel and of a frame's colour attachment that
//! every check (the lecture's cross-check, both verdicts of the suite, the
//! bench) shares.

use glam::DVec4;

use crate::error::{Error, Result};
use crate::vulkan::offscreen::{Frame, Pixels};

/// Pixel `i` of an RGBA f32 attachment, widened to f64.
#[must_use]
pub fn rgba(v: &[f32], i: usize) -> DVec4 {
    DVec4::new(
        v[4 * i].into(),
        v[4 * i + 1].into(),
        v[4 * i + 2].into(),
        v[4 * i + 3].into(),
    )
}

/// Pixel `i` of an RGBA8 attachment.
#[must_use]
pub fn pixel_codes(codes: &[u8], i: usize) -> [u8; 4] {
    [
        codes[4 * i],
        codes[4 * i + 1],
        codes[4 * i + 2],
        codes[4 * i + 3],
    ]
}

/// The 8-bit code the reference expects: clamp to [0, 1], scale by 255,
/// round to nearest (Vulkan's UNORM conversion; it may also return the other
/// neighbour, so the check allows ±1).
#[must_use]
pub fn expected_code(value: f64) -> u8 {
    (value.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The 8-bit colour attachment of a frame.
pub fn color_codes(frame: &Frame) -> Result<&[u8]> {
    match frame.attachments.first() {
        Some(Pixels::Unorm8(codes)) => Ok(codes),
        _ => Err(Error::InvalidParameter(
            "the frame has no 8-bit colour attachment".into(),
        )),
    }
}
