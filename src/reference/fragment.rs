//! Twin of `glsl/lecture.frag`.

use glam::DVec3;

use super::Uniforms;

/// The fragment shader's intermediates, kept so a failing pixel can be explained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FragmentOut {
    /// `lambertian = max(dot(lightDir, normal), 0.0)`.
    pub lambertian: f64,
    /// The unclamped `dot(lightDir, normal)`, which decides the specular branch.
    pub light_dot_normal: f64,
    /// `specular`.
    pub specular: f64,
    /// `distance` (after squaring, as the shader reuses the name).
    pub distance: f64,
    /// `colorLinear`.
    pub color_linear: DVec3,
    /// `colorGammaCorrected`: what the shader writes to `fragColor.rgb`.
    pub color_gamma_corrected: DVec3,
}

/// `void main()` of `lecture.frag`.
///
/// `force_specular_branch` evaluates the `if (lambertian > 0.0)` the other
/// way: `Some(true)` takes the branch even when f64 says `lambertian == 0`.
/// The cross-check uses it where f32 and f64 may disagree on that sign.
#[must_use]
pub fn lecture_frag(
    normal_interp: DVec3,
    vert_pos: DVec3,
    u: &Uniforms,
    force_specular_branch: Option<bool>,
) -> FragmentOut {
    let normal = normal_interp.normalize();
    let mut light_dir = u.light_pos - vert_pos;
    let mut distance = light_dir.length();
    distance = distance * distance;
    light_dir = light_dir.normalize();

    let light_dot_normal = light_dir.dot(normal);
    let lambertian = light_dot_normal.max(0.0);
    let mut specular = 0.0;

    if force_specular_branch.unwrap_or(lambertian > 0.0) {
        let view_dir = (-vert_pos).normalize();

        // this is blinn phong
        let half_dir = (light_dir + view_dir).normalize();
        let mut spec_angle = half_dir.dot(normal).max(0.0);
        specular = spec_angle.powf(u.shininess);

        // this is phong (for comparison)
        if u.mode == 2 {
            let reflect_dir = reflect(-light_dir, normal);
            spec_angle = reflect_dir.dot(view_dir).max(0.0);
            // note that the exponent is different here
            specular = spec_angle.powf(u.shininess / 4.0);
        }
    }
    let color_linear = u.ambient_color
        + u.diffuse_color * lambertian * u.light_color * u.light_power / distance
        + u.spec_color * specular * u.light_color * u.light_power / distance;
    // apply gamma correction (assume ambientColor, diffuseColor and specColor
    // have been linearized, i.e. have no gamma correction in them)
    let color_gamma_corrected = color_linear.powf(1.0 / u.screen_gamma);
    FragmentOut {
        lambertian,
        light_dot_normal,
        specular,
        distance,
        color_linear,
        color_gamma_corrected,
    }
}

/// GLSL `reflect(I, N) = I − 2·dot(N, I)·N` (N must be normalised).
#[must_use]
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lecture::lighting::{LectureBlock, LectureUniforms, Lighting, Mode};
    use glam::DMat4;

    fn uniforms(lighting: Lighting) -> Uniforms {
        Uniforms::from_block(&LectureBlock::new(&LectureUniforms {
            projection: DMat4::IDENTITY,
            modelview: DMat4::IDENTITY,
            normal_mat: DMat4::IDENTITY,
            lighting,
        }))
    }

    /// Light straight along the normal, viewer on the same axis: every cosine
    /// is 1, so the colour is ambient + (diffuse + specular) · 40 / d².
    #[test]
    fn head_on_light_gives_the_closed_form() {
        let light = Lighting {
            light_pos: DVec3::new(0.0, 0.0, 1.0),
            ..Lighting::default()
        };
        for mode in [Mode::BlinnPhong, Mode::Phong] {
            let u = uniforms(Lighting { mode, ..light });
            let out = lecture_frag(DVec3::Z * 3.0, DVec3::new(0.0, 0.0, -1.0), &u, None);
            assert_eq!(out.distance, 4.0);
            assert_eq!(out.lambertian, 1.0);
            assert!(
                (out.specular - 1.0).abs() < 1e-15,
                "{mode:?}: {}",
                out.specular
            );
            // The uniforms are the GPU's f32 values: ambient 0.1 is 0.100000001490116.
            let expected = DVec3::new(f64::from(0.1f32) + 0.5 * 10.0 + 10.0, 10.0, 10.0);
            assert!(
                (out.color_linear - expected).abs().max_element() < 1e-12,
                "{:?}",
                out.color_linear
            );
            let gamma = expected.powf(1.0 / f64::from(2.2f32));
            assert!((out.color_gamma_corrected - gamma).abs().max_element() < 1e-12);
        }
    }

    /// A light behind the surface leaves only the ambient term, and no
    /// specular, even though N·H > 0 would light a highlight.
    #[test]
    fn light_behind_the_surface_leaves_only_ambient() {
        let u = uniforms(Lighting {
            light_pos: DVec3::new(0.0, 0.0, -10.0),
            ..Lighting::default()
        });
        let out = lecture_frag(DVec3::Z, DVec3::new(0.0, 0.0, -1.0), &u, None);
        assert_eq!(out.lambertian, 0.0);
        assert_eq!(out.specular, 0.0);
        assert_eq!(out.color_linear, u.ambient_color);
        // Forcing the branch shows what the clamp guards against.
        let forced = lecture_frag(DVec3::Z, DVec3::new(0.0, 0.0, -1.0), &u, Some(true));
        assert_eq!(
            forced.specular, 0.0,
            "H·N is negative here too, so the max() clamps it"
        );
    }

    /// Blinn's half-angle exponent s against Phong's s/4: on the mirror
    /// direction both are 1, off it N·H = cos(α/2) and R·V = cos(α).
    #[test]
    fn blinn_and_phong_differ_off_the_mirror_direction() {
        let light_pos = DVec3::new(0.0, 0.0, 1.0);
        // Surface point at the origin plane, viewer at an angle α from the normal.
        let alpha = 30f64.to_radians();
        let vert_pos = -DVec3::new(alpha.sin(), 0.0, alpha.cos()) * 2.0;
        let normal = DVec3::Z;
        let light = Lighting {
            light_pos: light_pos + vert_pos,
            ..Lighting::default()
        };
        let blinn = lecture_frag(
            normal,
            vert_pos,
            &uniforms(Lighting {
                mode: Mode::BlinnPhong,
                ..light
            }),
            None,
        );
        let phong = lecture_frag(
            normal,
            vert_pos,
            &uniforms(Lighting {
                mode: Mode::Phong,
                ..light
            }),
            None,
        );
        assert!(
            (blinn.specular - (alpha / 2.0).cos().powf(16.0)).abs() < 1e-6,
            "{}",
            blinn.specular
        );
        assert!(
            (phong.specular - alpha.cos().powf(4.0)).abs() < 1e-6,
            "{}",
            phong.specular
        );
    }

    #[test]
    fn reflect_mirrors_about_the_normal() {
        let r = reflect(DVec3::new(1.0, -1.0, 0.0), DVec3::Y);
        assert_eq!(r, DVec3::new(1.0, 1.0, 0.0));
    }
}
