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

use glam::{DVec2, DVec3, DVec4};

use crate::codes::{expected_code, pixel_codes, rgba};
use crate::lecture::cross_check::{
    PixelFailure, BRANCH_AMBIGUITY, RELATIVE, RELATIVE_PER_EXPONENT,
};
use crate::model::params::{Shading, Transfer};
use crate::model::scene::{ModelScene, Prepared};
use crate::reference::interval::{self, Iv};
use crate::reference::model::{
    encode, model_vert, safe_normalize, shade, srgb_encode, Flip, FrameU, Lit, ObjectU,
};
use crate::reference::raster::PlaneRounding;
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
    /// Per pixel, how much of its allowance it used (> 1 fails), for heat maps.
    pub margins: Vec<f32>,
    /// The widest set of 8-bit codes the interval verdict allowed one channel
    /// of a pixel (width − 1), and where.
    pub widest_codes: (u8, String),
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
            writeln!(f, "  FAIL {failure}")?;
        }
        Ok(())
    }
}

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

/// Reference colour candidates at a point: the primary, plus each ambiguous
/// branch taken the other way. Returns (candidates, exponent n for the bound).
fn candidates(vert_pos: DVec3, normal: DVec3, o: &ObjectU, f: &FrameU) -> (Vec<Lit>, f64, bool) {
    let (primary, branches) = shade(vert_pos, normal, o, f, None);
    let mut out = vec![primary];
    let mut ambiguous = false;
    let mut spot_sensitivity: f64 = 0.0;

    for j in o.lights(f.lights.len()) {
        let light = &f.lights[j];
        let light_dir = if light.position.w == 0.0 {
            safe_normalize(light.position.truncate())
        } else {
            safe_normalize(light.position.truncate() - vert_pos)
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
    // The tolerance's exponent: the shininess (the single-light derivation),
    // or the specular pow's own sensitivity where that is larger (exponents
    // below 1 and small pow bases), plus the spot pow's.
    let exponent = o.blinn_exponent().max(branches.pow_sensitivity) + spot_sensitivity;
    (out, exponent, ambiguous)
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
    let objects = prepared.object_uniforms();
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
    report.margins = vec![0.0; codes.len() / 4];
    let mut cache = TriangleCache::new();

    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = (y * frame.width + x) as usize;
            let px = |v: &[f32]| rgba(v, i);
            let code = pixel_codes(codes, i);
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
                let mut interval_color = None;
                match check_covered(
                    prepared,
                    &objects,
                    &f,
                    textures,
                    precision,
                    frame,
                    &mut cache,
                    (x, y),
                    taps,
                ) {
                    Ok(v) => {
                        interval_color = v.interval_color;
                        report.margins[i] = v.margin.max(v.input_margin) as f32;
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
                if let Some(color) = interval_color.take() {
                    let encoded = interval::model_encode(&color, &f);
                    for k in 0..3 {
                        if !color[k].contains(gpu[k]) {
                            reasons.push(format!(
                                "interval verdict, channel {k}: linear colour {} outside [{}, {}]",
                                gpu[k], color[k].lo, color[k].hi
                            ));
                        }
                        if !srgb_target {
                            let (lo, hi) = interval::allowed_codes(encoded[k]);
                            if hi - lo > report.widest_codes.0 {
                                report.widest_codes = (
                                    hi - lo,
                                    format!("({x}, {y}) channel {k}: codes {lo}..={hi}"),
                                );
                            }
                            if code[k] < lo || code[k] > hi {
                                reasons.push(format!(
                                    "interval verdict, channel {k}: code {} outside {lo}..={hi}",
                                    code[k]
                                ));
                            }
                        }
                    }
                }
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
            let failed = !reasons.is_empty();
            for reason in reasons {
                report.failures.push(PixelFailure { x, y, reason });
            }
            if failed {
                report.margins[i] = report.margins[i].max(1.5);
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
    /// The interval of the linear colour every conforming implementation may
    /// compute (see [`interval`]).
    interval_color: Option<interval::Iv3>,
}

/// What the vertex stage makes of one triangle (for one side), computed once
/// per triangle rather than once per pixel.
struct TriangleWork {
    corners: [(DVec3, DVec3, DVec2); 3],
    outs: [crate::reference::model::ModelVertexOut; 3],
    /// Flat and Gouraud: each corner's candidate lights and tolerance exponent.
    per_vertex: Vec<(Vec<Lit>, f64)>,
    /// Whether any corner's branch was ambiguous.
    ambiguous: bool,
    /// Flat and Gouraud: each corner's light as intervals.
    lights: Option<[(interval::Iv3, interval::Iv3); 3]>,
}

type TriangleCache = std::collections::HashMap<(usize, usize, bool), TriangleWork>;

fn triangle_work(
    mesh: &crate::mesh::Mesh,
    primitive: usize,
    back: bool,
    shading: Shading,
    o: &ObjectU,
    f: &FrameU,
) -> Result<TriangleWork, String> {
    let corners = triangle(mesh, primitive)
        .ok_or_else(|| format!("primitive {primitive} is not a triangle of its mesh"))?;
    let outs = corners.map(|(p, n, uv)| model_vert(p, n, uv, o, f, shading));
    let (mut per_vertex, mut ambiguous, mut lights) = (Vec::new(), false, None);
    if shading != Shading::Phong {
        per_vertex = outs
            .iter()
            .map(|v| {
                let nn = safe_normalize(v.normal_interp);
                let (c, e, amb) = candidates(v.vert_pos, if back { -nn } else { nn }, o, f);
                ambiguous |= amb;
                (c, e)
            })
            .collect();
        // The interval verdict: the vertex shader's light at each corner as
        // intervals (its matrix products included).
        lights = Some(corners.map(|(p, n, _)| {
            let (_, front_lit, back_lit) = interval::model_vert(p, n, o, f);
            if back {
                back_lit
            } else {
                front_lit
            }
        }));
    }
    Ok(TriangleWork {
        corners,
        outs,
        per_vertex,
        ambiguous,
        lights,
    })
}

#[allow(clippy::too_many_arguments)]
fn check_covered(
    prepared: &Prepared,
    objects: &[ObjectU],
    f: &FrameU,
    textures: &[SampledTexture],
    precision: Precision,
    frame: &Frame,
    cache: &mut TriangleCache,
    pixel: (u32, u32),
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
    let work = match cache.entry((draw, primitive, back)) {
        std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
        std::collections::hash_map::Entry::Vacant(e) => {
            e.insert(triangle_work(mesh, primitive, back, shading, o, f)?)
        }
    };
    let (corners, outs) = (work.corners, work.outs);
    let vert_pos = tap_pos.truncate();
    let raster = PlaneRounding::new(
        &outs.map(|v| v.gl_position),
        frame.width,
        frame.height,
        DVec2::new(f64::from(pixel.0) + 0.5, f64::from(pixel.1) + 0.5),
    );
    let positions = outs.map(|v| v.vert_pos);
    // The inputs themselves, against the reference vertex shader interpolated
    // with the barycentrics of the tapped vertPos.
    let tap_uv = DVec3::new(tap_tex.x, tap_tex.y, 0.0);
    let (uv_margin, uv_expected) = interpolation_margin(
        tap_uv,
        vert_pos,
        &positions,
        &outs.map(|v| v.tex_coord.extend(0.0)),
        &raster,
    )?;
    let (normal_margin, normal_expected) = if shading == Shading::Phong {
        normal_interpolation_margin(
            tap_normal.truncate(),
            vert_pos,
            &positions,
            &outs.map(|v| v.normal_interp),
            o.normal_mat,
            &corners.map(|(_, n, _)| n),
            &raster,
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
    let ambiguous: bool;
    let interval_color: Option<interval::Iv3>;
    let expect = match shading {
        Shading::Phong => {
            let n = safe_normalize(tap_normal.truncate());
            let (lits, exponent, amb) = candidates(vert_pos, if back { -n } else { n }, o, f);
            ambiguous = amb;
            // The interval verdict on the same exact inputs.
            let tap_n = tap_normal.truncate();
            let mut n_iv = interval::safe_normalize(&[
                Iv::point(tap_n.x),
                Iv::point(tap_n.y),
                Iv::point(tap_n.z),
            ]);
            if back {
                n_iv = interval::neg3(&n_iv);
            }
            let pos_iv = [
                Iv::point(vert_pos.x),
                Iv::point(vert_pos.y),
                Iv::point(vert_pos.z),
            ];
            let (other, diffuse) = interval::model_shade(&pos_iv, &n_iv, o, f);
            let texel_iv: interval::Iv3 = std::array::from_fn(|k| Iv {
                lo: texel.0[k],
                hi: texel.1[k],
            });
            interval_color = Some(interval::model_color(
                &other,
                &diffuse,
                o.diffuse_color,
                &texel_iv,
            ));
            combine(&lits, o.diffuse_color, texel, exponent)
        }
        Shading::Flat | Shading::Gouraud => {
            let per_vertex = &work.per_vertex;
            ambiguous = work.ambiguous;
            let lights = work
                .lights
                .ok_or("no vertex lights for a flat or Gouraud triangle")?;
            let texel_iv: interval::Iv3 = std::array::from_fn(|k| Iv {
                lo: texel.0[k],
                hi: texel.1[k],
            });
            if shading == Shading::Flat {
                let (other, diffuse) = &lights[0];
                interval_color = Some(interval::model_color(
                    other,
                    diffuse,
                    o.diffuse_color,
                    &texel_iv,
                ));
                let (lits, e) = &per_vertex[0];
                combine(lits, o.diffuse_color, texel, *e)
            } else {
                let (lambda, dlambda) = barycentrics(vert_pos, &positions, &raster)?;
                // Σ λᵢ·[loᵢ, hiᵢ], widened by the interpolation's bound.
                let interpolate =
                    |pick: fn(&(interval::Iv3, interval::Iv3)) -> interval::Iv3| -> interval::Iv3 {
                        std::array::from_fn(|k| {
                            let (mut lo, mut hi) = (0.0, 0.0);
                            for (l, light) in lambda.iter().zip(&lights) {
                                let v = pick(light)[k];
                                let (a, b) = if *l >= 0.0 {
                                    (l * v.lo, l * v.hi)
                                } else {
                                    (l * v.hi, l * v.lo)
                                };
                                lo += a;
                                hi += b;
                            }
                            let tops = [0, 1, 2].map(|i| pick(&lights[i])[k].magnitude());
                            Iv { lo, hi }.widen_abs(attribute_bound(tops, dlambda, &raster))
                        })
                    };
                let (other, diffuse) = (interpolate(|l| l.0), interpolate(|l| l.1));
                interval_color = Some(interval::model_color(
                    &other,
                    &diffuse,
                    o.diffuse_color,
                    &texel_iv,
                ));
                gouraud_expect(
                    vert_pos,
                    &positions,
                    per_vertex,
                    o.diffuse_color,
                    texel,
                    &raster,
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
        interval_color,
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
/// of the tapped `vertPos`, within [`attribute_bound`] per component.
fn interpolation_margin(
    gpu: DVec3,
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    values: &[DVec3; 3],
    raster: &PlaneRounding,
) -> Result<(f64, DVec3), String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, raster)?;
    let expected: DVec3 = (0..3).map(|i| lambda[i] * values[i]).sum();
    let bound = DVec3::from_array(std::array::from_fn(|k| {
        attribute_bound([values[0][k], values[1][k], values[2][k]], dlambda, raster) + 1e-30
    }));
    Ok((((gpu - expected).abs() / bound).max_element(), expected))
}

/// The barycentrics λ of `vert_pos` in the triangle `corners` (least
/// squares in its plane), and the bound |δλ| on how far the f32 rounding can
/// have moved them: the tapped `vertPos` is itself interpolated
/// ([`PlaneRounding::error`] per component) from f32 vertex-shader outputs (3u·R
/// each, R the largest |pᵢ|), and a position error ε moves λ by ε/h, h the
/// triangle's smallest altitude in view space.
fn barycentrics(
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    raster: &PlaneRounding,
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
    let interpolation: f64 = (0..3).map(|k| raster.error([p0[k], p1[k], p2[k]])).sum();
    let epsilon = interpolation + 6.0 * U * radius;
    Ok(([1.0 - l1 - l2, l1, l2], epsilon / (area2 / longest)))
}

/// The bound on one interpolated attribute component, `values` at the three
/// corners: the barycentric error moves it by |δλ|·Σ|aᵢ|, and its own
/// interpolation rounds by [`PlaneRounding::error`].
fn attribute_bound(values: [f64; 3], dlambda: f64, raster: &PlaneRounding) -> f64 {
    dlambda * values.iter().map(|v| v.abs()).sum::<f64>() + raster.error(values)
}

/// Phong's inputs: the tapped `normalInterp` must be the reference vertex
/// normals (`normalMat · inputNormal`) interpolated with the barycentrics of
/// the tapped `vertPos`: within [`attribute_bound`] per component, plus the
/// f32 product with the normal matrix (3u·Σⱼ|Mₖⱼ nⱼ| per vertex).
fn normal_interpolation_margin(
    gpu_normal: DVec3,
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    normals: &[DVec3; 3],
    normal_mat: glam::DMat4,
    object_normals: &[DVec3; 3],
    raster: &PlaneRounding,
) -> Result<(f64, DVec3), String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, raster)?;
    let m = glam::DMat3::from_mat4(normal_mat);
    let m_abs = glam::DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
    let expected: DVec3 = (0..3).map(|i| lambda[i] * normals[i]).sum();
    let product: DVec3 = object_normals.iter().map(|n| m_abs * n.abs()).sum();
    let bound = DVec3::from_array(std::array::from_fn(|k| {
        attribute_bound(
            [normals[0][k], normals[1][k], normals[2][k]],
            dlambda,
            raster,
        ) + 3.0 * U * product[k]
            + 1e-30
    }));
    let margin = ((gpu_normal - expected).abs() / bound).max_element();
    Ok((margin, expected))
}

/// Gouraud: the GPU interpolates its vertex lights (`other`, `diffuse`)
/// with the same perspective-correct barycentrics it interpolates `vertPos`
/// with, so the barycentrics λ of the tapped `vertPos` in the reference
/// triangle give the expected Σ λᵢ·lightᵢ, then `other + k_d·texel·diffuse`.
///
/// Bound, per channel: each vertex light carries the shading bound
/// (`linear_tolerance` at that vertex), plus [`attribute_bound`] for the
/// interpolation.
fn gouraud_expect(
    vert_pos: DVec3,
    corners: &[DVec3; 3],
    per_vertex: &[(Vec<Lit>, f64)],
    kd: DVec3,
    texel: (DVec3, DVec3),
    raster: &PlaneRounding,
) -> Result<Expect, String> {
    let (lambda, dlambda) = barycentrics(vert_pos, corners, raster)?;
    let (mut lo, mut hi, mut slack) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for k in 0..3 {
        // The interval of an interpolated part over every vertex's candidates.
        let part = |pick: fn(&Lit) -> DVec3| {
            let (mut plo, mut phi, mut bound) = (0.0, 0.0, 0.0);
            let mut tops = [0.0; 3];
            for (vertex, (l, (lits, e))) in lambda.iter().zip(per_vertex).enumerate() {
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
                tops[vertex] = vmax;
            }
            (plo, phi, bound + attribute_bound(tops, dlambda, raster))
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

/// Names, for each of `pixels`, the first of light 0's intermediates that
/// left its interval, from a frame rendered with
/// [`crate::model::render::Target::Diagnostics`] beside the taps frame (same
/// geometry and vertex shader, so the same fragment inputs). Phong pixels
/// only: flat and Gouraud evaluate the light in the vertex shader.
#[must_use]
pub fn diagnose(
    prepared: &Prepared,
    textures: &[SampledTexture],
    precision: Precision,
    taps: &Frame,
    diag: &Frame,
    pixels: &[(u32, u32)],
) -> Vec<String> {
    let at = |frame: &Frame, k: usize, i: usize| match frame.attachments.get(k) {
        Some(Pixels::Float(v)) => rgba(v, i),
        _ => DVec4::ZERO,
    };
    let f = FrameU::from_block(&prepared.frame);
    let mut out = Vec::new();
    for &(x, y) in pixels {
        let i = (y * taps.width + x) as usize;
        let (color, pos, normal, tex) = (
            at(taps, 1, i),
            at(taps, 2, i),
            at(taps, 3, i),
            at(taps, 4, i),
        );
        if pos.w == 0.0 || at(diag, 5, i).w != pos.w {
            continue;
        }
        let draw = color.w as usize;
        let (Some(d), Some(texture)) = (prepared.draws.get(draw), textures.get(draw)) else {
            continue;
        };
        if d.shading != Shading::Phong {
            continue;
        }
        let o = ObjectU::from_block(&d.block);
        let back = o.flags[1] != 0 && normal.w == 0.0;
        let pi = |v: DVec3| [Iv::point(v.x), Iv::point(v.y), Iv::point(v.z)];
        let mut n = interval::safe_normalize(&pi(normal.truncate()));
        if back {
            n = interval::neg3(&n);
        }
        let (other, diffuse, lz) = interval::model_shade_diagnosed(&pi(pos.truncate()), &n, &o, &f);
        let (t_lo, t_hi) = sample(
            &texture.levels,
            texture.filter,
            texture.wrap,
            tex.x,
            tex.y,
            tex.z,
            precision,
        );
        let texel: interval::Iv3 = std::array::from_fn(|k| Iv {
            lo: t_lo[k],
            hi: t_hi[k],
        });
        let colour = interval::model_color(&other, &diffuse, o.diffuse_color, &texel);
        let (dn, dl, dv, dh, dc) = (
            at(diag, 1, i),
            at(diag, 2, i),
            at(diag, 3, i),
            at(diag, 4, i),
            at(diag, 5, i),
        );
        let vector = |iv: &interval::Iv3, got: DVec3| (0..3).all(|k| iv[k].contains(got[k]));
        let show = |iv: &interval::Iv3| format!("{:?}", iv.map(|c| [c.lo, c.hi]));
        let checks: [(&str, bool, String, String); 9] = [
            ("normalize(normalInterp)", vector(&n, dn.truncate()), format!("{:?}", dn.truncate().to_array()), show(&n)),
            ("viewDir = normalize(-vertPos)", vector(&lz.view_dir, dv.truncate()), format!("{:?}", dv.truncate().to_array()), show(&lz.view_dir)),
            ("lightDir = normalize(lightPos - vertPos)", vector(&lz.light_dir, dl.truncate()), format!("{:?}", dl.truncate().to_array()), show(&lz.light_dir)),
            ("attenuation", lz.attenuation.contains(dh.w), dh.w.to_string(), format!("[{}, {}]", lz.attenuation.lo, lz.attenuation.hi)),
            ("lambertian = max(dot(lightDir, normal), 0)", lz.lambertian.contains(dn.w), dn.w.to_string(), format!("[{}, {}]", lz.lambertian.lo, lz.lambertian.hi)),
            ("halfDir = normalize(lightDir + viewDir)", vector(&lz.half_dir, dh.truncate()), format!("{:?}", dh.truncate().to_array()), show(&lz.half_dir)),
            ("specAngle = max(dot(halfDir, normal) | dot(reflect(-lightDir, normal), viewDir), 0)", lz.spec_angle.contains(dv.w), dv.w.to_string(), format!("[{}, {}]", lz.spec_angle.lo, lz.spec_angle.hi)),
            ("specular = pow(specAngle, exponent)", lz.specular.contains(dl.w), dl.w.to_string(), format!("[{}, {}]", lz.specular.lo, lz.specular.hi)),
            ("colorLinear", vector(&colour, dc.truncate()), format!("{:?}", dc.truncate().to_array()), show(&colour)),
        ];
        match checks.iter().find(|(_, inside, _, _)| !inside) {
            Some((op, _, got, allowed)) => out.push(format!("`{op}` at ({x}, {y}): got {got}, allowed {allowed}")),
            None => out.push(format!(
                "({x}, {y}): light 0's intermediates and colorLinear all inside their intervals; the fault is after them (the output encoding)"
            )),
        }
    }
    out
}
