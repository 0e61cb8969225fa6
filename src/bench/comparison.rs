//! Two configurations timed side by side, and how far apart their images
//! are: for a knob that must not move a code by more than one (light
//! culling), its time and its image difference are one measurement.

use std::sync::Arc;

use serde::Serialize;

use crate::error::Result;
use crate::pixels::codes::color_codes;
use crate::vulkan::device::Device;

use super::config::Config;
use super::timing::{median, side_by_side, Subject};

/// Two configurations timed side by side, and how far their images differ.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// What is compared.
    pub what: String,
    /// The first configuration's label.
    pub a: String,
    /// The second's.
    pub b: String,
    /// Their medians, ms.
    pub a_ms: f64,
    /// The second's median, ms.
    pub b_ms: f64,
    /// `a_ms / b_ms`.
    pub ratio: f64,
    /// The largest difference of one channel's code between the two images.
    pub max_code_difference: u8,
    /// Pixels whose codes differ at all.
    pub pixels_differing: usize,
}

/// Times `a` against `b` side by side and compares their images.
fn compare(
    device: &Arc<Device>,
    what: &str,
    (a, b): (&Config, &Config),
    runs: usize,
) -> Result<Comparison> {
    let mut subjects = [Subject::new(device, a)?.0, Subject::new(device, b)?.0];
    let timed = side_by_side(&mut subjects, runs)?;
    let (a_codes, b_codes) = (color_codes(&timed[0].1)?, color_codes(&timed[1].1)?);
    let mut max_code_difference = 0;
    let mut pixels_differing = 0;
    for (p, q) in a_codes.chunks_exact(4).zip(b_codes.chunks_exact(4)) {
        let d = p
            .iter()
            .zip(q)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max_code_difference = max_code_difference.max(d);
        pixels_differing += usize::from(d > 0);
    }
    let (a_ms, b_ms) = (median(&timed[0].0), median(&timed[1].0));
    Ok(Comparison {
        what: what.to_string(),
        a: a.label(),
        b: b.label(),
        a_ms,
        b_ms,
        ratio: a_ms / b_ms,
        max_code_difference,
        pixels_differing,
    })
}

/// The light-culling comparison: sixteen lights, fourteen of which cannot
/// move a code, against the two that matter, over `runs` rounds.
pub(super) fn light_culling(device: &Arc<Device>, runs: usize) -> Result<Comparison> {
    compare(
        device,
        "light culling: sixteen lights, fourteen of which cannot move a code, against the two that matter",
        (
            &Config {
                lights: 16,
                ..Config::BASE
            },
            &Config {
                lights: 2,
                ..Config::BASE
            },
        ),
        runs,
    )
}
