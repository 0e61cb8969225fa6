//! The cross-check of the full model: every covered pixel against the Rust
//! twin of `glsl/model*.{vert,frag,glsl}`, on the GPU's own inputs.
//!
//! The model's TAPS pipeline writes, beside the colour: the linear colour the
//! fragment shader encoded (`tapColorLinear`, w = draw index), `vertPos`
//! (w = `gl_PrimitiveID` + 1, 0 where nothing was drawn) and `normalInterp`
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

use glam::{DVec2, DVec3, DVec4};

use crate::cross_check::{
    expected_code, PixelFailure, BRANCH_AMBIGUITY, RELATIVE, RELATIVE_PER_EXPONENT,
};
use crate::model::{Shading, Transfer};
use crate::model_scene::{ModelScene, Prepared};
use crate::reference::model::{encode, model_vert, shade, srgb_encode, Flip, FrameU, Lit, ObjectU};
use crate::reference::texture::{sample, Precision, SampledTexture};
use crate::vulkan::offscreen::{Frame, Pixels};

/// Absolute part of the bound on a linear colour channel: the terms that are
/// zero in f64 may come out as a few denormal-sized or pow-underflow values in
/// f32; 1e-6 is below 1/1000 of a code for every transfer.
pub const ABSOLUTE_LINEAR: f64 = 1e-6;

/// Where a spot light's `spotCos − cos(cutoff)` is below this, f32 may put the
/// point on the other side of the cone's edge (a dot of unit vectors is off by
/// ≈ 1e-6 at most, as for [`BRANCH_AMBIGUITY`]); both sides are accepted.
pub const SPOT_EDGE_AMBIGUITY: f64 = 4e-6;

/// The unit roundoff of f32.
const U: f64 = 1.0 / 16_777_216.0;

/// The outcome of one model cross-check.
#[derive(Clone, Debug, Default)]
pub struct ModelReport {
    /// Covered pixels checked, per shading (flat, Gouraud, Phong).
    pub covered: [usize; 3],
    /// Uncovered pixels checked to be the background.
    pub background: usize,
    /// Pixels where a branch was ambiguous and both sides were accepted.
    pub ambiguous: usize,
    /// Largest |gpu − ref| / tolerance over covered pixels.
    pub worst_margin: f64,
    /// Where it was, and the values.
    pub worst: String,
    /// Largest |normalInterp − interpolated reference| / bound (Phong pixels).
    pub worst_normal_margin: f64,
    /// Largest |code − expected code|.
    pub max_code_difference: u8,
    /// Every failing pixel.
    pub failures: Vec<PixelFailure>,
    /// The GPU's 8-bit image.
    pub actual: Vec<u8>,
    /// The expected 8-bit image.
    pub expected: Vec<u8>,
    /// |actual − expected| × 32.
    pub difference: Vec<u8>,
}

impl ModelReport {
    /// Whether every pixel passed (and some were covered).
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failures.is_empty() && self.covered.iter().sum::<usize>() > 0
    }
}

impl std::fmt::Display for ModelReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "covered pixels checked: {} flat, {} Gouraud, {} Phong ({} with an ambiguous branch); \
             {} background pixels; max 8-bit difference {}; worst margin {:.3} of the tolerance \
             (normalInterp {:.3} of its bound); {} failure(s)",
            self.covered[0],
            self.covered[1],
            self.covered[2],
            self.ambiguous,
            self.background,
            self.max_code_difference,
            self.worst_margin,
            self.worst_normal_margin,
            self.failures.len()
        )?;
        if !self.worst.is_empty() {
            writeln!(f, "worst: {}", self.worst)?;
        }
        for failure in self.failures.iter().take(20) {
            writeln!(
                f,
                "  FAIL ({}, {}): {}",
                failure.x, failure.y, failure.reason
            )?;
        }
        Ok(())
    }
}

