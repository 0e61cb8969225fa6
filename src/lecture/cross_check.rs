//! The cross-check: the GPU's colour against the Rust reference evaluated on
//! the GPU's own fragment inputs.
//!
//! The TAPS pipeline writes, in the same pass as the colour, `vertPos` and
//! `normalInterp` exactly as the fragment shader received them. At every
//! covered pixel the f64 reference ([`crate::reference::fragment::lecture_frag`])
//! runs on those inputs and the uniforms the GPU read, so rasterization and
//! interpolation are out of the comparison and what is left is the shader
//! arithmetic, which the Vulkan precision rules bound.

use std::fmt;

use glam::{DVec3, DVec4};

use crate::lecture::lighting::LectureBlock;
use crate::lecture::scene::Scene;
use crate::pixels::codes::{expected_code, pixel_codes, rgba};
use crate::pixels::failure::PixelFailure;
use crate::reference::fragment::{lecture_frag, FragmentOut};
use crate::reference::Uniforms;
use crate::vulkan::offscreen::{Frame, Pixels};

/// Absolute part of the per-channel bound on the float colour.
///
/// Where the reference is ~0 (a channel with no ambient or diffuse term, far
/// from the highlight) the GPU may return a denormal-flushed 0 or a result of
/// pow's absolute log2 error: 2⁻²¹ in log2 becomes ≤ 1e-6 after
/// `pow(·, 1/2.2)` for every value below 2e-13, and is below 1/2000 of a code.
pub const ABSOLUTE: f64 = 1e-6;
/// Relative part, independent of the exponent.
///
/// From the precision table (u = 2⁻²⁴): four `normalize` (≈4e-7 each:
/// dot 1.5u + inversesqrt 2 ULP + mul 0.5 ULP), `length` squared (≈1.2e-6),
/// `lightPower / distance` (2.5 ULP), three dots (≈2e-7), the sums (1 ULP
/// each), then `pow(c, 1/2.2)`, which scales the relative error by 1/2.2 and
/// adds its own exp2∘log2 error (3 + 2|y·log2 c| ULP plus log2's 2⁻²¹
/// absolute near 1): ≈ 1.5e-5 in all. 5e-5 is that with the margin the team
/// measured as necessary on lavapipe's polynomials (3.2e-5 observed at n = 16,
/// `../shared/notes/precision.md` §4 level A).
pub const RELATIVE: f64 = 5e-5;
/// Relative part per unit of the Blinn exponent n.
///
/// `pow(x, n) = exp2(n·log2 x)`: log2's absolute error 2⁻²¹ becomes a
/// relative error ln2·n·2⁻²¹ ≈ 3.3e-7·n, plus n times the relative error of
/// `specAngle` itself (≈ 2e-7 absolute over x ≥ 0.5, where the highlight is
/// visible). 5e-7·n covers both.
pub const RELATIVE_PER_EXPONENT: f64 = 5e-7;
/// Where |dot(lightDir, normal)| is below this, f32 and f64 may disagree on
/// `lambertian > 0.0`, and with it on whether the specular term exists at
/// all. Both results are then accepted. The f32 dot of two normalised vectors
/// is off by at most ≈ 4e-7 (normalize) · 2 + 3u ≈ 1e-6; 4e-6 leaves margin.
pub const BRANCH_AMBIGUITY: f64 = 4e-6;

/// The allowed |gpu − ref| of one channel whose reference value is `reference`.
#[must_use]
pub fn tolerance(reference: f64, blinn_exponent: f64) -> f64 {
    ABSOLUTE + (RELATIVE + RELATIVE_PER_EXPONENT * blinn_exponent) * reference.abs()
}

/// The pixel closest to its bound (or furthest past it).
#[derive(Clone, Debug)]
pub struct Worst {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// |gpu − ref| / tolerance of the worst channel (≤ 1 passes).
    pub margin: f64,
    /// `vertPos` as the GPU interpolated it.
    pub vert_pos: DVec3,
    /// `normalInterp` as the GPU interpolated it.
    pub normal_interp: DVec3,
    /// The GPU's float colour.
    pub gpu: DVec4,
    /// The reference colour.
    pub reference: DVec3,
}

