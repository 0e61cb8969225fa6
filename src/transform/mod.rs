//! Coordinate conventions, written down once, and the matrices built from them.
//!
//! - **Right-handed.** The camera looks down −Z in view space, +Y is up, +X right.
//! - **Column vectors, column-major** (glam's convention): `p' = M · p`.
//! - **Clip space is Vulkan's**: x right, **y down**, depth z/w in [0, 1]. The
//!   projection flips Y itself, so the viewport stays the plain
//!   `(x, y, width, height)` and row 0 of the framebuffer is the top of the
//!   picture, the same order as a PNG.
//! - **Pixel centres** are at `(x + 0.5, y + 0.5)` in framebuffer coordinates.
//! - Everything is built **in f64 on the CPU** and rounded to f32 once on upload,
//!   so the modelview of an object far from the origin does not lose the
//!   digits that the shader's view-space arithmetic needs.
//! - The **normal matrix** is the inverse transpose of the modelview's upper
//!   3×3: a normal must stay perpendicular to the surface, and under a
//!   non-uniform scale the modelview itself does not keep it so. It is built
//!   from the cofactor matrix, which needs no 1/det ([`normal_matrix`]).
//! - **Camera-relative**: the modelview `V · M` is multiplied in f64 before
//!   the one rounding, so an object 10⁷ from the origin but near the camera
//!   gets a small, accurate modelview: precision follows the distance to the
//!   camera, not to the origin (`tests/guards.rs` shows an f32 `V · M` losing it).

pub mod visibility;

use glam::{DMat3, DMat4, DVec3};

use crate::error::{Error, Result};

/// A look-at camera with a symmetric perspective projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Where the eye is, in world space.
    pub eye: DVec3,
    /// The point the eye looks at.
    pub target: DVec3,
    /// Which way is up (need not be perpendicular to the view direction).
    pub up: DVec3,
    /// Vertical field of view in degrees (perspective).
    pub fov_y_degrees: f64,
    /// `Some(height)`: an orthographic camera showing `height` units
    /// vertically, instead of the perspective one.
    pub ortho_height: Option<f64>,
    /// Near clip distance (> 0).
    pub near: f64,
    /// Far clip distance (> near).
    pub far: f64,
    /// The lecture's optimisation (OpenGL's `LOCAL_VIEWER = false`): the
    /// specular term takes the view direction as +Z everywhere, as if the
    /// eye were infinitely far, so a directional light's half vector is one
    /// constant, computed on the CPU. Opt-in: it changes the model.
    pub infinite_viewer: bool,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: DVec3::new(0.0, 0.0, 3.0),
            target: DVec3::ZERO,
            up: DVec3::Y,
            fov_y_degrees: 45.0,
            ortho_height: None,
            near: 0.1,
            far: 100.0,
            infinite_viewer: false,
        }
    }
}

impl Camera {
    /// Rejects cameras that would give a singular or NaN matrix.
    pub fn validate(&self) -> Result<()> {
        let finite = self.eye.is_finite()
            && self.target.is_finite()
            && self.up.is_finite()
            && self.fov_y_degrees.is_finite()
            && self.near.is_finite()
            && self.far.is_finite();
        if !finite {
            return Err(Error::InvalidParameter(
                "camera: a value is NaN or infinite".into(),
            ));
        }
        let forward = self.target - self.eye;
        if forward.length_squared() == 0.0 {
            return Err(Error::InvalidParameter(
                "camera: eye and target are the same point".into(),
            ));
        }
        if forward.cross(self.up).length_squared()
            <= 1e-24 * forward.length_squared() * self.up.length_squared()
        {
            return Err(Error::InvalidParameter(
                "camera: up is zero or parallel to the view direction".into(),
            ));
        }
        if let Some(h) = self.ortho_height {
            if !(h.is_finite() && h > 0.0) {
                return Err(Error::InvalidParameter(format!(
                    "camera: orthographic height {h} must be > 0"
                )));
            }
        }
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err(Error::InvalidParameter(format!(
                "camera: fov-y {} is outside (0, 180) degrees",
                self.fov_y_degrees
            )));
        }
        if !(self.near > 0.0 && self.far > self.near) {
            return Err(Error::InvalidParameter(format!(
                "camera: need 0 < near < far, got near {} far {}",
                self.near, self.far
            )));
        }
        Ok(())
    }

    /// World → view: glam's right-handed look-at (the eye looks down −Z).
    #[must_use]
    pub fn view(&self) -> DMat4 {
        DMat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// View → Vulkan clip space for a viewport of `aspect` = width / height.
    ///
    /// This is glam's `perspective_rh` (depth 0 at `near`, 1 at `far`) with the
    /// Y row negated, because Vulkan's framebuffer Y points down; or, with
    /// [`Camera::ortho_height`], the orthographic projection of the same box.
    #[must_use]
    pub fn projection(&self, aspect: f64) -> DMat4 {
        if let Some(height) = self.ortho_height {
            let (sx, sy) = (2.0 / (height * aspect), 2.0 / height);
            let range = 1.0 / (self.near - self.far);
            return DMat4::from_cols_array(&[
                sx,
                0.0,
                0.0,
                0.0, // column 0
                0.0,
                -sy,
                0.0,
                0.0, // column 1: −sy flips Y for Vulkan
                0.0,
                0.0,
                range,
                0.0, // column 2
                0.0,
                0.0,
                range * self.near,
                1.0, // column 3
            ]);
        }
        let f = 1.0 / (self.fov_y_degrees.to_radians() * 0.5).tan();
        let range = self.far / (self.near - self.far);
        DMat4::from_cols_array(&[
            f / aspect,
            0.0,
            0.0,
            0.0, // column 0
            0.0,
            -f,
            0.0,
            0.0, // column 1: −f flips Y for Vulkan
            0.0,
            0.0,
            range,
            -1.0, // column 2
            0.0,
            0.0,
            range * self.near,
            0.0, // column 3
        ])
    }
}

