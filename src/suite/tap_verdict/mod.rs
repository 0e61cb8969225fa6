//! The cross-check of the full model: every covered pixel against the Rust
//! twin of `glsl/model*.{vert,frag,glsl}`, on the GPU's own inputs.
//!
//! The model's TAPS pipeline writes, beside the colour: the linear colour the
//! fragment shader encoded (`tapColorLinear`, w = draw index), `vertPos`
//! (w = the triangle's index in the draw + 1, 0 where nothing was drawn) and `normalInterp`
//! (w = `gl_FrontFacing`). From the draw and primitive the check finds the
//! triangle, so each shading is held to what it promises:
//!
//! - **Phong**: the reference `shade()` at the tapped `vertPos` and
//!   `normalInterp` (flipped for a two-sided back face).
//! - **Flat**: the reference `shade()` at the triangle's provoking (first)
//!   vertex with its face normal, the same colour for every pixel of it.
//! - **Gouraud**: the reference vertex colours interpolated with the
//!   barycentrics of the tapped `vertPos` in the reference triangle.
//!
//! Then the 8-bit code must be the reference encoding of the tapped linear
//! colour, within 1 code.
//!
//! Each pixel is held to two verdicts at once:
//!
//! - the **relative bound** of [`linear_tolerance`] (the single-light
//!   derivation of [`crate::lecture::cross_check`], with the exponent term widened by
//!   the pow and spot sensitivities), and
//! - the **interval verdict** of [`crate::reference::interval`]: the value every
//!   conforming fp32 implementation may produce, op by op from the Vulkan
//!   precision table, and the allowed 8-bit codes that follows from it.
//!
//! The tapped inputs themselves (`normalInterp`, `texCoord`) are checked
//! against the reference vertex shader interpolated with the barycentrics of
//! the tapped `vertPos`, within the bound of the rasterizer's arithmetic
//! ([`crate::reference::raster::PlaneRounding`]). [`diagnose`] names the first failing operation of a pixel
//! from the DIAG variant's intermediates.
//!
//! ## The files
//!
//! - `covered.rs`: one covered pixel, from its tapped draw and primitive to
//!   what its shading expects;
//! - `expect.rs`: the reference's colour candidates at a point and the
//!   relative bound's interval (the spot-edge terms in `spot_edge_terms`);
//! - `interpolation.rs`: the barycentrics of the tapped `vertPos` and the
//!   interpolation margins of the tapped inputs;
//! - `gouraud.rs`: the Gouraud expectation, under both verdicts;
//! - `diagnosis.rs`: [`diagnose`];
//! - `report.rs`: [`ModelReport`], and what it keeps of each pixel.

mod covered;
mod diagnosis;
mod expect;
mod gouraud;
mod interpolation;
mod report;

use glam::{DVec3, DVec4};

use crate::lecture::cross_check::{RELATIVE, RELATIVE_PER_EXPONENT};
use crate::model::params::Transfer;
use crate::model::scene::{ModelScene, Prepared};
use crate::pixels::codes::{expected_code, pixel_codes, rgba};
use crate::pixels::failure::PixelFailure;
use crate::reference::interval::{self, Iv3};
use crate::reference::model::{encode, srgb_encode, FrameU};
use crate::reference::texture::{Precision, SampledTexture};
use crate::vulkan::offscreen::{Frame, Pixels};
use covered::{check_covered, DrawnFrame, Tapped, TriangleCache, Verdict};
// The module's API beside `check_model`: its result, and the diagnosis of
// a failing pixel.
pub use diagnosis::diagnose;
pub use report::ModelReport;

/// Absolute part of the bound on a linear colour channel: the terms that are
/// zero in f64 may come out as a few denormal-sized or pow-underflow values in
/// f32; 1e-6 is below 1/1000 of a code for every transfer.
pub const ABSOLUTE_LINEAR: f64 = 1e-6;

/// Where a spot light's `spotCos − cos(cutoff)` is below this, f32 may put the
/// point on the other side of the cone's edge (a dot of unit vectors is off by
/// ≈ 1e-6 at most, as for [`BRANCH_AMBIGUITY`](crate::lecture::cross_check::BRANCH_AMBIGUITY)); both sides are accepted.
pub const SPOT_EDGE_AMBIGUITY: f64 = 4e-6;

