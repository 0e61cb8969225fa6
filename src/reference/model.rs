//! Twin of `glsl/model_lighting.glsl`, `glsl/model.vert` and `glsl/model.frag`:
//! the full reflection model of [`crate::model::params`], in f64, on the f32 values
//! the GPU reads (the uploaded [`crate::model::blocks`], widened without change).

use glam::{DMat4, DVec3, DVec4};

use super::fragment::reflect;
use crate::shader_interface::light_kind::LightKind;
use crate::shader_interface::model_blocks::{FrameBlock, ObjectBlock};
use crate::shader_interface::shading::Shading;
// The exact curves live in the shader interface (the texture upload decodes
// with them too); `encode()`'s twin below names them here.
pub use crate::shader_interface::srgb::{srgb_decode, srgb_encode};

/// One light of the `Frame` block, widened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightU {
    /// `position`.
    pub position: DVec4,
    /// `ambient.rgb`.
    pub ambient: DVec3,
    /// `diffuse.rgb`.
    pub diffuse: DVec3,
    /// `specular.rgb`.
    pub specular: DVec3,
    /// `attenuation` (constant, linear, quadratic, power).
    pub attenuation: DVec4,
    /// `spotDirection` (w = cos cutoff).
    pub spot_direction: DVec4,
    /// `spotParams` (x = exponent, y = spot flag).
    pub spot_params: DVec4,
    /// `halfDir` (an infinite viewer's constant H of a directional light).
    pub half_dir: DVec3,
}

impl LightU {
    /// The light's kind, read as the generic `shade()` reads it: the twin
    /// of [`crate::model::blocks::LightBlock::kind`] on the widened values.
    #[must_use]
    pub fn kind(&self) -> LightKind {
        LightKind::new(
            self.position.w == 0.0,
            self.spot_params.y != 0.0,
            self.attenuation.y != 0.0 || self.attenuation.z != 0.0,
        )
    }
}

/// The `Frame` block, widened.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameU {
    /// `counts`.
    pub counts: [i32; 4],
    /// `screen.x`.
    pub screen_gamma: f64,
    /// The first `counts.x` lights.
    pub lights: Vec<LightU>,
}

/// The `Object` block, widened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectU {
    /// `projection`.
    pub projection: DMat4,
    /// `modelview`.
    pub modelview: DMat4,
    /// `normalMat`.
    pub normal_mat: DMat4,
    /// `ambientColor.rgb`.
    pub ambient_color: DVec3,
    /// `diffuseColor.rgb`.
    pub diffuse_color: DVec3,
    /// `specColor.rgb`.
    pub spec_color: DVec3,
    /// `specColor.w`.
    pub shininess: f64,
    /// `emissionColor.rgb`.
    pub emission_color: DVec3,
    /// `flags`.
    pub flags: [i32; 4],
    /// `lightList`.
    pub light_list: [[i32; 4]; crate::shader_interface::model_blocks::MAX_LIGHTS / 4],
}

fn d4(a: [f32; 4]) -> DVec4 {
    DVec4::new(a[0].into(), a[1].into(), a[2].into(), a[3].into())
}

impl FrameU {
    /// Widens the uploaded block.
    #[must_use]
    pub fn from_block(b: &FrameBlock) -> Self {
        let count = b.counts[0].clamp(0, b.lights.len() as i32) as usize;
        FrameU {
            counts: b.counts,
            screen_gamma: b.screen[0].into(),
            lights: b.lights[..count]
                .iter()
                .map(|l| LightU {
                    position: d4(l.position),
                    ambient: d4(l.ambient).truncate(),
                    diffuse: d4(l.diffuse).truncate(),
                    specular: d4(l.specular).truncate(),
                    attenuation: d4(l.attenuation),
                    spot_direction: d4(l.spot_direction),
                    spot_params: d4(l.spot_params),
                    half_dir: d4(l.half_dir).truncate(),
                })
                .collect(),
        }
    }
}

impl ObjectU {
    /// Widens the uploaded block.
    #[must_use]
    pub fn from_block(b: &ObjectBlock) -> Self {
        let m4 = |a: [f32; 16]| DMat4::from_cols_array(&a.map(f64::from));
        ObjectU {
            projection: m4(b.projection),
            modelview: m4(b.modelview),
            normal_mat: m4(b.normal_mat),
            ambient_color: d4(b.ambient_color).truncate(),
            diffuse_color: d4(b.diffuse_color).truncate(),
            spec_color: d4(b.spec_color).truncate(),
            shininess: b.spec_color[3].into(),
            emission_color: d4(b.emission_color).truncate(),
            flags: b.flags,
            light_list: b.light_list,
        }
    }

