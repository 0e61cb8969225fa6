//! The `Lecture` uniform block of `glsl/lecture.{vert,frag}` and its `mode`:
//! what the lecture program uploads ([`crate::lecture::lighting`] makes the
//! block from the slide's parameters) and the Rust twin reads
//! ([`crate::reference::Uniforms::from_block`]).

/// Which specular term the fragment shader uses (the lecture's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Mode {
    /// `mode = 1`: `pow(max(dot(halfDir, normal), 0), shininess)`.
    BlinnPhong,
    /// `mode = 2`: `pow(max(dot(reflectDir, viewDir), 0), shininess / 4)`.
    Phong,
}

impl Mode {
    /// The integer the shader compares against.
    #[must_use]
    pub fn shader_value(self) -> i32 {
        match self {
            Mode::BlinnPhong => 1,
            Mode::Phong => 2,
        }
    }

    /// The exponent applied to `specAngle` (the lecture's `shininess` or `shininess/4`).
    #[must_use]
    pub fn exponent(self, shininess: f64) -> f64 {
        match self {
            Mode::BlinnPhong => shininess,
            Mode::Phong => shininess / 4.0,
        }
    }
}

/// The `Lecture` uniform block exactly as std140 lays it out in
/// `glsl/lecture.{vert,frag}`: each `vec3` starts on 16 bytes and the scalar
/// after it fills its fourth slot. 272 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LectureBlock {
    /// `mat4 projection`.
    pub projection: [f32; 16],
    /// `mat4 modelview`.
    pub modelview: [f32; 16],
    /// `mat4 normalMat`.
    pub normal_mat: [f32; 16],
    /// `vec3 lightPos`.
    pub light_pos: [f32; 3],
    /// `float lightPower`.
    pub light_power: f32,
    /// `vec3 lightColor`.
    pub light_color: [f32; 3],
    /// `float shininess`.
    pub shininess: f32,
    /// `vec3 ambientColor`.
    pub ambient_color: [f32; 3],
    /// `float screenGamma`.
    pub screen_gamma: f32,
    /// `vec3 diffuseColor`.
    pub diffuse_color: [f32; 3],
    /// `int mode`.
    pub mode: i32,
    /// `vec3 specColor`, padded to the block's 16-byte size.
    pub spec_color: [f32; 4],
}

const _: () = assert!(std::mem::size_of::<LectureBlock>() == 272);

impl LectureBlock {
    /// The block's bytes, as copied into the uniform buffer.
    #[must_use]
    pub fn as_bytes(&self) -> &[u8] {
        // SAFETY: `LectureBlock` is `repr(C)`, made only of f32/i32 with no
        // padding (checked by the size assertion above), so every byte is initialised.
        unsafe {
            std::slice::from_raw_parts(
                (self as *const Self).cast::<u8>(),
                std::mem::size_of::<Self>(),
            )
        }
    }
}
