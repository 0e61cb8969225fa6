//! The interval twin of `glsl/lecture.frag`: the lecture program's fragment
//! shader, line by line as [`crate::reference::fragment`] has it, over
//! intervals.

use glam::DVec3;

use super::iv::Iv;
use super::vector::{add3, dot, length, neg3, normalize, point3, reflect, sub3, Iv3};
use crate::reference::Uniforms;

/// The interval twin of [`crate::reference::fragment::lecture_frag`]: every value a
/// conforming fp32 implementation of `glsl/lecture.frag` may write to
/// `fragColor.rgb` for these exact inputs. Where the interval of
/// `dot(lightDir, normal)` contains 0, both sides of `if (lambertian > 0.0)`
/// are possible, and the specular term's interval includes 0.
#[must_use]
pub fn lecture_frag(normal_interp: DVec3, vert_pos: DVec3, u: &Uniforms) -> Iv3 {
    let p = point3;
    let s = Iv::point;
    let normal = normalize(&p(normal_interp));
    let mut light_dir = sub3(&p(u.light_pos), &p(vert_pos));
    let mut distance = length(&light_dir);
    distance = distance.times(distance);
    light_dir = normalize(&light_dir);

    let light_dot_normal = dot(&light_dir, &normal);
    let lambertian = light_dot_normal.max_c(0.0);
    let mut specular = s(0.0);

    if lambertian.hi > 0.0 {
        let view_dir = normalize(&neg3(&p(vert_pos)));

        // this is blinn phong
        let half_dir = normalize(&add3(&light_dir, &view_dir));
        let mut spec_angle = dot(&half_dir, &normal).max_c(0.0);
        specular = spec_angle.pow(s(u.shininess));

        // this is phong (for comparison)
        if u.mode == 2 {
            let reflect_dir = reflect(&neg3(&light_dir), &normal);
            spec_angle = dot(&reflect_dir, &view_dir).max_c(0.0);
            // note that the exponent is different here
            specular = spec_angle.pow(s(u.shininess).over(s(4.0)));
        }
        if lambertian.lo <= 0.0 {
            // f32 may not take the branch at all.
            specular = specular.hull(s(0.0));
        }
    }
    let exponent = s(1.0).over(s(u.screen_gamma));
    let channel = |k: usize| {
        let (ambient, diffuse, spec, color) = (
            s(u.ambient_color[k]),
            s(u.diffuse_color[k]),
            s(u.spec_color[k]),
            s(u.light_color[k]),
        );
        let power = s(u.light_power);
        let diffuse_term = diffuse
            .times(lambertian)
            .times(color)
            .times(power)
            .over(distance);
        let spec_term = spec
            .times(specular)
            .times(color)
            .times(power)
            .over(distance);
        let color_linear = ambient.plus(diffuse_term).plus(spec_term);
        color_linear.max_c(0.0).pow(exponent)
    };
    [channel(0), channel(1), channel(2)]
}
