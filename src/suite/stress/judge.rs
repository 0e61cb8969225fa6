//! Judging one case: its scene and its perturbed twin rendered with the
//! TAPS variant and held to the three checks — finite, bounded (the raster
//! verdict), stable — with the figures of its class.

use std::sync::Arc;

use crate::error::Result;
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::pixels::codes::color_codes;
use crate::suite::raster_verdict::{check_raster, RasterReport, Widths};
use crate::suite::relaxed_precision::Stages;
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Pixels};
use crate::vulkan::shaders;

use super::report::ClassReport;
use super::scene;
use super::unguarded::{self, Replacement};
use super::{StressCase, SIZE};

/// Renders and judges one case on `device` (its scene and the perturbed
/// twin) with phongvk's shaders (`None`) or an unguarded variant (a name
/// from [`crate::suite::planted::UNGUARDED`]): the figures, or the failed checks named.
/// The regression tests replay the scenes a run found this way.
pub fn check_case(
    device: &Arc<Device>,
    case: &StressCase,
    unguarded: Option<&str>,
) -> std::result::Result<ClassReport, String> {
    let relaxed = Stages::of(shaders::MODEL_TAPS_VERT, shaders::MODEL_TAPS_FRAG)
        .map_err(|e| format!("reading the SPIR-V: {e}"))?;
    let replacement = unguarded
        .map(unguarded::variant)
        .transpose()
        .map_err(|e| e.to_string())?;
    let mut class = ClassReport::default();
    judge(device, relaxed, replacement, case, &mut class)?;
    Ok(class)
}

/// One render and its verdict.
struct Judged {
    frame: Frame,
    report: RasterReport,
}

/// Renders `scene` with the TAPS variant (or `replacement`) and judges its
/// colour with the raster verdict.
fn render_and_judge(
    device: &Arc<Device>,
    relaxed: Stages,
    replacement: Replacement,
    scene: &ModelScene,
) -> Result<Judged> {
    let mut renderer = ModelRenderer::with_shaders(device, scene, Target::Taps, replacement)?;
    let frame = renderer.render()?;
    let codes = color_codes(&frame)?;
    let report = check_raster(
        scene,
        renderer.prepared(),
        &renderer.draw_textures()?,
        renderer.raster_setup(1),
        codes,
        relaxed,
        renderer.precision(),
        Widths::Explained,
    );
    Ok(Judged { frame, report })
}

