//! What a camera lets the renderer skip, decided on the CPU before any draw:
//! objects wholly outside the view frustum, and the back faces of closed
//! meshes seen from outside. Both programs use it (the lecture panels and the
//! full model); each skip changes no pixel.

use ash::vk;
use glam::{DMat3, DVec3};

use crate::mesh::Mesh;

/// Whether a view-space sphere may reach into the view frustum of
/// `projection` (Vulkan clip volume −w ≤ x, y ≤ w, 0 ≤ z ≤ w). The six planes
/// are sums of the projection's rows (Gribb and Hartmann); a sphere wholly
/// outside one of them cannot make a fragment. The margin of 10⁻⁶ relative
/// covers the f32 vertex arithmetic, so only spheres surely outside go.
#[must_use]
pub fn in_frustum(projection: glam::DMat4, centre: DVec3, radius: f64) -> bool {
    let row = |i: usize| projection.row(i);
    let planes = [
        row(3) + row(0),
        row(3) - row(0),
        row(3) + row(1),
        row(3) - row(1),
        row(2),
        row(3) - row(2),
    ];
    planes.iter().all(|p| {
        let n = p.truncate();
        let length = n.length();
        if length == 0.0 || !length.is_finite() {
            return true;
        }
        let distance = (n.dot(centre) + p.w) / length;
        distance >= -radius - 1e-6 * (radius + centre.length() + 1.0)
    })
}

/// A mesh's bounding sphere carried into view space by `modelview`: the
/// centre transformed, the radius scaled by the Frobenius norm of the linear
/// part (at least its largest singular value).
#[must_use]
pub fn view_bounds(mesh: &Mesh, modelview: glam::DMat4) -> (DVec3, f64) {
    let (centre, radius) = mesh.bounding_sphere();
    let m = DMat3::from_mat4(modelview);
    let scale =
        (m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()).sqrt();
    (modelview.transform_point3(centre), radius * scale)
}

/// Whether a mesh with view-space bounding sphere `bounds` lies wholly in
/// front of the near plane: then, if it is closed, the camera is outside it
/// and its back faces can never be seen. Only then does closedness change a
/// cull decision, so only then is it worth finding ([`crate::mesh::Mesh::is_closed`]).
#[must_use]
pub fn seen_from_outside((centre, radius): (DVec3, f64), near: f64) -> bool {
    centre.z + radius < -near
}

/// The cull mode and front face of an object drawn with `modelview`: its
/// back faces are culled if it asks for it (`cull_back_faces`), or if its
/// mesh is closed — `closed_bounds` is then `Some` of its bounding sphere
/// in view space ([`view_bounds`]) — and seen from outside: that sphere
/// wholly beyond the near plane `near`. Then every ray into it meets a front
/// face first, so culling the back faces skips their fragments and changes
/// no pixel.
#[must_use]
pub fn culling(
    cull_back_faces: bool,
    closed_bounds: Option<(DVec3, f64)>,
    modelview: glam::DMat4,
    near: f64,
) -> (vk::CullModeFlags, vk::FrontFace) {
    // A mirroring transform turns counter-clockwise triangles clockwise.
    let mirrored = DMat3::from_mat4(modelview).determinant() < 0.0;
    let front_face = if mirrored {
        vk::FrontFace::CLOCKWISE
    } else {
        vk::FrontFace::COUNTER_CLOCKWISE
    };
    let seen_from_outside = closed_bounds.is_some_and(|bounds| seen_from_outside(bounds, near));
    let cull = if cull_back_faces || seen_from_outside {
        vk::CullModeFlags::BACK
    } else {
        vk::CullModeFlags::NONE
    };
    (cull, front_face)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transform::Camera;

    #[test]
    fn only_spheres_surely_outside_the_frustum_are_culled() {
        let camera = Camera::default();
        let p = camera.projection(1.0);
        // The default camera looks down −Z from the view-space origin.
        assert!(in_frustum(p, DVec3::new(0.0, 0.0, -3.0), 1.0));
        assert!(
            !in_frustum(p, DVec3::new(0.0, 0.0, 5.0), 1.0),
            "behind the eye"
        );
        assert!(
            !in_frustum(p, DVec3::new(0.0, 0.0, -500.0), 1.0),
            "beyond the far plane"
        );
        assert!(
            !in_frustum(p, DVec3::new(-40.0, 0.0, -3.0), 1.0),
            "far to the left"
        );
        // Straddling the near plane, or a side plane: drawn.
        assert!(in_frustum(p, DVec3::new(0.0, 0.0, 0.5), 1.0));
        let edge = (22.5f64).to_radians().tan() * 3.0;
        assert!(in_frustum(p, DVec3::new(edge + 0.5, 0.0, -3.0), 1.0));
        assert!(!in_frustum(p, DVec3::new(edge + 1.5, 0.0, -3.0), 1.0));
    }
}
