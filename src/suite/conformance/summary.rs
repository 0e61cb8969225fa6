//! The one-paragraph summary of a run, printed at the end and written to
//! `summary.txt`: the counts, the device and the limits the verdicts used,
//! the baseline's tally, each verdict's worst figures, the precision the
//! shaders asked for, and the failed cases with their first details and
//! their expectation.

use super::baseline::{Outcome, Status};
use super::{CaseOutcome, RasterSummary, Run};

/// The summary of `run`, one line per figure.
#[must_use]
pub fn summary(run: &Run) -> String {
    let outcomes = &run.cases;
    let passed = outcomes.iter().filter(|o| o.passed).count();
    let pixels: usize = outcomes.iter().map(|o| o.pixels).sum();
    let mut text = format!(
        "{passed} passed, {} failed\n{} cases, {pixels} pixels checked\n",
        outcomes.len() - passed,
        outcomes.len(),
    );
    let d = &run.device;
    text.push_str(&format!(
        "device: {} ({}, {}, Vulkan {}); subPixelPrecisionBits {}, subTexelPrecisionBits {}, \
         mipmapPrecisionBits {}, standardSampleLocations {}\n",
        d.device,
        d.driver_name,
        d.driver_info,
        d.vulkan,
        d.sub_pixel_precision_bits,
        d.sub_texel_precision_bits,
        d.mipmap_precision_bits,
        d.standard_sample_locations
    ));
    text.push_str(&baseline(run));
    text.push_str(&tap_verdict(outcomes));
    text.push_str(&raster_verdict(outcomes));
    text.push_str(&precision(outcomes));
    text.push_str(&failed(outcomes));
    text
}

/// The tap verdict's worst margins (shading and inputs) and its widest
/// allowed set, or that it did not run.
fn tap_verdict(outcomes: &[CaseOutcome]) -> String {
    let worst = outcomes
        .iter()
        .max_by(|a, b| a.worst_margin.total_cmp(&b.worst_margin));
    let inputs = outcomes
        .iter()
        .max_by(|a, b| a.worst_input_margin.total_cmp(&b.worst_input_margin));
    let mut text = if outcomes.iter().any(|o| o.tap_verdict) {
        format!(
            "tap verdict (the GPU's own inputs): worst shading margin {:.3} of its allowance{}; \
             worst input interpolation margin {:.3}{}\n",
            worst.map_or(0.0, |w| w.worst_margin),
            worst
                .map(|w| format!(" in {}: {}", w.name, w.worst))
                .unwrap_or_default(),
            inputs.map_or(0.0, |w| w.worst_input_margin),
            inputs
                .map(|w| format!(" in {}", w.name))
                .unwrap_or_default()
        )
    } else {
        "tap verdict: not run (the user's shaders write no taps)\n".to_string()
    };
    if let Some(w) = outcomes
        .iter()
        .filter(|o| o.tap_verdict)
        .max_by_key(|o| o.widest_codes.0)
    {
        text.push_str(&format!(
            "widest allowed set of 8-bit codes (interval verdict): {} codes, in {} at {}\n",
            w.widest_codes.0, w.name, w.widest_codes.1
        ));
    }
    text
}

