//! How proptest draws a [`StressCase`]: a hazard, the shading, mode,
//! transfer and sidedness, three knobs and a direction, uniformly; one case
//! in five takes the hazard's exact special value.

use proptest::prelude::*;

use crate::lecture::lighting::Mode;
use crate::model::params::Shading;

use super::{Hazard, StressCase};

/// Cases at one of `hazards`.
pub fn cases(hazards: Vec<Hazard>) -> impl Strategy<Value = StressCase> {
    (
        prop::sample::select(hazards),
        prop::sample::select(vec![Shading::Flat, Shading::Gouraud, Shading::Phong]),
        any::<bool>(),
        0u8..3,
        any::<bool>(),
        prop::array::uniform3(-1.0f64..=1.0),
        prop::array::uniform3(-1.0f64..=1.0),
        prop::bool::weighted(0.2),
    )
        .prop_map(
            |(hazard, shading, phong, transfer, two_sided, knobs, direction, exact)| StressCase {
                hazard,
                shading,
                mode: if phong { Mode::Phong } else { Mode::BlinnPhong },
                transfer,
                two_sided,
                knobs,
                direction,
                exact,
            },
        )
}