/// The per-channel bound on a linear colour whose reference is `reference`,
/// for Blinn-equivalent exponent `n` (shininess, plus the spot sensitivity).
///
/// Every term of the model is ≥ 0, so the relative bounds of the single-light
/// derivation (see [`crate::cross_check::RELATIVE`]) hold for the sum:
/// |Σ tᵢ(1 + εᵢ) − Σ tᵢ| ≤ max|εᵢ|·Σ tᵢ.
#[must_use]
pub fn linear_tolerance(reference: f64, n: f64) -> f64 {
    ABSOLUTE_LINEAR + (RELATIVE + RELATIVE_PER_EXPONENT * n) * reference.abs()
}

/// Reference colour candidates at a point: the primary, plus each ambiguous
/// branch taken the other way. Returns (candidates, exponent n for the bound).
fn candidates(vert_pos: DVec3, normal: DVec3, o: &ObjectU, f: &FrameU) -> (Vec<Lit>, f64, bool) {
    let (primary, _) = shade(vert_pos, normal, o, f, None);
    let mut out = vec![primary];
    let mut ambiguous = false;
    let mut spot_sensitivity: f64 = 0.0;

    for (j, light) in f.lights.iter().enumerate() {
        let light_dir = if light.position.w == 0.0 {
            light.position.truncate().normalize()
        } else {
            (light.position.truncate() - vert_pos).normalize()
        };
        if light_dir.dot(normal).abs() < BRANCH_AMBIGUITY {
            ambiguous = true;
            out.push(shade(vert_pos, normal, o, f, Some(Flip::Specular(j))).0);
        }
        if light.spot_params.y != 0.0 {
            let spot_cos = (-light_dir).dot(light.spot_direction.truncate());
            if (spot_cos - light.spot_direction.w).abs() < SPOT_EDGE_AMBIGUITY {
                ambiguous = true;
                out.push(shade(vert_pos, normal, o, f, Some(Flip::SpotEdge(j))).0);
            }
            // pow(spotCos, e): an error δ ≈ 2e-7 in spotCos is a relative
            // error e·δ/spotCos, which RELATIVE_PER_EXPONENT covers per unit
            // of e / spotCos.
            if spot_cos > 0.0 && light.spot_params.x > 0.0 {
                spot_sensitivity = spot_sensitivity.max(light.spot_params.x / spot_cos.max(1e-3));
            }
        }
    }
    (out, o.blinn_exponent() + spot_sensitivity, ambiguous)
}

/// A per-channel interval the value must lie in, widened by `slack`.
#[derive(Clone, Copy, Debug)]
struct Expect {
    lo: DVec3,
    hi: DVec3,
    slack: DVec3,
}

impl Expect {
    /// How far outside the interval `gpu` is, in units of the slack (≤ 1 passes).
    fn margin(&self, gpu: DVec3) -> f64 {
        (0..3)
            .map(|k| {
                let miss = if gpu[k] < self.lo[k] {
                    self.lo[k] - gpu[k]
                } else if gpu[k] > self.hi[k] {
                    gpu[k] - self.hi[k]
                } else {
                    0.0
                };
                miss / self.slack[k]
            })
            .fold(0.0, f64::max)
    }

    fn middle(&self) -> DVec3 {
        (self.lo + self.hi) * 0.5
    }
}

/// `other + (k_d × texel) × diffuse` over every candidate light and every
/// texel value the sampler may return; all factors are ≥ 0, so the ends of
/// the interval come from the ends of the factors.
fn combine(lits: &[Lit], kd: DVec3, texel: (DVec3, DVec3), n: f64) -> Expect {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for l in lits {
        lo = lo.min(l.color_linear(kd, texel.0.max(DVec3::ZERO)));
        hi = hi.max(l.color_linear(kd, texel.1));
    }
    let slack = DVec3::from_array(hi.to_array().map(|h| linear_tolerance(h, n)));
    Expect { lo, hi, slack }
}

