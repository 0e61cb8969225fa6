//! The targets, each read off the figures of one run, with the
//! figure it was judged on.

use serde::Serialize;

use super::batch_speed::BatchSpeed;
use super::comparison::Comparison;
use super::config::Program;
use super::measurement::Measurement;
use super::plan::{LECTURE_COARSE_TESSELLATION, LECTURE_SIZE, LECTURE_TESSELLATION};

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
    out.extend(lecture_target(measurements));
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
    out.extend(batch.iter().map(batch_target));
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

/// The lecture shader within 10 % of its arithmetic ceiling. The ceiling
/// is the fine sphere's floor (its rasterizer's own cost: the same faces,
/// a constant colour) plus the shader's arithmetic over the same pixels,
/// which the coarse sphere measures with hardly any rasterizer work beside
/// it: its lecture time less its own floor. A shader whose cost were its
/// arithmetic per covered pixel would take exactly the ceiling; what the
/// fine sphere takes beyond it is the shader run on pixels no triangle
/// covers (lavapipe shades whole 4×4 blocks per triangle: the manual's
/// profile, [`crate::manual::benchmark`]).
fn lecture_target(measurements: &[Measurement]) -> Option<TargetCheck> {
    let row = |tessellation: (u32, u32)| {
        measurements.iter().find(|m| {
            m.config.program == Program::Lecture
                && m.config.tessellation == tessellation
                && m.config.size == LECTURE_SIZE
        })
    };
    let (fine, coarse) = (
        row(LECTURE_TESSELLATION)?,
        row(LECTURE_COARSE_TESSELLATION)?,
    );
    let arithmetic_ms = coarse.median_ms - coarse.floor_ms;
    let ceiling_ms = fine.floor_ms + arithmetic_ms;
    let ratio = fine.median_ms / ceiling_ms;
    Some(TargetCheck {
        target: format!(
            "the lecture shader at {0}x{0} on a {1}x{2} sphere within 10% of its arithmetic ceiling \
             (its floor plus the shader's arithmetic on the same pixels from {3} triangles)",
            LECTURE_SIZE,
            LECTURE_TESSELLATION.1,
            LECTURE_TESSELLATION.0,
            2 * LECTURE_COARSE_TESSELLATION.1 * (LECTURE_COARSE_TESSELLATION.0 - 1),
        ),
        measured: format!(
            "{:.2} ms against a ceiling of {:.2} ms (floor {:.2} ms + arithmetic {:.2} ms, the coarse sphere's {:.2} ms less its floor's {:.2} ms): {:.2}x the ceiling; {:.2}x the floor against a ceiling of {:.2}x",
            fine.median_ms,
            ceiling_ms,
            fine.floor_ms,
            arithmetic_ms,
            coarse.median_ms,
            coarse.floor_ms,
            ratio,
            fine.floor_ratio,
            ceiling_ms / fine.floor_ms,
        ),
        met: ratio <= 1.10,
    })
}

/// A batch at fast compression reaches at least 95 % of its measured
/// ceiling ([`BatchSpeed::ceiling_share`], paired round by round); at
/// default compression, where the encoders' work leaves room to overlap,
/// at least 1.7× the plain loop.
fn batch_target(b: &BatchSpeed) -> TargetCheck {
    let (target, met) = if b.compression == "fast" {
        (
            "reaches at least 95% of its measured ceiling".to_string(),
            b.ceiling_share >= 0.95,
        )
    } else {
        (
            "reaches at least 1.7x the plain loop's throughput".to_string(),
            b.speedup >= 1.7,
        )
    };
    TargetCheck {
        target: format!(
            "a batch of {} frames at {}x{} to PNG ({} compression) {target}",
            b.frames, b.size, b.size, b.compression
        ),
        measured: format!(
            "plain {:.2} s, overlapped {:.2} s: {:.2}x against a ceiling of {:.2}x; {:.0}% of the ceiling, round by round (rendering alone, no PNG: {:.2} s; the work: {:.2} CPU s on {} cores)",
            b.plain_s,
            b.overlapped_s,
            b.speedup,
            b.ceiling,
            100.0 * b.ceiling_share,
            b.render_only_s,
            b.plain_cpu_s,
            b.cores
        ),
        met,
    }
}
