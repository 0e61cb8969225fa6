//! The named model of an implementation's arithmetic that the verdicts
//! judge a device by, chosen from its `driverID`, or the fallback for one the
//! suite does not know.
//!
//! Where the spec leaves a choice open that a verdict's width depends on,
//! the verdict takes either the spec's freedom whole or, for an
//! implementation whose source says what it does, that implementation's
//! choice, cited. Today one choice is modelled this way, the snapping of a
//! vertex to the subpixel grid ([`Snapping`]): the spec says only how many
//! fractional bits are kept; llvmpipe and SwiftShader both round to the
//! nearest grid point. The rest of what the verdicts assume of an
//! implementation (the plane-equation rounding, `PlaneRounding`, is one) is
//! in the manual's table (`phongvk::manual::two_implementations`), with the
//! devices each covers.
//!
//! `PHONGVK_ARITHMETIC=spec` judges any device by the fallback, to measure
//! what the fallback allows (its width, its mutation score) where a named
//! model exists.

use ash::vk;

use crate::error::{Error, Result};
use crate::reference::raster::Snapping;
use crate::vulkan::physical_device::PhysicalDevice;

/// The variable that asks for the fallback on every device.
pub const ARITHMETIC_VARIABLE: &str = "PHONGVK_ARITHMETIC";

/// The arithmetic the verdicts assume of one device.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arithmetic {
    /// Whose model it is: an implementation's name, or the fallback's.
    pub name: &'static str,
    /// Where its choices are read from.
    pub source: &'static str,
    /// How it snaps a vertex to the subpixel grid.
    pub snapping: Snapping,
}

/// llvmpipe (Mesa's lavapipe), both versions the suite runs on.
const LLVMPIPE: Arithmetic = Arithmetic {
    name: "llvmpipe's",
    source: "Mesa src/gallium/drivers/llvmpipe/lp_setup_tri.c (subpixel_snap: util_iround)",
    snapping: Snapping::Nearest,
};

/// SwiftShader (Google's CPU driver).
const SWIFTSHADER: Arithmetic = Arithmetic {
    name: "SwiftShader's",
    source: "google/swiftshader src/Pipeline/VertexRoutine.cpp (RoundInt in grid units)",
    snapping: Snapping::Nearest,
};

/// The spec alone, for an implementation the suite does not know.
const FALLBACK: Arithmetic = Arithmetic {
    name: "the fallback (the spec alone)",
    source: "chapters/vertexpostproc.adoc: subPixelPrecisionBits fractional bits, rounding unsaid",
    snapping: Snapping::EitherWay,
};

impl Arithmetic {
    /// The model for `device`: its implementation's where the suite knows
    /// it, else the fallback; the fallback everywhere where
    /// [`ARITHMETIC_VARIABLE`] is `spec` (checked by [`Arithmetic::check_variable`]).
    #[must_use]
    pub fn of(device: &PhysicalDevice) -> Self {
        if std::env::var(ARITHMETIC_VARIABLE).as_deref() == Ok("spec") {
            return FALLBACK;
        }
        Self::of_driver(device.driver_id)
    }

    /// The named model of driver `id`, or the fallback.
    #[must_use]
    pub fn of_driver(id: vk::DriverId) -> Self {
        match id {
            vk::DriverId::MESA_LLVMPIPE => LLVMPIPE,
            vk::DriverId::GOOGLE_SWIFTSHADER => SWIFTSHADER,
            _ => FALLBACK,
        }
    }

    /// Whether this is the fallback.
    #[must_use]
    pub fn is_fallback(&self) -> bool {
        *self == FALLBACK
    }

    /// Refuses a value of [`ARITHMETIC_VARIABLE`] other than `spec` (or
    /// unset), before a run judges anything by a model the user did not ask
    /// for.
    pub fn check_variable() -> Result<()> {
        match std::env::var(ARITHMETIC_VARIABLE) {
            Err(std::env::VarError::NotPresent) => Ok(()),
            Ok(v) if v == "spec" || v.is_empty() => Ok(()),
            Ok(v) => Err(Error::InvalidParameter(format!(
                "{ARITHMETIC_VARIABLE}={v:?}: the only value is `spec` (judge by the spec's \
                 fallback instead of the device's named model)"
            ))),
            Err(e) => Err(Error::InvalidParameter(format!(
                "{ARITHMETIC_VARIABLE}: {e}"
            ))),
        }
    }

    /// The model in words, for the reports.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} (snapping {}; {})",
            self.name,
            self.snapping.describe(),
            self.source
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_known_implementations_have_their_models_and_any_other_the_fallback() {
        assert_eq!(Arithmetic::of_driver(vk::DriverId::MESA_LLVMPIPE), LLVMPIPE);
        assert_eq!(
            Arithmetic::of_driver(vk::DriverId::GOOGLE_SWIFTSHADER),
            SWIFTSHADER
        );
        for other in [
            vk::DriverId::NVIDIA_PROPRIETARY,
            vk::DriverId::MESA_RADV,
            vk::DriverId::MOLTENVK,
        ] {
            assert!(Arithmetic::of_driver(other).is_fallback());
        }
        assert_eq!(FALLBACK.snapping, Snapping::EitherWay);
    }
}