/// Checks a frame rendered with [`crate::model_render::Target::Taps`];
/// `textures[i]` is what draw i sampled
/// ([`crate::model_render::ModelRenderer::draw_textures`]).
#[must_use]
pub fn check_model(
    scene: &ModelScene,
    prepared: &Prepared,
    textures: &[SampledTexture],
    precision: Precision,
    frame: &Frame,
) -> ModelReport {
    let mut report = ModelReport::default();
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
        report.failures.push(PixelFailure {
            x: 0,
            y: 0,
            reason: "the frame was not rendered with the taps".into(),
        });
        return report;
    };
    let f = FrameU::from_block(&prepared.frame);
    let objects: Vec<ObjectU> = prepared
        .draws
        .iter()
        .map(|d| ObjectU::from_block(&d.block))
        .collect();
    let srgb_target = scene.transfer == Transfer::SrgbTarget;
    let to_code = |linear: DVec3| -> [u8; 3] {
        let stored = if srgb_target {
            DVec3::from_array(linear.to_array().map(srgb_encode))
        } else {
            encode(linear, &f)
        };
        [
            expected_code(stored.x),
            expected_code(stored.y),
            expected_code(stored.z),
        ]
    };
    let clear = DVec3::from_array(prepared.clear.map(f64::from));
    // The clear value is stored as given; an _SRGB target encodes it.
    let background_codes = if srgb_target {
        to_code(clear)
    } else {
        [
            expected_code(clear.x),
            expected_code(clear.y),
            expected_code(clear.z),
        ]
    };
    report.actual = codes.clone();
    report.expected = vec![0; codes.len()];
    report.difference = vec![0; codes.len()];

    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = (y * frame.width + x) as usize;
            let px = |v: &[f32]| {
                DVec4::new(
                    v[4 * i].into(),
                    v[4 * i + 1].into(),
                    v[4 * i + 2].into(),
                    v[4 * i + 3].into(),
                )
            };
            let code = [
                codes[4 * i],
                codes[4 * i + 1],
                codes[4 * i + 2],
                codes[4 * i + 3],
            ];
            let taps = (px(color), px(pos), px(normal), px(tex));
            let (tap_color, tap_pos, _, _) = taps;
            let mut reasons: Vec<String> = Vec::new();
            let expected: [u8; 3];
            if tap_pos.w == 0.0 {
                report.background += 1;
                // An _SRGB target's clear is encoded by the hardware: ±1 code.
                let slack = u8::from(srgb_target);
                let codes_ok = (0..3).all(|k| code[k].abs_diff(background_codes[k]) <= slack)
                    && code[3] == 255;
                if tap_color != clear.extend(1.0) || !codes_ok {
                    reasons.push(format!(
                        "uncovered pixel is not the background: float {:?}, codes {code:?}, expected {background_codes:?}",
                        tap_color.to_array()
                    ));
                }
                expected = background_codes;
            } else {
                let gpu = tap_color.truncate();
                match check_covered(prepared, &objects, &f, textures, precision, frame, taps) {
                    Ok(v) => {
                        report.covered[v.shading.constant() as usize] += 1;
                        report.ambiguous += usize::from(v.ambiguous);
                        report.worst_normal_margin = report.worst_normal_margin.max(v.input_margin);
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
                                scene.objects.get(v.draw).map(|o| o.name.as_str()).unwrap_or("?"),
                                v.inputs
                            ));
                        }
                        if v.margin > report.worst_margin {
                            report.worst_margin = v.margin;
                            report.worst = format!(
                                "({x}, {y}) {:?}: gpu {:?} reference {:?}, {:.3} of the tolerance",
                                v.shading,
                                gpu.to_array(),
                                v.expect.middle().to_array(),
                                v.margin
                            );
                        }
                    }
                    Err(reason) => reasons.push(reason),
                }
                expected = to_code(gpu);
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
            }
            for reason in reasons {
                report.failures.push(PixelFailure { x, y, reason });
            }
            for k in 0..3 {
                report.expected[4 * i + k] = expected[k];
                report.difference[4 * i + k] = code[k].abs_diff(expected[k]).saturating_mul(32);
            }
            report.expected[4 * i + 3] = 255;
            report.difference[4 * i + 3] = 255;
        }
    }
    report
}

/// The verdict on one covered pixel.
struct Verdict {
    shading: Shading,
    draw: usize,
    ambiguous: bool,
    expect: Expect,
    margin: f64,
    input_margin: f64,
    input_reason: String,
    inputs: String,
}

