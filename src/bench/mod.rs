//! `phongvk bench`: run time against error, side by side.
//!
//! Every configuration renders a scene whose exact answer is known — the
//! unit sphere, or a tilted square, lit by the lecture's light and material —
//! and is measured twice:
//!
//! - **time**: steady render + readback, median and range of several frames
//!   after one warm-up frame (lavapipe compiles the shaders at the first
//!   draw); startup (pipelines, upload, first frame) is reported apart. Every
//!   time is also given as a multiple of the **floor**: the same geometry
//!   and vertex shader with a constant-colour fragment shader
//!   (`glsl/constant.frag`), drawing the same faces, the rasterizer's own
//!   cost on this machine. A configuration and its floor are timed side by
//!   side, frame for frame in turn, so the shared
//!   machine's load drifts alike over both and the ratio holds where the
//!   absolute times do not.
//! - **error**: against the ground truth, computed in f64 by casting each
//!   pixel centre's ray at the exact surface and evaluating the model there
//!   ([`crate::reference::model::shade`]) — so tessellation, interpolation
//!   (flat, Gouraud, Phong), MSAA and the GPU's arithmetic all count. Over
//!   the interior pixels (the ray hits the exact surface and the pixel and
//!   its eight neighbours are covered in the image): the largest distance in
//!   8-bit codes from the exact value, the 99th percentile, the share of
//!   pixels more than 1 code off, and the RMSE.
//!
//! The Pareto frontier is taken over the main grid at one resolution: no
//! other configuration there is both faster and at most as wrong (largest
//! error).
//!
//! The files, in the order a run uses them: [`config`] (one point of the
//! sweep and its scene), [`plan`] (which points a run measures),
//! `timing` (side by side), [`ground_truth`] and [`error_stats`],
//! [`measurement`] (one point measured), [`frontier`], [`comparison`] (two
//! configurations against each other), [`batch_speed`], [`targets`]; then
//! the report's forms: [`report`] (table and CSV) and [`plot`]. Apart from
//! the sweep: [`process`] (`--process`, two whole commands side by side)
//! and [`png_choice`] (`--png`, the PNG encoder's settings on one image).

pub mod batch_speed;
pub mod comparison;
pub mod config;
pub mod error_stats;
pub mod frontier;
pub mod ground_truth;
pub mod measurement;
pub mod plan;
pub mod plot;
pub mod png_choice;
pub mod process;
pub mod report;
pub mod targets;
mod timing;

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::error::Result;
use crate::output::PngCompression;
use crate::vulkan::device::Device;

use self::batch_speed::BatchSpeed;
use self::comparison::Comparison;
use self::ground_truth::GroundTruths;
use self::measurement::Measurement;
use self::targets::TargetCheck;

// The bench's main API: what one point is, how much to run, `run`.
pub use self::config::Config;
pub use self::plan::Plan;

/// Everything one `phongvk bench` run measured.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// The device.
    pub device: String,
    /// Every configuration.
    pub measurements: Vec<Measurement>,
    /// Pairs timed side by side.
    pub comparisons: Vec<Comparison>,
    /// Batch throughput, per PNG compression level.
    pub batch: Vec<BatchSpeed>,
    /// The targets, checked against the figures above.
    pub targets: Vec<TargetCheck>,
    /// Wall time of the whole run, s.
    pub seconds: f64,
}

/// Runs the sweep of `plan` on `device`; `progress(done, total, label)` after each configuration.
pub fn run(
    device: &Arc<Device>,
    plan: Plan,
    scratch: &Path,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<BenchReport> {
    let started = Instant::now();
    let configs = plan::configurations(plan);
    let mut truths = GroundTruths::default();
    let mut measurements = Vec::with_capacity(configs.len());
    for (done, config) in configs.iter().enumerate() {
        measurements.push(measurement::measure(
            device,
            config,
            plan.runs(),
            &mut truths,
        )?);
        progress(done + 1, configs.len(), &config.label());
    }
    frontier::mark_frontier(&mut measurements);
    let comparisons = vec![comparison::light_culling(device, plan.runs() * 3)?];
    let batch = [PngCompression::Fast, PngCompression::Default]
        .into_iter()
        .map(|level| batch_speed::batch_speed(device, plan, scratch, level))
        .collect::<Result<Vec<_>>>()?;
    let targets = targets::targets(&measurements, &comparisons, &batch);
    Ok(BenchReport {
        device: device.physical.name.clone(),
        measurements,
        comparisons,
        batch,
        targets,
        seconds: started.elapsed().as_secs_f64(),
    })
}
