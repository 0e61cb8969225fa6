//! The std140 uniform blocks the full model's shaders read
//! ([`crate::shader_interface::model_blocks`]), made from the model.
//!
//! The parameters of [`crate::model::params`] are turned into view space in
//! f64 and rounded to f32 once, here; the GPU and the reference
//! ([`crate::reference::model`]) then read the very same values.

use glam::{DMat4, DVec3, DVec4};

use crate::error::{Error, Result};
use crate::lecture::lighting::Mode;
use crate::model::params::{Light, LightSpace, Material, Transfer, MAX_LIGHTS, VIEW_DISTANCE_MAX};
// Declared in the shader interface; the model makes them (below), and its
// users name them here.
pub use crate::shader_interface::model_blocks::{
    FrameBlock, LightBlock, ObjectBlock, UniformBlock, ALL_LIGHTS,
};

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
        let spot_flag = if light.kind().cone() { 1.0 } else { 0.0 };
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
            let directional = !block.kind().positional();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::LightKind;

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
