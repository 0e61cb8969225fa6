//! The suite's self-test: variants of the shaders with one guard taken out
//! ([`crate::suite::planted::UNGUARDED`]), judged instead of phongvk's own,
//! must fail on that guard's hazard.

use crate::error::{Error, Result};
use crate::suite::planted;

/// The vertex and TAPS fragment SPIR-V a run judges instead of phongvk's
/// own: `None` for phongvk's own.
pub type Replacement = Option<(&'static [u8], &'static [u8])>;

/// The vertex and TAPS fragment SPIR-V of the unguarded variant `name`.
pub fn variant(name: &str) -> Result<(&'static [u8], &'static [u8])> {
    planted::UNGUARDED
        .iter()
        .find(|u| u.name == name)
        .map(|u| (u.vertex, u.fragment_taps))
        .ok_or_else(|| {
            Error::InvalidParameter(format!(
                "no unguarded variant {name:?}; there are {}",
                planted::UNGUARDED
                    .iter()
                    .map(|u| u.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
}