/// The raster verdict over every render judged: the pixel counts, the
/// histogram of allowed-set widths and the widest set.
fn raster_verdict(outcomes: &[CaseOutcome]) -> String {
    let rasters: Vec<(&CaseOutcome, &RasterSummary)> = outcomes
        .iter()
        .flat_map(|o| o.raster.iter().map(move |r| (o, r)))
        .collect();
    let total =
        |pick: fn(&RasterSummary) -> usize| rasters.iter().map(|(_, r)| pick(r)).sum::<usize>();
    let mut text = format!(
        "raster verdict (reference rasterizer, no taps): {} full, {} partial, {} empty, {} unconstrained pixels; {} failure(s)\n",
        total(|r| r.full),
        total(|r| r.partial),
        total(|r| r.empty),
        total(|r| r.unconstrained),
        total(|r| r.failures)
    );
    let histogram = rasters.iter().fold([0usize; 5], |mut h, (_, r)| {
        for (a, b) in h.iter_mut().zip(r.width_histogram) {
            *a += b;
        }
        h
    });
    text.push_str(&format!(
        "allowed set per channel of the full pixels (raster verdict): 1 code {}, 2 codes {}, 3-4 codes {}, 5-16 codes {}, more {}\n",
        histogram[0], histogram[1], histogram[2], histogram[3], histogram[4]
    ));
    if let Some((o, r)) = rasters.iter().max_by_key(|(_, r)| r.widest_codes.0) {
        text.push_str(&format!(
            "widest allowed set of a fully covered pixel (raster verdict): {} codes, in {} ({}x) at {}\n",
            r.widest_codes.0, o.name, r.samples, r.widest_codes.1
        ));
    }
    text
}

/// Which kinds of operation the shaders' SPIR-V relaxed to half precision.
fn precision(outcomes: &[CaseOutcome]) -> String {
    let mut relaxed: Vec<&str> = outcomes
        .iter()
        .flat_map(|o| o.relaxed.iter().map(String::as_str))
        .collect();
    relaxed.sort_unstable();
    relaxed.dedup();
    if relaxed.is_empty() {
        "precision: no RelaxedPrecision in the shaders' SPIR-V; every operation bounded by the single-precision column\n".to_string()
    } else {
        format!(
            "precision: RelaxedPrecision in the shaders' SPIR-V; the half-precision column bounds {}\n",
            relaxed.join(", ")
        )
    }
}

/// The baseline's tally: each status's count, and each case whose result
/// it did not expect.
fn baseline(run: &Run) -> String {
    let Some(path) = &run.baseline else {
        return "baseline: none (every case expected to pass)\n".into();
    };
    let count = |s: Status| run.cases.iter().filter(|c| c.status == s).count();
    let mut text = format!(
        "baseline {}: {} Pass, {} ExpectedFail, {} Fail, {} Crash, {} UnexpectedPass\n",
        path.display(),
        count(Status::Pass),
        count(Status::ExpectedFail),
        count(Status::Fail),
        count(Status::Crash),
        count(Status::UnexpectedPass)
    );
    for c in run.unexpected() {
        text.push_str(&format!("UNEXPECTED {}: {}\n", c.name, expectation(c)));
    }
    text
}

/// A case's result beside its expectation, in words.
#[must_use]
pub fn expectation(c: &CaseOutcome) -> String {
    let because = c
        .expected_because
        .as_deref()
        .map(|r| format!(" ({r})"))
        .unwrap_or_default();
    match c.status {
        Status::Pass => "passed, as expected".into(),
        Status::ExpectedFail => format!("{:?}, as the baseline expects{because}", c.outcome),
        Status::UnexpectedPass => format!(
            "passed, but the baseline expects {:?}{because}: the baseline is stale",
            c.expected
        ),
        Status::Fail | Status::Crash if c.expected == Outcome::Pass => {
            format!("{:?}, where the baseline expects a pass", c.outcome)
        }
        Status::Fail | Status::Crash => format!(
            "{:?}, where the baseline expects {:?}{because}",
            c.outcome, c.expected
        ),
    }
}

/// Each failed case, with its first five details and validation messages.
fn failed(outcomes: &[CaseOutcome]) -> String {
    let mut text = String::new();
    for o in outcomes.iter().filter(|o| !o.passed) {
        let expected = if o.status == Status::ExpectedFail {
            " (expected by the baseline)"
        } else {
            ""
        };
        text.push_str(&format!(
            "FAILED {} ({}): {:?}, {} failing pixel(s){expected}\n",
            o.name, o.topic, o.outcome, o.failures
        ));
        for d in o.details.iter().take(5) {
            text.push_str(&format!("  {d}\n"));
        }
        for v in o.validation.iter().take(5) {
            text.push_str(&format!("  validation: {v}\n"));
        }
    }
    text
}
