//! Why an allowed set may be wide although the verdict is tight: places
//! where the reference itself is ill-conditioned, so that an input error the
//! spec allows moves the result a long way. The interval twin notes each
//! such place it meets while [`recording`] runs (and costs nothing
//! otherwise); the raster verdict asks only for the rare channel whose set
//! is wider than 16 codes, and reports it apart with its cause and
//! condition number (`raster_verdict/report.rs`).
//!
//! Each cause is a discontinuity or a steep slope of the lighting model as
//! written, not of the verdict:
//! - the spot cone's hard edge (`spotCos >= cutoff`);
//! - the terminator: `N·L` within its interval of 0, where the specular
//!   term ramps over 2⁻¹⁶ of `N·L` (`TERMINATOR_RAMP`) and is gated off;
//! - a grazing light: `N·L` below [`GRAZING`], where the dot product of two
//!   unit vectors cancels: its condition number `|N||L| / |N·L|` exceeds
//!   32, so the inputs' relative error (the interpolation bound's above all)
//!   comes out more than 32 times larger in the diffuse term, and an HDR
//!   light shows it;
//! - `pow(x, y)` near `x` = 0 with `y` < 1, where its slope grows without
//!   bound (and with `y` within its rounding of 0, x⁰ = 1 but 0^y = 0), or with a
//!   high exponent ([`HIGH_EXPONENT`], 32 or more), which multiplies the
//!   relative error of `x` by `y` — and the specular term `x^y` of a dot
//!   product `x` of unit vectors, whose condition number in those vectors
//!   is `y / x`, from 32 up (a high exponent, a grazing half vector or
//!   reflection, or a product of the two);
//! - a vector whose interval reaches near zero length before it is
//!   normalized (normals that nearly cancel), whose direction is then
//!   barely determined, or a light within a tenth of the fragment's distance
//!   from the eye, where `L − P` cancels (the error of P grows tenfold);
//! - the texture: a texel or mip-level boundary inside the coordinate or
//!   level-of-detail interval the spec allows;
//! - a display transfer's clamp at 1 inside the colour's interval of an HDR
//!   value, where a small relative error of a value ≫ 1 spans the range;
//! - a thin triangle, whose interpolated inputs the snapped corners
//!   determine only to more than 10⁻³ of their size (the interpolation,
//!   not the shading, is ill-conditioned: its κ grows as edge²/area).

use std::cell::Cell;

use serde::Serialize;

/// From this exponent up, `pow(x, y)` multiplies the relative error of `x`
/// by `y` ≥ 32, the same condition number as [`GRAZING`]'s: a high
/// exponent ([`Cause::HighExponent`]).
pub const HIGH_EXPONENT: f64 = 32.0;

/// Where a dot product of unit vectors is below this, its condition number
/// `|a||b| / |a·b|` is above 32: a grazing angle ([`Cause::Grazing`]).
pub const GRAZING: f64 = 1.0 / 32.0;

/// A place where the reference is ill-conditioned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Cause {
    /// The spot cone's edge lies inside `spotCos`'s interval.
    SpotEdge,
    /// `N·L`'s interval reaches 0: the terminator ramp and gate.
    Terminator,
    /// `N·L` below [`GRAZING`]: the dot product cancels.
    Grazing,
    /// `pow(x, y)` with `x` within ten widths of 0 and `y` < 1.
    PowerAtZero,
    /// `pow(x, y)` with `y` of [`HIGH_EXPONENT`] or more, or the specular
    /// term `x^y` of a dot product `x` with `y / x` that large.
    HighExponent,
    /// A vector near zero length normalized.
    NearZeroVector,
    /// A texel or level boundary inside the sampler's allowed range.
    TextureFilter,
    /// A display transfer's clamp at 1 inside an HDR colour's interval.
    Saturation,
    /// An interpolated input determined only to more than 10⁻³ relative.
    ThinTriangle,
}

impl Cause {
    /// Every cause, in report order.
    pub const ALL: [Cause; 9] = [
        Cause::SpotEdge,
        Cause::Terminator,
        Cause::Grazing,
        Cause::PowerAtZero,
        Cause::HighExponent,
        Cause::NearZeroVector,
        Cause::TextureFilter,
        Cause::Saturation,
        Cause::ThinTriangle,
    ];

    /// The cause in words.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Cause::SpotEdge => "the spot cone's hard edge",
            Cause::Terminator => "the terminator (N·L at 0: the specular ramp and gate)",
            Cause::Grazing => "a grazing light (N·L < 1/32: the dot product cancels, κ > 32)",
            Cause::PowerAtZero => {
                "pow(x, y) near x = 0 with y < 1 (a slope without bound; x⁰ = 1 but 0^y = 0)"
            }
            Cause::HighExponent => {
                "a steep power (pow(x, y) with y ≥ 32, or (N·H)^y, (R·V)^y with κ = y / x ≥ 32)"
            }
            Cause::NearZeroVector => "a vector near zero length normalized",
            Cause::TextureFilter => "a texel or mip-level boundary in the sampler's range",
            Cause::Saturation => "the clamp at 1 of an HDR value",
            Cause::ThinTriangle => "a thin triangle (inputs determined to > 10⁻³ relative)",
        }
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

thread_local! {
    // Set only while `recording` runs, so the twin's hot path pays one
    // thread-local read per noted place.
    static NOTED: Cell<Option<u16>> = const { Cell::new(None) };
}

/// Notes that the evaluation met `cause` (nothing unless [`recording`]).
pub fn note(cause: Cause) {
    NOTED.with(|n| {
        if let Some(bits) = n.get() {
            n.set(Some(bits | cause.bit()));
        }
    });
}

/// Runs `f` and returns what it returned with every cause it met.
pub fn recording<T>(f: impl FnOnce() -> T) -> (T, Vec<Cause>) {
    let before = NOTED.with(|n| n.replace(Some(0)));
    let out = f();
    let bits = NOTED.with(|n| n.replace(before)).unwrap_or(0);
    let causes = Cause::ALL
        .into_iter()
        .filter(|c| bits & c.bit() != 0)
        .collect();
    (out, causes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_are_kept_only_while_recording() {
        note(Cause::SpotEdge);
        let ((), causes) = recording(|| {
            note(Cause::Terminator);
            note(Cause::Terminator);
            note(Cause::Saturation);
        });
        assert_eq!(causes, vec![Cause::Terminator, Cause::Saturation]);
        let ((), none) = recording(|| {});
        assert!(none.is_empty());
    }
}