/// Judges one case, adding its figures to `class`; `Err` names the failed
/// checks.
pub fn judge(
    device: &Arc<Device>,
    relaxed: Stages,
    replacement: Replacement,
    case: &StressCase,
    class: &mut ClassReport,
) -> std::result::Result<(), String> {
    let a = scene::of(case, 0).map_err(|e| format!("scene: {e}"))?;
    let b = scene::of(case, 1).map_err(|e| format!("perturbed scene: {e}"))?;
    let first =
        render_and_judge(device, relaxed, replacement, &a).map_err(|e| format!("render: {e}"))?;
    let second = render_and_judge(device, relaxed, replacement, &b)
        .map_err(|e| format!("perturbed render: {e}"))?;
    let mut problems = Vec::new();
    for (name, judged) in [("scene", &first), ("perturbed", &second)] {
        finite_and_bounded(name, judged, class, &mut problems);
    }
    // render_and_judge read these codes already.
    let (ca, cb) = (
        color_codes(&first.frame).unwrap_or_default(),
        color_codes(&second.frame).unwrap_or_default(),
    );
    conditioning(&first.report, ca, class);
    stability(
        &first.report,
        &second.report,
        (ca, cb),
        class,
        &mut problems,
    );
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

/// The finite and bounded checks of the render `name`: its float outputs
/// counted where not finite, and its pixels outside their bound.
fn finite_and_bounded(
    name: &str,
    judged: &Judged,
    class: &mut ClassReport,
    problems: &mut Vec<String>,
) {
    let bad: usize = judged
        .frame
        .attachments
        .iter()
        .map(|p| match p {
            Pixels::Float(v) => v.iter().filter(|x| !x.is_finite()).count(),
            Pixels::Unorm8(_) => 0,
        })
        .sum();
    class.non_finite += bad;
    if bad > 0 {
        problems.push(format!("{name}: {bad} non-finite float outputs"));
    }
    if let Some(f) = judged.report.failures.first() {
        problems.push(format!(
            "{name}: {} pixel(s) outside their bound, first {f}",
            judged.report.failures.len()
        ));
    }
}

/// The figures of the bound itself, on the full pixels of the first render
/// (`codes` its colour): how many are well-conditioned (every channel's
/// allowed set at most 3 codes wide), the GPU's largest distance from the
/// middle of such a set, and the widest set.
fn conditioning(report: &RasterReport, codes: &[u8], class: &mut ClassReport) {
    for (i, set) in report.full_sets.iter().enumerate() {
        let Some(set) = set else { continue };
        class.full_pixels += 1;
        if set.iter().all(|(lo, hi)| hi - lo <= 2) {
            class.well_conditioned += 1;
            for (k, &(lo, hi)) in set.iter().enumerate() {
                let middle = (f64::from(lo) + f64::from(hi)) / 2.0;
                class.worst_error = class
                    .worst_error
                    .max((f64::from(codes[4 * i + k]) - middle).abs());
            }
        }
    }
    if report.widest_codes.0 >= class.widest_bound {
        class.widest_bound = report.widest_codes.0;
        class.widest_where = report.widest_codes.1.clone();
    }
    class.width_histogram = report.width_histogram;
    class.exact_histogram = report.exact_histogram;
    class.floor_histogram = report.floor_histogram;
    class.floor_covered = report.floor_covered;
    class.floor_outside = report.floor_outside.len();
    for w in &report.wide {
        match w.causes.first() {
            Some(cause) => match class.wide_by_cause.iter_mut().find(|(c, _)| c == cause) {
                Some(entry) => entry.1 += 1,
                None => class.wide_by_cause.push((*cause, 1)),
            },
            None => {
                class.wide_unexplained += 1;
                if class.first_unexplained.is_empty() {
                    class.first_unexplained = w.describe();
                }
            }
        }
    }
    class.wide_by_cause.sort();
}

/// The stable check between a render (`first`) and its perturbed twin
/// (`second`), `codes` their colours: the same coverage, and where the
/// reference moved by less than a code, the GPU by at most 1.
fn stability(
    first: &RasterReport,
    second: &RasterReport,
    (ca, cb): (&[u8], &[u8]),
    class: &mut ClassReport,
    problems: &mut Vec<String>,
) {
    // Coverage must not move: the perturbation touches no geometry (an
    // offset scene's geometry relative to the camera is the same).
    let (ea, eb) = (&first.empty_pixels, &second.empty_pixels);
    for (i, (sa, sb)) in first.full_sets.iter().zip(&second.full_sets).enumerate() {
        if (sa.is_some() && eb[i]) || (sb.is_some() && ea[i]) {
            problems.push(format!(
                "pixel ({}, {}) is covered in one render and empty in its perturbed twin",
                i as u32 % SIZE,
                i as u32 / SIZE
            ));
            break;
        }
        let (Some(sa), Some(sb)) = (sa, sb) else {
            continue;
        };
        let stable = (0..3).all(|k| {
            let ((la, ha), (lb, hb)) = (sa[k], sb[k]);
            ha - la <= 1 && hb - lb <= 1 && la <= hb && lb <= ha
        });
        if !stable {
            continue;
        }
        class.stable_pixels += 1;
        let change = (0..3)
            .map(|k| ca[4 * i + k].abs_diff(cb[4 * i + k]))
            .max()
            .unwrap_or(0);
        class.worst_stability = class.worst_stability.max(change);
        if change > 1 {
            problems.push(format!(
                "pixel ({}, {}): the reference moved by less than a code, the GPU by {change}",
                i as u32 % SIZE,
                i as u32 / SIZE
            ));
        }
    }
}
