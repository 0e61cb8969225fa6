//! The mesh module's unit tests, one file per concept, and the geometric
//! helpers they share. (The closedness and fitting tests are few, and stay
//! beside their code in `topology.rs` and `bounds.rs`.)

use glam::DVec3;

use super::normals::face_cross;
use super::Mesh;

mod normals;
mod obj;
mod obj_fault;
mod shapes;

fn v3(a: [f32; 3]) -> DVec3 {
    DVec3::from(glam::Vec3::from(a))
}

fn close(a: [f32; 3], b: [f32; 3]) -> bool {
    (v3(a) - v3(b)).length() < 1e-6
}

/// The positions of each triangle, checking that every index is in range.
fn triangles(mesh: &Mesh) -> Vec<[[f32; 3]; 3]> {
    assert_eq!(mesh.indices.len() % 3, 0);
    mesh.indices
        .chunks_exact(3)
        .map(|t| [0, 1, 2].map(|k| mesh.vertices[t[k] as usize].position))
        .collect()
}

/// For a mesh that surrounds the origin: each triangle's `e1 × e2` must
/// point away from the origin, i.e. the corners run counter-clockwise
/// seen from outside.
fn assert_counter_clockwise_from_outside(mesh: &Mesh) {
    for (i, t) in triangles(mesh).into_iter().enumerate() {
        let centroid = (v3(t[0]) + v3(t[1]) + v3(t[2])) / 3.0;
        assert!(
            face_cross(t).dot(centroid) > 0.0,
            "triangle {i} {t:?} is clockwise seen from outside"
        );
    }
}

#[test]
fn errors_are_std_errors() {
    let error: Box<dyn std::error::Error> = Box::new(Mesh::uv_sphere(1, 1).unwrap_err());
    assert!(error.to_string().contains("stacks"));
}