/// The model transform: scale, then rotate about X, then Y, then Z (fixed
/// axes), then translate: `M = T · Rz · Ry · Rx · S`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelTransform {
    /// Per-axis scale (may be non-uniform; a negative factor mirrors).
    pub scale: DVec3,
    /// Rotations about X, Y and Z, in degrees.
    pub rotate_degrees: DVec3,
    /// Translation in world space.
    pub translate: DVec3,
}

impl Default for ModelTransform {
    fn default() -> Self {
        ModelTransform {
            scale: DVec3::ONE,
            rotate_degrees: DVec3::ZERO,
            translate: DVec3::ZERO,
        }
    }
}

impl ModelTransform {
    /// Rejects NaN and singular (zero-scale) transforms.
    pub fn validate(&self) -> Result<()> {
        if !(self.scale.is_finite()
            && self.rotate_degrees.is_finite()
            && self.translate.is_finite())
        {
            return Err(Error::InvalidParameter(
                "model transform: a value is NaN or infinite".into(),
            ));
        }
        if self.scale.x == 0.0 || self.scale.y == 0.0 || self.scale.z == 0.0 {
            return Err(Error::InvalidParameter(format!(
                "model transform: scale {:?} has a zero factor, which flattens the model and has no normal matrix",
                self.scale.to_array()
            )));
        }
        Ok(())
    }

    /// Model → world.
    #[must_use]
    pub fn matrix(&self) -> DMat4 {
        let r = self.rotate_degrees * (std::f64::consts::PI / 180.0);
        DMat4::from_translation(self.translate)
            * DMat4::from_rotation_z(r.z)
            * DMat4::from_rotation_y(r.y)
            * DMat4::from_rotation_x(r.x)
            * DMat4::from_scale(self.scale)
    }
}