    /// The indices of the lights that light this object, in the shader's
    /// order: `lightList[0..flags.w]`, or every one of `count` in order.
    #[must_use]
    pub fn lights(&self, count: usize) -> Vec<usize> {
        if self.flags[3] < 0 {
            return (0..count).collect();
        }
        (0..self.flags[3] as usize)
            .map(|n| self.light_list[n / 4][n % 4] as usize)
            .filter(|&j| j < count)
            .collect()
    }

    /// The Blinn-equivalent exponent n of the tolerance.
    #[must_use]
    pub fn blinn_exponent(&self) -> f64 {
        self.shininess
    }
}

// The guards of `model_lighting.glsl`, same names, same thresholds (the f32
// values of its literals); why each exists is written there.

/// `NORMALIZE_TINY`: 2⁻⁶⁰.
pub const NORMALIZE_TINY: f32 = 8.673_617_4e-19;
/// `NORMALIZE_HUGE`: 2⁶⁰.
pub const NORMALIZE_HUGE: f32 = 1.152_921_5e18;
/// `ATTENUATION_DIVISOR_MIN`: a point light is a ball of radius 0.01.
pub const ATTENUATION_DIVISOR_MIN: f32 = 1.0e-4;
/// `TERMINATOR_RAMP`: the specular term ramps to 0 over the last 2⁻¹⁶ of N·L.
pub const TERMINATOR_RAMP: f64 = 65536.0;

/// `safeNormalize()`: a zero (or NaN) vector stays zero; every other one is
/// normalised (the shader's power-of-two prescale of tiny and huge vectors
/// is exact, and f64 needs none).
#[must_use]
pub fn safe_normalize(v: DVec3) -> DVec3 {
    if v.is_nan() || v.abs().max_element() == 0.0 {
        return DVec3::ZERO;
    }
    v.normalize()
}

/// `safePow()`: x⁰ = 1 for every x, 0^y = 0 for y > 0, and `pow` is never
/// called with a zero base.
#[must_use]
pub fn safe_pow(x: f64, y: f64) -> f64 {
    if y == 0.0 {
        1.0
    } else if x > 0.0 {
        x.powf(y)
    } else {
        0.0
    }
}

/// How `shade` decided the specular branch of each light, for the cross-check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Branches {
    /// The smallest |dot(lightDir, normal)| over the lights: where it is
    /// tiny, f32 may take the other side of `lambertian > 0.0`.
    pub min_abs_light_dot_normal: f64,
    /// The smallest |spotCos − cos(cutoff)| over spot lights: where it is
    /// tiny, f32 may fall on the other side of the cone's edge.
    pub min_abs_spot_edge: f64,
    /// The largest e·(0.66 + 0.4/x) over the specular `pow(x, e)` evaluated
    /// with x > 0: the exponent the cross-check's tolerance must allow for.
    /// pow is exp2(e·log2 x): log2's 2⁻²¹ absolute error is a relative error
    /// ln2·e·2⁻²¹ ≈ 0.66·e·5e-7 of the result, and an error δ ≈ 2e-7 in x
    /// (a dot of unit vectors) is e·δ/x ≈ 0.4·(e/x)·5e-7.
    pub pow_sensitivity: f64,
}

/// A decision `shade` can be asked to take the other way, where f32 and f64
/// may disagree on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flip {
    /// Light j's `if (lambertian > 0.0)`.
    Specular(usize),
    /// Light j's `spotCos >= cos(cutoff)`.
    SpotEdge(usize),
}

/// The `Lit` struct of `model_lighting.glsl`: `colorLinear = other + (k_d ×
/// texel) × diffuse`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lit {
    /// Emission, ambient and specular terms.
    pub other: DVec3,
    /// Σ att · spot · I_d · max(N·L, 0), before k_d and the texel.
    pub diffuse: DVec3,
}

impl Lit {
    /// `light.other + (diffuseColor.rgb * texel) * light.diffuse`.
    #[must_use]
    pub fn color_linear(&self, diffuse_color: DVec3, texel: DVec3) -> DVec3 {
        self.other + (diffuse_color * texel) * self.diffuse
    }
}

