//! Crease and flat normals.

use glam::DVec3;

use super::{assert_counter_clockwise_from_outside, close, v3};
use crate::mesh::normals::face_normal;
use crate::mesh::{Mesh, Vertex, FALLBACK_NORMAL};

/// The largest angle, in degrees, between two different normals at one
/// position (0 where every position has a single normal).
fn max_normal_split(mesh: &Mesh) -> f64 {
    let mut by_position: std::collections::HashMap<[u32; 3], Vec<DVec3>> =
        std::collections::HashMap::new();
    for v in &mesh.vertices {
        let n = DVec3::from(v.normal.map(f64::from));
        let list = by_position.entry(v.position.map(f32::to_bits)).or_default();
        if !list.contains(&n) {
            list.push(n);
        }
    }
    by_position
        .values()
        .flat_map(|ns| {
            ns.iter().enumerate().flat_map(move |(i, a)| {
                ns[i + 1..]
                    .iter()
                    .map(move |b| a.dot(*b).clamp(-1.0, 1.0).acos())
            })
        })
        .fold(0.0, f64::max)
        .to_degrees()
}

#[test]
fn crease_angle_keeps_cube_edges_sharp_and_a_sphere_smooth() {
    // Measured as the largest angle between the normals that meet at one
    // position: 90° at a sharp cube corner, 0° where the surface is smooth.
    let cube = Mesh::cube();
    let creased = cube.with_crease_normals(30.0);
    assert!(
        (max_normal_split(&creased) - 90.0).abs() < 1e-4,
        "{}",
        max_normal_split(&creased)
    );
    assert!(creased
        .vertices
        .iter()
        .all(|v| v.normal.iter().filter(|c| c.abs() == 1.0).count() == 1));
    let smoothed = cube.with_crease_normals(180.0);
    assert!(
        max_normal_split(&smoothed) < 1e-4,
        "a smoothed cube has one normal per corner"
    );
    let corners: std::collections::HashSet<[u32; 6]> = smoothed
        .vertices
        .iter()
        .map(|v| {
            let [a, b, c] = v.position.map(f32::to_bits);
            let [d, e, f] = v.normal.map(f32::to_bits);
            [a, b, c, d, e, f]
        })
        .collect();
    assert_eq!(
        corners.len(),
        8,
        "8 corners, each with one normal (texture coordinates still differ)"
    );
    let sphere = Mesh::uv_sphere(16, 32).expect("sphere");
    let sphere_creased = sphere.with_crease_normals(30.0);
    assert!(
        max_normal_split(&sphere_creased) < 1e-4,
        "the sphere stays smooth"
    );
    // And the recomputed sphere normals are close to the analytic ones.
    for v in &sphere_creased.vertices {
        let p = DVec3::from(v.position.map(f64::from));
        let n = DVec3::from(v.normal.map(f64::from));
        assert!(p.normalize().dot(n) > 0.99, "{p} {n}");
    }
}

#[test]
fn crease_normals_survive_degenerate_faces() {
    let mut mesh = Mesh::cube();
    // A zero-area triangle (all three corners at one point) in the middle.
    mesh.indices.extend([0, 0, 0]);
    let creased = mesh.with_crease_normals(30.0);
    assert!(creased
        .vertices
        .iter()
        .all(|v| v.normal.iter().all(|c| c.is_finite())));
    assert_eq!(creased.triangle_count(), 13);
}

#[test]
fn flat_normals_unshare_vertices_and_use_face_normals() {
    let sphere = Mesh::uv_sphere(6, 9).unwrap();
    let flat = sphere.with_flat_normals();
    assert_eq!(flat.triangle_count(), sphere.triangle_count());
    assert_eq!(flat.vertices.len(), 3 * flat.triangle_count());
    assert_eq!(
        flat.indices,
        (0..flat.vertices.len() as u32).collect::<Vec<_>>()
    );
    assert_counter_clockwise_from_outside(&flat);
    for corners in flat.vertices.chunks_exact(3) {
        let expected = face_normal([0, 1, 2].map(|i| corners[i].position)).unwrap();
        for corner in corners {
            assert!(close(corner.normal, expected.as_vec3().to_array()));
            assert!((v3(corner.normal).length() - 1.0).abs() < 1e-6);
        }
    }
    // The cube's normals were flat already.
    let cube = Mesh::cube().with_flat_normals();
    assert_eq!(cube.vertices.len(), 36);
    assert!(cube
        .vertices
        .iter()
        .all(|v| v.normal.iter().all(|x| x.abs() == 0.0 || x.abs() == 1.0)));
}

#[test]
fn flat_normals_drop_zero_area_and_broken_triangles() {
    let vertex = |position| Vertex {
        position,
        tex_coord: [0.0, 0.0],
        normal: FALLBACK_NORMAL,
    };
    let mesh = Mesh {
        vertices: vec![
            vertex([0.0, 0.0, 0.0]),
            vertex([1.0, 0.0, 0.0]),
            vertex([0.0, 1.0, 0.0]),
            vertex([2.0, 0.0, 0.0]),
            vertex([f32::NAN, 0.0, 0.0]),
        ],
        // Good, collinear, repeated corner, NaN corner, out of range, and
        // a dangling index that is not a whole triangle.
        indices: vec![0, 1, 2, 0, 1, 3, 1, 1, 2, 4, 1, 2, 0, 1, 99, 0],
    };
    let flat = mesh.with_flat_normals();
    assert_eq!(flat.triangle_count(), 1);
    assert!(flat.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
}