fn check_covered(
    prepared: &Prepared,
    objects: &[ObjectU],
    f: &FrameU,
    textures: &[SampledTexture],
    precision: Precision,
    frame: &Frame,
    (tap_color, tap_pos, tap_normal, tap_tex): (DVec4, DVec4, DVec4, DVec4),
) -> Result<Verdict, String> {
    let draw = tap_color.w as usize;
    let primitive = tap_pos.w as usize - 1;
    let front = tap_normal.w != 0.0;
    let (Some(d), Some(o), Some(texture)) = (
        prepared.draws.get(draw),
        objects.get(draw),
        textures.get(draw),
    ) else {
        return Err(format!("tapped draw index {draw} does not exist"));
    };
    let mesh = &prepared.meshes[d.mesh];
    let back = o.flags[1] != 0 && !front;
    let shading = d.shading;
    let corners = triangle(mesh, primitive)
        .ok_or_else(|| format!("primitive {primitive} is not a triangle of its mesh"))?;
    let outs = corners.map(|(p, n, uv)| model_vert(p, n, uv, o, f, shading));
    let vert_pos = tap_pos.truncate();
    let kappa = screen_conditioning(&outs.map(|v| v.gl_position), frame.width, frame.height);
    let positions = outs.map(|v| v.vert_pos);
    // The inputs themselves, against the reference vertex shader interpolated
    // with the barycentrics of the tapped vertPos.
    let tap_uv = DVec3::new(tap_tex.x, tap_tex.y, 0.0);
    let (uv_margin, uv_expected) = interpolation_margin(
        tap_uv,
        vert_pos,
        &positions,
        &outs.map(|v| v.tex_coord.extend(0.0)),
        kappa,
    )?;
    let (normal_margin, normal_expected) = if shading == Shading::Phong {
        normal_interpolation_margin(
            tap_normal.truncate(),
            vert_pos,
            &positions,
            &outs.map(|v| v.normal_interp),
            o.normal_mat,
            &corners.map(|(_, n, _)| n),
            kappa,
        )?
    } else {
        (0.0, DVec3::ZERO)
    };
    let input_margin = uv_margin.max(normal_margin);
    let input_reason = format!(
        "texCoord {:?} vs interpolated {:?} ({uv_margin:.3} of its bound), normalInterp {:?} vs {:?} \
         ({normal_margin:.3}); draw {draw}, triangle {primitive}",
        [tap_tex.x, tap_tex.y],
        [uv_expected.x, uv_expected.y],
        tap_normal.truncate().to_array(),
        normal_expected.to_array()
    );
    let (t_lo, t_hi) = sample(
        &texture.levels,
        texture.filter,
        texture.wrap,
        tap_tex.x,
        tap_tex.y,
        tap_tex.z,
        precision,
    );
    let texel = (t_lo.truncate(), t_hi.truncate());
    let mut ambiguous = false;
    let expect = match shading {
        Shading::Phong => {
            let n = tap_normal.truncate().normalize();
            let (lits, exponent, amb) = candidates(vert_pos, if back { -n } else { n }, o, f);
            ambiguous = amb;
            combine(&lits, o.diffuse_color, texel, exponent)
        }
        Shading::Flat | Shading::Gouraud => {
            let per_vertex: Vec<(Vec<Lit>, f64)> = outs
                .iter()
                .map(|v| {
                    let nn = v.normal_interp.normalize();
                    let (c, e, amb) = candidates(v.vert_pos, if back { -nn } else { nn }, o, f);
                    ambiguous |= amb;
                    (c, e)
                })
                .collect();
            if shading == Shading::Flat {
                let (lits, e) = &per_vertex[0];
                combine(lits, o.diffuse_color, texel, *e)
            } else {
                gouraud_expect(
                    vert_pos,
                    &positions,
                    &per_vertex,
                    o.diffuse_color,
                    texel,
                    kappa,
                )?
            }
        }
    };
    let margin = expect.margin(tap_color.truncate());
    let inputs = format!(
        "triangle {primitive}, vertPos {:?}, normalInterp {:?}, texCoord {:?}, lod {}, front {front}",
        vert_pos.to_array(),
        tap_normal.truncate().to_array(),
        [tap_tex.x, tap_tex.y],
        tap_tex.z
    );
    Ok(Verdict {
        shading,
        draw,
        ambiguous,
        expect,
        margin,
        input_margin,
        input_reason,
        inputs,
    })
}

