//! The Rust twin of `glsl/`: the lecture's shaders, line by line, in f64.
//!
//! Same names as the GLSL (`normalInterp` → `normal_interp`, …), same clamps
//! (`max(…, 0.0)`), same order of operations, so a reader can hold
//! [`fragment::lecture_frag`] beside `glsl/lecture.frag` and see one program.
//!
//! The reference reads the uniforms **as the GPU reads them**: the f32 values
//! of the uploaded block, widened to f64 ([`Uniforms::from_block`]). Any
//! difference from the GPU is then the shader arithmetic alone, which is what
//! the cross-check's tolerance bounds.
//!
//! Two GLSL behaviours are written out instead of borrowed from Rust, because
//! Rust differs: `pow(0, y)` is 0 for the y > 0 the parameters allow (Rust's
//! `powf` agrees there; y ≤ 0 is rejected by [`crate::lecture::lighting::Lighting::validate`]),
//! and `normalize` of a zero vector is NaN in both, which the meshes never produce.

pub mod fragment;
pub mod interval;
pub mod lod;
pub mod model;
pub mod raster;
pub mod texture;
pub mod vertex;

use glam::{DMat4, DVec3};

use crate::shader_interface::lecture_block::{LectureBlock, Mode};

/// The `Lecture` block as f64, exactly the f32 values the GPU reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniforms {
    /// `projection`.
    pub projection: DMat4,
    /// `modelview`.
    pub modelview: DMat4,
    /// `normalMat`.
    pub normal_mat: DMat4,
    /// `lightPos`.
    pub light_pos: DVec3,
    /// `lightPower`.
    pub light_power: f64,
    /// `lightColor`.
    pub light_color: DVec3,
    /// `shininess`.
    pub shininess: f64,
    /// `ambientColor`.
    pub ambient_color: DVec3,
    /// `screenGamma`.
    pub screen_gamma: f64,
    /// `diffuseColor`.
    pub diffuse_color: DVec3,
    /// `mode` (1 Blinn–Phong, 2 Phong).
    pub mode: i32,
    /// `specColor`.
    pub spec_color: DVec3,
}

impl Uniforms {
    /// Widens the uploaded f32 block to f64 without changing a value.
    #[must_use]
    pub fn from_block(b: &LectureBlock) -> Self {
        let v3 = |a: [f32; 3]| DVec3::new(a[0].into(), a[1].into(), a[2].into());
        let m4 = |a: [f32; 16]| DMat4::from_cols_array(&a.map(f64::from));
        Uniforms {
            projection: m4(b.projection),
            modelview: m4(b.modelview),
            normal_mat: m4(b.normal_mat),
            light_pos: v3(b.light_pos),
            light_power: b.light_power.into(),
            light_color: v3(b.light_color),
            shininess: b.shininess.into(),
            ambient_color: v3(b.ambient_color),
            screen_gamma: b.screen_gamma.into(),
            diffuse_color: v3(b.diffuse_color),
            mode: b.mode,
            spec_color: v3([b.spec_color[0], b.spec_color[1], b.spec_color[2]]),
        }
    }

    /// The exponent `pow` is raised to in this mode (the Blinn-equivalent
    /// exponent `n` of the tolerance is [`Uniforms::blinn_exponent`]).
    #[must_use]
    pub fn mode(&self) -> Mode {
        if self.mode == 2 {
            Mode::Phong
        } else {
            Mode::BlinnPhong
        }
    }

    /// `n` in the cross-check tolerance: the Blinn exponent, or 4 × the
    /// Phong exponent (the slide's `shininess/4` makes both equal `shininess`).
    #[must_use]
    pub fn blinn_exponent(&self) -> f64 {
        self.shininess
    }
}
