//! The `SHADING` specialization constant of `glsl/model.{vert,frag}`.

/// Where lighting is evaluated, as the lecture's "Normals interpolation" slide defines it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Shading {
    /// Once per triangle, with the face normal.
    Flat,
    /// Once per vertex; colours interpolated.
    Gouraud,
    /// Once per fragment; normals interpolated.
    Phong,
}

impl Shading {
    /// The `SHADING` specialization constant.
    #[must_use]
    pub fn constant(self) -> i32 {
        match self {
            Shading::Flat => 0,
            Shading::Gouraud => 1,
            Shading::Phong => 2,
        }
    }
}
