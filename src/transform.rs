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
//!   non-uniform scale the modelview itself does not keep it so.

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
    /// Vertical field of view in degrees.
    pub fov_y_degrees: f64,
    /// Near clip distance (> 0).
    pub near: f64,
    /// Far clip distance (> near).
    pub far: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: DVec3::new(0.0, 0.0, 3.0),
            target: DVec3::ZERO,
            up: DVec3::Y,
            fov_y_degrees: 45.0,
            near: 0.1,
            far: 100.0,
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
    /// Y row negated, because Vulkan's framebuffer Y points down.
    #[must_use]
    pub fn projection(&self, aspect: f64) -> DMat4 {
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

/// The model transform: scale, then rotate about Y, then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelTransform {
    /// Per-axis scale (may be non-uniform; a negative factor mirrors).
    pub scale: DVec3,
    /// Rotation about the model's Y axis, in degrees.
    pub rotate_y_degrees: f64,
    /// Translation in world space.
    pub translate: DVec3,
}

impl Default for ModelTransform {
    fn default() -> Self {
        ModelTransform {
            scale: DVec3::ONE,
            rotate_y_degrees: 0.0,
            translate: DVec3::ZERO,
        }
    }
}

impl ModelTransform {
    /// Rejects NaN and singular (zero-scale) transforms.
    pub fn validate(&self) -> Result<()> {
        if !(self.scale.is_finite()
            && self.rotate_y_degrees.is_finite()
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
        DMat4::from_translation(self.translate)
            * DMat4::from_rotation_y(self.rotate_y_degrees.to_radians())
            * DMat4::from_scale(self.scale)
    }
}

/// The inverse transpose of the upper 3×3 of `modelview`, in a `mat4` with a
/// zero translation, as the lecture's `normalMat * vec4(inputNormal, 0.0)` reads it.
///
/// A mirror (negative determinant) needs no special case: the inverse transpose
/// of a reflection is the same reflection, so the normal mirrors with the surface.
#[must_use]
pub fn normal_matrix(modelview: DMat4) -> DMat4 {
    let upper = DMat3::from_mat4(modelview);
    DMat4::from_mat3(upper.inverse().transpose())
}
