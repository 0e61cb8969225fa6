//! The lecture's lighting parameters and the `Lecture` uniform block that
//! carries them to the shaders.
//!
//! On the slide these are `const`s in the fragment shader; here they are
//! parameters whose [`Default`] is exactly the slide's values. Colours are
//! linear (the shader gamma-encodes at the end), the light is in **view
//! space**, fixed to the camera as on the slide.

use glam::{DMat4, DVec3};

use crate::error::{Error, Result};
// The block is declared in the shader interface; the lecture makes it from
// its parameters (`LectureBlock::new`, below).
pub use crate::shader_interface::lecture_block::{LectureBlock, Mode};

/// The lecture's constants, as parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// `lightPos`, in view space.
    pub light_pos: DVec3,
    /// `lightColor`.
    pub light_color: DVec3,
    /// `lightPower`, divided by the squared distance to the light.
    pub light_power: f64,
    /// `ambientColor`.
    pub ambient_color: DVec3,
    /// `diffuseColor`.
    pub diffuse_color: DVec3,
    /// `specColor`.
    pub spec_color: DVec3,
    /// `shininess` (> 0).
    pub shininess: f64,
    /// `screenGamma` (> 0): the output is `pow(colorLinear, 1 / screenGamma)`.
    pub screen_gamma: f64,
    /// `mode`.
    pub mode: Mode,
}

impl Default for Lighting {
    /// The slide's values.
    fn default() -> Self {
        Lighting {
            light_pos: DVec3::new(1.0, 1.0, 1.0),
            light_color: DVec3::new(1.0, 1.0, 1.0),
            light_power: 40.0,
            ambient_color: DVec3::new(0.1, 0.0, 0.0),
            diffuse_color: DVec3::new(0.5, 0.0, 0.0),
            spec_color: DVec3::new(1.0, 1.0, 1.0),
            shininess: 16.0,
            screen_gamma: 2.2,
            mode: Mode::BlinnPhong,
        }
    }
}

impl Lighting {
    /// Rejects values for which the shader's arithmetic is undefined.
    ///
    /// `shininess > 0` keeps `pow(0, shininess)` defined (GLSL.std.450 Pow is
    /// poison for x = 0, y ≤ 0); non-negative colours and power keep
    /// `colorLinear ≥ 0`, so the gamma `pow` never sees a negative base.
    pub fn validate(&self) -> Result<()> {
        let vectors = [
            ("light position", self.light_pos),
            ("light colour", self.light_color),
            ("ambient colour", self.ambient_color),
            ("diffuse colour", self.diffuse_color),
            ("specular colour", self.spec_color),
        ];
        for (name, v) in vectors {
            if !v.is_finite() {
                return Err(Error::InvalidParameter(format!(
                    "{name} {:?} is not finite",
                    v.to_array()
                )));
            }
        }
        for (name, v) in &vectors[1..] {
            if v.min_element() < 0.0 {
                return Err(Error::InvalidParameter(format!(
                    "{name} {:?} is negative",
                    v.to_array()
                )));
            }
        }
        let positive = [("shininess", self.shininess), ("gamma", self.screen_gamma)];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter(format!(
                    "{name} {v} must be finite and > 0"
                )));
            }
        }
        if !(self.light_power.is_finite() && self.light_power >= 0.0) {
            return Err(Error::InvalidParameter(format!(
                "light power {} must be finite and >= 0",
                self.light_power
            )));
        }
        Ok(())
    }
}

/// The matrices and lighting of one draw, in f64: what both the GPU (after
/// [`LectureBlock::new`]) and the Rust reference read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LectureUniforms {
    /// View → clip.
    pub projection: DMat4,
    /// Model → view.
    pub modelview: DMat4,
    /// Inverse transpose of the modelview's upper 3×3 ([`crate::transform::normal_matrix`]).
    pub normal_mat: DMat4,
    /// The lighting parameters.
    pub lighting: Lighting,
}

impl LectureBlock {
    /// Rounds the f64 uniforms to the f32 the shader reads.
    #[must_use]
    pub fn new(u: &LectureUniforms) -> Self {
        let l = &u.lighting;
        LectureBlock {
            projection: u.projection.as_mat4().to_cols_array(),
            modelview: u.modelview.as_mat4().to_cols_array(),
            normal_mat: u.normal_mat.as_mat4().to_cols_array(),
            light_pos: l.light_pos.as_vec3().to_array(),
            light_power: l.light_power as f32,
            light_color: l.light_color.as_vec3().to_array(),
            shininess: l.shininess as f32,
            ambient_color: l.ambient_color.as_vec3().to_array(),
            screen_gamma: l.screen_gamma as f32,
            diffuse_color: l.diffuse_color.as_vec3().to_array(),
            mode: l.mode.shader_value(),
            spec_color: l.spec_color.as_vec3().extend(0.0).to_array(),
        }
    }
}
