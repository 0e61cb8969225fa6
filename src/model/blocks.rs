//! The std140 uniform blocks the full model's shaders read: the `Object`
//! block of one draw, the `Frame` block of lights, as
//! `glsl/model_lighting.glsl` declares them, field for field.
//!
//! The parameters of [`crate::model::params`] are turned into view space in
//! f64 and rounded to f32 once, here; the GPU and the reference
//! ([`crate::reference::model`]) then read the very same values.

use glam::{DMat4, DVec3, DVec4};

use crate::error::{Error, Result};
use crate::lecture::lighting::Mode;
use crate::model::params::{
    Light, LightKind, LightSpace, Material, Transfer, MAX_LIGHTS, VIEW_DISTANCE_MAX,
};

/// One light as the shader reads it (std140, 8 × vec4 = 128 bytes), in view space.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightBlock {
    /// `position`: view space, w = 0 directional.
    pub position: [f32; 4],
    /// `ambient.rgb`.
    pub ambient: [f32; 4],
    /// `diffuse.rgb`.
    pub diffuse: [f32; 4],
    /// `specular.rgb`.
    pub specular: [f32; 4],
    /// `attenuation`: constant, linear, quadratic, power.
    pub attenuation: [f32; 4],
    /// `spotDirection`: unit view-space direction, w = cos(cutoff).
    pub spot_direction: [f32; 4],
    /// `spotParams`: x = exponent, y = 1 for a spot light.
    pub spot_params: [f32; 4],
    /// `halfDir`: with an infinite viewer, a directional light's constant
    /// half vector normalize(L + (0, 0, 1)), from f64; zero otherwise.
    pub half_dir: [f32; 4],
}

/// The `Frame` block of `glsl/model_lighting.glsl` (binding 1).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameBlock {
    /// `counts`: x = light count, y = transfer code, z = 1 for an
    /// orthographic camera, w = 1 for an infinite viewer.
    pub counts: [i32; 4],
    /// `screen`: x = gamma.
    pub screen: [f32; 4],
    /// `lights`.
    pub lights: [LightBlock; MAX_LIGHTS],
}

/// The `Object` block of `glsl/model_lighting.glsl` (binding 0, one per draw).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectBlock {
    /// `projection`.
    pub projection: [f32; 16],
    /// `modelview`.
    pub modelview: [f32; 16],
    /// `normalMat`.
    pub normal_mat: [f32; 16],
    /// `ambientColor.rgb` (k_a).
    pub ambient_color: [f32; 4],
    /// `diffuseColor.rgb` (k_d).
    pub diffuse_color: [f32; 4],
    /// `specColor.rgb` (k_s), w = shininess.
    pub spec_color: [f32; 4],
    /// `emissionColor.rgb` (k_e).
    pub emission_color: [f32; 4],
    /// `flags`: x = mode (1 Blinn–Phong, 2 Phong), y = two-sided, z = draw
    /// index, w = how many entries of `light_list` light this object, or
    /// [`ALL_LIGHTS`] for every light of the frame in order.
    pub flags: [i32; 4],
    /// `lightList`: the indices of the lights that can move one of this
    /// object's codes, ascending, four per ivec4
    /// ([`crate::model::scene::ModelScene::object_lights`]).
    pub light_list: [[i32; 4]; MAX_LIGHTS / 4],
}

const _: () = assert!(std::mem::size_of::<LightBlock>() == 128);
const _: () = assert!(std::mem::size_of::<FrameBlock>() == 32 + 128 * MAX_LIGHTS);
const _: () = assert!(std::mem::size_of::<ObjectBlock>() == 272 + 16 * MAX_LIGHTS / 4);

fn v4(v: DVec3, w: f64) -> [f32; 4] {
    v.extend(w).as_vec4().to_array()
}

impl LightBlock {
    /// The light in view space, rounded to f32 once.
    #[must_use]
    pub fn new(light: &Light, view: DMat4) -> Self {
        let (position, direction) = match light.space {
            LightSpace::View => (light.position, light.spot_direction),
            LightSpace::World => (
                view * light.position,
                view.transform_vector3(light.spot_direction),
            ),
        };
        let direction = direction.normalize_or_zero();
        let spot_flag = match light.kind() {
            LightKind::Spot { .. } | LightKind::DirectionalSpot => 1.0,
            LightKind::Directional | LightKind::Point { .. } => 0.0,
        };
        LightBlock {
            position: position.as_vec4().to_array(),
            ambient: v4(light.ambient, 0.0),
            diffuse: v4(light.diffuse, 0.0),
            specular: v4(light.specular, 0.0),
            attenuation: light.attenuation.extend(light.power).as_vec4().to_array(),
            spot_direction: v4(direction, light.spot_cutoff_degrees.to_radians().cos()),
            spot_params: [light.spot_exponent as f32, spot_flag, 0.0, 0.0],
            half_dir: [0.0; 4],
        }
    }

    /// The light's kind as the generic `shade()` reads it from this block:
    /// `position.w` 0 is directional, a non-zero `spotParams.y` a cone, a
    /// non-zero linear or quadratic `attenuation` factor attenuated. On the
    /// f32 values: what the specialized pipelines' masks must agree with
    /// (the reference reads its widened twin so,
    /// [`crate::reference::model::LightU::kind`]).
    #[must_use]
    pub fn kind(&self) -> LightKind {
        LightKind::new(
            self.position[3] == 0.0,
            self.spot_params[1] != 0.0,
            self.attenuation[1] != 0.0 || self.attenuation[2] != 0.0,
        )
    }
}

