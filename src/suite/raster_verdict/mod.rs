//! The raster verdict: every pixel of an 8-bit image against the reference
//! rasterizer ([`crate::reference::raster`]) and the interval twin of the
//! shaders, with no help from the GPU (no taps), so it judges any shader
//! that keeps the model's interface, the user's own included
//! (`phongvk conformance --shaders DIR`).
//!
//! Each sample of a pixel is classified from the triangles that may cover it
//! and their depth intervals (depth test `LESS`, cleared to 1):
//!
//! - **empty**: no triangle may cover it; the pixel must be the background;
//! - **full**: one triangle covers it whatever the rounding and no other
//!   may be in front; the pixel must be in the shading verdict of that
//!   triangle at the pixel centre, on the reference's own interpolants
//!   widened by the interpolation bound of
//!   [`ScreenTriangle::interpolate`](crate::reference::raster::ScreenTriangle::interpolate);
//! - **partial**: anything else; the sample may be the background (unless
//!   some triangle surely covers it) or any candidate triangle's shading
//!   verdict at the pixel centre (where the fragment shader runs, inside the
//!   triangle or not).
//!
//! One sample per pixel: the pixel's RGB must be one candidate's allowed
//! codes (all three channels from the same candidate). Four samples: the
//! resolve averages them, so each channel must lie between the mean of the
//! samples' lowest allowed codes and the mean of their highest, each
//! rounded outwards (the UNORM rule; the f32 average itself is off by
//! < 10⁻³ code, allowed for). This is the verdict's [`pass_rule`].
//!
//! The allowed codes of a candidate are [`crate::reference::interval::allowed_codes`] of the
//! encoded interval colour; for an `_SRGB` target, the exact sRGB curve of
//! the linear interval, widened by one code for the hardware's encoder
//! (the spec does not bound it tighter; lavapipe's polynomial is within 0.17).
//!
//! ## The files
//!
//! - `triangles.rs`: the vertex stage of every triangle the GPU draws, in
//!   intervals;
//! - `class.rs`: each sample's class from the triangles that may cover it,
//!   and each pixel's from its samples';
//! - `candidate.rs`: the codes a candidate triangle may write at a pixel
//!   centre;
//! - `floor.rs`: the codes no sound verdict can narrow a full pixel below
//!   (the snapping and the UNORM rule at exact arithmetic), for the width
//!   histogram's floor;
//! - [`pass_rule`]: where a pixel passes;
//! - `explain.rs`: what a failing pixel says about the port (the channel,
//!   the reference's parts there, and which part the codes fit);
//! - `report.rs`: [`RasterReport`], and what it keeps of each pixel.

mod candidate;
mod class;
mod explain;
mod floor;
pub mod pass_rule;
mod report;
mod triangles;

use glam::{DVec2, DVec4};

use crate::model::params::Transfer;
use crate::model::scene::{ModelScene, Prepared};
use crate::pixels::codes::{expected_code, pixel_codes};
use crate::reference::interval::with_relaxed;
use crate::reference::model::{srgb_encode, FrameU};
use crate::reference::raster::Setup;
use crate::reference::texture::{Precision, SampledTexture};
use crate::suite::relaxed_precision::Stages;
use candidate::{FragmentStage, PixelCandidates};
use class::{Coverage, PixelClass, SampleClass};
use explain::FailingPixel;
use pass_rule::Codes;
// The verdict's result: part of this module's API beside `check_raster`.
pub use report::{bin, describe_histogram, RasterReport, WideChannel, WIDE};

/// What a raster verdict measures of its allowed sets beyond judging.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Widths {
    /// The verdict's own width histogram (and the wide channels' causes).
    #[default]
    Verdict,
    /// Also the histogram with the interpolated inputs taken as exact and
    /// the floor under any sound verdict (`floor.rs`): what the widths are
    /// made of. It about doubles the verdict's time, so runs that only need
    /// pass or fail (mutants) leave it out.
    Explained,
}

/// Runs the raster verdict on `codes` (RGBA8, `setup.width × setup.height`);
/// `relaxed` says which operations of each stage take the half-precision
/// column; `widths`, how much of the allowed sets' widths to measure.
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn check_raster(
    scene: &ModelScene,
    prepared: &Prepared,
    textures: &[SampledTexture],
    setup: Setup,
    codes: &[u8],
    relaxed: Stages,
    precision: Precision,
    widths: Widths,
) -> RasterReport {
    let f = FrameU::from_block(&prepared.frame);
    let objects = prepared.object_uniforms();
    let srgb_target = scene.transfer == Transfer::SrgbTarget;
    let background = background_codes(prepared, srgb_target);

    // Set up every triangle the GPU draws (back faces culled where the
    // orientation is certain), in the vertex stage's precision.
    let triangles = with_relaxed(relaxed.vertex, || {
        triangles::set_up(prepared, &objects, &f, &setup)
    });

    // Which triangles may own each sample, with their depth intervals.
    let coverage = Coverage::of(triangles.iter().map(|(t, _)| t), &setup);

    let stage = FragmentStage {
        triangles: &triangles,
        objects: &objects,
        prepared,
        textures,
        f: &f,
        srgb_target,
        setup: &setup,
        precision,
        relaxed: relaxed.fragment,
    };
    let pixels = (setup.width * setup.height) as usize;
    let mut report = RasterReport::new(pixels, codes.len());
    for y in 0..setup.height {
        for x in 0..setup.width {
            record_pixel(
                &mut report,
                &stage,
                &coverage,
                background,
                codes,
                (x, y),
                widths,
            );
        }
    }
    report.explain_failures();
    report
}

