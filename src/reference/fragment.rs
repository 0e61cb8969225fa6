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
