//! The one-paragraph summary of a run, printed at the end and written to
//! `summary.txt`: the counts, the device and the limits the verdicts used,
//! the baseline's tally, each verdict's worst figures, the precision the
//! shaders asked for, and the failed cases with their first details and
//! their expectation.

use super::baseline::{Outcome, Status};
use super::{CaseOutcome, RasterSummary, Run, OWN_SHADERS};
use crate::suite::raster_verdict::describe_histogram;

/// The summary of `run`, one line per figure.
#[must_use]
pub fn summary(run: &Run) -> String {
    let outcomes = &run.cases;
    let passed = outcomes.iter().filter(|o| o.passed).count();
    let not_supported = outcomes
        .iter()
        .filter(|o| o.outcome == Outcome::NotSupported)
        .count();
    let pixels: usize = outcomes.iter().map(|o| o.pixels).sum();
    let mut text = format!(
        "{passed} passed, {} failed{}\n{} cases, {pixels} pixels checked\n",
        outcomes.len() - passed - not_supported,
        if not_supported > 0 {
            format!(", {not_supported} not supported by the device")
        } else {
            String::new()
        },
        outcomes.len(),
    );
    text.push_str(&format!("shaders: {}\n", run.shaders));
    if !run.not_drawn.is_empty() {
        text.push_str(&format!(
            "judged on the {} of {} catalog case(s) the lecture program can draw; not run \
             (report.json says why of each): {}\n",
            outcomes.len(),
            outcomes.len() + run.not_drawn.len(),
            run.not_drawn
                .iter()
                .map(|n| n.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let d = &run.device;
    text.push_str(&format!(
        "device: {} ({}, {}, Vulkan {}); subPixelPrecisionBits {}, subTexelPrecisionBits {}, \
         mipmapPrecisionBits {}, standardSampleLocations {}\n\
         arithmetic the verdicts assume: {}\n",
        d.device,
        d.driver_name,
        d.driver_info,
        d.vulkan,
        d.sub_pixel_precision_bits,
        d.sub_texel_precision_bits,
        d.mipmap_precision_bits,
        d.standard_sample_locations,
        d.arithmetic
    ));
    text.push_str(&baseline(run));
    text.push_str(&tap_verdict(outcomes, run.shaders == OWN_SHADERS));
    text.push_str(&raster_verdict(outcomes));
    text.push_str(&precision(outcomes));
    text.push_str(&failed(outcomes));
    text
}

/// The tap verdict's worst margins (shading and inputs) and its widest
/// allowed set, or that it did not run.
fn tap_verdict(outcomes: &[CaseOutcome], own_shaders: bool) -> String {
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
    } else if own_shaders {
        // phongvk's own shaders write taps on every device: a run without a
        // tap verdict is one whose cases all stopped before it.
        "tap verdict: not run (no case reached it; the failed cases below say why)\n".to_string()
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
        let h = outcomes.iter().fold([0usize; 5], |mut h, o| {
            for (a, b) in h.iter_mut().zip(o.tap_width_histogram) {
                *a += b;
            }
            h
        });
        text.push_str(&format!(
            "allowed set per channel of the covered pixels (tap verdict, the GPU's own inputs; \
             non-_SRGB targets): {}\n",
            describe_histogram(h)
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
    let sum = |of: fn(&RasterSummary) -> [usize; 5]| {
        rasters.iter().fold([0usize; 5], |mut h, (_, r)| {
            for (a, b) in h.iter_mut().zip(of(r)) {
                *a += b;
            }
            h
        })
    };
    let share =
        |h: [usize; 5]| 100.0 * (h[0] + h[1]) as f64 / h.iter().sum::<usize>().max(1) as f64;
    for (what, h) in [
        ("", sum(|r| r.width_histogram)),
        (
            " with the interpolated inputs taken as exact",
            sum(|r| r.exact_histogram),
        ),
    ] {
        text.push_str(&format!(
            "allowed set per channel of the full pixels (raster verdict){what}: {}\n",
            describe_histogram(h)
        ));
    }
    let (floor, covered) = (sum(|r| r.floor_histogram), sum(|r| r.floor_covered));
    text.push_str(&format!(
        "the floor under any sound verdict (snapping and the UNORM rule at exact arithmetic; untextured 1x non-_SRGB full channels, {} of them, {} left out): \
         {} (this verdict on the same channels: {:.1} %)\n",
        floor.iter().sum::<usize>(),
        rasters.iter().map(|(_, r)| r.floor_left_out).sum::<usize>(),
        describe_histogram(floor),
        share(covered)
    ));
    let outside: usize = rasters.iter().map(|(_, r)| r.floor_outside.0).sum();
    text.push_str(&format!(
        "floor inside the verdict's set (the verdict allows every code the floor's GPUs may write): {}\n",
        if outside == 0 {
            "every channel".to_string()
        } else {
            let (o, r) = rasters.iter().find(|(_, r)| r.floor_outside.0 > 0).expect("counted");
            format!(
                "NOT at {outside} channel(s), first in {} ({}x) at {}",
                o.name,
                r.samples,
                r.floor_outside.1.first().cloned().unwrap_or_default()
            )
        }
    ));
    if let Some((o, r)) = rasters.iter().max_by_key(|(_, r)| r.widest_codes.0) {
        text.push_str(&format!(
            "widest allowed set of a fully covered pixel (raster verdict): {} codes, in {} ({}x) at {}\n",
            r.widest_codes.0, o.name, r.samples, r.widest_codes.1
        ));
    }
    text.push_str(&wide_channels(&rasters));
    text
}

/// The channels allowing more than 16 codes, apart: by the cause of the
/// reference's ill-conditioning, each cause with its count and its largest
/// condition number, then every one with no cause (a looseness).
fn wide_channels(rasters: &[(&CaseOutcome, &RasterSummary)]) -> String {
    let mut by_cause: Vec<(String, usize, f64, String)> = Vec::new();
    for (o, r) in rasters {
        for (cause, n, kappa, at) in &r.wide_by_cause {
            let at = format!("{} ({}x) at {at}", o.name, r.samples);
            match by_cause.iter_mut().find(|(c, ..)| c == cause) {
                Some(entry) => {
                    entry.1 += n;
                    if *kappa > entry.2 {
                        (entry.2, entry.3) = (*kappa, at);
                    }
                }
                None => by_cause.push((cause.clone(), *n, *kappa, at)),
            }
        }
    }
    let unexplained: Vec<String> = rasters
        .iter()
        .flat_map(|(o, r)| {
            r.wide_unexplained
                .iter()
                .map(move |w| format!("{} ({}x) at {w}", o.name, r.samples))
        })
        .collect();
    let total: usize = by_cause.iter().map(|c| c.1).sum::<usize>() + unexplained.len();
    let mut text = format!(
        "channels allowing more than {} codes, apart: {total}; {} where the reference is ill-conditioned, {} unexplained\n",
        crate::suite::raster_verdict::WIDE,
        total - unexplained.len(),
        unexplained.len()
    );
    for (cause, n, kappa, at) in &by_cause {
        text.push_str(&format!(
            "  {cause}: {n} channel(s), largest κ {kappa:.1e} in {at}\n"
        ));
    }
    for w in unexplained.iter().take(20) {
        text.push_str(&format!("  UNEXPLAINED {w}\n"));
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
        "baseline {}: {} Pass, {} ExpectedFail, {} Fail, {} Crash, {} UnexpectedPass{}\n",
        path.display(),
        count(Status::Pass),
        count(Status::ExpectedFail),
        count(Status::Fail),
        count(Status::Crash),
        count(Status::UnexpectedPass),
        match count(Status::NotSupported) {
            0 => String::new(),
            n => format!(", {n} NotSupported"),
        }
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
        Status::NotSupported => "not supported by the device (counted apart)".into(),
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
        if o.outcome == Outcome::NotSupported {
            text.push_str(&format!("NOT SUPPORTED {} ({})\n", o.name, o.topic));
            for d in o.details.iter().take(2) {
                text.push_str(&format!("  {d}\n"));
            }
            continue;
        }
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