/// The codes of the clear colour; the hardware encodes it too on an `_SRGB`
/// target (±1 code).
fn background_codes(prepared: &Prepared, srgb_target: bool) -> Codes {
    // The colour: alpha is 1, a case being opaque (`scene_file::load_case`).
    let clear = DVec4::from_array(prepared.clear.map(f64::from)).truncate();
    std::array::from_fn(|k| {
        if srgb_target {
            // The hardware encodes the clear value too.
            let c = expected_code(srgb_encode(clear[k]));
            (c.saturating_sub(1), c.saturating_add(1))
        } else {
            let c = expected_code(clear[k]);
            (c, c)
        }
    })
}

/// One pixel: its samples' classes and options, the pass rule, and what the
/// report keeps of it.
fn record_pixel(
    report: &mut RasterReport,
    stage: &FragmentStage,
    coverage: &Coverage,
    background: Codes,
    codes: &[u8],
    (x, y): (u32, u32),
    widths: Widths,
) {
    let setup = stage.setup;
    let i = (y * setup.width + x) as usize;
    let code = pixel_codes(codes, i);
    if coverage.unknown[i] {
        report.record_unconstrained(i, code);
        return;
    }
    let states = coverage.sample_classes(i);
    let centre = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
    let mut candidates = PixelCandidates::new(stage, centre);
    // Each sample's options: lists of allowed code sets (None = anything).
    let options: Vec<Vec<Option<Codes>>> = states
        .iter()
        .map(|state| sample_options(state, background, &mut candidates))
        .collect();
    let class = PixelClass::of(&states);
    report.record_class(i, class, stage.triangles);
    if options.iter().any(|o| o.iter().any(Option::is_none)) {
        report.record_unconstrained(i, code);
        return;
    }
    let sets: Vec<Vec<Codes>> = options
        .into_iter()
        .map(|o| o.into_iter().flatten().collect())
        .collect();
    let judgement = pass_rule::judge_pixel(&sets, code);
    match class {
        PixelClass::Full { owner } => {
            report.record_full_set(
                i,
                (x, y),
                judgement.nearest,
                widths == Widths::Explained,
                || stage.codes_at(owner, centre, true),
                || floor::floor_codes(stage, owner, centre),
                || stage.explain(owner, centre),
            );
        }
        PixelClass::Empty | PixelClass::Partial => {}
    }
    let shown = shown_codes(&states, &candidates, judgement.nearest, background);
    report.record_expected(i, shown, judgement.miss);
    if !judgement.passed {
        let background = states
            .iter()
            .any(SampleClass::may_be_background)
            .then_some(background);
        // The triangle the pixel was judged against, for the explanation.
        let judged = match class {
            PixelClass::Full { owner } => Some(owner),
            PixelClass::Partial if states.len() == 1 => {
                candidates.judged_against(judgement.nearest)
            }
            PixelClass::Empty | PixelClass::Partial => None,
        };
        let failing = FailingPixel {
            at: (x, y),
            code,
            nearest: judgement.nearest,
            miss: judgement.miss,
            parts: judged.map(|t| stage.parts_at(t, candidates.centre())),
        };
        report.record_failure(class, failing, &candidates, background);
    }
}

/// The allowed code sets one sample may take (`None`: anything).
fn sample_options(
    state: &SampleClass,
    background: Codes,
    candidates: &mut PixelCandidates,
) -> Vec<Option<Codes>> {
    match state {
        SampleClass::Empty => vec![Some(background)],
        SampleClass::Full(t) => vec![candidates.allowed(*t)],
        SampleClass::Partial {
            candidates: owners,
            background: may_be_background,
        } => {
            let mut o = Vec::new();
            if *may_be_background {
                o.push(Some(background));
            }
            for t in owners {
                o.push(candidates.allowed(*t));
            }
            o
        }
        SampleClass::Unknown => vec![None],
    }
}

/// The expected image's codes at a pixel: an exact rasterizer's choice. For
/// one sample on an edge, the nearest candidate the top-left rule gives the
/// centre to (or the background); otherwise the set nearest the GPU's codes.
fn shown_codes(
    states: &[SampleClass],
    candidates: &PixelCandidates,
    nearest: Codes,
    background: Codes,
) -> Codes {
    match states {
        [SampleClass::Partial {
            candidates: owners, ..
        }] => match candidates.nominal_owner(owners) {
            Some(t) => candidates.shaded_codes(t).unwrap_or(nearest),
            None => background,
        },
        [SampleClass::Empty | SampleClass::Full(_) | SampleClass::Unknown] => nearest,
        // Several samples: the resolved range.
        _ => nearest,
    }
}
