//! A failing case's artifacts, in `cases/NAME/` of the report folder: for
//! each verdict that failed, the actual, expected and difference images and
//! a heat map; a repro (the command that renders the case, and every
//! failure); and the case file itself.

use std::path::Path;

use crate::error::Result;
use crate::output;
use crate::pixels::codes::color_codes;
use crate::suite::raster_verdict::RasterReport;
use crate::suite::tap_verdict::ModelReport;
use crate::vulkan::offscreen::Frame;

use super::{io, CaseOutcome};

/// One render of a case and its raster verdict.
pub struct Judged {
    /// The render.
    pub frame: Frame,
    /// Its raster verdict.
    pub raster: RasterReport,
    /// Its samples per pixel.
    pub samples: u32,
}

/// Writes the artifacts of the failing case `case` (its file): `renders`
/// are the judged renders, the 1× one first (the one `report`, the tap
/// verdict, judged too).
pub fn write(
    out: &Path,
    case: &Path,
    shaders: Option<&Path>,
    outcome: &CaseOutcome,
    report: &ModelReport,
    renders: &[Judged],
) -> Result<()> {
    let dir = out.join("cases").join(&outcome.name);
    let Some(first) = renders.first() else {
        return Ok(());
    };
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    for judged in renders.iter().filter(|j| !j.raster.passed()) {
        write_raster_images(&dir, judged)?;
    }
    write_tap_images(&dir, &first.frame, report)?;
    write_repro(&dir, case, shaders, outcome, report)?;
    std::fs::copy(case, dir.join("case.toml")).map_err(io(case))?;
    Ok(())
}

/// `raster-Nx-{actual,expected,difference,heatmap}.png`: the raster
/// verdict of one render.
fn write_raster_images(dir: &Path, judged: &Judged) -> Result<()> {
    let (raster, (w, h)) = (&judged.raster, (judged.frame.width, judged.frame.height));
    let Ok(actual) = color_codes(&judged.frame) else {
        return Ok(());
    };
    let difference: Vec<u8> = actual
        .iter()
        .zip(&raster.expected)
        .enumerate()
        .map(|(i, (a, e))| {
            if i % 4 == 3 {
                255
            } else {
                a.abs_diff(*e).saturating_mul(32)
            }
        })
        .collect();
    let prefix = format!("raster-{}x-", judged.samples);
    output::write_comparison(
        dir,
        &prefix,
        (w, h),
        [actual, &raster.expected, &difference],
    )?;
    // Heat map in codes outside the allowed set: black = inside,
    // dark red = 1 code out, bright red = 8 or more.
    let heat: Vec<u8> = raster
        .margins
        .iter()
        .flat_map(|&m| {
            let t = if m > 0.0 {
                96 + (m.min(8.0) * 19.875) as u8
            } else {
                0
            };
            [t, 0, 0, 255]
        })
        .collect();
    output::write_png(&dir.join(format!("{prefix}heatmap.png")), w, h, &heat)
}

/// `{actual,expected,difference,heatmap}.png`: the tap verdict of the 1×
/// render `frame`, where it ran (its images are the frame's size).
fn write_tap_images(dir: &Path, frame: &Frame, report: &ModelReport) -> Result<()> {
    let (w, h) = (frame.width, frame.height);
    if report.actual.len() != (w * h * 4) as usize {
        return Ok(());
    }
    output::write_comparison(
        dir,
        "",
        (w, h),
        [&report.actual, &report.expected, &report.difference],
    )?;
    // Heat map: black = exact, green → yellow = using the allowance, red = outside it.
    let heat: Vec<u8> = report
        .margins
        .iter()
        .flat_map(|&m| {
            if m > 1.0 {
                [255, 0, 0, 255]
            } else {
                let t = (m.clamp(0.0, 1.0) * 255.0) as u8;
                [t, if m > 0.0 { 128u8.max(t) } else { 0 }, 0, 255]
            }
        })
        .collect();
    output::write_png(&dir.join("heatmap.png"), w, h, &heat)
}

/// `repro.txt`: the command that renders the case — with the user's
/// shaders where they were judged (`--shaders DIR`) — then every failing
/// pixel, detail and validation message.
fn write_repro(
    dir: &Path,
    case: &Path,
    shaders: Option<&Path>,
    outcome: &CaseOutcome,
    report: &ModelReport,
) -> Result<()> {
    let absolute = |p: &Path| p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
    let port = shaders
        .map(|d| format!(" --shaders {}", absolute(d).display()))
        .unwrap_or_default();
    let mut repro = format!(
        "# Repro for conformance case {}\n# {}\n\nphongvk render {}{port} --validate --output {}.png\n\nFailing pixels (x, y): reason\n",
        outcome.name,
        outcome.description,
        absolute(case).display(),
        outcome.name
    );
    for f in &report.failures {
        repro.push_str(&format!("{f}\n"));
    }
    for d in &outcome.details {
        repro.push_str(&format!("{d}\n"));
    }
    for v in &outcome.validation {
        repro.push_str(&format!("validation: {v}\n"));
    }
    std::fs::write(dir.join("repro.txt"), repro).map_err(io(dir))
}
