//! The UV sphere, the grid and the cube: counts, winding, normals and
//! texture coordinates.

use super::{assert_counter_clockwise_from_outside, close, triangles, v3};
use crate::mesh::normals::{face_cross, face_normal};
use crate::mesh::{Mesh, MeshError, MAX_VERTICES};

#[test]
fn sphere_vertex_and_index_counts() {
    for (stacks, slices) in [(2, 3), (3, 4), (8, 16), (17, 5), (64, 128)] {
        let mesh = Mesh::uv_sphere(stacks, slices).unwrap();
        let (st, sl) = (stacks as usize, slices as usize);
        assert_eq!(mesh.vertices.len(), (st + 1) * (sl + 1));
        assert_eq!(mesh.indices.len(), 6 * sl * (st - 1));
        assert_eq!(mesh.triangle_count(), 2 * sl * (st - 1));
    }
}

#[test]
fn sphere_normals_are_unit_and_equal_to_positions() {
    let mesh = Mesh::uv_sphere(9, 14).unwrap();
    for v in &mesh.vertices {
        assert_eq!(v.normal, v.position);
        assert!((v3(v.normal).length() - 1.0).abs() < 1e-6, "{v:?}");
    }
}

#[test]
fn sphere_triangles_are_counter_clockwise_from_outside() {
    for (stacks, slices) in [(2, 3), (5, 7), (16, 32)] {
        assert_counter_clockwise_from_outside(&Mesh::uv_sphere(stacks, slices).unwrap());
    }
}

#[test]
fn sphere_has_no_zero_area_triangle() {
    for (stacks, slices) in [(2, 3), (16, 32), (90, 180)] {
        let mesh = Mesh::uv_sphere(stacks, slices).unwrap();
        for t in triangles(&mesh) {
            assert!(face_cross(t).length() > 1e-7, "degenerate {t:?}");
        }
    }
}

#[test]
fn sphere_tex_coords_and_seam() {
    let (stacks, slices) = (6u32, 8u32);
    let mesh = Mesh::uv_sphere(stacks, slices).unwrap();
    let row = slices as usize + 1;
    for (k, v) in mesh.vertices.iter().enumerate() {
        let (stack, slice) = (k / row, k % row);
        let expected = [slice as f32 / slices as f32, stack as f32 / stacks as f32];
        assert!((v.tex_coord[0] - expected[0]).abs() < 1e-6, "{k}: {v:?}");
        assert!((v.tex_coord[1] - expected[1]).abs() < 1e-6, "{k}: {v:?}");
    }
    // v = 0 is the top of the image, which is the +Y pole.
    assert_eq!(mesh.vertices[0].position, [0.0, 1.0, 0.0]);
    assert!((mesh.vertices[mesh.vertices.len() - 1].position[1] + 1.0).abs() < 1e-7);
    // Both copies of a seam vertex are the same point.
    for stack in 0..=stacks as usize {
        let (first, last) = (
            &mesh.vertices[stack * row],
            &mesh.vertices[stack * row + row - 1],
        );
        assert_eq!(first.position, last.position);
        assert_eq!((first.tex_coord[0], last.tex_coord[0]), (0.0, 1.0));
    }
}

#[test]
fn sphere_texture_is_not_mirrored_from_outside() {
    // Where the sphere faces +Z, u must grow towards +X (to the right of a
    // camera on +Z looking back), and v towards −Y.
    let mesh = Mesh::uv_sphere(4, 4).unwrap();
    let front = mesh
        .vertices
        .iter()
        .find(|v| close(v.position, [0.0, 0.0, 1.0]))
        .unwrap();
    assert_eq!(front.tex_coord, [0.5, 0.5]);
    let right = mesh
        .vertices
        .iter()
        .find(|v| close(v.position, [1.0, 0.0, 0.0]))
        .unwrap();
    assert_eq!(right.tex_coord, [0.75, 0.5]);
}

#[test]
fn sphere_rejects_bad_parameters() {
    for (stacks, slices, needle) in [
        (1, 8, "stacks must be at least 2"),
        (0, 8, "stacks must be at least 2"),
        (8, 2, "slices must be at least 3"),
        (4096, 4096, "16777216"),
        (u32::MAX, 3, "16777216"),
        (u32::MAX, u32::MAX, "u32"),
    ] {
        let error = Mesh::uv_sphere(stacks, slices).unwrap_err();
        assert!(
            matches!(error, MeshError::InvalidSphere { .. }),
            "{error:?}"
        );
        let message = error.to_string();
        assert!(message.contains(needle), "{message:?} lacks {needle:?}");
    }
    // 3 × 5_592_406 is two past the cap; the check must come before any
    // allocation, or this test would take half a gigabyte.
    assert!(Mesh::uv_sphere(2, MAX_VERTICES / 3).is_err());
}

#[test]
fn cube_counts_normals_and_winding() {
    let cube = Mesh::cube();
    assert_eq!(cube.vertices.len(), 24);
    assert_eq!(cube.indices.len(), 36);
    assert_eq!(cube.triangle_count(), 12);
    assert_counter_clockwise_from_outside(&cube);
    let mut seen = Vec::new();
    for triangle in cube.indices.chunks_exact(3) {
        let corners = cube.corners(triangle).unwrap();
        let normal = corners[0].normal;
        // One axis is ±1, the others 0, and it points outward.
        let mut sorted = normal.map(f32::abs);
        sorted.sort_by(f32::total_cmp);
        assert_eq!(sorted, [0.0, 0.0, 1.0], "{normal:?} not axis aligned");
        for corner in corners {
            assert_eq!(corner.normal, normal, "face normal not flat");
            assert_eq!(v3(corner.position).dot(v3(normal)), 1.0, "not outward");
        }
        let true_normal = face_normal(corners.map(|c| c.position)).unwrap();
        assert!(close(true_normal.as_vec3().to_array(), normal));
        if !seen.contains(&normal) {
            seen.push(normal);
        }
    }
    assert_eq!(seen.len(), 6);
    for v in &cube.vertices {
        assert!(v.position.iter().all(|x| x.abs() == 1.0));
        assert!(v.tex_coord.iter().all(|t| *t == 0.0 || *t == 1.0));
    }
}

#[test]
fn cube_faces_use_the_whole_texture_unmirrored() {
    let cube = Mesh::cube();
    for face in cube.vertices.chunks_exact(4) {
        let n = v3(face[0].normal);
        let mut tex: Vec<[f32; 2]> = face.iter().map(|v| v.tex_coord).collect();
        tex.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(tex, [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]);
        // Texture right (du) × texture up (−dv) must be the outward normal.
        let at = |uv: [f32; 2]| v3(face.iter().find(|v| v.tex_coord == uv).unwrap().position);
        let du = at([1.0, 1.0]) - at([0.0, 1.0]);
        let up = at([0.0, 0.0]) - at([0.0, 1.0]);
        assert!(du.cross(up).dot(n) > 0.0, "mirrored face {n}");
    }
}