/// The per-channel bound on a linear colour whose reference is `reference`,
/// for Blinn-equivalent exponent `n` (shininess, plus the spot sensitivity).
///
/// Every term of the model is ≥ 0, so the relative bounds of the single-light
/// derivation (see [`crate::lecture::cross_check::RELATIVE`]) hold for the sum:
/// |Σ tᵢ(1 + εᵢ) − Σ tᵢ| ≤ max|εᵢ|·Σ tᵢ.
#[must_use]
pub fn linear_tolerance(reference: f64, n: f64) -> f64 {
    ABSOLUTE_LINEAR + (RELATIVE + RELATIVE_PER_EXPONENT * n) * reference.abs()
}

/// Checks a frame rendered with [`crate::model::render::Target::Taps`];
/// `textures[i]` is what draw i sampled
/// ([`crate::model::render::ModelRenderer::draw_textures`]).
#[must_use]
pub fn check_model(
    scene: &ModelScene,
    prepared: &Prepared,
    textures: &[SampledTexture],
    precision: Precision,
    frame: &Frame,
) -> ModelReport {
    let Some(taps) = Taps::of(frame) else {
        let mut report = ModelReport::default();
        report.failures.push(PixelFailure {
            x: 0,
            y: 0,
            reason: "the frame was not rendered with the taps".into(),
        });
        return report;
    };
    let f = FrameU::from_block(&prepared.frame);
    let objects = prepared.object_uniforms();
    let check = FrameCheck::new(
        scene,
        DrawnFrame {
            prepared,
            objects: &objects,
            f: &f,
            textures,
            precision,
            size: (frame.width, frame.height),
        },
    );
    let mut report = ModelReport::new(taps.codes);
    let mut cache = TriangleCache::new();
    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = (y * frame.width + x) as usize;
            let code = pixel_codes(taps.codes, i);
            let tapped = taps.at(i);
            let (reasons, expected) = if tapped.pos.w == 0.0 {
                report.background += 1;
                (check.background_reasons(code, &tapped), check.background)
            } else {
                check.covered_pixel(&mut report, &mut cache, (x, y), code, &tapped)
            };
            report.record_pixel(i, (x, y), code, expected, reasons);
        }
    }
    report
}

/// The attachments of a frame rendered with the taps.
struct Taps<'a> {
    /// The 8-bit colour.
    codes: &'a [u8],
    /// `tapColorLinear`.
    color: &'a [f32],
    /// `vertPos`.
    pos: &'a [f32],
    /// `normalInterp`.
    normal: &'a [f32],
    /// `texCoord`.
    tex: &'a [f32],
}

impl<'a> Taps<'a> {
    /// The taps of `frame`, or `None` where it was not rendered with them.
    fn of(frame: &'a Frame) -> Option<Self> {
        let taps = (
            frame.attachments.first(),
            frame.attachments.get(1),
            frame.attachments.get(2),
            frame.attachments.get(3),
            frame.attachments.get(4),
        );
        let (
            Some(Pixels::Unorm8(codes)),
            Some(Pixels::Float(color)),
            Some(Pixels::Float(pos)),
            Some(Pixels::Float(normal)),
            Some(Pixels::Float(tex)),
        ) = taps
        else {
            return None;
        };
        Some(Taps {
            codes,
            color,
            pos,
            normal,
            tex,
        })
    }

    /// What was tapped at pixel `i`.
    fn at(&self, i: usize) -> Tapped {
        Tapped {
            color: rgba(self.color, i),
            pos: rgba(self.pos, i),
            normal: rgba(self.normal, i),
            tex: rgba(self.tex, i),
        }
    }
}

/// What every pixel of one frame is checked against.
struct FrameCheck<'a> {
    scene: &'a ModelScene,
    drawn: DrawnFrame<'a>,
    /// Whether the target is `_SRGB` (the hardware encodes on store).
    srgb_target: bool,
    /// The clear colour.
    clear: DVec3,
    /// The codes of the clear colour.
    background: [u8; 3],
}

impl<'a> FrameCheck<'a> {
    fn new(scene: &'a ModelScene, drawn: DrawnFrame<'a>) -> Self {
        let srgb_target = scene.transfer == Transfer::SrgbTarget;
        // Alpha is 1: a case is opaque (`scene_file::load_case`), and the
        // taps need an opaque frame (`ModelRenderer`'s targets).
        let clear = DVec4::from_array(drawn.prepared.clear.map(f64::from)).truncate();
        let mut check = FrameCheck {
            scene,
            drawn,
            srgb_target,
            clear,
            background: [0; 3],
        };
        // The clear value is stored as given; an _SRGB target encodes it.
        check.background = if srgb_target {
            check.encoded(clear)
        } else {
            [
                expected_code(clear.x),
                expected_code(clear.y),
                expected_code(clear.z),
            ]
        };
        check
    }

