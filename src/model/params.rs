//! The lecture's whole reflection model, as data: many lights, materials,
//! three shading interpolations, and the output transfer.
//!
//! For each light j (all vectors in view space, N the unit normal, V the unit
//! direction to the viewer, L the unit direction to the light):
//!
//! ```text
//! colorLinear = k_e + Σⱼ ( k_a·I_aʲ
//!                        + attʲ·spotʲ·( k_d·I_dʲ·max(0, N·L)
//!                                     + k_s·I_sʲ·max(0, N·H)^s ) )     Blinn–Phong, H = norm(L + V)
//!                                                 max(0, R·V)^(s/4)    Phong, R = reflect(−L, N)
//! ```
//!
//! - The specular term exists only where `N·L > 0`, as in the lecture's
//!   `if (lambertian > 0.0)`.
//! - `attʲ = power / (c + l·d + q·d²)`: the lecture's `lightPower / distance²`
//!   is power 40, (c, l, q) = (0, 0, 1); OpenGL's default is power 1, (1, 0, 0).
//!   Directional lights (w = 0) have `att = power`.
//! - `spotʲ` is OpenGL's: 0 outside the cutoff cone, `max(0, −L·D)^exponent` inside.
//! - The ambient term is **not** attenuated: the lecture adds `ambientColor`
//!   once, whatever the distance. (OpenGL's fixed function attenuates it too.)
//! - Light positions are homogeneous, as `glLightfv(GL_POSITION)`, and given in
//!   view space (fixed to the camera, as on the slide) or world space; both are
//!   turned into view space on the CPU in f64.
//! - Flat shading evaluates the model once per triangle, at its first
//!   (provoking) vertex, with the true face normal; Gouraud once per vertex
//!   with the vertex normal, interpolating the colours; Phong per fragment,
//!   interpolating the normals.
//!
//! [`crate::model::blocks`] rounds these into the std140 blocks the shaders
//! read, once, in view space.

use glam::{DVec3, DVec4};

use crate::error::{Error, Result};
// Declared in the shader interface (the GLSL and the twins read them too);
// the model's parameters are named with them here.
pub use crate::shader_interface::light_kind::LightKind;
pub use crate::shader_interface::model_blocks::MAX_LIGHTS;
pub use crate::shader_interface::shading::Shading;

/// The largest intensity, power, attenuation factor or material colour a
/// scene may give. With the attenuation divisor at least 10⁻⁴
/// (`ATTENUATION_DIVISOR_MIN`), one light's term is at most
/// 10⁹·10⁹·10⁹/10⁻⁴ = 10³¹, and 32 of them stay far below f32's 3.4·10³⁸:
/// the shader's sums never overflow, so no ∞ can meet a 0.
pub const INTENSITY_MAX: f64 = 1e9;

/// The largest shininess (and spot exponent): x^s for x ≤ 1 needs no more,
/// and the spec's pow error, 3 + 2·|s·log2 x| ULP, grows with s.
pub const SHININESS_MAX: f64 = 1e6;

/// How far from the camera (view space, per component) a light or an
/// object may lie: distances stay below 2·10¹⁵, so d² stays far inside f32
/// and `length()` never overflows.
pub const VIEW_DISTANCE_MAX: f64 = 1e15;

/// Checks that `value` is finite and within `0..=max`.
fn bounded(what: &str, name: &str, value: f64, max: f64) -> Result<()> {
    if value.is_finite() && (0.0..=max).contains(&value) {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "{what}: {name} {value} must be finite and within 0..={max:e}"
        )))
    }
}

/// Which coordinate frame a light's position is given in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightSpace {
    /// Fixed to the camera (the lecture's light).
    View,
    /// Fixed in the world.
    World,
}

/// One light, as OpenGL's `GL_LIGHTi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Homogeneous position: w = 1 a point light, w = 0 a directional light
    /// shining *from* direction xyz.
    pub position: DVec4,
    /// The frame `position` and `spot_direction` are in.
    pub space: LightSpace,
    /// `I_a`.
    pub ambient: DVec3,
    /// `I_d`.
    pub diffuse: DVec3,
    /// `I_s`.
    pub specular: DVec3,
    /// Numerator of the attenuation (the lecture's `lightPower`).
    pub power: f64,
    /// Constant, linear and quadratic attenuation factors.
    pub attenuation: DVec3,
    /// Direction the spot points, in the light's frame.
    pub spot_direction: DVec3,
    /// Half-angle of the cone in degrees, 0..=90, or 180 for no spot.
    pub spot_cutoff_degrees: f64,
    /// Spot falloff exponent (>= 0).
    pub spot_exponent: f64,
}

impl Light {
    /// The lecture's light: white, at view-space (1, 1, 1), `40 / distance²`.
    #[must_use]
    pub fn lecture() -> Self {
        Light {
            position: DVec4::new(1.0, 1.0, 1.0, 1.0),
            space: LightSpace::View,
            ambient: DVec3::ONE,
            diffuse: DVec3::ONE,
            specular: DVec3::ONE,
            power: 40.0,
            attenuation: DVec3::new(0.0, 0.0, 1.0),
            spot_direction: DVec3::NEG_Z,
            spot_cutoff_degrees: 180.0,
            spot_exponent: 0.0,
        }
    }

