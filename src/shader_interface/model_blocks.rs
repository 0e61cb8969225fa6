//! The std140 uniform blocks of the full model's shaders: the `Object`
//! block of one draw and the `Frame` block of lights, as
//! `glsl/model_lighting.glsl` declares them, field for field.
//! [`crate::model::blocks`] makes them from the model's parameters; the
//! reference ([`crate::reference::model`]) reads the very same values.

use crate::shader_interface::light_kind::LightKind;

/// How many lights one scene may have (the `lights` array in `glsl/model_lighting.glsl`).
pub const MAX_LIGHTS: usize = 32;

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

impl LightBlock {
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
