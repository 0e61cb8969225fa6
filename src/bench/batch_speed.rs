//! Batch throughput: the overlapped batch against the plain
//! render-then-encode loop, timed alternately in one run, beside the two
//! ceilings that bound what overlapping can gain on this machine (rendering
//! alone, and the plain loop's CPU work spread over every core).

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use glam::DVec3;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::batch::{self, BatchOptions, Pipelining};
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::output::PngCompression;
use crate::vulkan::device::Device;

use super::config::{scene, Config};
use super::plan::Plan;
use super::timing::{median, sorted};

/// Batch throughput, overlapped against the plain loop, measured side by side.
#[derive(Clone, Debug, Serialize)]
pub struct BatchSpeed {
    /// PNG compression level.
    pub compression: String,
    /// Frames each way.
    pub frames: u32,
    /// Image side.
    pub size: u32,
    /// Seconds for the plain render-then-encode loop (median of the runs).
    pub plain_s: f64,
    /// Seconds for the overlapped batch.
    pub overlapped_s: f64,
    /// plain / overlapped.
    pub speedup: f64,
    /// Seconds for the same frames rendered and read back, two in flight,
    /// with no PNG written: no overlapped batch can be faster.
    pub render_only_s: f64,
    /// CPU seconds (all threads) the plain loop used: the batch's work,
    /// which no schedule on `cores` cores finishes in less than
    /// `plain_cpu_s / cores`.
    pub plain_cpu_s: f64,
    /// Cores the process may use.
    pub cores: usize,
    /// plain / max(render only, plain CPU / cores): about the most
    /// overlapping can gain here (each term is a separate, noisy run).
    pub ceiling: f64,
    /// The share of the ceiling reached: per round, max(render only, plain
    /// CPU / cores) over the overlapped time, the three runs of a round
    /// timed back to back; the median over the rounds. Pairing within a
    /// round keeps the shared machine's drift out of it, which the ratio of
    /// the medians above does not.
    pub ceiling_share: f64,
}

/// Renders `plan`'s batch of turntable frames at 512² both ways, in the
/// same run, alternating, [`Plan::batch_repeats`] times each, into
/// `scratch`: medians.
pub(super) fn batch_speed(
    device: &Arc<Device>,
    plan: Plan,
    scratch: &Path,
    compression: PngCompression,
) -> Result<BatchSpeed> {
    let frames = plan.batch_frames();
    let config = Config::BASE;
    let size = config.size;
    let mut scene = scene(&config)?;
    scene.camera.eye = DVec3::new(0.0, 1.0, 3.0);
    std::fs::create_dir_all(scratch).map_err(|source| Error::Io {
        path: scratch.to_path_buf(),
        source,
    })?;
    let encoders = batch::default_encoders();
    let (mut plain, mut overlapped, mut render_only) = (Vec::new(), Vec::new(), Vec::new());
    let mut plain_cpu = Vec::new();
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    for _ in 0..plan.batch_repeats() {
        render_only.push(render_only_seconds(device, &scene, frames)?);
        for pipelining in [Pipelining::Plain, Pipelining::Overlapped] {
            let options = BatchOptions {
                frames,
                range: 0..frames,
                output: scratch.join("batch.png"),
                compression,
                encoders,
                pipelining,
            };
            let cpu = process_cpu_seconds();
            let report = batch::render_batch(device, &scene, &options, &|_| {})?;
            match pipelining {
                Pipelining::Plain => {
                    plain.push(report.seconds);
                    plain_cpu.push(process_cpu_seconds() - cpu);
                }
                Pipelining::Overlapped => overlapped.push(report.seconds),
            }
        }
    }
    let shares: Vec<f64> = render_only
        .iter()
        .zip(&plain_cpu)
        .zip(&overlapped)
        .map(|((render, cpu), overlapped)| render.max(cpu / cores as f64) / overlapped)
        .collect();
    let (plain_s, overlapped_s) = (median(&sorted(plain)), median(&sorted(overlapped)));
    let render_only_s = median(&sorted(render_only));
    let plain_cpu_s = median(&sorted(plain_cpu));
    Ok(BatchSpeed {
        compression: format!("{compression:?}").to_lowercase(),
        frames,
        size,
        plain_s,
        overlapped_s,
        speedup: plain_s / overlapped_s,
        render_only_s,
        plain_cpu_s,
        cores,
        ceiling: plain_s / render_only_s.max(plain_cpu_s / cores as f64),
        ceiling_share: median(&sorted(shares)),
    })
}

/// CPU seconds this process has used, all threads, user and system
/// (`/proc/self/stat` fields 14 and 15, in the kernel's fixed 100 ticks per
/// second); 0 where it cannot be read.
fn process_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // The command name may hold spaces: the fields follow its ')'.
            let fields: Vec<&str> = s.rsplit_once(')')?.1.split_whitespace().collect();
            let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
            Some((ticks(11)? + ticks(12)?) / 100.0)
        })
        .unwrap_or(0.0)
}

/// The batch's frames with the batch's renderer, two in flight as the
/// overlapped batch has them, each read back and dropped: its time bounds
/// any overlapped batch from below.
fn render_only_seconds(device: &Arc<Device>, scene: &ModelScene, frames: u32) -> Result<f64> {
    let started = Instant::now();
    let mut renderer = ModelRenderer::for_batch(device, scene, Target::Codes)?;
    batch::render_in_flight(&mut renderer, scene, 0..frames, frames, |_, _| Ok(()))?;
    Ok(started.elapsed().as_secs_f64())
}