/// The three (position, normal, texture coordinate) corners of triangle `primitive`.
fn triangle(mesh: &crate::mesh::Mesh, primitive: usize) -> Option<[(DVec3, DVec3, DVec2); 3]> {
    let idx = mesh.indices.get(3 * primitive..3 * primitive + 3)?;
    let corner = |k: usize| {
        let v = mesh.vertices.get(idx[k] as usize)?;
        Some((
            DVec3::from(v.position.map(f64::from)),
            DVec3::from(v.normal.map(f64::from)),
            DVec2::from(v.tex_coord.map(f64::from)),
        ))
    };
    Some([corner(0)?, corner(1)?, corner(2)?])
}

/// An interpolated vertex attribute (here `texCoord`, as a vec3 with z = 0)
/// against the reference vertex values interpolated with the barycentrics
/// of the tapped `vertPos`. Bound per component: (|δλ| + 4u·κ)·Σ|aᵢ| (see
/// [`barycentrics`] and [`screen_conditioning`]).
fn interpolation_margin(
    gpu: DVec3,
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    values: &[DVec3; 3],
    kappa: f64,
) -> Result<(f64, DVec3), String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, kappa)?;
    let expected: DVec3 = (0..3).map(|i| lambda[i] * values[i]).sum();
    let sum_abs: DVec3 = values.iter().map(|v| v.abs()).sum();
    let bound = (dlambda + 4.0 * U * kappa) * sum_abs + DVec3::splat(1e-30);
    Ok((((gpu - expected).abs() / bound).max_element(), expected))
}

/// How ill-conditioned a triangle is on screen: its longest edge over its
/// smallest altitude, in pixels (at least 1), from the clip-space corners.
///
/// A plane-equation rasterizer interpolates a(x, y) = a₀ + ∂a/∂x·(x − x₀) +
/// ∂a/∂y·(y − y₀), with gradients made of vertex differences divided by the
/// screen area. Their f32 rounding is relative to |∂a/∂x|·|x − x₀|, which is
/// up to Σ|aᵢ|·L/h: a triangle seen edge-on (near a silhouette) interpolates
/// less precisely than one seen face-on. Vulkan states no bound on
/// interpolation precision; this is the bound of that arithmetic.
fn screen_conditioning(clip: &[DVec4; 3], width: u32, height: u32) -> f64 {
    let px = |c: DVec4| {
        glam::DVec2::new(
            (c.x / c.w * 0.5 + 0.5) * f64::from(width),
            (c.y / c.w * 0.5 + 0.5) * f64::from(height),
        )
    };
    let [a, b, c] = clip.map(px);
    let area2 = (b - a).perp_dot(c - a).abs();
    let longest = [(b - a).length(), (c - a).length(), (c - b).length()]
        .into_iter()
        .fold(0.0, f64::max);
    if area2 <= 0.0 || !area2.is_finite() {
        return f64::INFINITY;
    }
    (longest * longest / area2).max(1.0)
}

/// The barycentrics λ of `vert_pos` in the triangle `corners` (least
/// squares in its plane), and the bound |δλ| ≤ 16u·κ·R/h on how far the f32
/// rounding of the interpolated and transformed positions can move them (R
/// the largest |pᵢ|, h the triangle's smallest altitude in view space: a
/// position error ε moves λ by ε/h; κ the [`screen_conditioning`] that
/// scales the interpolation's rounding).
fn barycentrics(
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    kappa: f64,
) -> Result<([f64; 3], f64), String> {
    let [p0, p1, p2] = *corners;
    let (e1, e2, w) = (p1 - p0, p2 - p0, vert_pos - p0);
    let (a, b, c) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let det = a * c - b * b;
    if det.is_nan() || det <= 0.0 {
        return Err("the reference triangle is degenerate".into());
    }
    let l1 = (c * w.dot(e1) - b * w.dot(e2)) / det;
    let l2 = (a * w.dot(e2) - b * w.dot(e1)) / det;
    let area2 = e1.cross(e2).length();
    let longest = [e1.length(), e2.length(), (p2 - p1).length()]
        .into_iter()
        .fold(0.0, f64::max);
    let radius = [p0.length(), p1.length(), p2.length()]
        .into_iter()
        .fold(0.0, f64::max);
    Ok((
        [1.0 - l1 - l2, l1, l2],
        16.0 * U * kappa * radius / (area2 / longest),
    ))
}