/// `shade()`: the light at `vert_pos` with unit `normal`, and how close its
/// branches came to going the other way. `flip` takes one of them the other way.
#[must_use]
pub fn shade(
    vert_pos: DVec3,
    normal: DVec3,
    o: &ObjectU,
    f: &FrameU,
    flip: Option<Flip>,
) -> (Lit, Branches) {
    let view_dir = view_dir(vert_pos, f);
    let mut light_out = Lit {
        other: o.emission_color,
        diffuse: DVec3::ZERO,
    };
    let mut branches = Branches {
        min_abs_light_dot_normal: f64::INFINITY,
        min_abs_spot_edge: f64::INFINITY,
        pow_sensitivity: 0.0,
    };
    for j in o.lights(f.lights.len()) {
        let t = light_terms(j, vert_pos, normal, view_dir, o, f, flip, &mut branches);
        light_out.other += t.ambient + t.specular_term;
        light_out.diffuse += t.diffuse;
    }
    (light_out, branches)
}

/// One light's pass through the loop of `shade()`: its intermediates, with
/// the shader's names, and the terms it adds to `light.other` and
/// `light.diffuse`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerms {
    /// The light's index in the `Frame` block (`j`).
    pub j: usize,
    /// `lambertian`: max(N·L, 0).
    pub lambertian: f64,
    /// `specAngle`: N·H (Blinn–Phong) or R·V (Phong, `mode == 2`), clamped;
    /// 0 where the specular branch is not taken.
    pub spec_angle: f64,
    /// The spot factor (`spot`, or 0 outside the cone); 1 for a light with
    /// no cone.
    pub spot: f64,
    /// `attenuation`, the spot factor included.
    pub attenuation: f64,
    /// `specular`: `safePow(specAngle, …)` times the terminator ramp.
    pub specular: f64,
    /// `ambientColor.rgb * lights[j].ambient.rgb`.
    pub ambient: DVec3,
    /// `specColor.rgb * specular * lights[j].specular.rgb * attenuation`.
    pub specular_term: DVec3,
    /// `lambertian * lights[j].diffuse.rgb * attenuation` (before k_d and
    /// the texel).
    pub diffuse: DVec3,
}

/// `shade()` taken apart: the emission and every light's terms, in the
/// shader's order (for explaining a failing pixel; [`shade`] sums the same
/// terms).
#[must_use]
pub fn shade_parts(vert_pos: DVec3, normal: DVec3, o: &ObjectU, f: &FrameU) -> Vec<LightTerms> {
    let view_dir = view_dir(vert_pos, f);
    let mut branches = Branches {
        min_abs_light_dot_normal: f64::INFINITY,
        min_abs_spot_edge: f64::INFINITY,
        pow_sensitivity: 0.0,
    };
    o.lights(f.lights.len())
        .into_iter()
        .map(|j| light_terms(j, vert_pos, normal, view_dir, o, f, None, &mut branches))
        .collect()
}

/// `viewDir` of `shade()`.
fn view_dir(vert_pos: DVec3, f: &FrameU) -> DVec3 {
    // An orthographic camera looks along -Z from everywhere; so does an
    // infinite viewer.
    if f.counts[2] != 0 || f.counts[3] != 0 {
        DVec3::Z
    } else {
        safe_normalize(-vert_pos)
    }
}

