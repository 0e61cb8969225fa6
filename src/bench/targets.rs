//! The targets, each read off the figures of one run, with the
//! figure it was judged on.

use serde::Serialize;

use super::batch_speed::BatchSpeed;
use super::comparison::Comparison;
use super::config::Program;
use super::measurement::Measurement;
use super::plan::{LECTURE_SIZE, LECTURE_TESSELLATION};

/// One of the targets, as this run measured it.
#[derive(Clone, Debug, Serialize)]
pub struct TargetCheck {
    /// The target.
    pub target: String,
    /// What was measured.
    pub measured: String,
    /// Whether the measurement meets the target.
    pub met: bool,
}

/// The targets, read off the figures of one run.
#[must_use]
pub fn targets(
    measurements: &[Measurement],
    comparisons: &[Comparison],
    batch: &[BatchSpeed],
) -> Vec<TargetCheck> {
    let mut out = Vec::new();
    if let Some(m) = measurements.iter().find(|m| {
        m.config.program == Program::Lecture
            && m.config.tessellation == LECTURE_TESSELLATION
            && m.config.size == LECTURE_SIZE
    }) {
        out.push(TargetCheck {
            target: format!(
                "the lecture shader at {0}x{0} on a {1}x{2} sphere costs at most 1.3x the floor",
                LECTURE_SIZE, LECTURE_TESSELLATION.1, LECTURE_TESSELLATION.0
            ),
            measured: format!(
                "{:.2} ms against the floor's {:.2} ms: {:.2}x",
                m.median_ms, m.floor_ms, m.floor_ratio
            ),
            met: m.floor_ratio <= 1.3,
        });
    }
    for c in comparisons
        .iter()
        .filter(|c| c.what.starts_with("light culling"))
    {
        out.push(TargetCheck {
            target: "16 lights of which 14 cannot move a code render in at most 1.15x the time of the 2 that matter, images within 1 code".into(),
            measured: format!(
                "{:.2} ms against {:.2} ms: {:.3}x; images differ by at most {} code(s), {} pixel(s)",
                c.a_ms, c.b_ms, c.ratio, c.max_code_difference, c.pixels_differing
            ),
            met: c.ratio <= 1.15 && c.max_code_difference <= 1,
        });
    }
    for b in batch {
        out.push(TargetCheck {
            target: format!(
                "a batch of {} frames at {}x{} to PNG ({} compression) reaches at least 1.7x the plain loop's throughput",
                b.frames, b.size, b.size, b.compression
            ),
            measured: format!(
                "plain {:.2} s, overlapped {:.2} s: {:.2}x (rendering alone, no PNG: {:.2} s; the work: {:.2} CPU s on {} cores; a ceiling of about {:.2}x)",
                b.plain_s, b.overlapped_s, b.speedup, b.render_only_s, b.plain_cpu_s, b.cores, b.ceiling
            ),
            met: b.speedup >= 1.7,
        });
    }
    let best = measurements
        .iter()
        .filter(|m| m.frontier)
        .min_by(|a, b| a.error.max.total_cmp(&b.error.max));
    if let Some(m) = best {
        out.push(TargetCheck {
            target: "the frontier contains a configuration at most 1 code from the ground truth on every interior pixel".into(),
            measured: format!(
                "{}: largest error {:.2} codes over {} interior pixels",
                m.label, m.error.max, m.error.pixels
            ),
            met: m.error.max <= 1.0,
        });
    }
    out
}