/// Phong's inputs: the tapped `normalInterp` must be the reference vertex
/// normals (`normalMat · inputNormal`) interpolated with the barycentrics of
/// the tapped `vertPos`. Bound per component: the barycentric error
/// (|δλ|·Σ|nᵢ|, see [`barycentrics`]), the f32 product with the normal
/// matrix (3u·Σⱼ|Mₖⱼ nⱼ| per vertex) and the interpolation's own rounding
/// (4u·κ·Σ|nᵢ|, κ the [`screen_conditioning`]).
fn normal_interpolation_margin(
    gpu_normal: DVec3,
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    normals: &[DVec3; 3],
    normal_mat: glam::DMat4,
    object_normals: &[DVec3; 3],
    kappa: f64,
) -> Result<(f64, DVec3), String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, kappa)?;
    let m = glam::DMat3::from_mat4(normal_mat);
    let m_abs = glam::DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
    let expected: DVec3 = (0..3).map(|i| lambda[i] * normals[i]).sum();
    let sum_abs: DVec3 = normals.iter().map(|n| n.abs()).sum();
    let product: DVec3 = object_normals.iter().map(|n| m_abs * n.abs()).sum();
    let bound = (dlambda + 4.0 * U * kappa) * sum_abs + 3.0 * U * product + DVec3::splat(1e-30);
    let margin = ((gpu_normal - expected).abs() / bound).max_element();
    Ok((margin, expected))
}

/// Gouraud: the GPU interpolates its vertex lights (`other`, `diffuse`)
/// with the same perspective-correct barycentrics it interpolates `vertPos`
/// with, so the barycentrics λ of the tapped `vertPos` in the reference
/// triangle give the expected Σ λᵢ·lightᵢ, then `other + k_d·texel·diffuse`.
///
/// Bound, per channel: each vertex light carries the shading bound
/// (`linear_tolerance` at that vertex); λ is off by |δλ| ([`barycentrics`]),
/// which moves the value by |δλ|·Σ|cᵢ|; and the f32 interpolation itself
/// rounds, 4u·κ·Σ|cᵢ| ([`screen_conditioning`]).
fn gouraud_expect(
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    per_vertex: &[(Vec<Lit>, f64)],
    kd: DVec3,
    texel: (DVec3, DVec3),
    kappa: f64,
) -> Result<Expect, String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, kappa)?;
    let (mut lo, mut hi, mut slack) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for k in 0..3 {
        // The interval of an interpolated part over every vertex's candidates.
        let part = |pick: fn(&Lit) -> DVec3| {
            let (mut plo, mut phi, mut bound, mut sum_abs) = (0.0, 0.0, 0.0, 0.0);
            for (l, (lits, e)) in lambda.iter().zip(per_vertex) {
                let (vmin, vmax) = lits
                    .iter()
                    .map(|lit| pick(lit)[k])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                let (a, b) = if *l >= 0.0 {
                    (l * vmin, l * vmax)
                } else {
                    (l * vmax, l * vmin)
                };
                plo += a;
                phi += b;
                bound += l.abs() * linear_tolerance(vmax, *e);
                sum_abs += vmax.abs();
            }
            (plo, phi, bound + (dlambda + 4.0 * U * kappa) * sum_abs)
        };
        let (olo, ohi, ob) = part(|l| l.other);
        let (dlo, dhi, db) = part(|l| l.diffuse);
        let (tlo, thi) = (texel.0[k].max(0.0), texel.1[k]);
        lo[k] = olo + kd[k] * tlo * dlo.max(0.0);
        hi[k] = ohi + kd[k] * thi * dhi;
        slack[k] = ob + kd[k] * thi * db + ABSOLUTE_LINEAR;
    }
    Ok(Expect { lo, hi, slack })
}
