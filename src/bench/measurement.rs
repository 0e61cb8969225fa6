//! One configuration measured: its steady frame time beside its floor's,
//! and its image's error against the ground truth.

use std::sync::Arc;

use serde::Serialize;

use crate::error::Result;
use crate::pixels::codes::color_codes;
use crate::vulkan::device::Device;

use super::config::Config;
use super::error_stats::{error_stats, ErrorStats};
use super::ground_truth::GroundTruths;
use super::timing::{median, side_by_side, Subject};

/// One measured configuration.
#[derive(Clone, Debug, Serialize)]
pub struct Measurement {
    /// What was run.
    pub config: Config,
    /// Its label.
    pub label: String,
    /// Pipelines, upload and first frame, ms.
    pub startup_ms: f64,
    /// Steady frame: median, min, max, ms.
    pub median_ms: f64,
    /// Fastest steady frame.
    pub min_ms: f64,
    /// Slowest steady frame.
    pub max_ms: f64,
    /// The floor's median, timed side by side with this configuration.
    pub floor_ms: f64,
    /// `median_ms` over `floor_ms`.
    pub floor_ratio: f64,
    /// Against the ground truth.
    pub error: ErrorStats,
    /// Whether it is on the Pareto frontier of the main grid.
    pub frontier: bool,
}

/// Measures `config`: timed over `runs` rounds side by side with its floor
/// (after each one's warm-up frame), its last frame compared with the
/// ground truth from `truths`. Not yet on the frontier.
pub fn measure(
    device: &Arc<Device>,
    config: &Config,
    runs: usize,
    truths: &mut GroundTruths,
) -> Result<Measurement> {
    let (subject, startup_ms) = Subject::new(device, config)?;
    let (floor, _) = Subject::new(device, &config.floor())?;
    let mut timed = side_by_side(&mut [subject, floor], runs)?;
    let (floor_times, _) = timed.pop().expect("two subjects");
    let (times, frame) = timed.pop().expect("two subjects");
    let truth = truths.of(config)?;
    let error = error_stats(truth, color_codes(&frame)?, frame.width, [0, 0, 0]);
    let (median_ms, floor_ms) = (median(&times), median(&floor_times));
    Ok(Measurement {
        config: *config,
        label: config.label(),
        startup_ms,
        median_ms,
        min_ms: times[0],
        max_ms: times[times.len() - 1],
        floor_ms,
        floor_ratio: median_ms / floor_ms,
        error,
        frontier: false,
    })
}
