//! Coverage alpha: a transparent background, and an alpha channel that
//! says how much of each pixel the scene covers, for compositing.
//!
//! ## How the renderer makes it
//!
//! Every fragment the model draws writes alpha 1 (`glsl/model.frag`; the
//! port's contract, [`crate::manual::port_contract`]), and nothing blends, so
//! a sample some triangle covers stores alpha 1. With [`Alpha::Coverage`]
//! the colour attachment is cleared to transparent black, (0, 0, 0, 0),
//! instead of the background with alpha 1 ([`Alpha::clear`]), so a sample
//! nothing covers stores 0 in all four channels. With one sample per pixel
//! alpha is therefore 1 or 0. With `n` samples (`msaa = 4`), of which `k`
//! are covered, with stored colours `cᵢ`, the resolve averages each channel:
//!
//! ```text
//! A = k/n                                   the coverage
//! RGB = (1/n)·Σ_covered cᵢ = A · mean_covered(cᵢ)
//! ```
//!
//! The resolve's colour is the covered samples' mean *premultiplied* by the
//! coverage, in whatever space the samples are stored in. The opaque render
//! of the same scene stores the background `b` in the other `n − k`
//! samples, and its resolve is `A·mean_covered(cᵢ) + (1 − A)·b`: exactly the
//! "over" operator, in that same space. So the colour of each edge pixel is
//! recovered, and composites back into the opaque render, only if it is
//! divided by `A` in the space the resolve averaged in:
//!
//! - **A UNORM target** (the `gamma`, `srgb` and `linear` transfers: the
//!   shader encodes, or nothing does): the samples hold the codes of the
//!   encoded colour, and the resolve averages codes. The straight colour is
//!   `R/A` in codes ([`straighten`]), and over a background in codes it
//!   gives the opaque render's edge, which mixes codes too. PNG's straight
//!   (unassociated) alpha is what this module writes.
//! - **An `_SRGB` target** (`srgb-target`): the samples hold sRGB codes, but
//!   the resolve "should" convert them to linear before averaging (Vulkan,
//!   `VkResolveModeFlagBits`): whether it averages codes or linear light is
//!   the implementation's choice, so the space to divide in is unknown.
//!   With one sample alpha is 0 or 1 and nothing is averaged, so one sample
//!   is allowed and four are refused ([`Alpha::validate`]); `transfer =
//!   "srgb"` applies the same curve in the shader, into UNORM.
//! - **The float target** (EXR, scene-linear): the samples hold linear f32,
//!   the resolve averages linear values, and its RGB is the linear colour
//!   premultiplied by coverage: what OpenEXR stores (associated alpha, its
//!   Technical Introduction), so an EXR is written as resolved. The `image`
//!   crate's encoder writes the R, G, B, A channels as given.
//!
//! ## Precision of the straight colour
//!
//! The resolve rounds `R` to one of the two codes nearest the exact mean
//! (the UNORM rule), so `R/A` is known to within `1/A` of a code in 255ths:
//! `255·R/A` within `255/A` codes, which is 1 code where the pixel is
//! covered (A = 255, where [`straighten`] changes nothing), and 4 codes
//! where one sample of four is (A = 64). That is the quantisation of the
//! premultiplied codes, not an error of the division: over a background,
//! `A·S/255` is `R` to within half a code however small `A` is (a code
//! where the clamp of [`straighten`] applies), and a
//! composite is as close to the opaque render as the resolve's rounding
//! allows (tests/alpha.rs derives the bound). Where `A = 0` nothing is
//! covered and the colour means nothing; it is stored as 0, (0, 0, 0, 0),
//! which is also what the resolve gives there.

use crate::error::{Error, Result};
use crate::model::params::Transfer;

/// What the alpha channel of a render holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Alpha {
    /// 1 everywhere: the background is drawn, in its colour.
    #[default]
    Opaque,
    /// The fraction of each pixel's samples covered, over a transparent
    /// background: straight alpha in a PNG, premultiplied in an EXR.
    Coverage,
}

impl Alpha {
    /// The clear value of the colour attachment, RGBA: `background` (as
    /// stored, already decoded for an `_SRGB` target) with alpha 1, or
    /// transparent black for coverage alpha, so that an uncovered sample
    /// adds nothing to the resolve's sum (module docs).
    #[must_use]
    pub fn clear(self, background: [f32; 3]) -> [f32; 4] {
        match self {
            Alpha::Opaque => {
                let [r, g, b] = background;
                [r, g, b, 1.0]
            }
            Alpha::Coverage => [0.0; 4],
        }
    }

