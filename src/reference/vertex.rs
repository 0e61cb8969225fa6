//! Twin of `glsl/lecture.vert`.

use glam::{DVec3, DVec4};

use super::Uniforms;

/// What the vertex shader hands to the rasterizer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexOut {
    /// `gl_Position`, in Vulkan clip space.
    pub gl_position: DVec4,
    /// `normalInterp`: the view-space normal, not normalised.
    pub normal_interp: DVec3,
    /// `vertPos`: the view-space position.
    pub vert_pos: DVec3,
}

/// `void main()` of `lecture.vert`.
#[must_use]
pub fn lecture_vert(input_position: DVec3, input_normal: DVec3, u: &Uniforms) -> VertexOut {
    let gl_position = u.projection * u.modelview * input_position.extend(1.0);
    let vert_pos4 = u.modelview * input_position.extend(1.0);
    let vert_pos = vert_pos4.truncate() / vert_pos4.w;
    let normal_interp = (u.normal_mat * input_normal.extend(0.0)).truncate();
    VertexOut {
        gl_position,
        normal_interp,
        vert_pos,
    }
}