/// The outcome of one cross-check.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Pixels a triangle covered, each checked against the reference.
    pub covered: usize,
    /// Pixels no triangle covered, each checked to be the background.
    pub background: usize,
    /// Covered pixels where the specular branch was ambiguous.
    pub ambiguous_branch: usize,
    /// The largest |code − expected code| over covered pixels.
    pub max_code_difference: u8,
    /// The widest set of 8-bit codes the interval verdict allowed a channel
    /// ([`crate::reference::interval`]), and where.
    pub widest_codes: (u8, String),
    /// The worst covered pixel.
    pub worst: Option<Worst>,
    /// Every failing pixel (the first 20 are printed).
    pub failures: Vec<PixelFailure>,
    /// The expected 8-bit image (reference codes; background where uncovered).
    pub expected: Vec<u8>,
    /// |actual − expected| per channel, scaled ×32 so ±1 code is visible.
    pub difference: Vec<u8>,
    /// The GPU's 8-bit image.
    pub actual: Vec<u8>,
}

impl Report {
    /// Whether every pixel passed.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failures.is_empty() && self.covered > 0
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} covered pixels checked against the reference ({} with an ambiguous specular branch), \
             {} background pixels checked, max 8-bit difference {} code(s), {} failure(s)",
            self.covered,
            self.ambiguous_branch,
            self.background,
            self.max_code_difference,
            self.failures.len()
        )?;
        writeln!(
            f,
            "widest allowed code set: {} codes wide at {}",
            self.widest_codes.0 + 1,
            self.widest_codes.1
        )?;
        if let Some(w) = &self.worst {
            writeln!(
                f,
                "worst pixel ({}, {}): {:.3} of its tolerance; vertPos {:?}, normalInterp {:?}; gpu {:?}, reference {:?}",
                w.x,
                w.y,
                w.margin,
                w.vert_pos.to_array(),
                w.normal_interp.to_array(),
                w.gpu.to_array(),
                w.reference.to_array()
            )?;
        }
        for failure in self.failures.iter().take(20) {
            writeln!(f, "  FAIL {failure}")?;
        }
        Ok(())
    }
}

/// Checks a frame rendered with [`crate::vulkan::pipeline::Outputs::Taps`] (UNORM) against `scene`.
///
/// Covered pixels (tap w = 1): every channel of the float colour within
/// [`tolerance`] of the reference, alpha exactly 1, and the 8-bit code within
/// 1 of [`expected_code`]. Uncovered pixels: exactly the background, in both
/// the float and the 8-bit attachment.
#[must_use]
pub fn check(scene: &Scene, frame: &Frame) -> Report {
    let mut report = Report::default();
    let (
        Some(Pixels::Unorm8(codes)),
        Some(Pixels::Float(color)),
        Some(Pixels::Float(pos)),
        Some(Pixels::Float(normal)),
    ) = (
        frame.attachments.first(),
        frame.attachments.get(1),
        frame.attachments.get(2),
        frame.attachments.get(3),
    )
    else {
        report.failures.push(PixelFailure {
            x: 0,
            y: 0,
            reason: "the frame was not rendered with the taps".into(),
        });
        return report;
    };
    let background = scene.background.as_vec3().as_dvec3();
    let background_codes = [
        expected_code(background.x),
        expected_code(background.y),
        expected_code(background.z),
        255,
    ];
    // The fragment shader reads only the lighting, which every object of a
    // panel shares, so any object of the panel gives its fragment uniforms.
    let panel_uniforms: Vec<Option<Uniforms>> = scene
        .panels
        .iter()
        .map(|panel| {
            let object = panel.objects.first()?;
            Some(Uniforms::from_block(&LectureBlock::new(
                &scene.uniforms(panel, object),
            )))
        })
        .collect();
    report.actual = codes.clone();
    report.expected = vec![0; codes.len()];
    report.difference = vec![0; codes.len()];

    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = (y * frame.width + x) as usize;
            let px = |v: &[f32]| rgba(v, i);
            let code = pixel_codes(codes, i);
            let gpu = px(color);
            let tap_pos = px(pos);
            let panel = scene.panels.iter().position(|p| {
                x >= p.viewport.x
                    && x < p.viewport.x + p.viewport.width
                    && y >= p.viewport.y
                    && y < p.viewport.y + p.viewport.height
            });
            let mut fail = |reason: String| report.failures.push(PixelFailure { x, y, reason });
            let expected: [u8; 4] = if tap_pos.w == 0.0 {
                report.background += 1;
                let float_bg = gpu == background.extend(1.0);
                if !float_bg || code != background_codes {
                    fail(format!(
                        "uncovered pixel is not the background: float {:?}, codes {code:?}, background {:?}",
                        gpu.to_array(),
                        background.to_array()
                    ));
                }
                background_codes
            } else {
                report.covered += 1;
                let Some(u) = panel.and_then(|p| panel_uniforms[p]) else {
                    fail("a covered pixel outside every panel".into());
                    continue;
                };
                check_covered(
                    &mut report,
                    &u,
                    (x, y),
                    gpu,
                    code,
                    tap_pos.truncate(),
                    px(normal).truncate(),
                )
            };
            for k in 0..4 {
                report.expected[4 * i + k] = expected[k];
                report.difference[4 * i + k] = if k == 3 {
                    255
                } else {
                    code[k].abs_diff(expected[k]).saturating_mul(32)
                };
            }
        }
    }
    report
}