/// The inverse transpose of the upper 3×3 of `modelview`, in a `mat4` with a
/// zero translation, as the lecture's `normalMat * vec4(inputNormal, 0.0)` reads it.
///
/// Only its directions matter, since the shaders normalise what it makes. It
/// is the cofactor matrix cof(M) = det(M)·M⁻ᵀ (columns b×c, c×a, a×b of
/// M = (a, b, c)) times 1/det — glam's `inverse().transpose()` bit for bit —
/// wherever that keeps its entries well inside f32 (2⁻⁶⁰..2⁶⁰). Where 1/det
/// would leave that range (a near-singular M, e.g. a scale of 10⁻¹³ on every
/// axis, or one exactly singular) it is cof(M)·sign(det), scaled by a power
/// of two to a largest entry near 1: the same directions (Filament's
/// `getTransformForNormals`), with no division to overflow.
///
/// A mirror (negative determinant) needs no special case: the inverse transpose
/// of a reflection is the same reflection, so the normal mirrors with the surface.
#[must_use]
pub fn normal_matrix(modelview: DMat4) -> DMat4 {
    let m = DMat3::from_mat4(modelview);
    let cofactor = DMat3::from_cols(
        m.y_axis.cross(m.z_axis),
        m.z_axis.cross(m.x_axis),
        m.x_axis.cross(m.y_axis),
    );
    let det = m.z_axis.dot(cofactor.z_axis);
    let largest = |a: &DMat3| a.to_cols_array().iter().fold(0.0f64, |l, x| l.max(x.abs()));
    let inverse_transpose = cofactor * det.recip();
    let l = largest(&inverse_transpose);
    if l.is_finite() && (2f64.powi(-60)..=2f64.powi(60)).contains(&l) {
        return DMat4::from_mat3(inverse_transpose);
    }
    let c = largest(&cofactor);
    if !(c > 0.0 && c.is_finite()) {
        // Rank ≤ 1: no direction is defined; zero normals light nothing.
        return DMat4::from_mat3(DMat3::ZERO);
    }
    let sign = if det < 0.0 { -1.0 } else { 1.0 };
    DMat4::from_mat3(cofactor * (sign * 2f64.powi(-(c.log2().round() as i32))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_is_vulkan_clip_space_with_y_down() {
        let camera = Camera::default();
        let p = camera.projection(2.0);
        let clip = |v: DVec3| {
            let c = p * v.extend(1.0);
            c.truncate() / c.w
        };
        // On the near and far planes depth is 0 and 1.
        assert!((clip(DVec3::new(0.0, 0.0, -camera.near)).z).abs() < 1e-12);
        assert!((clip(DVec3::new(0.0, 0.0, -camera.far)).z - 1.0).abs() < 1e-12);
        // A point above the axis lands in the upper half: negative y in Vulkan.
        assert!(clip(DVec3::new(0.0, 1.0, -5.0)).y < 0.0);
        assert!(clip(DVec3::new(1.0, 0.0, -5.0)).x > 0.0);
        // The top of the field of view is y = −1; the aspect widens x.
        let top = (camera.fov_y_degrees.to_radians() / 2.0).tan() * 5.0;
        assert!((clip(DVec3::new(0.0, top, -5.0)).y + 1.0).abs() < 1e-12);
        assert!((clip(DVec3::new(2.0 * top, 0.0, -5.0)).x - 1.0).abs() < 1e-12);
    }

    #[test]
    fn normal_matrix_keeps_normals_perpendicular() {
        let model = ModelTransform {
            scale: DVec3::new(1.0, 3.0, -0.5),
            rotate_degrees: DVec3::new(0.0, 30.0, 0.0),
            translate: DVec3::new(1.0, 2.0, 3.0),
        };
        let modelview = Camera::default().view() * model.matrix();
        let n = normal_matrix(modelview);
        // A plane through the origin with normal (1, 1, 1) contains these tangents.
        let normal = DVec3::ONE.normalize();
        for tangent in [DVec3::new(1.0, -1.0, 0.0), DVec3::new(0.0, 1.0, -1.0)] {
            let t = modelview.transform_vector3(tangent);
            assert!(n.transform_vector3(normal).dot(t).abs() < 1e-12);
            // The plain modelview does not keep it perpendicular.
            assert!(
                modelview
                    .transform_vector3(normal)
                    .normalize()
                    .dot(t.normalize())
                    .abs()
                    > 0.1
            );
        }
    }

    #[test]
    fn bad_cameras_and_transforms_are_rejected() {
        let bad = [
            Camera {
                eye: DVec3::ZERO,
                ..Camera::default()
            },
            Camera {
                up: DVec3::Z,
                ..Camera::default()
            },
            Camera {
                fov_y_degrees: 180.0,
                ..Camera::default()
            },
            Camera {
                near: 0.0,
                ..Camera::default()
            },
            Camera {
                far: 0.05,
                ..Camera::default()
            },
            Camera {
                eye: DVec3::new(f64::NAN, 0.0, 3.0),
                ..Camera::default()
            },
        ];
        for camera in bad {
            assert!(camera.validate().is_err(), "{camera:?}");
        }
        assert!(Camera::default().validate().is_ok());
        assert!(ModelTransform {
            scale: DVec3::new(1.0, 0.0, 1.0),
            ..Default::default()
        }
        .validate()
        .is_err());
        assert!(ModelTransform {
            rotate_degrees: DVec3::new(0.0, f64::INFINITY, 0.0),
            ..Default::default()
        }
        .validate()
        .is_err());
    }
}
