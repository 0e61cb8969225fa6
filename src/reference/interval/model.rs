//! The interval twin of the full model (`glsl/model_lighting.glsl`,
//! `glsl/model.vert`, `glsl/model.frag`), as [`crate::reference::model`] has
//! it in f64: `shade()` ([`model_shade`], and [`model_shade_diagnosed`] with
//! the DIAG variant's intermediates), `colorLinear` ([`model_color`]),
//! `encode()` ([`model_encode`]) and the vertex shader ([`model_vert`]).

use glam::DVec3;

use super::conditioning::{self, Cause};
use super::iv::Iv;
use super::vector::{add3, dot, length, mat_vec, neg3, point3, reflect, safe_normalize, sub3, Iv3};
use crate::reference::model::{FrameU, ObjectU, ATTENUATION_DIVISOR_MIN, TERMINATOR_RAMP};

/// The interval twin of `shade()` in `glsl/model_lighting.glsl`
/// ([`crate::reference::model::shade`]): the (`other`, `diffuse`) parts of the light
/// every conforming fp32 implementation may compute at these exact inputs.
/// A branch whose condition's interval straddles its edge (`lambertian > 0`,
/// a spot's cone) contributes the hull of both outcomes.
#[must_use]
pub fn model_shade(vert_pos: &Iv3, normal_in: &Iv3, o: &ObjectU, f: &FrameU) -> (Iv3, Iv3) {
    shade_recording(vert_pos, normal_in, o, f, None)
}

/// Light 0's intermediates, as the DIAG variant of `model.frag` writes them.
#[derive(Clone, Copy, Debug)]
pub struct LightZero {
    /// `viewDir`.
    pub view_dir: Iv3,
    /// `lightDir` (normalised).
    pub light_dir: Iv3,
    /// `halfDir` (0 where the specular branch is not taken).
    pub half_dir: Iv3,
    /// `lambertian`.
    pub lambertian: Iv,
    /// `specAngle` (the Phong one in mode 2).
    pub spec_angle: Iv,
    /// `specular`.
    pub specular: Iv,
    /// `attenuation` (spot included).
    pub attenuation: Iv,
}

/// [`model_shade`], also returning light 0's intermediates.
#[must_use]
pub fn model_shade_diagnosed(
    vert_pos: &Iv3,
    normal_in: &Iv3,
    o: &ObjectU,
    f: &FrameU,
) -> (Iv3, Iv3, LightZero) {
    let zero = Iv::point(0.0);
    let mut record = LightZero {
        view_dir: [zero; 3],
        light_dir: [zero; 3],
        half_dir: [zero; 3],
        lambertian: zero,
        spec_angle: zero,
        specular: zero,
        attenuation: zero,
    };
    let (other, diffuse) = shade_recording(vert_pos, normal_in, o, f, Some(&mut record));
    (other, diffuse, record)
}