impl FrameBlock {
    /// The frame's lights (at most [`MAX_LIGHTS`]) and output transfer.
    pub fn new(
        lights: &[Light],
        view: DMat4,
        transfer: Transfer,
        orthographic: bool,
        infinite_viewer: bool,
    ) -> Result<Self> {
        if lights.len() > MAX_LIGHTS {
            return Err(Error::InvalidParameter(format!(
                "{} lights; at most {MAX_LIGHTS} are supported",
                lights.len()
            )));
        }
        let mut blocks = [LightBlock::default(); MAX_LIGHTS];
        for (i, (block, light)) in blocks.iter_mut().zip(lights).enumerate() {
            *block = LightBlock::new(light, view);
            let position = DVec4::from_array(block.position.map(f64::from));
            let distance = position.abs().max_element();
            if distance.is_nan() || distance > VIEW_DISTANCE_MAX {
                return Err(Error::InvalidParameter(format!(
                    "light {}: its view-space position {:?} lies beyond {VIEW_DISTANCE_MAX:e} from the camera (f32 lighting needs d² to fit)",
                    i + 1,
                    position.to_array()
                )));
            }
            let directional = match block.kind() {
                LightKind::Directional | LightKind::DirectionalSpot => true,
                LightKind::Point { .. } | LightKind::Spot { .. } => false,
            };
            if infinite_viewer && directional {
                // Once per light, in f64: the lecture's "H computed once".
                let l = DVec3::new(
                    block.position[0].into(),
                    block.position[1].into(),
                    block.position[2].into(),
                )
                .normalize();
                block.half_dir = v4((l + DVec3::Z).normalize(), 0.0);
            }
        }
        let gamma = if let Transfer::Gamma(g) = transfer {
            g
        } else {
            1.0
        };
        Ok(FrameBlock {
            counts: [
                lights.len() as i32,
                transfer.shader_code(),
                i32::from(orthographic),
                i32::from(infinite_viewer),
            ],
            screen: [gamma as f32, 0.0, 0.0, 0.0],
            lights: blocks,
        })
    }
}

impl ObjectBlock {
    /// One draw's matrices and material, rounded to f32 once.
    #[must_use]
    pub fn new(
        projection: DMat4,
        modelview: DMat4,
        normal_mat: DMat4,
        material: &Material,
        mode: Mode,
        two_sided: bool,
        draw_index: u32,
    ) -> Self {
        ObjectBlock {
            projection: projection.as_mat4().to_cols_array(),
            modelview: modelview.as_mat4().to_cols_array(),
            normal_mat: normal_mat.as_mat4().to_cols_array(),
            ambient_color: v4(material.ambient, 0.0),
            diffuse_color: v4(material.diffuse, 0.0),
            spec_color: v4(material.specular, material.shininess),
            emission_color: v4(material.emission, 0.0),
            flags: [
                mode.shader_value(),
                i32::from(two_sided),
                draw_index as i32,
                ALL_LIGHTS,
            ],
            light_list: [[0; 4]; MAX_LIGHTS / 4],
        }
    }
}

/// `flags.w` when every light of the frame lights the object, in order.
pub const ALL_LIGHTS: i32 = -1;

/// A uniform block whose bytes can be copied as they are.
///
/// # Safety
///
/// Implement only for `repr(C)` types made of 4-byte fields with no padding
/// (their sizes are asserted above), so that every byte is initialised.
pub unsafe trait UniformBlock: Copy {
    /// The block's bytes, as copied into a uniform buffer.
    fn as_bytes(&self) -> &[u8] {
        // SAFETY: guaranteed by the trait's contract.
        unsafe {
            std::slice::from_raw_parts(
                (self as *const Self).cast::<u8>(),
                std::mem::size_of::<Self>(),
            )
        }
    }
}

// SAFETY: repr(C), 4-byte fields only, sizes asserted.
unsafe impl UniformBlock for FrameBlock {}
// SAFETY: repr(C), 4-byte fields only, sizes asserted.
unsafe impl UniformBlock for ObjectBlock {}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kind is derived, not stored: packing keeps it, in either space.
    #[test]
    fn a_light_block_has_its_lights_kind() {
        let point = Light::lecture();
        let unattenuated = Light {
            attenuation: DVec3::X,
            ..point
        };
        let spot = Light {
            spot_cutoff_degrees: 30.0,
            ..point
        };
        let directional = Light {
            position: DVec4::new(0.0, 0.0, 1.0, 0.0),
            ..point
        };
        let view = DMat4::look_at_rh(DVec3::new(1.0, 2.0, 3.0), DVec3::ZERO, DVec3::Y);
        for (light, kind, spot_flag) in [
            (point, LightKind::Point { attenuated: true }, 0.0),
            (unattenuated, LightKind::Point { attenuated: false }, 0.0),
            (spot, LightKind::Spot { attenuated: true }, 1.0),
            (
                Light {
                    attenuation: DVec3::X,
                    ..spot
                },
                LightKind::Spot { attenuated: false },
                1.0,
            ),
            (directional, LightKind::Directional, 0.0),
            (
                Light {
                    spot_cutoff_degrees: 30.0,
                    ..directional
                },
                LightKind::DirectionalSpot,
                1.0,
            ),
        ] {
            assert_eq!(light.kind(), kind);
            for space in [LightSpace::View, LightSpace::World] {
                let block = LightBlock::new(&Light { space, ..light }, view);
                assert_eq!(block.kind(), kind, "{space:?}");
                assert_eq!(block.spot_params[1], spot_flag);
            }
        }
    }
}