    /// Its kind: `position.w` 0 is directional (any other w positional,
    /// which [`Light::validate`] allows only as 1), a `spot_cutoff_degrees`
    /// other than 180 a cone, a non-zero linear or quadratic attenuation
    /// factor attenuated.
    #[must_use]
    pub fn kind(&self) -> LightKind {
        LightKind::new(
            self.position.w == 0.0,
            self.spot_cutoff_degrees != 180.0,
            self.attenuation.y != 0.0 || self.attenuation.z != 0.0,
        )
    }

    /// Rejects values for which the model is undefined; `what` names the light.
    pub fn validate(&self, what: &str) -> Result<()> {
        let bad = |reason: String| Err(Error::InvalidParameter(format!("{what}: {reason}")));
        if !(self.position.is_finite() && self.spot_direction.is_finite()) {
            return bad("position and spot direction must be finite".into());
        }
        if self.position.w != 0.0 && self.position.w != 1.0 {
            return bad(format!(
                "position w is {}, must be 1 (point) or 0 (directional)",
                self.position.w
            ));
        }
        let kind = self.kind();
        if !kind.positional() && self.position.truncate().length_squared() == 0.0 {
            return bad("a directional light needs a non-zero direction".into());
        }
        for (name, c) in [
            ("ambient", self.ambient),
            ("diffuse", self.diffuse),
            ("specular", self.specular),
        ] {
            if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > INTENSITY_MAX {
                return bad(format!(
                    "{name} {:?} must be finite and within 0..={INTENSITY_MAX:e}",
                    c.to_array()
                ));
            }
        }
        bounded(what, "power", self.power, INTENSITY_MAX)?;
        let a = self.attenuation;
        if !a.is_finite()
            || a.min_element() < 0.0
            || a.max_element() == 0.0
            || a.max_element() > INTENSITY_MAX
        {
            return bad(format!(
                "attenuation {:?} must be finite, within 0..={INTENSITY_MAX:e} and not all zero (it divides)",
                a.to_array()
            ));
        }
        let cutoff = self.spot_cutoff_degrees;
        if !(cutoff == 180.0 || (0.0..=90.0).contains(&cutoff)) {
            return bad(format!(
                "spot cutoff {cutoff} must be within 0..=90 degrees, or 180 for no spot"
            ));
        }
        if kind.cone() && self.spot_direction.length_squared() == 0.0 {
            return bad("a spot light needs a non-zero spot direction".into());
        }
        bounded(what, "spot exponent", self.spot_exponent, SHININESS_MAX)?;
        Ok(())
    }
}

/// A material, as `glMaterialfv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `k_a`.
    pub ambient: DVec3,
    /// `k_d`.
    pub diffuse: DVec3,
    /// `k_s`.
    pub specular: DVec3,
    /// `k_e`, added once.
    pub emission: DVec3,
    /// The exponent `s` (0..=[`SHININESS_MAX`]; 0 gives the specular colour
    /// wherever the surface is lit, `safePow`'s x⁰ = 1).
    pub shininess: f64,
    /// Index into [`crate::model::scene::ModelScene::textures`] of a diffuse
    /// texture that modulates `k_d` (`k_d × texel`), or none.
    pub texture: Option<usize>,
}

impl Material {
    /// The lecture's red material.
    #[must_use]
    pub fn lecture() -> Self {
        Material {
            ambient: DVec3::new(0.1, 0.0, 0.0),
            diffuse: DVec3::new(0.5, 0.0, 0.0),
            specular: DVec3::ONE,
            emission: DVec3::ZERO,
            shininess: 16.0,
            texture: None,
        }
    }

    /// Rejects negative, non-finite or huge colours and a shininess outside
    /// 0..=[`SHININESS_MAX`]; `what` names the material.
    pub fn validate(&self, what: &str) -> Result<()> {
        for (name, c) in [
            ("ambient", self.ambient),
            ("diffuse", self.diffuse),
            ("specular", self.specular),
            ("emission", self.emission),
        ] {
            if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > INTENSITY_MAX {
                return Err(Error::InvalidParameter(format!(
                    "{what}: {name} {:?} must be finite and within 0..={INTENSITY_MAX:e}",
                    c.to_array()
                )));
            }
        }
        bounded(what, "shininess", self.shininess, SHININESS_MAX)
    }
}

/// How the linear colour becomes the stored value.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Transfer {
    /// The lecture's `pow(c, 1/gamma)` in the shader, into UNORM.
    Gamma(f64),
    /// The exact piecewise sRGB curve in the shader, into UNORM.
    Srgb,
    /// No shader encoding; an `R8G8B8A8_SRGB` target encodes on store.
    SrgbTarget,
    /// No encoding at all (for float output).
    Linear,
}

impl Transfer {
    /// The code the fragment shader switches on (0: none, 1: gamma, 2: sRGB).
    #[must_use]
    pub fn shader_code(self) -> i32 {
        match self {
            Transfer::Gamma(_) => 1,
            Transfer::Srgb => 2,
            Transfer::SrgbTarget | Transfer::Linear => 0,
        }
    }

    /// What the 8-bit codes of an image with this transfer hold, for the
    /// PNG's colour chunks: the sRGB curve whether the shader or an `_SRGB`
    /// target applied it.
    #[must_use]
    pub fn png_colour(self) -> crate::output::PngColour {
        use crate::output::PngColour;
        match self {
            Transfer::Gamma(gamma) => PngColour::Gamma(gamma),
            Transfer::Srgb | Transfer::SrgbTarget => PngColour::Srgb,
            Transfer::Linear => PngColour::Linear,
        }
    }
}