/// The body of `shade()`'s loop for light `j`.
#[allow(clippy::too_many_arguments)]
fn light_terms(
    j: usize,
    vert_pos: DVec3,
    normal: DVec3,
    view_dir: DVec3,
    o: &ObjectU,
    f: &FrameU,
    flip: Option<Flip>,
    branches: &mut Branches,
) -> LightTerms {
    let infinite_viewer = f.counts[3] != 0;
    let shininess = o.shininess;
    let light = &f.lights[j];
    // The generic pipeline's tests; `attenuated` only lets the shader
    // skip `length()` where the divisor is k.x exactly.
    let kind = light.kind();
    let (positional, spot) = (kind.positional(), kind.cone());
    let mut light_dir;
    let mut attenuation;
    if !positional {
        light_dir = safe_normalize(light.position.truncate());
        attenuation = light.attenuation.w;
    } else {
        light_dir = light.position.truncate() - vert_pos;
        let distance = light_dir.length();
        light_dir = safe_normalize(light_dir);
        let k = light.attenuation;
        attenuation = k.w
            / (k.x + k.y * distance + k.z * distance * distance)
                .max(ATTENUATION_DIVISOR_MIN.into());
    }
    let mut spot_factor = 1.0;
    if spot {
        let spot_cos = (-light_dir).dot(light.spot_direction.truncate());
        let exponent = light.spot_params.x;
        // exponent 0 is a flat cone (safe_pow: x⁰ = 1).
        let spot = safe_pow(spot_cos.max(0.0), exponent);
        let edge = spot_cos - light.spot_direction.w;
        branches.min_abs_spot_edge = branches.min_abs_spot_edge.min(edge.abs());
        let inside = (edge >= 0.0) != (flip == Some(Flip::SpotEdge(j)));
        spot_factor = if inside { spot } else { 0.0 };
        attenuation *= spot_factor;
    }

    let light_dot_normal = light_dir.dot(normal);
    branches.min_abs_light_dot_normal = branches
        .min_abs_light_dot_normal
        .min(light_dot_normal.abs());
    let lambertian = light_dot_normal.max(0.0);
    let mut specular = 0.0;
    let mut spec_angle = 0.0;

    if (lambertian > 0.0) != (flip == Some(Flip::Specular(j))) {
        // this is blinn phong
        let half_dir = if infinite_viewer && !positional {
            light.half_dir
        } else {
            safe_normalize(light_dir + view_dir)
        };
        spec_angle = half_dir.dot(normal).clamp(0.0, 1.0);
        specular = safe_pow(spec_angle, shininess);

        // this is phong (for comparison)
        if o.flags[0] == 2 {
            let reflect_dir = reflect(-light_dir, normal);
            spec_angle = reflect_dir.dot(view_dir).clamp(0.0, 1.0);
            // note that the exponent is different here
            specular = safe_pow(spec_angle, shininess / 4.0);
        }
        specular *= (lambertian * TERMINATOR_RAMP).min(1.0);
        let exponent = if o.flags[0] == 2 {
            shininess / 4.0
        } else {
            shininess
        };
        if spec_angle > 0.0 {
            branches.pow_sensitivity = branches
                .pow_sensitivity
                .max(exponent * (0.66 + 0.4 / spec_angle));
        }
    }
    LightTerms {
        j,
        lambertian,
        spec_angle,
        spot: spot_factor,
        attenuation,
        specular,
        ambient: o.ambient_color * light.ambient,
        specular_term: o.spec_color * specular * light.specular * attenuation,
        diffuse: lambertian * light.diffuse * attenuation,
    }
}

/// `encode()`: the output transfer of the frame.
#[must_use]
pub fn encode(color_linear: DVec3, f: &FrameU) -> DVec3 {
    // Interpolation may undershoot 0: clamped there first. HDR: a display
    // transfer is clamped per channel after it.
    let color_linear = color_linear.max(DVec3::ZERO);
    match f.counts[1] {
        1 => color_linear.powf(1.0 / f.screen_gamma).min(DVec3::ONE),
        2 => DVec3::from_array(color_linear.to_array().map(srgb_encode)).min(DVec3::ONE),
        _ => color_linear,
    }
}

/// What `model.vert` hands on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelVertexOut {
    /// `gl_Position`.
    pub gl_position: DVec4,
    /// `vertPos`.
    pub vert_pos: DVec3,
    /// `normalInterp`.
    pub normal_interp: DVec3,
    /// `texCoord`.
    pub tex_coord: glam::DVec2,
    /// The front light (`gouraudOtherFront`, `gouraudDiffuseFront`; zero for Phong shading).
    pub front: Lit,
    /// The back light.
    pub back: Lit,
}

/// `void main()` of `model.vert`.
#[must_use]
pub fn model_vert(
    input_position: DVec3,
    input_normal: DVec3,
    input_tex_coord: glam::DVec2,
    o: &ObjectU,
    f: &FrameU,
    shading: Shading,
) -> ModelVertexOut {
    let gl_position = o.projection * o.modelview * input_position.extend(1.0);
    let vert_pos4 = o.modelview * input_position.extend(1.0);
    let vert_pos = vert_pos4.truncate() / vert_pos4.w;
    let normal_interp = (o.normal_mat * input_normal.extend(0.0)).truncate();
    let zero = Lit {
        other: DVec3::ZERO,
        diffuse: DVec3::ZERO,
    };
    let (mut front, mut back) = (zero, zero);
    if shading != Shading::Phong {
        let normal = safe_normalize(normal_interp);
        front = shade(vert_pos, normal, o, f, None).0;
        back = if o.flags[1] != 0 {
            shade(vert_pos, -normal, o, f, None).0
        } else {
            front
        };
    }
    ModelVertexOut {
        gl_position,
        vert_pos,
        normal_interp,
        tex_coord: input_tex_coord,
        front,
        back,
    }
}