    /// The codes the output stores for the linear colour `linear`.
    fn encoded(&self, linear: DVec3) -> [u8; 3] {
        let stored = if self.srgb_target {
            DVec3::from_array(linear.to_array().map(srgb_encode))
        } else {
            encode(linear, self.drawn.f)
        };
        [
            expected_code(stored.x),
            expected_code(stored.y),
            expected_code(stored.z),
        ]
    }

    /// An uncovered pixel must be the background, in float and in codes.
    fn background_reasons(&self, code: [u8; 4], tapped: &Tapped) -> Vec<String> {
        // An _SRGB target's clear is encoded by the hardware: ±1 code.
        let slack = u8::from(self.srgb_target);
        let codes_ok =
            (0..3).all(|k| code[k].abs_diff(self.background[k]) <= slack) && code[3] == 255;
        if tapped.color != self.clear.extend(1.0) || !codes_ok {
            vec![format!(
                "uncovered pixel is not the background: float {:?}, codes {code:?}, expected {:?}",
                tapped.color.to_array(),
                self.background
            )]
        } else {
            Vec::new()
        }
    }

    /// A covered pixel under both verdicts, and its codes against the
    /// encoding of its own tapped colour (within 1 code). Returns the
    /// failures and the expected codes.
    fn covered_pixel(
        &self,
        report: &mut ModelReport,
        cache: &mut TriangleCache,
        (x, y): (u32, u32),
        code: [u8; 4],
        tapped: &Tapped,
    ) -> (Vec<String>, [u8; 3]) {
        let i = (y * self.drawn.size.0 + x) as usize;
        let gpu = tapped.color.truncate();
        let mut reasons = Vec::new();
        match check_covered(&self.drawn, cache, (x, y), tapped) {
            Ok(v) => {
                report.record_covered(i, (x, y), gpu, &v);
                reasons.extend(self.relative_reasons(&v, gpu));
                reasons.extend(self.interval_reasons(report, &v.interval_color, gpu, code, (x, y)));
            }
            Err(reason) => reasons.push(reason),
        }
        let expected = self.encoded(gpu);
        let diff = (0..3)
            .map(|k| code[k].abs_diff(expected[k]))
            .max()
            .unwrap_or(0);
        report.max_code_difference = report.max_code_difference.max(diff);
        if diff > 1 || code[3] != 255 {
            reasons.push(format!(
                "codes {code:?} vs the encoding of the tapped colour {expected:?}"
            ));
        }
        (reasons, expected)
    }

    /// The relative bound's failures: the tapped inputs outside their
    /// bounds, the linear colour outside its interval.
    fn relative_reasons(&self, v: &Verdict, gpu: DVec3) -> Vec<String> {
        let mut reasons = Vec::new();
        let inputs_ok = v.input_margin <= 1.0; // false for NaN, which must fail
        if !inputs_ok {
            reasons.push(format!("{:?} inputs: {}", v.shading, v.input_reason));
        }
        let within = v.margin <= 1.0;
        if !within || !gpu.is_finite() {
            reasons.push(format!(
                "{:?} linear colour {:?} outside [{:?}, {:?}] by {:.3} of the slack; draw {} ({:?}), {}",
                v.shading,
                gpu.to_array(),
                v.expect.lo.to_array(),
                v.expect.hi.to_array(),
                v.margin,
                v.draw,
                self.scene.objects.get(v.draw).map(|o| o.name.as_str()).unwrap_or("?"),
                v.inputs
            ));
        }
        reasons
    }

    /// The interval verdict's failures: a channel's linear colour outside
    /// `color`, or (unless the target encodes) its code outside the codes
    /// the encoded interval allows.
    fn interval_reasons(
        &self,
        report: &mut ModelReport,
        color: &Iv3,
        gpu: DVec3,
        code: [u8; 4],
        (x, y): (u32, u32),
    ) -> Vec<String> {
        let mut reasons = Vec::new();
        let encoded = interval::model_encode(color, self.drawn.f);
        for k in 0..3 {
            if !color[k].contains(gpu[k]) {
                reasons.push(format!(
                    "interval verdict, channel {k}: linear colour {} outside [{}, {}]",
                    gpu[k], color[k].lo, color[k].hi
                ));
            }
            if !self.srgb_target {
                let (lo, hi) = interval::allowed_codes(encoded[k]);
                report.record_code_set((x, y), k, (lo, hi));
                if code[k] < lo || code[k] > hi {
                    reasons.push(format!(
                        "interval verdict, channel {k}: code {} outside {lo}..={hi}",
                        code[k]
                    ));
                }
            }
        }
        reasons
    }
}