    /// Refuses what coverage alpha cannot mean: a background colour (the
    /// background is transparent, and a colour given for it would be
    /// silently dropped), and an `_SRGB` target with several samples, whose
    /// resolve averages in a space the implementation chooses (module docs).
    pub fn validate(self, background: [f64; 3], transfer: Transfer, msaa: u32) -> Result<()> {
        match self {
            Alpha::Opaque => Ok(()),
            Alpha::Coverage if background != [0.0; 3] => Err(Error::InvalidParameter(format!(
                "background {background:?} with coverage alpha: the background is transparent \
                     (0, 0, 0, 0), so it has no colour; leave the background out, or render opaque"
            ))),
            Alpha::Coverage if transfer == Transfer::SrgbTarget && msaa > 1 => {
                Err(Error::InvalidParameter(format!(
                    "coverage alpha with msaa = {msaa} on an _SRGB target (transfer srgb-target): \
                     Vulkan leaves open whether its resolve averages sRGB codes or linear light, \
                     so the straight colour of an edge cannot be recovered; use transfer \"srgb\" \
                     (the same curve, in the shader) or msaa = 1"
                )))
            }
            Alpha::Coverage => Ok(()),
        }
    }

    /// Turns a frame's RGBA8 codes, as resolved, into what a PNG stores:
    /// unchanged for opaque renders, [`straighten`]ed for coverage alpha.
    pub fn png_codes(self, codes: &mut [u8]) {
        match self {
            Alpha::Opaque => {}
            Alpha::Coverage => straighten(codes),
        }
    }
}

/// Premultiplied RGBA8 codes (a resolve over transparent black) to straight
/// ones, in place, in the space of the codes themselves (the module docs say
/// why that is the space the resolve averaged in): each colour channel
/// becomes `round(255·R/A)`, clamped to 255, and is 0 where `A` is 0.
///
/// The clamp: `R` and `A` are each within a code of their exact values, and
/// exactly `R ≤ A` (no sample is brighter than 255), so rounding may leave
/// `R` one code above `A`, and `255·R/A` just above 255.
pub fn straighten(codes: &mut [u8]) {
    for pixel in codes.chunks_exact_mut(4) {
        let a = u32::from(pixel[3]);
        for channel in &mut pixel[..3] {
            // Round half up, in integers: (255·R + A/2) / A; no division
            // where A = 0, whose colour is 0.
            *channel = (255 * u32::from(*channel) + a / 2)
                .checked_div(a)
                .map_or(0, |straight| straight.min(255) as u8);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_covered_pixel_is_unchanged_and_an_uncovered_one_is_transparent_black() {
        let mut codes = [12, 200, 255, 255, 9, 9, 9, 0];
        straighten(&mut codes);
        assert_eq!(codes, [12, 200, 255, 255, 0, 0, 0, 0]);
    }

    #[test]
    fn an_edge_pixel_is_divided_by_its_coverage_in_codes() {
        // Half of the samples covered by code 200: the resolve's 100, alpha
        // 128 (127.5 rounded up) → 255·100/128 = 199.2 → 199; alpha 127 →
        // 200.8 → 201. Either is within 255/A ≈ 2 codes of 200.
        let mut codes = [100, 0, 50, 128, 100, 0, 50, 127];
        straighten(&mut codes);
        assert_eq!(codes, [199, 0, 100, 128, 201, 0, 100, 127]);
        // A quarter covered, by 255 (resolve 63.75): R rounded up to 64 with
        // A rounded down to 63 is 259 before the clamp.
        let mut codes = [64, 64, 16, 63];
        straighten(&mut codes);
        assert_eq!(codes, [255, 255, 65, 63]);
    }

    #[test]
    fn the_clear_is_transparent_black_for_coverage_only() {
        assert_eq!(Alpha::Opaque.clear([0.25, 0.5, 1.0]), [0.25, 0.5, 1.0, 1.0]);
        assert_eq!(Alpha::Coverage.clear([0.0; 3]), [0.0; 4]);
        let mut codes = [100, 0, 50, 128];
        Alpha::Opaque.png_codes(&mut codes);
        assert_eq!(codes, [100, 0, 50, 128]);
    }

    #[test]
    fn coverage_refuses_a_background_and_an_srgb_target_resolve() {
        let gamma = Transfer::Gamma(2.2);
        assert!(Alpha::Coverage.validate([0.0; 3], gamma, 4).is_ok());
        assert!(Alpha::Coverage.validate([0.0, 0.5, 0.0], gamma, 1).is_err());
        assert!(Alpha::Opaque.validate([0.0, 0.5, 0.0], gamma, 1).is_ok());
        assert!(Alpha::Coverage
            .validate([0.0; 3], Transfer::SrgbTarget, 1)
            .is_ok());
        let refused = Alpha::Coverage.validate([0.0; 3], Transfer::SrgbTarget, 4);
        assert!(
            refused.is_err_and(|e| e.to_string().contains("transfer \"srgb\"")),
            "the message names the way out"
        );
    }
}