fn shade_recording(
    vert_pos: &Iv3,
    normal_in: &Iv3,
    o: &ObjectU,
    f: &FrameU,
    mut record: Option<&mut LightZero>,
) -> (Iv3, Iv3) {
    let p = point3;
    let s = Iv::point;
    let normal = *normal_in;
    let infinite_viewer = f.counts[3] != 0;
    let view_dir = if f.counts[2] != 0 || infinite_viewer {
        p(DVec3::Z)
    } else {
        safe_normalize(&neg3(vert_pos))
    };
    let shininess = s(o.shininess);
    let mut other = p(o.emission_color);
    let mut diffuse = [s(0.0); 3];
    if let Some(r) = record.as_deref_mut() {
        r.view_dir = view_dir;
    }
    for j in o.lights(f.lights.len()) {
        let light = &f.lights[j];
        // The twin of `shade()`'s kind tests, as the f64 twin matches them.
        let kind = light.kind();
        let (positional, spot) = (kind.positional(), kind.cone());
        let (mut light_dir, mut attenuation);
        if !positional {
            light_dir = safe_normalize(&p(light.position.truncate()));
            attenuation = s(light.attenuation.w);
        } else {
            light_dir = sub3(&p(light.position.truncate()), vert_pos);
            // A light close to the surface: L − P cancels, and the error of
            // P is a large part of what is left (`conditioning`).
            let size = |v: &Iv3| v.iter().map(|c| c.magnitude()).fold(0.0, f64::max);
            if size(&light_dir) < 0.1 * size(vert_pos) {
                conditioning::note(Cause::NearZeroVector);
            }
            let distance = length(&light_dir);
            light_dir = safe_normalize(&light_dir);
            let k = light.attenuation;
            let denominator = s(k.x)
                .plus(s(k.y).times(distance))
                .plus(s(k.z).times(distance).times(distance))
                .max_c(ATTENUATION_DIVISOR_MIN.into());
            attenuation = s(k.w).over(denominator);
        }
        if spot {
            let spot_cos = dot(&neg3(&light_dir), &p(light.spot_direction.truncate()));
            let exponent = light.spot_params.x;
            let spot = spot_cos.max_c(0.0).safe_pow(s(exponent));
            let cut = light.spot_direction.w;
            let inside = attenuation.times(spot);
            attenuation = if spot_cos.lo >= cut {
                inside
            } else if spot_cos.hi < cut {
                s(0.0)
            } else {
                conditioning::note(Cause::SpotEdge);
                inside.hull(s(0.0))
            };
        }
        let lambertian = dot(&light_dir, &normal).max_c(0.0);
        if lambertian.hi > 0.0 && lambertian.lo < conditioning::GRAZING {
            conditioning::note(Cause::Grazing);
        }
        let mut specular = s(0.0);
        let (mut half_seen, mut angle_seen) = ([s(0.0); 3], s(0.0));
        if lambertian.hi > 0.0 {
            let half_dir = if infinite_viewer && !positional {
                p(light.half_dir)
            } else {
                safe_normalize(&add3(&light_dir, &view_dir))
            };
            half_seen = half_dir;
            let mut spec_angle = dot(&half_dir, &normal).max_c(0.0).min_c(1.0);
            let mut exponent = shininess;
            specular = spec_angle.safe_pow(exponent);
            if o.flags[0] == 2 {
                let reflect_dir = reflect(&neg3(&light_dir), &normal);
                spec_angle = dot(&reflect_dir, &view_dir).max_c(0.0).min_c(1.0);
                exponent = shininess.over(s(4.0));
                specular = spec_angle.safe_pow(exponent);
            }
            // (a·b)^y of unit vectors has condition number y / (a·b): a
            // high exponent, a grazing angle, or a product of the two.
            if spec_angle.hi > 0.0 && exponent.hi >= conditioning::HIGH_EXPONENT * spec_angle.lo {
                conditioning::note(Cause::HighExponent);
            }
            // The terminator ramp; ×65536 is exact, and ×1.0 changes nothing.
            let ramp = lambertian.scaled_exact(TERMINATOR_RAMP).min_c(1.0);
            if ramp.lo < 1.0 {
                conditioning::note(Cause::Terminator);
                specular = specular.times(ramp);
            }
            angle_seen = spec_angle;
            if lambertian.lo <= 0.0 {
                specular = specular.hull(s(0.0));
                half_seen = half_seen.map(|x| x.hull(s(0.0)));
                angle_seen = angle_seen.hull(s(0.0));
            }
        }
        if j == 0 {
            if let Some(r) = record.as_deref_mut() {
                r.light_dir = light_dir;
                r.half_dir = half_seen;
                r.lambertian = lambertian;
                r.spec_angle = angle_seen;
                r.specular = specular;
                r.attenuation = attenuation;
            }
        }
        for k in 0..3 {
            let ambient = s(o.ambient_color[k]).times(s(light.ambient[k]));
            let spec = s(o.spec_color[k])
                .times(specular)
                .times(s(light.specular[k]))
                .times(attenuation);
            other[k] = other[k].plus(ambient.plus(spec));
            diffuse[k] = diffuse[k].plus(lambertian.times(s(light.diffuse[k])).times(attenuation));
        }
    }
    (other, diffuse)
}

/// `colorLinear = other + (diffuseColor * texel) * diffuse`, over intervals.
#[must_use]
pub fn model_color(other: &Iv3, diffuse: &Iv3, kd: DVec3, texel: &Iv3) -> Iv3 {
    std::array::from_fn(|k| other[k].plus(Iv::point(kd[k]).times(texel[k]).times(diffuse[k])))
}

/// The interval twin of `encode()` (none, the lecture's gamma, or the exact
/// sRGB curve, whose branch is taken both ways where the interval straddles
/// 0.0031308).
#[must_use]
pub fn model_encode(c: &Iv3, f: &FrameU) -> Iv3 {
    let s = Iv::point;
    // Interpolation may undershoot 0: clamped there first. HDR: a display
    // transfer is clamped per channel after it.
    let c = &c.map(|x| x.max_c(0.0));
    if matches!(f.counts[1], 1 | 2) && c.iter().any(|x| x.lo < 1.0 && x.hi > 1.0) {
        // The display clamp at 1 inside the interval (`conditioning`).
        conditioning::note(Cause::Saturation);
    }
    match f.counts[1] {
        1 => {
            let exponent = s(1.0).over(s(f.screen_gamma));
            c.map(|x| x.max_c(0.0).pow(exponent))
        }
        2 => c.map(|x| {
            let low = s(12.92).times(x);
            let high = s(1.055)
                .times(x.max_c(0.0).pow(s(1.0).over(s(2.4))))
                .minus(s(0.055));
            if x.lo >= 0.0031308 {
                high
            } else if x.hi < 0.0031308 {
                low
            } else {
                low.hull(high)
            }
        }),
        _ => return *c,
    }
    .map(|x| x.min_c(1.0))
}

/// The interval twin of `model.vert` for flat and Gouraud shading: the
/// vertex's `vertPos`, and its front and back light parts.
#[must_use]
pub fn model_vert(
    input_position: DVec3,
    input_normal: DVec3,
    o: &ObjectU,
    f: &FrameU,
) -> (Iv3, (Iv3, Iv3), (Iv3, Iv3)) {
    let vert_pos4 = mat_vec(&o.modelview, input_position.extend(1.0));
    let vert_pos: Iv3 = std::array::from_fn(|k| vert_pos4[k].over(vert_pos4[3]));
    let n4 = mat_vec(&o.normal_mat, input_normal.extend(0.0));
    let normal = safe_normalize(&[n4[0], n4[1], n4[2]]);
    let front = model_shade(&vert_pos, &normal, o, f);
    let back = if o.flags[1] != 0 {
        model_shade(&vert_pos, &neg3(&normal), o, f)
    } else {
        front
    };
    (vert_pos, front, back)
}