/// One covered pixel against the twin: the float colour within the
/// [`tolerance`] of the reference (or of the other side of an ambiguous
/// branch), alpha exactly 1, the code within 1 of [`expected_code`], and both
/// inside the interval verdict. Returns the expected codes.
fn check_covered(
    report: &mut Report,
    u: &Uniforms,
    (x, y): (u32, u32),
    gpu: DVec4,
    code: [u8; 4],
    vert_pos: DVec3,
    normal_interp: DVec3,
) -> [u8; 4] {
    let mut fail = |reason: String| report.failures.push(PixelFailure { x, y, reason });
    let n = u.blinn_exponent();
    let primary = lecture_frag(normal_interp, vert_pos, u, None);
    let mut candidates: Vec<FragmentOut> = vec![primary];
    if primary.light_dot_normal.abs() < BRANCH_AMBIGUITY {
        report.ambiguous_branch += 1;
        candidates.push(lecture_frag(
            normal_interp,
            vert_pos,
            u,
            Some(primary.lambertian <= 0.0),
        ));
    }
    let margin_of = |c: &FragmentOut| {
        (0..3)
            .map(|k| {
                (gpu[k] - c.color_gamma_corrected[k]).abs()
                    / tolerance(c.color_gamma_corrected[k], n)
            })
            .fold(0.0, f64::max)
    };
    let (best, margin) = candidates
        .iter()
        .map(|c| (c, margin_of(c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least the primary candidate");
    let reference = best.color_gamma_corrected;
    let expected = [
        expected_code(reference.x),
        expected_code(reference.y),
        expected_code(reference.z),
        255,
    ];
    let code_diff = (0..4)
        .map(|k| code[k].abs_diff(expected[k]))
        .max()
        .unwrap_or(0);
    // `margin` is NaN when the GPU value is: NaN must fail, so test for the pass.
    let within = margin <= 1.0;
    if !gpu.is_finite() || !within || gpu.w != 1.0 {
        fail(format!(
            "float colour {:?} vs reference {:?}: {margin:.3} of the tolerance (n = {n}); \
             vertPos {:?}, normalInterp {:?}",
            gpu.to_array(),
            reference.to_array(),
            vert_pos.to_array(),
            normal_interp.to_array()
        ));
    }
    if code_diff > 1 {
        fail(format!(
            "8-bit codes {code:?} vs expected {expected:?}: {code_diff} codes apart"
        ));
    }
    // The interval verdict: the float colour inside what every
    // conforming fp32 implementation may compute, and each code
    // one the UNORM rule allows for some value in it.
    let allowed = crate::reference::interval::lecture_frag(normal_interp, vert_pos, u);
    for k in 0..3 {
        let (lo, hi) = crate::reference::interval::allowed_codes(allowed[k]);
        if hi - lo > report.widest_codes.0 {
            report.widest_codes = (
                hi - lo,
                format!(
                    "({x}, {y}) channel {k}: codes {lo}..={hi} for [{}, {}]",
                    allowed[k].lo, allowed[k].hi
                ),
            );
        }
        if !allowed[k].contains(gpu[k]) || code[k] < lo || code[k] > hi {
            fail(format!(
                "interval verdict, channel {k}: float {} code {} outside [{}, {}] (codes {lo}..={hi})",
                gpu[k], code[k], allowed[k].lo, allowed[k].hi
            ));
        }
    }
    report.max_code_difference = report.max_code_difference.max(code_diff);
    if report.worst.as_ref().is_none_or(|w| margin > w.margin) {
        report.worst = Some(Worst {
            x,
            y,
            margin,
            vert_pos,
            normal_interp,
            gpu,
            reference,
        });
    }
    expected
}
